"""Planner construction by kind."""

from __future__ import annotations

from occsim.errors import OccsimInputError
from occsim.planning.base import Planner, PlannerKind


def parse_kind(name: str) -> PlannerKind:
    try:
        return PlannerKind(name)
    except ValueError:
        raise OccsimInputError(f"unknown planner {name!r} (choose from {', '.join(k.value for k in PlannerKind)})") from None


def make_planner(kind: PlannerKind, context) -> Planner:
    """A fresh planner of ``kind`` on a ``PlanningContext``."""
    if kind is PlannerKind.HYBRID:
        from occsim.planning.hybrid import HybridPlanner
        return HybridPlanner(context)
    if kind is PlannerKind.BASELINE:
        from occsim.planning.baseline import BaselinePlanner
        return BaselinePlanner(context)
    from occsim.planning.naive import NaivePlanner
    return NaivePlanner(context)
