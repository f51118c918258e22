"""The follower rule the harness enforces on pursuers (docs/DESIGN.md §1.2)."""

import numpy as np

from occsim.odd import ODD
from occsim.scenarios.model import Behaviour, PursuerSpec
from occsim.sim.pursuers import FollowerView, next_speed

SPEC = PursuerSpec(route=("E0",), lane="E0_0", pos_m=0.0, speed_mps=20.0, behaviour=Behaviour.MAX_SPEED)


def _chase(gap, v_f, v_e, ego_brakes, steps=200, dt=0.1):
    """Simulate a max-speed pursuer behind the ego; returns the smallest gap."""
    odd = ODD()
    worst = gap
    for k in range(steps):
        a_e = -8.0 if ego_brakes else 0.0
        v_e_next = max(v_e + a_e * dt, 0.0)
        v_f = next_speed(SPEC, k * dt, v_f, 30.0, odd, dt, FollowerView(gap=gap, ego_speed=v_e))
        gap += 0.5 * (v_e + v_e_next) * dt - v_f * dt
        v_e = v_e_next
        worst = min(worst, gap)
    return worst


def test_a_follower_with_room_to_brake_never_reaches_a_hard_braking_ego():
    rng = np.random.default_rng(2)
    for _ in range(500):
        v_f, v_e = rng.uniform(0, 30), rng.uniform(0, 30)
        need = max(v_f ** 2 - v_e ** 2, 0.0) / 16.0
        gap = need + v_f * 0.1 + 0.5 + rng.uniform(0, 20)
        assert _chase(gap, v_f, v_e, ego_brakes=True) > 0.0


def test_a_follower_is_otherwise_free_to_close_in():
    # far behind a slow ego it keeps its adversarial acceleration and closes most of the gap
    assert _chase(60.0, 10.0, 5.0, ego_brakes=False, steps=150) < 5.0
