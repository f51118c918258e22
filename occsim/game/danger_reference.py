"""The slow, plain-Python twin of the kernel's box danger test (``danger.box_danger``), written
as "enumerate the lane paths, then walk the time steps with a per-lane follower record" so
that the agreement test compares two independent readings of the same model
(docs/DESIGN.md §1.7)."""

from __future__ import annotations

import math

from occsim.game.danger import RolloutOccupancy, Shield


def _dmin(v, t, d):
    if d <= 0.0:
        return v * t
    return v * t - 0.5 * d * t * t if t < v / d else v * v / (2 * d)


def _dmax(v, t, a, V):
    if v >= V:
        return v * t
    t1 = (V - v) / a
    return v * t + 0.5 * a * t * t if t <= t1 else v * t1 + 0.5 * a * t1 * t1 + V * (t - t1)


def _time_to_cover(dist, v, a, V):
    """Earliest time [s] in which full acceleration from v (cap V) covers dist [m]."""
    if dist <= 0:
        return 0.0
    v = min(v, V)
    t1 = (V - v) / a
    d1 = v * t1 + 0.5 * a * t1 * t1
    return (-v + math.sqrt(v * v + 2 * a * dist)) / a if dist <= d1 else t1 + (dist - d1) / V


def _follow(u, tau, a, d, V, delay):
    """Follower displacement: free for ``delay``, then braking (tau = inf: until it stops)."""
    if tau <= delay:
        return _dmax(u, tau, a, V)
    x1, u1 = _dmax(u, delay, a, V), min(V, u + a * delay)
    return x1 + (u1 * u1 / (2 * d) if math.isinf(tau) else _dmin(u1, tau - delay, d))


def box_danger_reference(ctx, occ: RolloutOccupancy, r: int, lane: int, p_lo: float, p_hi: float,
                         v_lo: float, v_hi: float, length: float, shield: Shield | None = None,
                         bound: bool = False) -> bool:
    """Plain-Python version of the kernel's box test for rollout r (same model, written as
    'enumerate paths, then walk the steps with a per-lane follower record'). ``bound``: the
    box's vehicles are bound followers (docs/DESIGN.md §1.2, duty history), who cannot catch a
    rollout along which the ego never stops being certainly in their own-direction lane."""
    if bound and ctx.lane_slot[lane] >= 0 and int(occ.n_steps[r]) > 0 \
            and all(occ.present[r, lane, n] for n in range(int(occ.n_steps[r]))):
        return False
    dt, a, d = ctx.manoeuvres.dt, ctx.odd.a_max, ctx.odd.d_max
    delay = ctx.danger.follower_delay
    nf = int(occ.n_steps[r]) - 1

    def pushed(t):
        return -math.inf if shield is None else min(shield.front + _dmin(shield.speed, t, ctx.odd.d_obs), shield.lane_end) + length

    def lowest_front(t):
        return max(p_lo + length + _dmin(v_lo, t, d), pushed(t))

    def highest_front(t, V):
        return max(p_hi + length + _dmax(v_hi, t, a, V), pushed(t))

    def speed_bound(u):
        return u if shield is None else max(u, shield.speed)

    ids = ctx.graph.lane_ids
    for path in ctx.paths_of(lane):
        V = max(max(ctx.lane_vmax[j] for j, _ in path), v_hi, 0.0 if shield is None else shield.speed)
        f_lo, f_hi = p_lo + length, p_hi + length
        # q -> (t_e, X_e, U_e, entrants, U_entry, t_entry, entry point)
        follow: dict[int, tuple] = {}
        # the lanes that go on from the one before as one physical lane keep its followers
        runs = {q for q in range(1, len(path)) if ctx.net.run_successor(ids[path[q - 1][0]]) == ids[path[q][0]]}

        def entry_of(q):
            # where vehicles enter the run of lanes that q belongs to on this path
            while q in runs:
                q -= 1
            return path[q][1]

        def bound_now(n, state, base):
            x = base
            for q, _ in state.items():
                j, off = path[q]
                x = min(x, occ.cert_lo[r, j, n] + off)
            return x

        for n in range(nf):
            t0, t1 = n * dt, (n + 1) * dt
            lo_front = lowest_front(t0)
            up0 = bound_now(n, follow, highest_front(t0, V))
            for q, (j, off) in enumerate(path):
                if ctx.lane_slot[j] < 0 or not occ.present[r, j, n] or q in follow:
                    continue
                src = q - 1
                while src >= 0 and src + 1 in runs and src not in follow:
                    src -= 1
                if src >= 0 and src + 1 in runs:
                    follow[q] = follow[src]
                elif occ.lo[r, j, n] <= occ.hi[r, j, n] and up0 < occ.lo[r, j, n] + off:
                    entry = entry_of(q)
                    u_ent = speed_bound(min(V, math.sqrt(v_hi ** 2 + 2 * a * max(0.0, entry - f_lo))))
                    t_arr = max(t0, _time_to_cover(entry - f_hi, v_hi, a, V))
                    if shield is not None and shield.speed > 0:
                        t_arr = min(t_arr, max(t0, (entry - length - shield.front) / shield.speed))
                    follow[q] = (t0, up0, speed_bound(min(V, v_hi + a * t0)), lo_front < entry, u_ent, t_arr, entry)
            for q, (j, _) in enumerate(path):
                if not occ.present[r, j, n]:
                    follow.pop(q, None)
            up1 = bound_now(n + 1, follow, highest_front(t1, V))
            for q, (j, off) in enumerate(path):
                lo_, hi_ = occ.lo[r, j, n], occ.hi[r, j, n]
                if lo_ > hi_:
                    continue
                if q in follow:
                    te, xe, ue, ent, uent, t_arr, entry = follow[q]
                    reach = xe + _follow(ue, t1 - te, a, d, V, delay)
                    if ent and t1 > t_arr:
                        reach = max(reach, entry + _follow(uent, t1 - t_arr, a, d, V, delay))
                    if reach >= lo_ + off:
                        return True
                elif lo_front <= hi_ + off + length and up1 >= lo_ + off:
                    return True
        tf = nf * dt
        upf = bound_now(nf, follow, highest_front(tf, V))
        for q, (j, off) in enumerate(path):
            lo_, hi_ = occ.lo[r, j, nf], occ.hi[r, j, nf]
            if lo_ > hi_:
                continue
            if ctx.lane_slot[j] >= 0 and occ.present[r, j, nf]:
                if q in follow:
                    te, xe, ue, ent, uent, _, entry = follow[q]
                    reach = xe + _follow(ue, math.inf, a, d, V, delay)
                    if ent:
                        reach = max(reach, entry + _follow(uent, math.inf, a, d, V, delay))
                    if reach >= lo_ + off:
                        return True
                    continue
                if upf < lo_ + off:
                    reach = upf + _follow(speed_bound(min(V, v_hi + a * tf)), math.inf, a, d, V, delay)
                    entry = entry_of(q)
                    if lowest_front(tf) < entry:
                        u2 = speed_bound(min(V, math.sqrt(v_hi ** 2 + 2 * a * max(0.0, entry - f_lo))))
                        reach = max(reach, entry + _follow(u2, math.inf, a, d, V, delay))
                    if reach >= lo_ + off:
                        return True
                    continue
            # a follower held behind the stopped ego never gets past its body
            cap = bound_now(nf, follow, math.inf)
            if lowest_front(tf) <= hi_ + off + length and cap >= lo_ + off:
                return True
    return False
