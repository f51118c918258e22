"""The ego's family of evasive manoeuvres and their rollouts to the invariant safe set Ω.

A manoeuvre is a longitudinal profile (max, mild or gentle brake, hold, max accel, speed kept in
[0, v_cap]; or merge braking: full braking that stops at a merge speed while the ego moves
sideways, because standing still it could not move sideways within the heading bound) times a
lateral target (the centre of the lane the ego is in, or of any lane of
its own direction). The lateral move is a cubic Hermite from the current (l, v_lat) to
(target, 0) whose duration is the shortest one keeping |a_lat| <= a_lat and the heading
deviation atan(v_lat / v_lon) within the tables' bound; during it the longitudinal
acceleration is clipped to sqrt(a_total^2 - a_lat^2) (friction circle). A move that would cut
into an observed vehicle of the target lane waits (in steps of dt) until it clears it. The
rollout ends at the first state in Ω, after which the Ω policy (a full stop in the lane) is
appended. A rollout is rejected if it leaves the road or the grid, exceeds the heading bound,
touches an observed vehicle's constant-speed prediction (followers in the ego's lane excepted
once in Ω) or does not reach Ω within the horizon.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum, IntEnum

import numpy as np

from occsim.game.ego import EgoLimits, EgoState
from occsim.game.kernels import records as R
from occsim.game.kernels.rollout import rollout_kernel


class Longitudinal(Enum):
    """Longitudinal profiles of the family."""

    MAX_BRAKE = "max_brake"
    MILD_BRAKE = "mild_brake"
    GENTLE_BRAKE = "gentle_brake"
    HOLD = "hold"
    MAX_ACCEL = "max_accel"
    MERGE_BRAKE = "merge_brake"

    def accel(self, limits: EgoLimits) -> float:
        """Commanded acceleration [m/s^2]."""
        return {Longitudinal.MAX_BRAKE: limits.a_lon_min, Longitudinal.MILD_BRAKE: limits.a_lon_min / 2,
                Longitudinal.GENTLE_BRAKE: limits.a_lon_min / 4,
                Longitudinal.HOLD: 0.0, Longitudinal.MAX_ACCEL: limits.a_lon_max,
                Longitudinal.MERGE_BRAKE: limits.a_lon_min}[self]

    def floor(self, params: "ManoeuvreParams") -> float:
        """Speed at which braking stops during a lateral move [m/s] (0: none)."""
        return params.v_merge if self is Longitudinal.MERGE_BRAKE else 0.0


# the gentle brake matters when a lateral move is long (pulling back in from the oncoming
# lane): a harder brake stops the ego before the move can end within the heading bound; merge
# braking drops back behind a vehicle the ego is alongside (an aborted overtake) as fast as
# possible and still completes the move
LONGITUDINALS = (Longitudinal.MAX_BRAKE, Longitudinal.MILD_BRAKE, Longitudinal.GENTLE_BRAKE, Longitudinal.HOLD,
                 Longitudinal.MAX_ACCEL, Longitudinal.MERGE_BRAKE)


class RolloutStatus(IntEnum):
    """Why a rollout was kept or rejected (values shared with the kernel)."""

    FEASIBLE = R.ST_FEASIBLE
    OFF_ROAD = R.ST_OFF_ROAD
    COLLISION = R.ST_COLLISION
    NO_OMEGA = R.ST_NO_OMEGA
    HEADING = R.ST_HEADING
    DUPLICATE = R.ST_DUPLICATE


@dataclass(frozen=True)
class ManoeuvreParams:
    """Parameters of the manoeuvre family and its rollouts.

    Attributes:
        dt: rollout time step [s].
        horizon_s: time allowed to reach Ω [s].
        a_lat: lateral acceleration bound of lateral moves [m/s^2].
        psi_max: largest heading deviation from the path [rad] (also the tables' bound).
        n_psi: heading-deviation bins of the occupancy tables.
        v_lat_eps: lateral speed counted as zero [m/s].
        v_cap: ego speed cap [m/s]; None: the highest speed limit of the route's normal lanes.
        lead_margin: extra gap kept to an observed leader in Ω [m].
        lat_margin: lateral clearance used to time a merge past an observed vehicle [m].
        lon_margin: longitudinal clearance used to time a merge [m].
        road_tol: tolerance of the road-edge test [m].
        omega_margin: clearance of Ω footprints to lane edges and junctions [m].
        v_merge: speed that merge braking holds until its lateral move ends [m/s].
    """

    dt: float = 0.1
    horizon_s: float = 8.0
    a_lat: float = 4.0
    psi_max: float = 0.4
    n_psi: int = 5
    v_lat_eps: float = 1e-3
    v_cap: float | None = None
    lead_margin: float = 0.5
    lat_margin: float = 0.3
    lon_margin: float = 0.5
    road_tol: float = 0.05
    omega_margin: float = 0.1
    v_merge: float = 5.0

    @property
    def horizon_steps(self) -> int:
        return int(round(self.horizon_s / self.dt))


@dataclass(frozen=True)
class Manoeuvre:
    """One member of the family, fully determined from the ego state it starts at.

    Attributes:
        longitudinal: the longitudinal profile.
        a_lon: acceleration applied until Ω is reached [m/s^2].
        l_target: lateral target, route frame [m].
        lat_delay: wait before the lateral move starts [s].
        lat_duration: duration of the lateral move [s] (0: none); after t_omega the lateral
            position is held.
        v_lat_start: lateral speed the move starts from [m/s].
        t_omega: time at which Ω is reached [s] (NaN if never).
        a_tail: braking of the Ω policy after t_omega [m/s^2].
        v_cap: speed cap [m/s].
        v_floor: braking before t_omega stops at this speed [m/s] (0: none).
    """

    longitudinal: Longitudinal
    a_lon: float
    l_target: float
    lat_delay: float
    lat_duration: float
    v_lat_start: float
    t_omega: float
    a_tail: float
    v_cap: float
    v_floor: float = 0.0

    def states(self, ego: EgoState, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(s, l, v_lon, v_lat) at times ``t`` [s] after ``ego`` (closed form, numpy)."""
        t = np.asarray(t, dtype=float)
        tom = self.t_omega if np.isfinite(self.t_omega) else np.inf
        pre = np.minimum(t, tom)
        s, v = _lon(ego.s, ego.v_lon, self.a_lon, self.v_cap, pre, self.v_floor)
        if np.isfinite(tom):
            s_om, v_om = _lon(ego.s, ego.v_lon, self.a_lon, self.v_cap, np.asarray(tom), self.v_floor)
            s2, v2 = _lon(float(s_om), float(v_om), self.a_tail, self.v_cap, np.maximum(t - tom, 0.0))
            s = np.where(t > tom, s2, s)
            v = np.where(t > tom, v2, v)
        if self.lat_duration > 0:
            # the Ω policy keeps the lateral position reached at t_omega
            l, vl = _hermite(ego.l, self.v_lat_start, self.l_target, self.lat_delay, self.lat_duration, pre)
            vl = np.where(t > tom, 0.0, vl)
        else:
            l, vl = np.full(t.shape, ego.l), np.zeros(t.shape)
        return s, l, v, vl


def _lon(s0: float, v0: float, a: float, vcap: float, t: np.ndarray, v_floor: float = 0.0):
    """Constant acceleration with the speed kept in [0, vcap], braking stopping at v_floor
    (numpy reference)."""
    if a < 0 and v_floor > 0:
        if v0 <= v_floor:
            return s0 + v0 * t, np.full(np.shape(t), v0)
        t1 = (v0 - v_floor) / -a
        return (np.where(t <= t1, s0 + v0 * t + 0.5 * a * t ** 2, s0 + v0 * t1 + 0.5 * a * t1 ** 2 + v_floor * (t - t1)),
                np.where(t <= t1, v0 + a * t, v_floor))
    if a > 0 and v0 < vcap:
        t1 = (vcap - v0) / a
        s = np.where(t <= t1, s0 + v0 * t + 0.5 * a * t ** 2, s0 + v0 * t1 + 0.5 * a * t1 ** 2 + vcap * (t - t1))
        return s, np.where(t <= t1, v0 + a * t, vcap)
    if a < 0:
        t1 = v0 / -a
        return (np.where(t <= t1, s0 + v0 * t + 0.5 * a * t ** 2, s0 + v0 ** 2 / (-2 * a)),
                np.where(t <= t1, v0 + a * t, 0.0))
    return s0 + v0 * t, np.full(np.shape(t), v0)


def _hermite(l0: float, v0: float, lt: float, delay: float, T: float, t: np.ndarray):
    u = np.clip((t - delay) / T, 0.0, 1.0)
    h00, h10, h01 = 2 * u ** 3 - 3 * u ** 2 + 1, u ** 3 - 2 * u ** 2 + u, -2 * u ** 3 + 3 * u ** 2
    l = h00 * l0 + h10 * T * v0 + h01 * lt
    v = ((6 * u ** 2 - 6 * u) * l0 + (3 * u ** 2 - 4 * u + 1) * T * v0 + (-6 * u ** 2 + 6 * u) * lt) / T
    v = np.where(u >= 1.0, 0.0, np.where(t <= delay, v0 if delay == 0 else 0.0, v))
    return l, v


@dataclass(frozen=True, eq=False)
class Rollouts:
    """The rolled-out family from one ego state (M manoeuvres, N steps of dt).

    Attributes:
        ego: the start state.
        manoeuvres: the M manoeuvres.
        status: (M,) RolloutStatus values.
        s: (M, N) path arc length [m] (NaN past n_steps).
        l: (M, N) lateral offset [m].
        v_lon: (M, N) longitudinal speed [m/s].
        v_lat: (M, N) lateral speed [m/s].
        n_steps: (M,) states per rollout, the last one stopped in Ω (for feasible ones).
        omega_step: (M,) first step in Ω (-1 if none).
        dt: step [s].
    """

    ego: EgoState
    manoeuvres: tuple[Manoeuvre, ...]
    status: np.ndarray
    s: np.ndarray
    l: np.ndarray
    v_lon: np.ndarray
    v_lat: np.ndarray
    n_steps: np.ndarray
    omega_step: np.ndarray
    dt: float

    def __len__(self) -> int:
        return len(self.manoeuvres)

    @property
    def feasible(self) -> np.ndarray:
        """(M,) True for kept rollouts (duplicates of an earlier one are not counted)."""
        return self.status == int(RolloutStatus.FEASIBLE)

    def progress(self) -> np.ndarray:
        """(M,) where each rollout finally stops [m] (-inf for rejected ones)."""
        out = np.full(len(self), -np.inf)
        kept = (self.status == int(RolloutStatus.FEASIBLE)) | (self.status == int(RolloutStatus.DUPLICATE))
        rows = np.nonzero(kept)[0]
        out[rows] = self.s[rows, self.n_steps[rows] - 1]
        return out


def rollouts_from_work(ego: EgoState, work, n: int, limits: EgoLimits, v_cap: float, dt: float,
                       v_lat_eps: float = 1e-3) -> Rollouts:
    """Copy the kernel workspace into a Rollouts (the first n rollouts)."""
    mi, mf = work.mi[:n].copy(), work.mf[:n].tolist()
    N = work.S.shape[1]
    mask = np.arange(N)[None, :] < mi[:, R.MI_N_STEPS:R.MI_N_STEPS + 1]
    arr = [np.where(mask, a[:n], np.nan) for a in (work.S, work.L, work.VLON, work.VLAT)]
    v0 = ego.v_lat if abs(ego.v_lat) > v_lat_eps else 0.0
    cols = [R.MI_OMEGA_STEP, R.MI_ACCEL, R.MI_LATERAL]
    mans = [Manoeuvre(longitudinal=LONGITUDINALS[a_idx], a_lon=f[R.MF_A_EFF], l_target=f[R.MF_L_TARGET],
                      lat_delay=f[R.MF_DELAY], lat_duration=f[R.MF_T_LAT] if lat == 1 else 0.0, v_lat_start=v0,
                      t_omega=om * dt if om >= 0 else np.nan, a_tail=limits.a_lon_min, v_cap=v_cap,
                      v_floor=f[R.MF_V_FLOOR])
            for (om, a_idx, lat), f in zip(mi[:, cols].tolist(), mf)]
    return Rollouts(ego=ego, manoeuvres=tuple(mans), status=mi[:, R.MI_STATUS].copy(), s=arr[0], l=arr[1],
                    v_lon=arr[2], v_lat=arr[3], n_steps=mi[:, R.MI_N_STEPS].copy(),
                    omega_step=mi[:, R.MI_OMEGA_STEP].copy(), dt=dt)


def roll_out(ego: EgoState, observed, ctx) -> Rollouts:
    """Roll out the manoeuvre family from ``ego`` against ``observed`` (a GameContext ctx)."""
    n = ctx.call(rollout_kernel, ctx.kernel, ctx.kernel_observed(observed, ego.t), float(ego.s), float(ego.l),
                 float(ego.v_lon), float(ego.v_lat), ctx.work)
    return rollouts_from_work(ego, ctx.work_arrays, n, ctx.limits, ctx.v_cap, ctx.manoeuvres.dt,
                              ctx.manoeuvres.v_lat_eps)
