"""Fig. 8 snapshots: the game captured from a real episode and drawn."""

from PIL import Image

from occsim.reporting.snapshots import capture, snapshot_figure
from occsim.planning.base import PlannerKind
from occsim.scenarios.loader import load_scenario


def test_committed_ego_has_a_danger_zone_disjoint_from_the_hidden_set(tmp_path):
    sc = load_scenario("junction_pass")
    moments, trace, scene = capture(sc, PlannerKind.HYBRID, (1.0, 5.0))
    assert [round(m.t, 1) for m in moments] == [1.0, 5.0]
    early, late = moments
    # far from the junction the ego can always brake: nothing is dangerous
    assert all(len(iv) == 0 for iv in early.danger.values())
    # close to the junction at 9 m/s, after slowing to look, it is committed: the near lane's
    # end is dangerous...
    assert late.ego.v_lon > 8 and len(late.danger["W2J_0"]) > 0
    # ...but the hybrid only drives there because no hidden pursuer can be in that zone
    l_min = sc.odd.l_min
    for lane, lo, hi in late.hidden:
        for a, b in late.danger.get(lane, ()):
            rear_hi = hi - l_min
            assert rear_hi < a - 0.5 or lo > b + 0.5, (lane, lo, hi, a, b)
    assert len(scene) and set(trace["t"].round(6)) >= {1.0, 5.0}


def test_snapshot_figure_is_written(tmp_path):
    path = snapshot_figure(load_scenario("junction_yield"), PlannerKind.NAIVE, (2.0, 3.0), tmp_path / "s.png",
                           title="t")
    with Image.open(path) as im:
        w, h = im.size
    assert w > 1.5 * h  # two panels side by side
