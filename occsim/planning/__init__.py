"""Planners: the lattice and A*, the hybrid, baseline and naive planners, the mode machine,
and the interface every planner (plugged-in ones too) implements: ``Planner.tick(obs, dt) ->
Decision`` with ``obs`` an ``Observation`` (docs/DESIGN.md §3.5)."""

from occsim.planning.base import Decision, Mode, Observation, Planner, integrate

__all__ = ["Decision", "Mode", "Observation", "Planner", "integrate"]
