"""numba kernels of lane-sample visibility, by stage (reference: ``occsim.perception.reference``).

Definition (the reference implements the same one with shapely): a point ``q`` is visible
from the sensor ``s`` iff |q - s| <= r (horizontal), the closed segment [s, q] meets no
occluder polygon (closed sets: touching an edge or a corner blocks; a sensor inside or on an
occluder sees nothing), and the 3-D sight line clears the terrain (see ``terrain.py``).
``occupied`` marks in-range points in the closed footprint of a vehicle occluder.

Stages: ``layout`` (the argument groups and record columns), ``predicates`` (exact
orientation), ``culling`` (angular bins and distances), ``prepare`` (per-pose polygon data),
``pose`` (the per-point tests of one pose), ``batch`` (many poses, visible runs per lane),
``cleared`` (one pose, runs of visible-or-occupied samples per lane: the predicted FOV),
``boxes`` (vehicle boxes appended to the occluders).

Candidates come from ``culling``; blocks of consecutive samples wholly out of range are
skipped at once. The exact tests use the exact orientation predicate: for a strictly convex
occluder, q must be in the closed cone of its front chain (the edges facing the sensor) and
not strictly on the sensor's side of the front edge its sight line passes; for any other
polygon every edge is intersected with the sight segment.
"""

from occsim.perception.kernels.batch import visibility
from occsim.perception.kernels.boxes import append_boxes
from occsim.perception.kernels.layout import OccluderArrays, SampleArrays, TerrainArrays

__all__ = ["OccluderArrays", "SampleArrays", "TerrainArrays", "append_boxes", "visibility"]
