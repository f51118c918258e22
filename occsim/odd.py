"""The operational design domain: what a hidden vehicle may be and do (docs/DESIGN.md §2)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ODD:
    """Bounds on hidden vehicles. All of them are scenario parameters.

    Attributes:
        a_max: largest longitudinal acceleration of a hidden vehicle [m/s^2].
        d_max: largest braking deceleration (positive number) [m/s^2].
        v_tol: how far above the lane's speed limit a hidden vehicle may drive [m/s].
        l_min: shortest hidden vehicle [m]; a shadow shorter than this holds none.
        h_min: height above the road at which a vehicle must be seen to be detected [m].
    """

    a_max: float = 4.0
    d_max: float = 8.0
    v_tol: float = 0.0
    l_min: float = 3.0
    h_min: float = 1.0

    def __post_init__(self) -> None:
        for name in ("a_max", "d_max", "l_min", "h_min"):
            if not getattr(self, name) > 0:
                raise ValueError(f"odd.{name} must be positive, got {getattr(self, name)}")
        if self.v_tol < 0:
            raise ValueError(f"odd.v_tol must be >= 0, got {self.v_tol}")

    def v_max(self, speed_limit: float) -> float:
        """Top speed of a hidden vehicle on a lane with this limit [m/s]."""
        return speed_limit + self.v_tol
