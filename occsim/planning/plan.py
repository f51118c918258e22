"""An open-loop plan: a chain of lattice edges, each a constant (a_lon, a_lat) for one step,
followed exactly at the simulation tick."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.ego import EgoState
from occsim.planning.base import integrate


@dataclass(frozen=True, eq=False)
class Plan:
    """Attributes:
        states: waypoints from the plan's start (index 0) to its end.
        actions: (K, 2) the edge accelerations leading to waypoints 1..K [m/s^2].
        step_s: duration of an edge [s].
        complete: whether the plan reaches the full horizon.
    """

    states: tuple[EgoState, ...]
    actions: np.ndarray
    step_s: float
    complete: bool

    @property
    def t0(self) -> float:
        return self.states[0].t

    @property
    def t_end(self) -> float:
        return self.states[-1].t

    def __len__(self) -> int:
        return len(self.states) - 1

    def action_at(self, t: float) -> tuple[float, float] | None:
        """The edge acceleration in force at time ``t``, or None past the plan's end."""
        k = int(np.floor((t - self.t0) / self.step_s + 1e-9))
        if k < 0 or k >= len(self.actions):
            return None
        return float(self.actions[k, 0]), float(self.actions[k, 1])

    @staticmethod
    def from_search(result, step_s: float) -> "Plan | None":
        """The plan a search returned (None when it returned no node past the root)."""
        if not result.nodes:
            return None
        return Plan(states=tuple(n.state for n in result.nodes),
                    actions=np.array([n.action for n in result.nodes[1:]], dtype=float), step_s=step_s,
                    complete=result.complete)

    def waypoints(self) -> np.ndarray:
        """(K+1, 5) columns t, s, l, v_lon, v_lat."""
        return np.array([(st.t, st.s, st.l, st.v_lon, st.v_lat) for st in self.states])


def follow(plan: Plan, state: EgoState, dt: float, v_cap: float) -> tuple[EgoState, float, float] | None:
    """The state ``dt`` later following the plan from ``state``, or None past its end."""
    act = plan.action_at(state.t)
    if act is None:
        return None
    nxt = integrate(state, act[0], act[1], dt, v_cap=max(v_cap, state.v_lon))
    return nxt, act[0], act[1]


def remaining_actions(plan: Plan | None, t: float) -> list[tuple[float, float]] | None:
    """The plan's edge actions from time ``t`` on (a seed for the next search), if any."""
    if plan is None:
        return None
    k = int(np.floor((t - plan.t0) / plan.step_s + 1e-9))
    rest = [(float(a), float(b)) for a, b in plan.actions[max(k, 0):]]
    return rest or None
