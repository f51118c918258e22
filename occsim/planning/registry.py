"""Planner construction by kind."""

from __future__ import annotations

from occsim.errors import OccsimInputError
from occsim.game.ego import EgoLimits
from occsim.planning.base import Planner, PlannerKind


def parse_kind(name: str) -> PlannerKind:
    try:
        return PlannerKind(name)
    except ValueError:
        raise OccsimInputError(f"unknown planner {name!r} (choose from {', '.join(k.value for k in PlannerKind)})") from None


def make_planner(kind: PlannerKind, limits: EgoLimits, context=None) -> Planner:
    if kind is PlannerKind.NAIVE:
        from occsim.planning.lane_keep import LaneKeepPlanner
        return LaneKeepPlanner(limits)
    raise OccsimInputError(f"planner {kind.value!r} is not available yet in this version")
