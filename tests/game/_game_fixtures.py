"""Shared builders for the closed-loop game tests: scenario contexts (built once per process),
shadows, and a vectorised pursuit simulator with exact rectangle overlap."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from occsim.game.context import GameContext
from occsim.game.ego import EgoLimits, EgoState
from occsim.hidden.shadows import ShadowArrays
from occsim.road.route import build_route
from occsim.road.sumo_net import load_network
from occsim.scenarios.catalogue import networks_dir

NETS = networks_dir()
SCENES = {"summit": ("blind_summit", ["E0"]), "junction": ("t_junction", ["S2J", "J2W"]),
          "overtake": ("overtake", ["E0"])}


@lru_cache(maxsize=None)
def context(scene: str, d_obs: float | None = None) -> GameContext:
    """The game context of a scene, on the default ODD or with its ``d_obs`` replaced."""
    from occsim.odd import ODD

    if scene == "ramp":
        net = load_network(ramp_demo_net())
        edges = RAMP_ROUTE
    else:
        name, edges = SCENES[scene]
        net = load_network(NETS / name / f"{name}.net.xml")
    return GameContext.build(net, build_route(net, edges), odd=ODD(d_obs=d_obs))


# SUMO's ramp demo (in the eclipse-sumo wheel): an on-ramp that SUMO splits into short edges,
# joined by runs of lanes (gneE15 -> :gneJ16_0 -> gneE17 -> :gneJ14_0) and then merging
RAMP_ROUTE = ["gneE15", "gneE17", "gneE18", "gneE13", "gneE14", "gneE7"]


def ramp_demo_net():
    import sumo
    import pytest

    path = Path(sumo.SUMO_HOME) / "tools" / "game" / "ramp" / "ramp.net.xml"
    if not path.exists():
        pytest.skip("this eclipse-sumo wheel ships no tools/game/ramp demo")
    return path


def shadows(ctx: GameContext, rows) -> ShadowArrays:
    """rows: (lane id, lo, hi, v_hi, open_rear)."""
    return ShadowArrays(lane=np.array([ctx.graph.index(r[0]) for r in rows], dtype=np.int64),
                        lo=np.array([r[1] for r in rows], float), hi=np.array([r[2] for r in rows], float),
                        v_hi=np.array([r[3] for r in rows], float), open_rear=np.array([r[4] for r in rows], bool))


# ------------------------------------------------------------------ exact geometry

def corners(x, y, yaw, length, width) -> np.ndarray:
    """(..., 4, 2) corners of centre-based rectangles."""
    x, y, yaw, length, width = np.broadcast_arrays(*(np.asarray(a, float) for a in (x, y, yaw, length, width)))
    c, s = np.cos(yaw), np.sin(yaw)
    out = np.empty(x.shape + (4, 2))
    for q, (a, b) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1))):
        out[..., q, 0] = x + a * length / 2 * c - b * width / 2 * s
        out[..., q, 1] = y + a * length / 2 * s + b * width / 2 * c
    return out


def rects_overlap(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Separating-axis test of rectangles given by corners (..., 4, 2): True where they overlap."""
    sep = np.zeros(A.shape[:-2], dtype=bool)
    for P in (A, B):
        for e in range(2):
            ax = P[..., e + 1, :] - P[..., e, :]
            n = np.stack([-ax[..., 1], ax[..., 0]], axis=-1)
            pa = np.einsum("...qd,...d->...q", A, n)
            pb = np.einsum("...qd,...d->...q", B, n)
            sep |= (pa.max(-1) < pb.min(-1)) | (pb.max(-1) < pa.min(-1))
    return ~sep


def rects_gap(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Euclidean distance between rectangles given by corners (..., 4, 2), 0 where they
    overlap: for two disjoint convex polygons the nearest points include a vertex of one, so
    the gap is the smallest vertex-to-edge distance either way."""
    best = np.full(A.shape[:-2], np.inf)
    for P, Q in ((A, B), (B, A)):
        for e in range(4):
            a = Q[..., e, :][..., None, :]
            b = Q[..., (e + 1) % 4, :][..., None, :]
            ab = b - a
            w = np.clip(np.einsum("...qd,...qd->...q", P - a, ab) / np.einsum("...qd,...qd->...q", ab, ab), 0.0, 1.0)
            dist = np.hypot(*np.moveaxis(P - a - w[..., None] * ab, -1, 0))
            best = np.minimum(best, dist.min(axis=-1))
    return np.where(rects_overlap(A, B), 0.0, best)


def ego_poses(ctx: GameContext, s, l, v_lon, v_lat):
    """Cartesian pose of the ego footprint centre for Frenet states (any shape)."""
    path = ctx.route.path
    xy = path.position(s, l)
    psi = np.where(v_lat == 0, 0.0, np.arctan2(v_lat, np.maximum(v_lon, 1e-12)))
    return xy[..., 0], xy[..., 1], path.heading(s) + psi


# ------------------------------------------------------------------ pursuit simulation

class PathBank:
    """Lane paths sampled densely: (path id, path coordinate) -> (x, y, heading, lane), vectorised."""

    def __init__(self, ctx: GameContext, paths: list[list[tuple[int, float]]], step: float = 0.05,
                 pad: float = 400.0):
        self.step = step
        self.paths = paths
        xs, ys, hs, lanes, base, x0, n = [], [], [], [], [], [], []
        route_lanes = [ctx.graph.index(l) for l in ctx.route.lane_ids if l in ctx.graph.lane_ids]
        self.own_off = np.full((len(paths), len(ctx.graph)), np.nan)
        total = 0
        for p, path in enumerate(paths):
            end = path[-1][1] + float(ctx.graph.length[path[-1][0]])
            x = np.arange(-pad, end + pad, step)
            px = np.zeros_like(x)
            py = np.zeros_like(x)
            ph = np.zeros_like(x)
            lane = np.full(x.shape, -1, dtype=np.int64)
            for q, (j, off) in enumerate(path):
                c = ctx.graph.lanes[j].centre
                ln = float(ctx.graph.length[j])
                sel = (x >= (-np.inf if q == 0 else off)) & (x < (np.inf if q == len(path) - 1 else off + ln))
                pos = c.position(x[sel] - off)
                px[sel], py[sel], ph[sel] = pos[:, 0], pos[:, 1], c.heading(x[sel] - off)
                lane[sel & (x >= off) & (x < off + ln)] = j
                if j in route_lanes:
                    self.own_off[p, j] = off
            xs.append(px)
            ys.append(py)
            hs.append(ph)
            lanes.append(lane)
            base.append(total)
            x0.append(x[0])
            n.append(len(x))
            total += len(x)
        self.xs, self.ys, self.hs = np.concatenate(xs), np.concatenate(ys), np.concatenate(hs)
        self.lane = np.concatenate(lanes)
        self.base, self.x0, self.n = np.array(base), np.array(x0), np.array(n)

    def at(self, pid: np.ndarray, xq: np.ndarray):
        """pid (N, 1) path ids, xq (N, S) path coordinates."""
        i = np.clip(np.round((xq - self.x0[pid]) / self.step).astype(np.int64), 0, self.n[pid] - 1) + self.base[pid]
        return self.xs[i], self.ys[i], self.hs[i], self.lane[i]


def bang_bang_strategies(t: np.ndarray, a_max: float, d_max: float, switches: np.ndarray) -> np.ndarray:
    """(S, T) accelerations: accelerate then brake, brake then accelerate (each switching at
    every time of ``switches``), and hold. The boundary of a double integrator's reachable set
    is traced by single-switch bang-bang controls, so this family is the worst case."""
    rows = [np.where(t < ts, a_max, -d_max) for ts in switches]
    rows += [np.where(t < ts, -d_max, a_max) for ts in switches]
    rows.append(np.zeros_like(t))
    return np.array(rows)


def random_strategies(rng, n: int, t: np.ndarray, a_max: float, d_max: float) -> np.ndarray:
    """(n, T) piecewise-constant accelerations with random holds of 0.2-2 s."""
    dt = t[1] - t[0]
    n_seg = int(np.ceil(t[-1] / 0.2)) + 1
    ends = np.cumsum(rng.uniform(0.2, 2.0, (n, n_seg)), axis=1)          # segment end times
    seg = (t[None, :, None] >= ends[:, None, :]).sum(axis=2)              # segment of each time
    level = rng.uniform(-d_max, a_max, (n, n_seg + 1))
    assert dt > 0
    return np.take_along_axis(level, seg, axis=1)


def _run_behind(ctx: GameContext, j: int) -> list[int]:
    """Graph indices of the lanes before lane j on its unbranched run (nearest first)."""
    out, lid = [], ctx.graph.lane_ids[j]
    while True:
        lid = ctx.net.run_predecessor(lid)
        if lid is None or lid not in ctx.graph.lane_ids or ctx.graph.index(lid) in out + [j]:
            return out
        out.append(ctx.graph.index(lid))


def simulate_pursuit(ctx: GameContext, ego0: list[EgoState], man, bank: PathBank, pid: np.ndarray,
                     front0: np.ndarray, v0: np.ndarray, length: np.ndarray, width: np.ndarray,
                     accel: np.ndarray, vcap: np.ndarray, dt: float, t_end: np.ndarray,
                     follower: str = "as_needed", floor: tuple[np.ndarray, np.ndarray] | None = None,
                     with_possible: bool = False, hug_floor: bool = False, gap_within: float = 0.0):
    """Execute manoeuvres against pursuers and report collisions.

    Pair i: the ego from ego0[i] executing man[i] (a Manoeuvre, closed form) until t_end[i];
    a pursuer on path pid[i] of ``bank`` with front at front0[i], speed v0[i], body
    length/width, speed cap vcap[i]; strategies accel[i] (S, T), sampled every dt. The
    follower rule of docs/DESIGN.md §1.2: while the pursuer's front is in one of the ego's route lanes
    (or in a lane before it on its unbranched run),
    the ego's centre lies within that lane's half width plus half its own width, and the ego's
    rearmost corner is ahead of the pursuer's front, the pursuer brakes at d_max whenever going
    on for a step would leave it unable to stop before the ego's own stopping point at d_max
    ("as_needed", the most adversarial follower), or at once ("always"). ``floor`` = (f0, u):
    an observed vehicle ahead of which pair i's pursuer starts, front f0[i] at speed u[i] on its
    first lane, braking at the ODD's d_obs (an admissible pursuer never forces it harder);
    strategies that would let it fall behind that front are impossible and never count as hits (unless it is braking as the ego's follower); with
    ``with_possible`` the (N, S) mask of the others is returned too. ``hug_floor``: such a
    strategy is not discarded but held at the floor instead (the pursuer brakes as hard as it
    can without forcing the vehicle behind it past d_obs: the extremal admissible pursuer).
    Returns (N, S): the footprints overlapped at some sample time (never by an impossible
    strategy). ``gap_within`` > 0: also return the (N, S) closest approach of the footprints
    over the sample times [m], exact where it is below ``gap_within`` (at least ``gap_within``
    otherwise), last.
    """
    lim: EgoLimits = ctx.limits
    d = ctx.odd.d_max
    n_pairs, n_strat, n_t = accel.shape
    t = np.arange(n_t) * dt
    S = np.zeros((n_pairs, n_t))
    L = np.zeros((n_pairs, n_t))
    VL = np.zeros((n_pairs, n_t))
    VT = np.zeros((n_pairs, n_t))
    for i in range(n_pairs):
        S[i], L[i], VL[i], VT[i] = man[i].states(ego0[i], t)
    ex, ey, eh = ego_poses(ctx, S, L, VL, VT)
    psi = eh - ctx.route.path.heading(S)
    # rearmost corner along the route (straight lanes exact; 0.15 m for the curve's chords)
    rear_e = S - (lim.length / 2 * np.cos(psi) + lim.width / 2 * np.abs(np.sin(psi))) - 0.15
    own = [(ctx.graph.index(lid), float(ctx.route.lane_start_s[q])) for q, lid in enumerate(ctx.route.lane_ids)
           if lid in ctx.graph.lane_ids]
    # the lanes behind each route lane on its unbranched run: their vehicles follow the ego there too
    behind = {j: np.array([j] + _run_behind(ctx, j)) for j, _ in own}
    pid = pid[:, None]
    x = np.repeat(front0[:, None], n_strat, axis=1).astype(float)
    v = np.repeat(v0[:, None], n_strat, axis=1).astype(float)
    hit = np.zeros((n_pairs, n_strat), dtype=bool)
    impossible = np.zeros((n_pairs, n_strat), dtype=bool)
    reach = np.hypot(lim.length, lim.width) / 2 + np.hypot(length, width)[:, None] / 2 + 0.05 + gap_within
    closest = np.full((n_pairs, n_strat), max(gap_within, 0.0))
    for k in range(n_t):
        px, py, ph, _ = bank.at(pid, x - length[:, None] / 2)
        plane = bank.at(pid, x)[3]
        near = (np.hypot(px - ex[:, k:k + 1], py - ey[:, k:k + 1]) < reach) & (t[k] <= t_end)[:, None]
        if near.any():
            ii, ss = np.nonzero(near)
            pc = corners(px[ii, ss], py[ii, ss], ph[ii, ss], length[ii], width[ii])
            ec = corners(ex[ii, k], ey[ii, k], eh[ii, k], lim.length, lim.width)
            if gap_within > 0.0:
                gp = rects_gap(pc, ec)
                np.minimum.at(closest, (ii, ss), np.minimum(gp, gap_within))
                ov = gp <= 0.0
            else:
                ov = rects_overlap(pc, ec)
            hit[ii[ov], ss[ov]] = True
        duty = np.zeros((n_pairs, n_strat), dtype=bool)
        gap = np.full((n_pairs, n_strat), np.inf)
        for j, start in own:
            w = float(ctx.graph.lanes[j].width)
            ego_in = (np.abs(L[:, k]) <= w / 2 + lim.width / 2) & (S[:, k] >= start) \
                & (S[:, k] <= start + float(ctx.graph.length[j])) & (t[k] <= t_end)
            off = bank.own_off[pid[:, 0], j][:, None]
            g = rear_e[:, k:k + 1] - start + off - x
            m = np.isin(plane, behind[j]) & ego_in[:, None] & (g >= 0) & np.isfinite(off)
            duty |= m
            gap = np.where(m, np.minimum(gap, g), gap)
        ve = VL[:, k:k + 1]
        v_next = np.clip(v + accel[:, :, k] * dt, 0.0, vcap[:, None])
        if follower == "always":
            brake = duty
        else:
            # going on for a step must leave the follower able to stop before the point where
            # the ego would stop braking at d_max from now (that point never moves back)
            stop_p = 0.5 * (v + v_next) * dt + v_next ** 2 / (2 * d)
            brake = duty & (stop_p >= gap + ve ** 2 / (2 * d) - 0.05)
        v_new = np.where(brake, np.maximum(v - d * dt, 0.0), v_next)
        x = x + 0.5 * (v + v_new) * dt
        v_old, v = v, v_new
        if floor is not None:
            # the vehicle brakes as hard as the ODD allows it (d_obs): the lowest front the shield admits;
            # a trajectory that falls behind it does not exist (the vehicle would run into it),
            # except while it brakes as the ego's follower (the vehicle behind it is then a
            # follower of the ego too, which Ω assumes brakes)
            tk = t[k] + dt
            u, dob = floor[1], ctx.odd.d_obs
            f = (floor[0] + np.where(tk < u / dob, u * tk - 0.5 * dob * tk * tk, u * u / (2 * dob)))[:, None] + length[:, None]
            below = (x < f - 1e-9) & ~duty
            if hug_floor:
                # held at the floor: at its speed, which it must reach within a_max (else the
                # pursuer cannot keep ahead of the vehicle and the state is not admissible)
                fv = np.maximum(u - dob * tk, 0.0)[:, None]
                impossible |= below & (fv > v_old + ctx.odd.a_max * dt + 1e-9)
                x = np.where(below, f, x)
                v = np.where(below, np.maximum(v, fv), v)
            else:
                impossible |= below
    if floor is not None:
        hit &= ~impossible
        closest = np.where(impossible, gap_within, closest)
    out = (hit, ~impossible) if with_possible else (hit,)
    if gap_within > 0.0:
        out += (closest,)
    return out if len(out) > 1 else out[0]
