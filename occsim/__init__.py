"""occsim: a SUMO co-simulation harness for safe occlusion-aware driving.

Packages in layer order, each importing only those before it (docs/DESIGN.md §3.2):
``errors``, ``odd``, ``road``, ``perception``, ``hidden``, ``game``, ``planning`` (pure domain code:
numpy and frozen dataclasses), ``scenarios``, ``sim`` (the only layer that talks to SUMO),
``episode``, ``batch``, ``reporting``, ``campaign``, ``bench``, ``cli``.
"""

__version__ = "0.1.0"
