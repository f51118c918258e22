"""The invariant safe set Ω (paper §V-B, widened to conflict areas; docs/DESIGN.md §1.5) and
the route's cross-section.

Ω: the ego's footprint lies inside the lanes of one own-direction slot (the route's lanes,
junction-internal ones included, or a same-direction neighbour to their left) and clear of
every *foe* lane area; it has no lateral motion; braking at its limit its stopping path stays
in such cells; it keeps a safe distance behind its observed leader in that slot, both braking
to a stop (the leader at the ODD's d_obs, from its predicted speed); and it is far enough into
the lane under its rear that a follower entering that lane at top speed can stop behind it
(``entry_distance``), counted from the start of the unbranched run of lanes it belongs to
(``run_entry_distance``: the follower duty holds along such a run). The known policy that keeps
the ego in Ω is that full stop: standing clear of every lane on which another vehicle could drive into its footprint, only a follower
in its own lanes can reach it, and a follower brakes.

A foe lane is any lane of the network (internal lanes included) that is not one of the ego's
own lanes and does not leave one of them (those carry the ego's followers and leaders, whom the
follower rule and the leader gap cover): crossing, merging and oncoming lanes; and an own lane
beside the route that leads into a route lane (a lane drop, such as the right lane where the
route's acceleration lane ends: its traffic drives into the ego from the side, unbound by the
follower rule, ``conflicts.merges_into_route``). Its area is the
centreline buffered by half its width plus the outward bulge of a vehicle body on its curves
(``conflicts.vertex_bulges``). So the ego may stand inside a junction short of the first foe lane (the creep
stop line of production stacks); stopping on the opposite lane is still not in Ω.

Tabulated per route grid cell (ψ = 0): ``valid`` (every pose of the cell, footprint grown by
the cell's inflation plus a margin, is inside one slot's lanes and clear of the foe areas),
``run_end`` (end of the contiguous run of valid cells ahead: the stopping path must end before
it) and ``slot`` (0 route lanes, 1 their left neighbours, ...).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from occsim.game.conflicts import foe_area, foe_lanes, own_lane_slots
from occsim.game.ego import EgoLimits, EgoState
from occsim.game.kernels.omega import omega_ok, safe_follow_gap
from occsim.road.lane_graph import LaneGraph
from occsim.game.route_grid import RouteGrid, cell_inflation
from occsim.odd import ODD
from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route

MAX_BANDS = 4


@dataclass(frozen=True, eq=False)
class CrossSection:
    """The lanes across the route at each grid s-cell, as lateral bands of the route frame.

    Attributes:
        n_band: (n_s,) number of bands.
        centre: (n_s, MAX_BANDS) band centre offset l [m].
        half: (n_s, MAX_BANDS) band half width [m].
        own: (n_s, MAX_BANDS) 1 for a lane of the ego's direction, 0 for an opposite lane.
        lane_ids: (n_s, MAX_BANDS) lane ids ('' where there is none).
        road_lo: (n_s,) right road edge [m].
        road_hi: (n_s,) left road edge [m].
    """

    n_band: np.ndarray
    centre: np.ndarray
    half: np.ndarray
    own: np.ndarray
    lane_ids: np.ndarray
    road_lo: np.ndarray
    road_hi: np.ndarray

    @staticmethod
    def build(net: RoadNetwork, route: Route, s_centres: np.ndarray) -> "CrossSection":
        n = len(s_centres)
        n_band = np.zeros(n, dtype=np.int64)
        centre = np.zeros((n, MAX_BANDS))
        half = np.zeros((n, MAX_BANDS))
        own = np.zeros((n, MAX_BANDS), dtype=np.int8)
        ids = np.full((n, MAX_BANDS), "", dtype=object)
        cache: dict[str, list[tuple[str, bool]]] = {}
        for i, s in enumerate(s_centres):
            lane_id, _ = route.lane_at(float(np.clip(s, 0.0, route.length)))
            if lane_id not in cache:
                cache[lane_id] = _bands_of(net, lane_id)
            edge = 0.0
            for b, (lid, is_own) in enumerate(cache[lane_id][:MAX_BANDS]):
                w = net.lane(lid).width
                if b == 0:
                    edge = -w / 2
                centre[i, b] = edge + w / 2
                half[i, b] = w / 2
                own[i, b] = 1 if is_own else 0
                ids[i, b] = lid
                edge += w
                n_band[i] = b + 1
        road_lo = np.array([centre[i, 0] - half[i, 0] for i in range(n)])
        road_hi = np.array([centre[i, n_band[i] - 1] + half[i, n_band[i] - 1] for i in range(n)])
        return CrossSection(n_band=n_band, centre=centre, half=half, own=own, lane_ids=ids,
                            road_lo=road_lo, road_hi=road_hi)


def _bands_of(net: RoadNetwork, lane_id: str) -> list[tuple[str, bool]]:
    """From the route lane leftwards: own-direction lanes, then the opposite edge's lanes."""
    out = [(lane_id, True)]
    lane = net.lane(lane_id)
    while lane.left_neighbour is not None:
        lane = net.lane(lane.left_neighbour)
        out.append((lane.id, True))
    if lane.opposite is not None and lane.opposite in net.lanes:
        opp = net.lane(lane.opposite)
        for lid in reversed(net.edge_lanes[opp.edge_id][:opp.index + 1]):
            out.append((lid, False))
    return out


def lane_slots(net: RoadNetwork, route: Route, graph: LaneGraph) -> np.ndarray:
    """Per lane of interest: 0 for a route lane, q for the q-th same-direction neighbour to
    the left of a route lane, -1 for every other lane (the follower rule and Ω use them)."""
    slot = np.full(len(graph), -1, dtype=np.int64)
    for rid in route.lane_ids:
        lane, q = net.lane(rid), 0
        while True:
            if lane.id in graph.lane_ids:
                k = graph.index(lane.id)
                slot[k] = q if slot[k] < 0 else min(slot[k], q)
            if lane.left_neighbour is None:
                break
            lane, q = net.lane(lane.left_neighbour), q + 1
    slot.setflags(write=False)
    return slot


@dataclass(frozen=True, eq=False)
class SafeSetTable:
    """Ω over the route grid (ψ = 0).

    Attributes:
        valid: (n_s, n_l) 1 where a still-standing ego anywhere in the cell is in Ω's lanes.
        enter: (n_s, n_l) 1 where ``valid`` and the cell's footprints are also clear of every
            junction area: where a manoeuvre that is still moving switches to its stop (inside
            a junction it may only stop by braking to rest; see ``kernels.rollout``).
        run_end: (n_s, n_l) path arc length where the run of valid cells ahead ends [m].
        slot: (n_s, n_l) own-lane slot of the cell (-1 where not valid).
        creep_end: (n_s,) for an s-cell where the ego centred on the route's lane (l = 0) is
            clear of every foe area: path arc length where that run of clear cells ahead ends,
            the creep stop line of the next conflict [m]; inf on or past a foe lane and where
            no conflict follows. One value per s-cell, whatever the lateral offset, so that no
            lateral move changes it. Not part of Ω: the planners' search uses it to value a
            plan's end (``planning.clearance.creep_room``).
        margin: extra clearance to lane edges and junctions beyond the cell inflation [m].
    """

    valid: np.ndarray
    enter: np.ndarray
    run_end: np.ndarray
    slot: np.ndarray
    creep_end: np.ndarray
    margin: float

    @staticmethod
    def build(net: RoadNetwork, route: Route, grid: RouteGrid, cross: CrossSection,
              limits: EgoLimits, margin: float = 0.1, odd: ODD = ODD(),
              follower_delay: float = 0.1) -> "SafeSetTable":
        import shapely
        from shapely.ops import unary_union

        from occsim.game.occupancy import lane_polygon

        cx, cy, hd, r_trans, dtheta = cell_inflation(route, grid, limits)
        hl, hw = limits.length / 2, limits.width / 2
        rho = float(np.hypot(hl, hw))
        grow = r_trans + 2 * rho * np.sin(dtheta[:, None] / 2) + margin   # (n_s, n_l)
        lc = grid.l_centres()
        slots = own_lane_slots(net, cross)
        # candidate cells: centre inside an own band by at least half the ego width
        cand = np.zeros((grid.n_s, grid.n_l), dtype=bool)
        for b in range(MAX_BANDS):
            inside = (np.abs(lc[None, :] - cross.centre[:, b:b + 1]) <= cross.half[:, b:b + 1] - hw + grid.dl)
            cand |= inside & (cross.own[:, b:b + 1] == 1) & (b < cross.n_band[:, None])
        ii, jj = np.nonzero(cand)
        c, s_ = np.cos(hd[ii]), np.sin(hd[ii])
        corners = np.stack([np.stack([cx[ii, jj] + a * hl * c - bb * hw * s_,
                                      cy[ii, jj] + a * hl * s_ + bb * hw * c], axis=-1)
                            for a, bb in ((1, 1), (-1, 1), (-1, -1), (1, -1))], axis=1)
        feet = shapely.buffer(shapely.polygons(corners), grow[ii, jj], join_style="mitre")
        valid = np.zeros((grid.n_s, grid.n_l), dtype=np.uint8)
        slot = np.full((grid.n_s, grid.n_l), -1, dtype=np.int8)
        clear = np.ones(len(ii), dtype=bool)
        foes = [foe_area(net.lane(lid)) for lid in foe_lanes(net, slots)]
        if foes:
            hit_feet, _ = shapely.STRtree(foes).query(feet, predicate="intersects")
            clear[hit_feet] = False
        s_lo = grid.s0 + ii * grid.ds
        # a follower entering the run of lanes under the ego's rear at its top speed must be
        # able to stop behind the ego (the follower rule binds only once it is in that run, one
        # tick late at worst)
        rear = s_lo - hl - grow[ii, jj]
        for b in sorted(set(slots.values())):
            lanes = [lid for lid, q in slots.items() if q == b]
            area = unary_union([lane_polygon(net.lane(lid)) for lid in lanes] + own_junctions(net, lanes))
            shapely.prepare(area)
            spans = [(lane_start_s(net, route, lid), net.lane(lid)) for lid in lanes]
            entry_ok = np.zeros(len(ii), dtype=bool)
            for start, lane in spans:
                under = (rear >= start) & (rear < start + lane.length)
                need = start + run_entry_distance(net, lane.id, odd, follower_delay)
                entry_ok |= under & (rear >= need)
            ok = shapely.within(feet, area) & clear & entry_ok
            valid[ii[ok], jj[ok]] = 1
            slot[ii[ok], jj[ok]] = b
        upper = grid.s0 + (np.arange(grid.n_s) + 1) * grid.ds
        run_end = _run_ends(valid == 1, upper, 0.0)
        # the route lane's centre column; a cell there that is no candidate (a lane narrower
        # than the ego) counts as clear, so that it never lifts the cap
        j0 = int(np.clip(np.floor(-grid.l0 / grid.dl), 0, grid.n_l - 1))
        centre_clear = ~cand[:, j0]
        on = jj == j0
        centre_clear[ii[on]] = clear[on]
        creep_end = _run_ends(centre_clear[:, None], upper, np.inf)[:, 0]
        creep_end[creep_end >= upper[-1]] = np.inf
        enter = valid.copy()
        junctions = [shapely.Polygon(p) for p in net.junction_shapes.values()]
        if junctions:
            inside = shapely.intersects(feet, unary_union(junctions))
            enter[ii[inside], jj[inside]] = 0
        for a in (valid, enter, run_end, slot, creep_end):
            a.setflags(write=False)
        return SafeSetTable(valid=valid, enter=enter, run_end=run_end, slot=slot, creep_end=creep_end, margin=margin)


def _run_ends(mask: np.ndarray, upper: np.ndarray, outside: float) -> np.ndarray:
    """(n_s, n_l): for a cell of ``mask``, the upper edge [m] of the last cell of the contiguous
    run of ``mask`` cells ahead of it (same lateral column); ``outside`` elsewhere."""
    n_s, n_l = mask.shape
    out = np.full((n_s, n_l), outside)
    cont = np.full(n_l, upper[-1])
    for i in range(n_s - 1, -1, -1):
        if i + 1 < n_s:
            cont = np.where(mask[i + 1], out[i + 1], upper[i])
        out[i] = np.where(mask[i], cont, outside)
    return out


def own_junctions(net: RoadNetwork, lanes: list[str]) -> list:
    """The junction areas that own internal lanes run through, as shapely polygons: road
    surface the ego may stand on (clear of foe lanes), which also closes the wedges that flat
    lane caps leave where a straight lane meets a curved internal one."""
    import shapely

    inside = [net.lane(lid) for lid in lanes if net.lane(lid).is_internal]
    if not inside:
        return []
    # one at a time: the lanes' point counts differ, which one ragged array cannot hold
    lines = np.array([shapely.linestrings(np.asarray(ln.centre.xy)) for ln in inside])
    out = []
    for shape in net.junction_shapes.values():
        poly = shapely.Polygon(shape)
        if poly.is_valid and bool(np.any(shapely.intersects(poly, lines))):
            out.append(poly)
    return out


def lane_start_s(net: RoadNetwork, route: Route, lane_id: str) -> float:
    """Route arc length where an own-direction lane begins (projected for a neighbour lane)."""
    if lane_id in route.lane_ids:
        return route.path_s(lane_id, 0.0)
    s, _ = route.path.project(net.lane(lane_id).centre.xy[0])
    return float(s)


def entry_distance(net: RoadNetwork, lane_id: str, odd: ODD, follower_delay: float, margin: float = 0.5) -> float:
    """How far into a lane a follower entering it at the top speed of the lane or of any lane
    leading into it (reaction delay included) needs to stop [m]."""
    lane = net.lane(lane_id)
    v = max([lane.speed_limit] + [net.lane(p).speed_limit for p in lane.predecessors]) + odd.v_tol
    run = v * follower_delay + 0.5 * odd.a_max * follower_delay ** 2
    v1 = v + odd.a_max * follower_delay
    return run + v1 * v1 / (2 * odd.d_max) + margin


def run_entry_distance(net: RoadNetwork, lane_id: str, odd: ODD, follower_delay: float) -> float:
    """How far into a lane [m] a follower must be able to stop behind the ego: the entry
    distance of the unbranched run of lanes it belongs to (``RoadNetwork.run_head``), less the
    run's length before the lane. Only at the run's head can a vehicle enter it unbound; further
    on, the follower duty already holds (docs/DESIGN.md §1.2). Negative where the whole lane is
    far enough in."""
    head, back = net.run_head(lane_id)
    return entry_distance(net, head, odd, follower_delay) - back


def inv_safe_state(ego: EgoState, observed, ctx) -> bool:
    """InvSafeState: is the ego state in Ω given the observed vehicles (a GameContext ``ctx``)."""
    ok, _ = ctx.call(omega_ok, ctx.kernel, ctx.kernel_observed(observed, ego.t), float(ego.s), float(ego.l),
                     float(ego.v_lon), float(ego.v_lat), 0.0)
    return bool(ok)


def inv_safe_state_reference(ego: EgoState, observed, ctx, n_path: int = 12) -> bool:
    """Slow shapely version of Ω, without table inflation, written from the definition: the
    own lanes from the route (slot 0) and their left neighbours (slots 1, ...), the foe lanes
    from the network's connections, and the footprint along the stopping path inside one
    slot's lanes and clear of every foe area; entry distance behind the rear; safe gap to
    leaders."""
    import shapely
    from shapely.ops import unary_union

    from occsim.game.conflicts import foe_area
    from occsim.game.occupancy import footprint_polygon, lane_polygon

    net, route, lim = ctx.net, ctx.route, ctx.limits
    if abs(ego.v_lat) > ctx.manoeuvres.v_lat_eps:
        return False
    stop = ego.s + ego.v_lon ** 2 / (-2 * lim.a_lon_min)
    feet = [footprint_polygon(route, s, ego.l, 0.0, lim) for s in np.linspace(ego.s, stop, n_path)]
    own: dict[str, int] = {}
    for rid in route.lane_ids:
        lane, q = net.lane(rid), 0
        while True:
            own.setdefault(lane.id, q)
            if lane.left_neighbour is None:
                break
            lane, q = net.lane(lane.left_neighbour), q + 1
    route_lanes = set(route.lane_ids)
    foes = [lid for lid, ln in net.lanes.items()
            if (lid not in own and not (ln.predecessors and set(ln.predecessors) <= set(own)))
            or (lid in own and lid not in route_lanes and any(x in route_lanes for x in ln.successors))]
    slot = None
    for q in sorted(set(own.values())):
        lanes = [lid for lid, b in own.items() if b == q]
        area = unary_union([lane_polygon(net.lane(lid)) for lid in lanes]
                           + [shapely.Polygon(p) for p in net.junction_shapes.values()
                              if shapely.Polygon(p).intersects(unary_union([lane_polygon(net.lane(x)) for x in lanes if net.lane(x).is_internal]))])
        if all(area.contains(f) for f in feet):
            slot = q
            break
    if slot is None:
        return False
    foe_union = unary_union([foe_area(net.lane(lid)) for lid in foes]) if foes else None
    if foe_union is not None and any(foe_union.intersects(f) for f in feet):
        return False
    rear = ego.s - lim.length / 2
    under = [lid for lid, b in own.items() if b == slot
             and lane_start_s(net, route, lid) <= rear < lane_start_s(net, route, lid) + net.lane(lid).length]
    delay = ctx.danger.follower_delay
    if not under or all(rear < lane_start_s(net, route, lid) + run_entry_distance(net, lid, ctx.odd, delay)
                        for lid in under):
        return False
    if observed is None:
        return True
    # each leader anywhere between braking at d_obs since its observation and constant speed:
    # a follower only if even its furthest position is behind, the gap from its nearest one
    # at its lowest speed
    far = ctx.observed_route_s(observed, ego.t)
    near = ctx.observed_route_s(observed, ego.t, braking=ctx.odd.d_obs)
    for q, ((s_far, ok_far), (s_near, ok_near)) in enumerate(zip(far, near)):
        k = int(observed.lane[q])
        if k < 0 or ctx.lane_slot[k] != slot or not (ok_far or ok_near):
            continue
        if ok_far and s_far + observed.length[q] / 2 <= ego.s - lim.length / 2:
            continue
        if not ok_near:
            return False
        gap = s_near - observed.length[q] / 2 - (ego.s + lim.length / 2)
        v_low = max(float(observed.speed[q]) - ctx.odd.d_obs * (ego.t - observed.t), 0.0)
        need = safe_follow_gap(ego.v_lon, v_low, -lim.a_lon_min, ctx.odd.d_obs)
        if gap < need + ctx.manoeuvres.lead_margin:
            return False
    return True
