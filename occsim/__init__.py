"""occsim: a SUMO co-simulation harness for safe occlusion-aware driving.

From Python::

    import occsim
    scenario = occsim.load_scenario("junction_pass", duration_s=12.0)
    summary, trace = occsim.run_episode(scenario, "hybrid", seed=0)
    runs = occsim.run_batch("experiments/smoke.toml", workers=2)
    table = occsim.report(runs)

(``occsim.api``; loaded on first use, so ``import occsim`` loads nothing else.)

Packages in layer order, each importing only those before it (docs/DESIGN.md §3.2):
``errors``, ``odd``, ``road``, ``perception``, ``hidden``, ``game``, ``planning`` (pure domain code:
numpy and frozen dataclasses), ``scenarios``, ``sim`` (the only layer that talks to SUMO),
``episode``, ``batch``, ``reporting``, ``campaign``, ``bench``, ``cli``, ``api``.
"""

__version__ = "0.1.0"

__all__ = ["load_scenario", "run_episode", "run_batch", "report", "OccsimInputError", "Planner", "Observation",
           "Decision"]

_EXPORTS = {"load_scenario": "occsim.api", "run_episode": "occsim.api", "run_batch": "occsim.api",
            "report": "occsim.api", "OccsimInputError": "occsim.errors", "Planner": "occsim.planning.base",
            "Observation": "occsim.planning.base", "Decision": "occsim.planning.base"}


def __getattr__(name: str):
    """The public API, imported on first access (PEP 562): no import-time side effects."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'occsim' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals()) + __all__)
