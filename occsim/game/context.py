"""The closed-loop game's scenario context: everything the game needs about one scenario
(route grid, cross-section, occupancy tables, Ω table, lane paths and polylines, the kernels'
arrays and workspace), computed once by ``GameContext.build`` and shared by every PlanSafe and
closed-loop call of the episode."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from occsim.game.danger import DangerParams
from occsim.game.ego import EgoLimits
from occsim.game.kernels import context as KC
from occsim.game.kernels import records as R
from occsim.game.kernels.reach import dmin_
from occsim.game.manoeuvres import LONGITUDINALS, ManoeuvreParams
from occsim.game.observed import Observed
from occsim.game.occupancy import OccupancyTables, build_occupancy_tables
from occsim.game.route_grid import RouteGrid
from occsim.game.safe_set import MAX_BANDS, CrossSection, SafeSetTable, lane_slots
from occsim.odd import ODD
from occsim.road.lane_graph import LaneGraph, lanes_of_interest
from occsim.road.lanes import RoadNetwork
from occsim.road.route import Route


_EMPTY = Observed.empty()


@dataclass(frozen=True, eq=False)
class GameContext:
    """Everything the closed-loop game needs about one scenario, computed once.

    Attributes:
        net: the road network.
        route: the ego route.
        graph: the lanes of interest.
        odd: the hidden vehicles' ODD.
        limits: the ego's limits.
        manoeuvres: manoeuvre-family parameters.
        danger: shadow-splitting parameters.
        grid: the route grid of the tables.
        cross: the route's cross-section (lane bands, road edges).
        tables: ego-to-lane occupancy tables.
        safe: the Ω table.
        lane_slot: (K,) own-lane slot per lane of interest (-1: not an own-direction lane).
        lane_vmax: (K,) top speed of a hidden vehicle per lane [m/s].
        v_cap: ego speed cap [m/s].
        arrays: the arrays handed to the kernels (for Python-side use).
        kernel: the same arrays as one StructRef kernel argument.
        work_arrays: the kernels' preallocated workspace (one context per process, not
            thread-safe).
        work: the same workspace as a StructRef.
    """

    net: RoadNetwork
    route: Route
    graph: LaneGraph
    odd: ODD
    limits: EgoLimits
    manoeuvres: ManoeuvreParams
    danger: DangerParams
    grid: RouteGrid
    cross: CrossSection
    tables: OccupancyTables
    safe: SafeSetTable
    lane_slot: np.ndarray
    lane_vmax: np.ndarray
    v_cap: float
    arrays: KC.KernelArrays
    kernel: KC.KernelContext
    work_arrays: KC.WorkArrays
    work: KC.KernelWork
    _entry: dict = field(default_factory=dict, repr=False)

    def call(self, dispatcher, *args):
        """Call a kernel, after the first call through its compiled entry point: with these
        argument types fixed per context this skips numba's type dispatch (~5 us a call)."""
        ep = self._entry.get(dispatcher)
        if ep is not None:
            return ep(*args)
        out = dispatcher(*args)
        sig = tuple(dispatcher.typeof_pyval(a) for a in args)
        cres = dispatcher.overloads.get(sig)
        if cres is not None:
            self._entry[dispatcher] = cres.entry_point
        return out

    @staticmethod
    def build(net: RoadNetwork, route: Route, graph: LaneGraph | None = None, *, odd: ODD = ODD(),
              limits: EgoLimits = EgoLimits(), manoeuvres: ManoeuvreParams = ManoeuvreParams(),
              danger: DangerParams = DangerParams(), ds: float = 0.25, dl: float = 0.25) -> "GameContext":
        graph = lanes_of_interest(net, route) if graph is None else graph
        mp = manoeuvres
        s_centres = -10.0 + (np.arange(int(np.ceil((route.length + 20.0) / ds))) + 0.5) * ds
        cross = CrossSection.build(net, route, s_centres)
        grid = RouteGrid.for_route(route, float(cross.road_lo.min()) + 0.5, float(cross.road_hi.max()) - 0.5,
                                   ds=ds, dl=dl, psi_max=mp.psi_max, n_psi=mp.n_psi, pad=10.0)
        assert grid.n_s == len(s_centres)
        v_cap = mp.v_cap if mp.v_cap is not None else max(
            net.lane(l).speed_limit for l in route.lane_ids if not net.lane(l).is_internal)
        cells = int(np.ceil(v_cap * mp.dt / ds)) + 2
        tables = build_occupancy_tables(route, graph, grid, limits, max_cells_per_query=max(cells, 2))
        safe = SafeSetTable.build(net, route, grid, cross, limits, margin=mp.omega_margin, odd=odd,
                                  follower_delay=danger.follower_delay)
        slot = lane_slots(net, route, graph)
        vmax = np.array([odd.v_max(float(v)) for v in graph.speed_limit])
        t_total = mp.horizon_s + v_cap / -limits.a_lon_min + 1.0
        paths = _paths(net, graph, vmax, t_total, odd)
        mp_s, mp_l, mp_ok, mp_off = _route_maps(route, graph, cross)
        lpx, lpy, lps, lvoff = _lane_polylines(graph)
        fp = np.zeros(KC.N_PARAMS)
        fp[KC.P_DT], fp[KC.P_HORIZON] = mp.dt, mp.horizon_steps
        fp[KC.P_A_MIN], fp[KC.P_A_MAX], fp[KC.P_A_TOT] = limits.a_lon_min, limits.a_lon_max, limits.a_total
        fp[KC.P_A_LAT], fp[KC.P_TAN_PSI], fp[KC.P_V_CAP] = mp.a_lat, math.tan(mp.psi_max), v_cap
        fp[KC.P_VLAT_EPS], fp[KC.P_HL], fp[KC.P_HW] = mp.v_lat_eps, limits.length / 2, limits.width / 2
        fp[KC.P_D_LEAD], fp[KC.P_LEAD_MARGIN] = odd.d_obs, mp.lead_margin
        fp[KC.P_LAT_MARGIN], fp[KC.P_LON_MARGIN], fp[KC.P_ROAD_TOL] = mp.lat_margin, mp.lon_margin, mp.road_tol
        fp[KC.P_A_ODD], fp[KC.P_D_ODD], fp[KC.P_V_TOL], fp[KC.P_L_MIN] = odd.a_max, odd.d_max, odd.v_tol, odd.l_min
        fp[KC.P_SPLIT_P], fp[KC.P_SPLIT_V] = danger.split_p, danger.split_v
        fp[KC.P_MIN_DP], fp[KC.P_MIN_DV] = danger.min_dp, danger.min_dv
        fp[KC.P_MAX_BOXES], fp[KC.P_MAX_DEPTH], fp[KC.P_OPEN_REAR_T] = danger.max_boxes, danger.max_depth, t_total
        fp[KC.P_FOLLOW_DELAY] = danger.follower_delay
        fp[KC.P_D_OBS] = odd.d_obs
        acc = np.array([m.accel(limits) for m in LONGITUDINALS])
        acc_floor = np.array([m.floor(mp) for m in LONGITUDINALS])
        kc = KC.KernelArrays(
            fp=fp, grid=grid.as_vector(), acc=acc, acc_floor=acc_floor,
            rpx=np.ascontiguousarray(route.path.xy[:, 0]), rpy=np.ascontiguousarray(route.path.xy[:, 1]),
            rps=np.ascontiguousarray(route.path.s),
            n_band=cross.n_band, band_c=cross.centre, band_h=cross.half, band_own=cross.own.astype(np.int64),
            road_lo=cross.road_lo, road_hi=cross.road_hi,
            om_valid=safe.valid, om_run=safe.run_end, om_slot=safe.slot.astype(np.int64),
            om_enter=safe.enter,
            lpx=lpx, lpy=lpy, lps=lps, lvoff=lvoff, lane_slot=slot, lane_vmax=vmax,
            mp_s=mp_s, mp_l=mp_l, mp_ok=mp_ok, mp_off=mp_off,
            LO=tables.LO, HI=tables.HI, PRES=tables.PRES, CERT=tables.CERT,
            off=tables.off, i0=tables.i0, nw=tables.nw, **paths)
        n_m = len(LONGITUDINALS) * (MAX_BANDS + 1)
        n_t = mp.horizon_steps + int(np.ceil(v_cap / -limits.a_lon_min / mp.dt)) + 4
        nk = len(graph)
        pmax = kc.path_lane.shape[1]
        work = KC.WorkArrays(
            S=np.zeros((n_m, n_t)), L=np.zeros((n_m, n_t)), VLON=np.zeros((n_m, n_t)), VLAT=np.zeros((n_m, n_t)),
            mi=np.zeros((n_m, R.N_MI), dtype=np.int64), mf=np.zeros((n_m, R.N_MF)),
            RF=np.zeros(R.N_RF), RI=np.zeros(R.N_RI, dtype=np.int64), TG=np.zeros(R.MAX_TARGETS),
            TGO=np.zeros(R.MAX_TARGETS, dtype=np.bool_), TGH=np.ones(R.MAX_TARGETS),
            OS=np.zeros((n_t, 0)), OL=np.zeros((n_t, 0)), OK=np.zeros((n_t, 0), dtype=np.bool_),
            OX=np.zeros((n_t, 0)), OY=np.zeros((n_t, 0)), OH=np.zeros((n_t, 0)), OC=np.zeros((n_t, 0)),
            OSN=np.zeros((n_t, 0)),
            OSB=np.zeros((n_t, 0)), OKB=np.zeros((n_t, 0), dtype=np.bool_), OXB=np.zeros((n_t, 0)),
            OYB=np.zeros((n_t, 0)), OHB=np.zeros((n_t, 0)), OCB=np.zeros((n_t, 0)), OSNB=np.zeros((n_t, 0)),
            OCC_LO=np.zeros((n_m, nk, n_t)), OCC_HI=np.zeros((n_m, nk, n_t)),
            OCC_PRES=np.zeros((n_m, nk, n_t), dtype=np.uint8), OCC_CERT=np.zeros((n_m, nk, n_t)),
            WIN=np.zeros((n_m, nk, R.N_WIN), dtype=np.int64), need=np.zeros(nk, dtype=np.uint8),
            STK=np.zeros((2 * danger.max_depth + R.STK_SLACK, R.N_STK)), EP=np.zeros((R.N_EP, pmax)),
            last_good=np.full(1, -1, dtype=np.int64))
        kc = KC.KernelArrays(*(np.ascontiguousarray(a) for a in kc))
        return GameContext(net=net, route=route, graph=graph, odd=odd, limits=limits, manoeuvres=mp,
                           danger=danger, grid=grid, cross=cross, tables=tables, safe=safe,
                           lane_slot=slot, lane_vmax=vmax, v_cap=float(v_cap), arrays=kc,
                           kernel=KC.KernelContext(*kc), work_arrays=work, work=KC.KernelWork(*work))

    # -- helpers for callers and references
    def kernel_observed(self, observed: Observed | None, t: float, as_seen_then: bool = False) -> KC.KernelObserved:
        """The observed vehicles as the kernels take them for a check at time t. By default
        they are the observation of ``observed.t``, ``t - observed.t`` old: the kernels bound
        what they may have done since (braking at most d_obs, ``reach.observed_body``).
        ``as_seen_then``: where their prediction puts them at t, as an observation made at t
        (a search node's check: the node's own observation would replace the prediction, and
        every executed tick is verified against a real one)."""
        o = observed if observed is not None else _EMPTY
        dt = float(t - o.t)
        if as_seen_then and dt != 0.0 and len(o):
            on = o.lane >= 0
            sx, sy = o.straight_ahead(dt)
            return KC.KernelObserved(lane=o.lane, s=np.where(on, o.lane_s + o.speed * dt, o.lane_s), v=o.speed,
                                    length=o.length, width=o.width, x=np.where(on, o.x, sx),
                                    y=np.where(on, o.y, sy), yaw=o.yaw, dt=0.0)
        return KC.KernelObserved(lane=o.lane, s=o.lane_s, v=o.speed, length=o.length, width=o.width,
                                x=o.x, y=o.y, yaw=o.yaw, dt=dt)

    def observed_route_s(self, observed: Observed, t: float, braking: float | None = None) -> list[tuple[float, bool]]:
        """Route arc length of each observed vehicle predicted to time t (ok False off-route);
        ``braking``: braking at that rate [m/s^2] since its observation, not at constant speed."""
        return [(s, ok) for s, _, ok in self.observed_route_sl(observed, t, braking)]

    def observed_route_sl(self, observed: Observed, t: float,
                          braking: float | None = None) -> list[tuple[float, float, bool]]:
        """Route Frenet (s, l) of each observed vehicle's centre predicted to time t (ok False
        off-route), at constant speed or, with ``braking``, braking at that rate [m/s^2]."""
        out = []
        tau = t - observed.t
        for q in range(len(observed)):
            k = int(observed.lane[q])
            if k < 0:
                out.append((0.0, 0.0, False))
                continue
            v = float(observed.speed[q])
            run = v * tau if braking is None else float(dmin_(v, tau, float(braking)))
            s, l, ok = KC.route_coords(self.kernel, k, observed.lane_s[q] + run)
            out.append((float(s), float(l), bool(ok)))
        return out

    def paths_of(self, lane: int) -> list[list[tuple[int, float]]]:
        """The lane paths (lane, offset) from ``lane`` the danger test follows."""
        kc = self.arrays
        return [[(int(kc.path_lane[p, q]), float(kc.path_off[p, q])) for q in range(kc.path_n[p])]
                for p in range(kc.lane_path0[lane], kc.lane_path0[lane + 1])]


def _paths(net: RoadNetwork, graph: LaneGraph, vmax: np.ndarray, t_total: float, odd: ODD) -> dict:
    """Every successor path from each lane, followed while a pursuer starting anywhere on the
    first lane could still get there (length + top speed x total time + stopping distance).
    ``path_run[p, q]`` is 1 where path lane q continues lane q - 1 as one physical lane
    (``RoadNetwork.run_successor``): the follower duty carries over from one to the other."""
    all_paths: list[list[tuple[int, float]]] = []
    start = [0]
    for k in range(len(graph)):
        reach = graph.length[k] + float(vmax.max()) * t_total + float(vmax.max()) ** 2 / (2 * odd.d_max) + 50.0
        stack = [[(k, 0.0)]]
        while stack:
            p = stack.pop()
            j, off = p[-1]
            nxt_off = off + float(graph.length[j])
            succ = [s for s in graph.successors[j] if s not in [q for q, _ in p]]
            if nxt_off >= reach or not succ:
                all_paths.append(p)
                continue
            for s in succ:
                stack.append(p + [(s, nxt_off)])
        start.append(len(all_paths))
    pmax = max(len(p) for p in all_paths)
    n = len(all_paths)
    lane = np.zeros((n, pmax), dtype=np.int64)
    off = np.zeros((n, pmax))
    cnt = np.zeros(n, dtype=np.int64)
    vcap = np.zeros(n)
    run = np.zeros((n, pmax), dtype=np.uint8)
    for i, p in enumerate(all_paths):
        cnt[i] = len(p)
        for q, (j, o) in enumerate(p):
            lane[i, q], off[i, q] = j, o
            if q > 0 and net.run_successor(graph.lane_ids[p[q - 1][0]]) == graph.lane_ids[j]:
                run[i, q] = 1
        vcap[i] = max(vmax[j] for j, _ in p)
    return dict(path_lane=lane, path_off=off, path_n=cnt, path_vcap=vcap, path_run=run,
                lane_path0=np.array(start, dtype=np.int64))


def _route_maps(route: Route, graph: LaneGraph, cross: CrossSection):
    """Per lane, its route Frenet coordinates every metre of lane arc length, where the lane
    runs along the route (same or opposite direction) within the road."""
    s_all, l_all, ok_all, off = [], [], [], [0]
    road = float(cross.road_hi.max()) + 1.0
    for k, lane in enumerate(graph.lanes):
        sig = np.arange(int(np.ceil(lane.length)) + 2, dtype=float)
        if lane.id in route.lane_ids:
            s = route.path_s(lane.id, 0.0) + sig
            l = np.zeros_like(sig)
            ok = np.ones(len(sig), dtype=np.uint8)
        else:
            xy = lane.centre.position(sig)
            s, l = route.path.project(xy)
            back = route.path.position(s, l)
            align = np.abs(np.cos(lane.centre.heading(sig) - route.path.heading(s)))
            ok = ((np.hypot(*(back - xy).T) < 0.05) & (np.abs(l) <= road) & (align > 0.95)
                  & (s >= 0) & (s <= route.length)).astype(np.uint8)
        s_all.append(s)
        l_all.append(l)
        ok_all.append(ok)
        off.append(off[-1] + len(sig))
    return (np.concatenate(s_all), np.concatenate(l_all), np.concatenate(ok_all),
            np.array(off, dtype=np.int64))


def _lane_polylines(graph: LaneGraph):
    xs, ys, ss, off = [], [], [], [0]
    for lane in graph.lanes:
        xs.append(lane.centre.xy[:, 0])
        ys.append(lane.centre.xy[:, 1])
        ss.append(lane.centre.s)
        off.append(off[-1] + len(lane.centre.s))
    return (np.concatenate(xs), np.concatenate(ys), np.concatenate(ss), np.array(off, dtype=np.int64))
