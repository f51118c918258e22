"""Planners by name: the three built-in kinds, entry points of the ``occsim.planners`` group and
``package.module:ClassName`` references (docs/DESIGN.md §3.5).

A planner travels through run specs, journals and tables as its *name*, a plain string, and is
built from it in whichever process runs the episode; so a plug-in must be importable there too
(installed, or on ``PYTHONPATH``).
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import inspect
from importlib import metadata
from typing import Any

from occsim.errors import OccsimInputError
from occsim.planning.base import Planner, PlannerKind

#: the entry-point group a package registers its planners in
ENTRY_POINT_GROUP = "occsim.planners"


def _builtin(kind: PlannerKind) -> type[Planner]:
    if kind is PlannerKind.HYBRID:
        from occsim.planning.hybrid import HybridPlanner
        return HybridPlanner
    if kind is PlannerKind.BASELINE:
        from occsim.planning.baseline import BaselinePlanner
        return BaselinePlanner
    from occsim.planning.naive import NaivePlanner
    return NaivePlanner


def _choices() -> str:
    names = [k.value for k in PlannerKind] + sorted(ep.name for ep in metadata.entry_points(group=ENTRY_POINT_GROUP))
    return (f"choose from {', '.join(dict.fromkeys(names))}, an entry point in group {ENTRY_POINT_GROUP!r}, "
            "or package.module:ClassName")


def _checked(name: str, obj: Any) -> type:
    if not inspect.isclass(obj) or not callable(getattr(obj, "tick", None)):
        raise OccsimInputError(f"planner {name!r} is not a class with a tick(obs, dt) method")
    return obj


def _import_reference(name: str) -> type:
    module_name, _, attr = name.partition(":")
    if not module_name or not attr:
        raise OccsimInputError(f"planner {name!r}: a plug-in reference reads package.module:ClassName")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise OccsimInputError(f"planner {name!r}: cannot import {module_name!r} ({exc}); "
                               "is it installed or on PYTHONPATH?") from None
    obj = module
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise OccsimInputError(f"planner {name!r}: module {module_name!r} has no {attr!r}")
        obj = getattr(obj, part)
    return _checked(name, obj)


def planner_class(name: str | PlannerKind) -> type:
    """The class a planner name stands for (raises :class:`OccsimInputError`, one line).

    A built-in kind (``hybrid``, ``baseline``, ``naive``) wins over an entry point of the same
    name; a name with a colon is a ``package.module:ClassName`` reference. Resolutions are
    cached, except classes of ``__main__`` (a notebook may redefine them)."""
    name = planner_name(name)
    if name.startswith("__main__:"):
        return _import_reference(name)
    return _resolved(name)


@functools.lru_cache(maxsize=None)
def _resolved(name: str) -> type:
    try:
        return _builtin(PlannerKind(name))
    except ValueError:
        pass
    if ":" in name:
        return _import_reference(name)
    found = [ep for ep in metadata.entry_points(group=ENTRY_POINT_GROUP) if ep.name == name]
    if not found:
        raise OccsimInputError(f"unknown planner {name!r} ({_choices()})")
    try:
        obj = found[0].load()
    except Exception as exc:  # a broken plug-in package: say which one
        raise OccsimInputError(f"planner {name!r}: entry point {found[0].value!r} failed to load: "
                               f"{type(exc).__name__}: {exc}") from None
    return _checked(name, obj)


planner_class.cache_clear = _resolved.cache_clear  # type: ignore[attr-defined]


def planner_name(planner: str | PlannerKind) -> str:
    """The plain-string name of a planner (a ``PlannerKind`` gives its value)."""
    if isinstance(planner, PlannerKind):
        return planner.value
    if not isinstance(planner, str) or not planner.strip():
        raise OccsimInputError(f"a planner is named by a non-empty string, got {planner!r}")
    return planner.strip()


def parse_planner(planner: str | PlannerKind) -> str:
    """Check that ``planner`` names a planner (importing a plug-in) and return its name."""
    name = planner_name(planner)
    planner_class(name)
    return name


def parse_kind(name: str) -> str:
    """Former name of :func:`parse_planner`."""
    return parse_planner(name)


def claims_safe(planner: str | PlannerKind) -> bool:
    """Whether the planner declares itself safe (class attribute ``claims_safe``): the
    campaign's safety verdict then applies to it (docs/DESIGN.md §6.4)."""
    return bool(getattr(planner_class(planner_name(planner)), "claims_safe", False))


@functools.lru_cache(maxsize=None)
def planner_digest(planner: str | PlannerKind) -> str:
    """16 hex digits over a plug-in's module source ('' for a built-in, which occsim's own code
    digest covers): a batch reruns a plug-in's rows when its code changes."""
    name = planner_name(planner)
    cls = planner_class(name)
    if name in {k.value for k in PlannerKind}:
        return ""
    try:
        source = inspect.getsource(inspect.getmodule(cls))
    except (OSError, TypeError):
        source = f"{cls.__module__}.{cls.__qualname__}"
    return hashlib.sha256(source.encode()).hexdigest()[:16]


def make_planner(planner: str | PlannerKind, context) -> Planner:
    """A fresh planner on a ``PlanningContext``: built-ins and plug-ins alike are constructed as
    ``cls(context)``."""
    return planner_class(planner_name(planner))(context)
