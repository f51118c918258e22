"""The ego obeys its traffic signals: a red or yellow light is a stop line for every planner.

A stop line the ego must respect becomes a *wall*: a stopped, zero-speed "vehicle" just past
the line in the route lane, in the observation's obstacles. Every planner already keeps its
plans and Ω clear of a stopped observed vehicle (the lattice edges, the rollouts' collision
check and Ω's leader gap all take it), so the one rule holds for the hybrid, the baseline,
the naive planner and any plug-in that avoids obstacles. The wall does not occlude.

When to stop (the dilemma-zone rule of production stacks): at a light's change to yellow the
ego stops if it can at a comfortable deceleration (half its strongest braking), and otherwise
goes on through that light (it is *committed* to it); at red it stops if it still can at its
strongest braking. Once a wall stands it stays until the light turns green, judged by the
strongest braking, so that a plan braking for it is never released half-way.

States are SUMO's signal characters: ``r`` red, ``y`` yellow, ``u`` red-yellow and ``s``
(a green that requires stopping first, treated as red) stop the ego; ``g``, ``G``, ``o``, ``O``
(off) let it go.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from occsim.game.ego import EgoLimits
from occsim.game.observed import Observed
from occsim.road.lane_graph import LaneGraph
from occsim.road.signals import RouteSignal

STOP_STATES = frozenset("ryus")
#: Length of a stop line's wall along the lane [m]; it ends at the line.
WALL_LENGTH_M = 0.5
#: Room the planners keep to a stopped vehicle ahead: the edges' clearance and Ω's leader
#: margin are 0.3 and 0.5 m; a stop that can only end closer than this cannot be planned [m].
STOP_ROOM_M = 1.0


def signal_state(states: Mapping[str, str], sig: RouteSignal) -> str:
    """The character of ``sig``'s link in its light's state string ('' when unknown)."""
    s = states.get(sig.tls_id, "")
    return s[sig.link_index] if sig.link_index < len(s) else ""


@dataclass
class SignalObeyer:
    """Per episode: which of the route's stop lines the ego must respect now, and how often it
    entered a junction on red.

    Attributes:
        signals: the route's signalised connections (``road.signals.route_signals``).
        limits: the ego's limits (strongest braking, length).
        red_entries: how many times the ego's front crossed a stop line while its light was
            red (the safety metric ``signal_red_entries``).
    """

    signals: tuple[RouteSignal, ...]
    limits: EgoLimits
    red_entries: int = 0
    _walled: set[int] = field(default_factory=set)
    _committed: set[int] = field(default_factory=set)
    _last_front: float | None = None

    def stop_lines(self, states: Mapping[str, str], s_front: float, v: float) -> list[RouteSignal]:
        """The stop lines ahead that the ego must stop at, given the lights' ``states``, the
        route arc length of its front ``s_front`` [m] and its speed ``v`` [m/s]. Call once per
        tick, in time order (it counts red entries and keeps the commitments)."""
        out = []
        b_max = -self.limits.a_lon_min
        for i, sig in enumerate(self.signals):
            ch = signal_state(states, sig)
            if self._last_front is not None and self._last_front < sig.s_line <= s_front and ch == "r":
                self.red_entries += 1
            d = sig.s_line - s_front
            if d < 0 or ch not in STOP_STATES:
                self._walled.discard(i)
                if ch not in STOP_STATES:
                    self._committed.discard(i)
                continue
            if i in self._committed:
                continue
            if i in self._walled:
                # kept while a stop before the line itself is still possible (a closed-loop
                # stop may end nearer than the planners' room)
                keep = v * v / (2 * b_max) <= d
            else:
                b = b_max if ch != "y" else b_max / 2
                keep = v * v / (2 * b) <= d - WALL_LENGTH_M - STOP_ROOM_M
            if keep:
                self._walled.add(i)
                out.append(sig)
            else:
                self._committed.add(i)  # it can no longer stop before the line: go on
        self._last_front = s_front
        return out

    @staticmethod
    def stop_s(lines: list[RouteSignal]) -> float:
        """The route arc length the ego's front must be able to stop before: the first
        line's, less its wall and the planners' room to a stopped vehicle (inf with none)."""
        return min((sig.s_line for sig in lines), default=math.inf) - WALL_LENGTH_M - STOP_ROOM_M

    @staticmethod
    def walls(lines: list[RouteSignal], graph: LaneGraph, t: float) -> Observed:
        """The walls of ``lines`` as non-occluding stopped vehicles at the end of every lane
        of the stop line's edge (the ego may be beside its route lane when it stops: the
        line holds it there too)."""
        ids = {sig.lane_id for sig in lines}
        on_edge = {ln.edge_id for ln in graph.lanes if ln.id in ids}
        lanes = [k for k, ln in enumerate(graph.lanes) if ln.edge_id in on_edge and not ln.is_internal]
        if not lanes:
            return Observed.empty(t)
        # the wall lies on the lane's last WALL_LENGTH_M, ending at the line: on the lane, as
        # an observed vehicle's position must be
        lane_s = [graph.lanes[k].length - WALL_LENGTH_M / 2 for k in lanes]
        width = [graph.lanes[k].width for k in lanes]
        n = len(lanes)
        obs = Observed.on_lanes(graph, [f"stop_line:{graph.lanes[k].id}" for k in lanes], lanes, lane_s,
                                np.zeros(n), np.full(n, WALL_LENGTH_M), width, t=t)
        return Observed(**{**obs.__dict__, "occludes": np.zeros(n, dtype=bool)})
