"""The per-tick trace of an episode (``trace.parquet``): one typed row per tick, whose field
order is the column order of the file."""

from __future__ import annotations

from dataclasses import dataclass, fields

import pandas as pd


@dataclass(frozen=True)
class TraceRow:
    """The state at ``t`` and the decision taken at ``t`` (applied from ``t`` on).

    Attributes:
        t: simulation time [s].
        s: ego arc length along its route [m].
        l: ego lateral offset from the route's centreline [m], left positive.
        x: ego footprint centre x, as SUMO reports it [m].
        y: ego footprint centre y, as SUMO reports it [m].
        yaw: ego heading as SUMO reports it [rad], counter-clockwise from +x.
        v_lon: ego speed along the route [m/s].
        v_lat: ego lateral speed [m/s].
        a_lon: longitudinal acceleration decided at ``t`` [m/s^2] (0 on the last tick).
        a_lat: lateral acceleration decided at ``t`` [m/s^2] (0 on the last tick).
        mode: the mode machine's mode after the decision ("open_loop" or "closed_loop").
        plan_ms: wall time of the planner's tick [ms] (0 on the last tick).
        visible_fraction: share of the lane samples of interest in view (0..1).
        hidden_len_m: total length of the tracked hidden set [m].
        pursuer_visible: whether a pursuer is detected.
        gap_to_pursuer_m: smallest footprint gap from the ego to a pursuer [m] (NaN with none).
        collided: whether the ego's footprint overlaps another vehicle's.
        collision_with: comma-separated ids of the vehicles it overlaps ("" with none).
        sumo_collision: whether SUMO reported a collision of the ego this step (cross-check).
        replanned: whether the planner searched for a new plan at this tick.
        nodes_expanded: search nodes expanded at this tick (0 when it did not search).
        plan: on replanning ticks the new plan flattened as t [s], s [m], l [m], v_lon [m/s],
            v_lat [m/s] per waypoint; otherwise empty.
        verify_failed: OpenLoop gave its plan up at this tick (its next state failed
            verification, or it had none), switching to ClosedLoop.
        plan_t0: when the plan in force was made [s] (in ClosedLoop: the plan given up; NaN
            for a planner without a mode machine, or before any plan).
        surprised: something unforeseen happened after ``plan_t0`` up to ``t``: a first
            detection, a detected vehicle lost, or an obstacle off its constant-speed
            prediction (``episode/consistency.py``); asked since the first tick when
            ``plan_t0`` is NaN.
        n_observed: vehicles the ego detects at ``t`` (every kind: background, scripted,
            parked, pursuers).
        signal: SUMO's state character of the next traffic light link on the ego's route
            ahead of its front (``r``, ``y``, ``G``, ...; "" with none left).
    """

    t: float
    s: float
    l: float
    x: float
    y: float
    yaw: float
    v_lon: float
    v_lat: float
    a_lon: float
    a_lat: float
    mode: str
    plan_ms: float
    visible_fraction: float
    hidden_len_m: float
    pursuer_visible: bool
    gap_to_pursuer_m: float
    collided: bool
    collision_with: str
    sumo_collision: bool
    replanned: bool
    nodes_expanded: int
    plan: list[float]
    verify_failed: bool
    plan_t0: float
    surprised: bool
    n_observed: int
    signal: str = ""


#: the columns of ``trace.parquet``, in order
TRACE_COLUMNS = [f.name for f in fields(TraceRow)]


def trace_frame(rows: list[TraceRow]) -> pd.DataFrame:
    """The trace as a DataFrame with ``TRACE_COLUMNS``."""
    # tuples rather than dataclasses.astuple: the plan lists are taken as they are, not copied
    return pd.DataFrame.from_records([tuple(getattr(r, c) for c in TRACE_COLUMNS) for r in rows],
                                     columns=TRACE_COLUMNS)
