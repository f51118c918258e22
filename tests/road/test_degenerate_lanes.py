"""Degenerate geometry SUMO accepts: zero-length internal lanes (all shape points equal), as in
the ``ramp`` demo shipped in the eclipse-sumo wheel."""

import math
from pathlib import Path

import numpy as np
import pytest


def _ramp_dir() -> Path:
    import sumo

    d = Path(sumo.SUMO_HOME) / "tools" / "game"
    if not (d / "ramp.sumocfg").exists():
        pytest.skip("this eclipse-sumo wheel ships no tools/game/ramp demo")
    return d


def test_a_zero_length_internal_lane_becomes_a_short_piece_continuing_its_predecessor():
    import sumolib

    from occsim.road.sumo_net import load_network

    path = _ramp_dir() / "ramp" / "ramp.net.xml"
    raw = sumolib.net.readNet(str(path), withInternal=True)
    degenerate = {ln.getID(): ln.getLength() for e in raw.getEdges(withInternal=True) for ln in e.getLanes()
                  if len({tuple(p) for p in ln.getShape()}) == 1}
    net = load_network(path)
    assert len(degenerate) >= 3
    for lid, length in degenerate.items():
        ln = net.lane(lid)
        assert ln.length == pytest.approx(length, abs=1e-6)  # the lane's own declared length
        pred = net.lane(ln.predecessors[0]).centre
        # it starts where its predecessor ends, heading the same way
        assert np.hypot(*(ln.centre.position(0.0) - pred.position(pred.length))) < 0.5
        d = float(ln.centre.heading(0.0) - pred.heading(pred.length))
        assert abs(math.atan2(math.sin(d), math.cos(d))) < 1e-6


def test_the_ramp_demo_runs_end_to_end_from_its_sumocfg(tmp_path):
    """A user scenario against SUMO's own ramp.sumocfg (its 2,500 veh/h demand included) runs;
    the ego drives through a zero-length internal lane onto the off-ramp."""
    from occsim.episode.loop import run_episode
    from occsim.planning.base import PlannerKind
    from occsim.scenarios.loader import load_scenario

    f = tmp_path / "ramp_user.toml"
    f.write_text(f'network = "{_ramp_dir() / "ramp.sumocfg"}"\nduration_s = 8\n[ego]\nroute = ["gneE2", "offramp"]\n'
                 'start_s = 300.0\nstart_speed_mps = 15.0\ngoal_s = 420.0\n')
    sc = load_scenario(str(f))
    assert [p.name for p in sc.route_files] == ["ramp.rou.xml"]
    res = run_episode(sc, PlannerKind("naive"))
    assert res.summary["goal_reached"] and not res.summary["collided"]
    assert res.trace["n_observed"].max() > 0  # its traffic is there and seen
