"""occsim: a SUMO co-simulation harness for safe occlusion-aware driving.

Layers (see DESIGN.md): ``road`` -> ``perception`` -> ``game`` -> ``planning`` are pure domain
code (numpy and frozen dataclasses); ``sim`` is the only layer that talks to SUMO and
``experiments`` the only one that builds DataFrames and figures.
"""

__version__ = "0.1.0"
