"""Pursuers drawn from the tracked hidden set, and the admissibility of scripted ones."""

import numpy as np

from occsim.episode.loop import run_episode
from occsim.hidden.queries import admissible_fronts, contains_vehicle, draw_state
from occsim.hidden.shadows import ShadowArrays
from occsim.planning.base import PlannerKind
from occsim.scenarios.loader import load_scenario


def _shadows():
    return ShadowArrays(lane=np.array([0, 0, 1]), lo=np.array([0.0, 20.0, 5.0]), hi=np.array([10.0, 22.0, 9.0]),
                        v_hi=np.array([12.0, 3.0, 20.0]), open_rear=np.zeros(3, bool))


def test_admissible_fronts_need_the_whole_body_inside_one_shadow():
    ivl, vhi = admissible_fronts(_shadows(), 0, 4.5)
    np.testing.assert_allclose(ivl, [[4.5, 10.0]])       # the 2 m shadow cannot hold the body
    assert list(vhi) == [12.0]
    assert contains_vehicle(_shadows(), 0, 7.0, 4.5, 11.0)
    assert not contains_vehicle(_shadows(), 0, 7.0, 4.5, 12.5)     # too fast for that shadow
    assert not contains_vehicle(_shadows(), 0, 3.0, 4.5, 0.0)      # rear would stick out
    assert not contains_vehicle(_shadows(), 1, 8.0, 4.5, 0.0)


def test_draw_state_spans_the_admissible_positions():
    assert draw_state(_shadows(), 0, 4.5, 0.0, 0.5, 30.0) == (4.5, 6.0)
    front, speed = draw_state(_shadows(), 0, 4.5, 1.0, 1.0, 10.0)
    assert front == 10.0 and speed == 10.0      # capped at the lane's top speed
    assert draw_state(_shadows(), 1, 4.5, 0.5, 0.5, 30.0) is None


def test_a_pursuer_drawn_from_the_hidden_set_spawns_unseen_and_admissible():
    sc = load_scenario("junction_yield", ["pursuer.0.spawn_time_s=2.0", "pursuer.0.pos_frac=0.5",
                                          "pursuer.0.speed_frac=1.0", "duration_s=4"])
    res = run_episode(sc, PlannerKind.NAIVE, seed=0)
    assert res.summary["pursuers_spawned"] == 1 and res.summary["pursuer_admissible"] is True
    at_spawn = res.trace[np.isclose(res.trace["t"], 2.0)]
    assert not bool(at_spawn["pursuer_visible"].iloc[0])


def test_a_pursuer_placed_in_plain_view_after_the_start_is_inadmissible():
    # 2 s in, the stretch of W2J just west of the junction has been seen empty: a vehicle
    # appearing there would have had to come from nowhere
    sc = load_scenario("junction_yield", ["pursuer.0.spawn_time_s=2.0", "pursuer.0.pos_m=190",
                                          "pursuer.0.speed_mps=5", "parked=[]", "duration_s=3"])
    res = run_episode(sc, PlannerKind.NAIVE, seed=0)
    assert res.summary["pursuers_spawned"] == 1 and res.summary["pursuer_admissible"] is False
