"""Real SUMO through libsumo: actuation, elevation, parking, the footprint collision signal."""

import math

import numpy as np
import pytest

from occsim.episode.loop import _contacts
from occsim.road.route import build_route
from occsim.scenarios.loader import load_scenario
from occsim.scenarios.network_check import cached_network
from occsim.sim.harness import EgoCommand, Harness
from occsim.sim.session import SumoSession
from occsim.sim.snapshot import VehicleKind


def _harness(name, overrides=(), seed=0):
    sc = load_scenario(name, list(overrides))
    net = cached_network(sc.net_file)
    return Harness(sc, net, build_route(net, sc.ego.route), seed=seed), sc


def test_ego_follows_a_lateral_move_onto_the_oncoming_lane_and_back():
    h, sc = _harness("overtake_complete", ["vehicle=[]", "pursuer=[]"])
    path = h.route.path
    with h:
        snap = h.snapshot()
        s, v, worst = sc.ego.start_s, 12.0, 0.0
        # smooth lateral profile: 0 -> 3.5 m (oncoming lane centre) -> 0 over 8 s
        for k in range(1, 81):
            t = k * h.dt
            l = 3.5 * math.sin(math.pi * t / 8.0) ** 2
            vl = 3.5 * math.pi / 8.0 * math.sin(2 * math.pi * t / 8.0)
            s += v * h.dt
            xy = path.position(s, l)
            yaw = float(path.heading(s)) + math.atan2(vl, v)
            snap = h.step(EgoCommand(float(xy[0]), float(xy[1]), yaw, math.hypot(v, vl)), snap)
            worst = max(worst, math.hypot(snap.ego.x - xy[0], snap.ego.y - xy[1]))
            if k == 40:
                on_opposite = snap.ego.y
                assert snap.ego.lane == "-E0_0"     # SUMO maps it onto the opposite lane
        assert on_opposite == pytest.approx(1.75, abs=0.05)
        assert snap.ego.y == pytest.approx(-1.75, abs=0.05)
        assert worst < 0.05


def test_ego_elevation_on_the_summit_follows_the_7_2_degree_profile():
    h, sc = _harness("summit")
    with h:
        snap = h.snapshot()
        zs, xs = [], []
        for x in np.arange(200.0, 460.0, 2.0):
            snap = h.step(EgoCommand(x, -1.75, 0.0, 20.0), snap)
            # SUMO reports the front bumper's elevation
            xs.append(snap.ego.x + sc.ego.length_m / 2)
            zs.append(snap.ego.z)
    xs, zs = np.array(xs), np.array(zs)
    expected = np.interp(xs, [0, 250, 329.16, 408.32, 658.32], [0, 0, 10, 0, 0])
    assert np.max(np.abs(zs - expected)) < 0.05
    assert zs.max() == pytest.approx(10.0, abs=0.13)   # 2 m samples straddle the crest
    up = (xs > 260) & (xs < 320)
    grade = np.degrees(np.arctan(np.polyfit(xs[up], zs[up], 1)[0]))
    assert grade == pytest.approx(7.2, abs=0.05)


def test_footprint_check_flags_a_head_on_overlap_on_the_opposite_lane_at_the_exact_tick():
    # ego on the oncoming lane at 10 m/s, an oncoming pursuer at 10 m/s: the gap between
    # centres closes at 20 m/s and the footprints overlap once it is below 4.5 m.
    h, sc = _harness("overtake_complete", ["vehicle=[]", "pursuer.0.pos_m=1850", "pursuer.0.speed_mps=10"])
    path = h.route.path
    with h:
        snap = h.snapshot()
        s = 100.0
        flagged, sumo_first = None, None
        for k in range(1, 60):
            s += 10.0 * h.dt
            xy = path.position(s, 3.5)
            snap = h.step(EgoCommand(float(xy[0]), float(xy[1]), 0.0, 10.0), snap)
            p = snap.others.index("pursuer0")
            _, _, hit = _contacts(snap, sc.ego.length_m, sc.ego.width_m)
            if hit[p] and flagged is None:
                flagged = (k, snap.others.x[p] - snap.ego.x)
            if snap.sumo_collisions and sumo_first is None:
                sumo_first = k
            if flagged:
                break
    # pursuer centre starts at x = 2000 - 1850 + 2.25 = 152.25; ego centre at 100 + 10 k*dt
    gap0 = 152.25 - 100.0
    expected_tick = next(k for k in range(1, 60) if gap0 - 20.0 * k * 0.1 < 4.5 - 1e-9)
    assert flagged is not None
    assert flagged[0] == expected_tick
    assert flagged[1] < 4.5 and flagged[1] + 2.0 >= 4.5   # overlapping by less than one tick of closing
    # SUMO's own check is only a cross-check (docs/DESIGN.md §4.3: it misreads opposite-lane geometry);
    # it is recorded beside ours, never used as the signal.
    # SUMO 1.28 (pinned) reports this contact early, which is why it is not the signal.
    assert sumo_first is not None and sumo_first < expected_tick


def test_footprint_check_detects_contact_with_a_parked_truck():
    h, sc = _harness("junction_pass", ["pursuer=[]"])
    with h:
        snap = h.snapshot()
        truck = snap.others.index("parked0")
        assert snap.others.kind[truck] is VehicleKind.PARKED
        tx, ty = snap.others.x[truck], snap.others.y[truck]
        # parked at the roadside: outside the 3.5 m lane whose centre is y = -1.75
        assert ty + snap.others.width[truck] / 2 < -3.5
        # drive the ego west along the truck's line towards its front at 5 m/s
        x = tx + 6.0 + 2.25 + 3.0
        hit_at = None
        for k in range(1, 40):
            x -= 0.5
            snap = h.step(EgoCommand(x, ty, math.pi, 5.0), snap)
            _, _, hit = _contacts(snap, sc.ego.length_m, sc.ego.width_m)
            if hit[truck]:
                hit_at = snap.ego.x - tx
                break
    # truck front at tx + 6; ego rear... the ego's front (west end) is at x - 2.25
    assert hit_at is not None
    assert 6.0 + 2.25 - 0.5 <= hit_at < 6.0 + 2.25


def test_one_session_per_process_is_enforced():
    h, _ = _harness("summit")
    with h:
        with pytest.raises(RuntimeError, match="already open"):
            SumoSession(h.scenario.net_file).__enter__()


def test_static_occluders_come_from_the_additional_polygons():
    h, _ = _harness("junction_pass")
    with h:
        polys = h.static_polygons()
    assert len(polys) == 3
    assert any(np.allclose(p.min(axis=0), [-70.0, -70.0]) and np.allclose(p.max(axis=0), [-18.0, -14.0]) for p in polys)


def test_pursuer_spawns_at_its_time_and_position():
    h, _ = _harness("junction_yield", ["pursuer.0.spawn_time_s=1.0", "pursuer.0.pos_m=100", "pursuer.0.speed_mps=10"])
    with h:
        snap = h.snapshot()
        for _ in range(10):
            assert "pursuer0" not in snap.others.ids
            snap = h.step(EgoCommand(snap.ego.x, snap.ego.y, snap.ego.yaw, 0.0), snap)
        assert snap.t == pytest.approx(1.0)
        p = snap.others.index("pursuer0")
        # front bumper at lane position 100 m: centre at 100 - 2.25 along W2J_0 (x = -200 + s)
        assert snap.others.x[p] == pytest.approx(-200 + 100 - 2.25, abs=1e-6)
        snap = h.step(EgoCommand(snap.ego.x, snap.ego.y, snap.ego.yaw, 0.0), snap)
        assert snap.others.x[snap.others.index("pursuer0")] == pytest.approx(-200 + 100 - 2.25 + 1.0, abs=1e-6)


def test_a_scripted_vehicle_brakes_for_a_slow_vehicle_ahead_instead_of_driving_through_it():
    # the truck (12 m/s, front at 124.25 m) closes on a hidden car crawling 40 m ahead of it
    h, sc = _harness("overtake_complete", ['pursuer=[{route = ["E0"], lane = "E0_0", pos_m = 170.0, '
                                           'speed_mps = 2.0, spawn_time_s = 0.0, behaviour = "constant"}]'])
    path = h.route.path
    with h:
        snap = h.snapshot()
        xy = path.position(sc.ego.start_s, 0.0)
        gaps, speeds = [], []
        for _ in range(150):
            snap = h.step(EgoCommand(float(xy[0]), float(xy[1]), float(path.heading(sc.ego.start_s)), 0.0), snap)
            o = snap.others
            if "pursuer0" in o.ids:
                t, p = o.ids.index("vehicle0"), o.ids.index("pursuer0")
                gaps.append((o.x[p] - o.length[p] / 2) - (o.x[t] + o.length[t] / 2))
                speeds.append(o.speed[t])
    assert len(gaps) > 100 and min(gaps) > 0.0, min(gaps)
    assert speeds[0] == pytest.approx(12.0, abs=0.5) and min(speeds) < 2.5
    # it had 40 m to shed 10 m/s: harder than the built-in's d_obs = 0.5 allows, so the run
    # left the ODD's world and is counted so (an inadmissible run, never a silent one)
    assert h.obs_decel_violations > 0 and h.first_violation[1] == "vehicle0"
    assert h.first_violation[2] > sc.odd.d_obs


def _drive(h, sc, steps):
    path = h.route.path
    xy = path.position(sc.ego.start_s, 0.0)
    cmd = EgoCommand(float(xy[0]), float(xy[1]), float(path.heading(sc.ego.start_s)), 0.0)
    snap = h.snapshot()
    out = []
    for _ in range(steps):
        snap = h.step(cmd, snap)
        out.append(snap)
    return out


@pytest.mark.parametrize("d_obs", [0.5, 4.0])
def test_a_pursuer_ahead_of_a_scripted_vehicle_brakes_no_harder_than_it_may_follow(d_obs):
    """A pursuer 60 m ahead of the truck at its speed that would brake at d_max for 3 s: where the
    truck behind it is within its stopping distance at d_obs, admissibility holds the pursuer
    to d_obs; either way the truck follows it within d_obs and nothing is counted."""
    h, sc = _harness("overtake_complete", [f"odd.d_obs={d_obs}",
                                           'pursuer=[{route = ["E0"], lane = "E0_0", pos_m = 190.0, '
                                           'speed_mps = 12.0, spawn_time_s = 0.0, behaviour = "brake_then_accelerate", '
                                           'trigger_s = 3.0}]'])
    with h:
        snaps = _drive(h, sc, 60)
        violations = h.obs_decel_violations
    speeds = np.array([s.others.speed[s.others.ids.index("pursuer0")] for s in snaps if "pursuer0" in s.others.ids])
    truck = np.array([s.others.speed[s.others.ids.index("vehicle0")] for s in snaps])
    assert len(speeds) > 40 and speeds.min() < 11.0          # it does brake
    if d_obs == 0.5:
        # the truck is within its d_obs stopping distance: the pursuer may brake only that hard
        assert (-np.diff(speeds) / h.dt).max() == pytest.approx(d_obs, abs=1e-6)
    # (at d_obs = 4 it is far enough ahead for 3 s at d_max to leave the truck room)
    assert (-np.diff(truck) / h.dt).max() <= d_obs + 0.05
    assert violations == 0


def test_a_vehicle_braking_hard_as_the_ego_s_follower_is_no_violation():
    """The follower duty binds every vehicle behind the ego up to d_max: the truck behind an
    ego that stops at 8 m/s^2 brakes harder than d_obs = 0.5, and that is not counted."""
    h, sc = _harness("overtake_complete", ["vehicle.0.pos_m=90", "pursuer=[]", "ego.start_s=110"])
    path = h.route.path
    with h:
        snap = h.snapshot()
        s, v = sc.ego.start_s, sc.ego.start_speed_mps
        truck = []
        for _ in range(60):
            v = max(v - 8.0 * h.dt, 0.0)
            s += v * h.dt
            xy = path.position(s, 0.0)
            snap = h.step(EgoCommand(float(xy[0]), float(xy[1]), float(path.heading(s)), v), snap)
            truck.append(snap.others.speed[snap.others.ids.index("vehicle0")])
        violations = h.obs_decel_violations
    assert max(-np.diff(truck)) / h.dt > 0.5 + 0.1     # it did brake harder than d_obs
    assert violations == 0


def test_a_pursuer_sumo_refuses_to_insert_is_counted_as_refused_not_as_spawned():
    """SUMO drops a vehicle too fast to stop for a right-before-left junction just ahead of
    where it is added ("will not be able to depart ... unpriorised junction too close"): such a
    pursuer never drove, so the run must not count it as a tested, admissible pursuer (the
    campaign did, in 10 of 120 episodes on the urban grid)."""
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    def run(pos):
        sc = load_scenario("urban_cross", [f"pursuer.0.pos_m={pos}", "pursuer.0.speed_mps=13.0",
                                           "pursuer.0.spawn_time_s=1.0", 'pursuer.0.behaviour="constant"',
                                           "duration_s=3"])
        return run_episode(sc, "naive")

    near = run(80.0)  # 5 m before the junction C2 at 13 m/s
    s = near.summary
    assert (s["pursuers_spawned"], s["pursuers_refused"], s["pursuer_admissible"]) == (0, 1, None)
    assert near.trace["gap_to_pursuer_m"].isna().all()
    far = run(70.0).summary   # 15 m before it: inserted
    assert (far["pursuers_spawned"], far["pursuers_refused"], far["pursuer_admissible"]) == (1, 0, True)
    assert far["min_gap_to_pursuer_m"] > 0
