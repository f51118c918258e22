"""Flat, frozen arrays describing a hidden set: the hand-over between the hidden-set tracker
and the danger-zone kernels."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class ShadowArrays:
    """N shadows: places on lanes of interest where an unseen vehicle's body could be now.

    Attributes:
        lane: (N,) int index into the LaneGraph.
        lo: (N,) rear end of the shadow in lane arc length [m].
        hi: (N,) front end of the shadow in lane arc length [m].
        v_hi: (N,) upper speed bound of a vehicle inside [m/s] (the lower bound is 0).
        open_rear: (N,) True where vehicles may still enter at the rear from outside the graph.
    """

    lane: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    v_hi: np.ndarray
    open_rear: np.ndarray

    def __len__(self) -> int:
        return int(self.lane.shape[0])

    @staticmethod
    def empty() -> "ShadowArrays":
        z = np.zeros(0)
        return ShadowArrays(lane=np.zeros(0, dtype=np.int64), lo=z, hi=z.copy(), v_hi=z.copy(),
                            open_rear=np.zeros(0, dtype=bool))
