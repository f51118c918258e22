

def test_traffic_findings_tell_seeds_and_variants_apart():
    import pandas as pd

    from occsim.reporting.findings import traffic_findings

    def run(scenario, seed, progress, cl=0):
        return {"scenario": scenario, "planner": "hybrid", "seed": seed, "status": "ok", "progress_m": progress,
                "closed_loop_ticks": cl, "min_speed_mps": 3.0, "mean_speed_mps": 9.0, "ticks": 200}

    runs = pd.DataFrame([run("a", 0, 100.0), run("a_traffic", 0, 100.0), run("a_traffic", 1, 90.0),
                         run("b", 0, 50.0), run("b_traffic", 0, 50.0), run("b_traffic", 1, 50.001),
                         run("c_traffic", 0, 10.0)])
    got = {(f.scenario, "seeds" if "between seeds" in f.claim else "variant"): f for f in traffic_findings(runs)}
    assert got[("a_traffic", "seeds")].holds and got[("a_traffic", "variant")].holds
    assert "1 of 2 seeds equal" in got[("a_traffic", "variant")].evidence
    # equal to the centimetre: the same outcome
    assert got[("b_traffic", "seeds")].holds is False and got[("b_traffic", "variant")].holds is False
    assert got[("c_traffic", "seeds")].holds is None and got[("c_traffic", "variant")].holds is None
    # a failed run does not count as a seed
    runs.loc[2, "status"] = "error"
    assert {(f.scenario, f.holds) for f in traffic_findings(runs) if "between seeds" in f.claim} >= {("a_traffic", None)}
