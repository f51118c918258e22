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
        bound: (N,) True where every vehicle in the shadow, and every later entrant into its
            lane, is bound by the follower duty towards the ego (docs/DESIGN.md §1.2, duty
            history); default all False.
    """

    lane: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    v_hi: np.ndarray
    open_rear: np.ndarray
    bound: np.ndarray | None = None

    def __post_init__(self):
        if self.bound is None:
            object.__setattr__(self, "bound", np.zeros(len(self.lane), dtype=bool))
        elif np.shape(self.bound) != np.shape(self.lane):
            raise ValueError(f"bound must have one flag per shadow ({len(self.lane)}), got shape {np.shape(self.bound)}")

    def __len__(self) -> int:
        return int(self.lane.shape[0])

    @staticmethod
    def empty() -> "ShadowArrays":
        z = np.zeros(0)
        return ShadowArrays(lane=np.zeros(0, dtype=np.int64), lo=z, hi=z.copy(), v_hi=z.copy(),
                            open_rear=np.zeros(0, dtype=bool), bound=np.zeros(0, dtype=bool))

    def concat(self, other: "ShadowArrays") -> "ShadowArrays":
        """These shadows followed by ``other``'s (flags included)."""
        if len(other) == 0:
            return self
        if len(self) == 0:
            return other
        return ShadowArrays(*(np.concatenate([getattr(self, f), getattr(other, f)])
                              for f in ("lane", "lo", "hi", "v_hi", "open_rear", "bound")))
