"""The operational design domain: what a hidden vehicle may be and do (docs/DESIGN.md §2)."""

from __future__ import annotations

from dataclasses import dataclass


#: Default braking bound of the vehicles other than the pursuer [m/s^2] (``ODD.d_obs``).
DEFAULT_D_OBS = 4.0


@dataclass(frozen=True)
class ODD:
    """Bounds on hidden vehicles. All of them are scenario parameters.

    Attributes:
        a_max: largest longitudinal acceleration of a hidden vehicle [m/s^2].
        d_max: largest braking deceleration (positive number) [m/s^2].
        v_tol: how far above the lane's speed limit a hidden vehicle may drive [m/s].
        l_min: shortest hidden vehicle [m]; a shadow shorter than this holds none.
        h_min: height above the road at which a vehicle must be seen to be detected [m].
        d_obs: hardest braking (positive number) of every vehicle other than the pursuer:
            scripted, parked and background ones, observed or not [m/s^2]. Behind the ego the
            follower duty (up to d_max) binds them all the same. ``d_obs = d_max`` is the
            model in which an observed vehicle may brake as hard as a hidden one. Default
            4.0 (SUMO's truck ``decel``, the usual minimum braking of responsibility-sensitive
            safety), or d_max if that is lower.
        hidden_obey_signals: whether a hidden vehicle stops at a red light. False (the only
            value built): a vehicle the ego cannot see may run a red light, so the ego's
            green proves nothing about the foe lanes; hidden vehicles are bounded only by
            a_max, d_max and the speed bound. True would need the foe lights' remaining red
            time in PlanSafe's pursuer reach (a light may turn green within the horizon), which
            is not built, so it is refused.
    """

    a_max: float = 4.0
    d_max: float = 8.0
    v_tol: float = 0.0
    l_min: float = 3.0
    h_min: float = 1.0
    d_obs: float | None = None
    hidden_obey_signals: bool = False

    def __post_init__(self) -> None:
        if self.hidden_obey_signals:
            raise ValueError("odd.hidden_obey_signals = true is not supported: hidden vehicles are assumed to "
                             "run red lights (PlanSafe has no bound on when a foe's light turns green)")
        for name in ("a_max", "d_max", "l_min", "h_min"):
            if not getattr(self, name) > 0:
                raise ValueError(f"odd.{name} must be positive, got {getattr(self, name)}")
        if self.v_tol < 0:
            raise ValueError(f"odd.v_tol must be >= 0, got {self.v_tol}")
        if self.d_obs is None:
            object.__setattr__(self, "d_obs", min(DEFAULT_D_OBS, self.d_max))
        if not 0.0 <= self.d_obs <= self.d_max:
            raise ValueError(f"odd.d_obs must be between 0 and odd.d_max ({self.d_max:g}), got {self.d_obs:g}")

    def v_max(self, speed_limit: float) -> float:
        """Top speed of a hidden vehicle on a lane with this limit [m/s]."""
        return speed_limit + self.v_tol
