"""What a sensor pose clears of the sampled lanes, as intervals, in one kernel call.

"Cleared" is what the hidden-set tracker is told (docs/DESIGN.md §1.3): the maximal runs of
lane samples that are visible or occupied, each the closed interval ``[s_i, s_j]`` of lane
arc length from its first to its last sample. ``LaneClearing.runs`` gives exactly the runs of
``lane_visibility(...).visible | .occupied`` (the reference path: ``runs_reference``) without
building the masks, the Sensor or the LaneVisibility in Python. It is the predicted field of
view's fast path: a planner asks it once for every search node it expands.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from occsim.perception.occluders import Occluders
from occsim.perception.terrain import Terrain
from occsim.perception.visibility import BLOCK_SIZE, DEFAULT_BINS, LaneSamples, Sensor, lane_visibility

_FLAT = Terrain.flat()


@dataclass(frozen=True, eq=False)
class LaneClearing:
    """One sensor (height, range), target height, lane samples and terrain, packed once.

    Attributes:
        samples: the lane samples.
        terrain: the road surface (None: flat).
        height: eye height above the road [m].
        range: horizontal range [m].
        h_min: height above the road at which a vehicle must be seen [m].
        nbins: angular bins of the culling (speed only).
        kernel: all of it as the kernel's one argument (``kernels.cleared.ClearingArrays``).
    """

    samples: LaneSamples
    terrain: Terrain | None
    height: float
    range: float
    h_min: float
    nbins: int
    kernel: object = field(repr=False)

    @staticmethod
    def build(samples: LaneSamples, terrain: Terrain | None, height: float, range: float, h_min: float,
              nbins: int = DEFAULT_BINS) -> "LaneClearing":
        from occsim.perception.kernels.cleared import ClearingArrays

        Sensor(0.0, 0.0, 0.0, height, range)  # validates height and range
        if not h_min > 0:
            raise ValueError(f"h_min must be positive, got {h_min}")
        ter = _FLAT if terrain is None else terrain
        kernel = ClearingArrays(samples.xyz, samples.blocks, BLOCK_SIZE, samples.lane_of, len(samples.lane_ids),
                                samples.s, ter.xy, ter.offsets, ter.plane, float(height), float(range),
                                float(h_min), int(nbins))
        return LaneClearing(samples=samples, terrain=terrain, height=float(height), range=float(range),
                            h_min=float(h_min), nbins=int(nbins), kernel=kernel)

    def runs(self, x: float, y: float, z: float, occluders: Occluders) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cleared runs from a sensor at (x, y) [m] over road elevation ``z`` [m].

        Returns:
            off (L+1,) int64, lo (M,), hi (M,) [m]: lane ``j`` (of ``samples.lane_ids``) owns
            the closed intervals ``[lo, hi]`` at ``off[j]:off[j+1]``, sorted and disjoint.
        """
        from occsim.perception.kernels.cleared import cleared_runs

        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            raise ValueError(f"sensor position must be finite, got ({x}, {y}, {z})")
        return cleared_runs(float(x), float(y), float(z), self.kernel, occluders.kernel_arrays())

    def runs_reference(self, x: float, y: float, z: float,
                       occluders: Occluders) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``runs`` the long way: ``lane_visibility``'s masks, their union, and its runs
        found sample by sample in plain Python."""
        sensor = Sensor(x=x, y=y, z=z, height=self.height, range=self.range)
        vis = lane_visibility(sensor, occluders, self.samples, self.terrain, self.h_min, self.nbins)
        cleared = vis.visible | vis.occupied
        smp = self.samples
        n_lanes = len(smp.lane_ids)
        lo, hi, count = [], [], [0] * n_lanes
        for j in range(n_lanes):
            a, b = int(smp.offsets[j]), int(smp.offsets[j + 1])
            i = a
            while i < b:
                if not cleared[i]:
                    i += 1
                    continue
                k = i
                while k + 1 < b and cleared[k + 1]:
                    k += 1
                lo.append(float(smp.s[i]))
                hi.append(float(smp.s[k]))
                count[j] += 1
                i = k + 1
        off = np.concatenate([[0], np.cumsum(count)]).astype(np.int64)
        return off, np.array(lo, dtype=float), np.array(hi, dtype=float)
