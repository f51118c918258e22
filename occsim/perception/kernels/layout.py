"""What the visibility kernels take: the three groups of arrays, and the named columns of
their box and plane records.

Each group travels as one named tuple (built per call from ``Occluders``, ``Terrain`` and
``LaneSamples``, whose arrays it shares), so a kernel takes a handful of arguments instead of
every array field by field.
"""

from __future__ import annotations

from collections import namedtuple

# columns of an axis-aligned box record (occluder bounding boxes, sample-block boxes) [m]
XMIN, YMIN, XMAX, YMAX = 0, 1, 2, 3
BOX_COLS = 4
# columns of a terrain plane record: the surface is z = A + B x + C y [m] over the primitive,
# whose highest point is ZMAX [m] (the order ``Terrain.plane`` is built in)
PLANE_A, PLANE_B, PLANE_C, PLANE_ZMAX = 0, 1, 2, 3

OccluderArrays = namedtuple("OccluderArrays", ["xy", "off", "veh", "convex", "box"])
OccluderArrays.__doc__ = """Occluder polygons (``Occluders``): vertices (V, 2) counter-clockwise [m],
offsets (P+1,), vehicle flags (P,), strict-convexity flags (P,), bounding boxes (P, 4) [m]."""

TerrainArrays = namedtuple("TerrainArrays", ["xy", "off", "plane"])
TerrainArrays.__doc__ = """Terrain primitives (``Terrain``): vertices (V, 2) [m], offsets (T+1,),
planes (T, 4) (columns ``PLANE_*``)."""

SampleArrays = namedtuple("SampleArrays", ["pts", "blocks", "block_size", "lane_of", "n_lanes", "s"])
SampleArrays.__doc__ = """Target points: (N, 3) points on the road [m]; (B, 4) boxes of runs of
``block_size`` consecutive points [m]; (N,) lane index of each point (points grouped by lane,
in order) out of ``n_lanes``; (N,) lane arc lengths [m]."""
