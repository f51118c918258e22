"""The kernels' arguments: the scenario context and the workspace as StructRefs, the slots of
the parameter and grid vectors, and the lookups every stage shares (grid cells, route
coordinates of a lane position)."""

from __future__ import annotations

import math
from collections import namedtuple

from numba import njit, types
from numba.experimental import structref

# Containers handed to the kernels. The scenario context and the workspace are StructRefs:
# a call then unboxes one pointer each instead of type-checking dozens of arrays (a tuple of
# ~40 arrays costs ~30 us per call in dispatch alone), and StructRef signatures can be cached.
CONTEXT_FIELDS = (
    "fp", "grid", "acc", "acc_floor", "rpx", "rpy", "rps",
    "n_band", "band_c", "band_h", "band_own", "road_lo", "road_hi",
    "om_valid", "om_run", "om_slot", "om_enter",
    "lpx", "lpy", "lps", "lvoff", "lane_slot", "lane_vmax",
    "mp_s", "mp_l", "mp_ok", "mp_off",
    "LO", "HI", "PRES", "CERT", "off", "i0", "nw",
    "path_lane", "path_off", "path_n", "path_vcap", "path_run", "lane_path0")
WORK_FIELDS = (
    "S", "L", "VLON", "VLAT", "mi", "mf", "RF", "RI", "TG", "TGO", "TGH",
    "OS", "OL", "OK", "OX", "OY", "OH", "OC", "OSN",
    "OSB", "OKB", "OXB", "OYB", "OHB", "OCB", "OSNB",
    "OCC_LO", "OCC_HI", "OCC_PRES", "OCC_CERT", "WIN", "need", "STK", "EP", "last_good")
KernelArrays = namedtuple("KernelArrays", CONTEXT_FIELDS)
WorkArrays = namedtuple("WorkArrays", WORK_FIELDS)
KernelObserved = namedtuple("KernelObserved", ["lane", "s", "v", "length", "width", "x", "y", "yaw", "dt"])
# the shadows as the kernels take them (``closed_loop._shadow_arrays``): lane index, rear-most
# and front-most arc length [m], speed bound [m/s], open rear, bound followers (per shadow)
KernelShadows = namedtuple("KernelShadows", ["lane", "lo", "hi", "v_hi", "open_rear", "bound"])


@structref.register
class KernelContextType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


@structref.register
class KernelWorkType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class KernelContext(structref.StructRefProxy):
    """The scenario's arrays as one kernel argument (see CONTEXT_FIELDS)."""


class KernelWork(structref.StructRefProxy):
    """Preallocated kernel workspace as one kernel argument (see WORK_FIELDS)."""


structref.define_proxy(KernelContext, KernelContextType, list(CONTEXT_FIELDS))
structref.define_proxy(KernelWork, KernelWorkType, list(WORK_FIELDS))


# ---------------------------------------------------------------- parameter and grid slots
# Parameter vector layout (KernelContext.fp).
P_DT = 0            # rollout step [s]
P_HORIZON = 1       # steps allowed before reaching Omega
P_A_MIN = 2         # ego strongest braking (negative) [m/s^2]
P_A_MAX = 3         # ego strongest acceleration [m/s^2]
P_A_TOT = 4         # friction circle [m/s^2]
P_A_LAT = 5         # lateral acceleration bound of lateral manoeuvres [m/s^2]
P_TAN_PSI = 6       # tan of the largest heading deviation
P_V_CAP = 7         # ego speed cap [m/s]
P_VLAT_EPS = 8      # lateral speed treated as zero [m/s]
P_HL = 9            # ego half length [m]
P_HW = 10           # ego half width [m]
P_D_LEAD = 11       # braking of an observed leader in the Omega test [m/s^2]
P_LEAD_MARGIN = 12  # extra gap to an observed leader [m]
P_LAT_MARGIN = 13   # lateral clearance used to time a merge [m]
P_LON_MARGIN = 14   # longitudinal clearance used to time a merge [m]
P_ROAD_TOL = 15     # tolerance of the road-edge test [m]
P_A_ODD = 16        # pursuer a_max [m/s^2]
P_D_ODD = 17        # pursuer d_max [m/s^2]
P_V_TOL = 18        # pursuer speed tolerance above the limit [m/s]
P_L_MIN = 19        # shortest pursuer [m]
P_SPLIT_P = 20      # position scale of box splitting [m]
P_SPLIT_V = 21      # speed scale of box splitting [m/s]
P_MIN_DP = 22       # smallest box width in position [m]
P_MIN_DV = 23       # smallest box width in speed [m/s]
P_MAX_BOXES = 24    # box budget per PlanSafe call
P_MAX_DEPTH = 25    # refinement depth
P_OPEN_REAR_T = 26  # how long vehicles entering at an open rear are considered [s]
P_FOLLOW_DELAY = 27  # how late a follower may start braking (rule applied at harness ticks) [s]
P_D_OBS = 28        # hardest braking of a vehicle other than the pursuer (ODD d_obs) [m/s^2]
N_PARAMS = 29

# grid vector layout (KernelContext.grid)
G_S0 = 0
G_DS = 1
G_L0 = 2
G_DL = 3
G_PSI_MAX = 4
G_NS = 5
G_NL = 6
G_NPSI = 7


@njit(cache=True, inline="always")
def cell(x, x0, dx, n):
    """Cell index of x, or -1 outside the grid."""
    c = math.floor((x - x0) / dx)
    if c < 0 or c >= n:
        return -1
    return int(c)


@njit(cache=True, inline="always")
def cell_clip(x, x0, dx, n):
    c = math.floor((x - x0) / dx)
    return int(min(max(c, 0), n - 1))


@njit(cache=True, inline="always")
def psi_bin(psi, psi_max, n_psi):
    c = math.floor((psi + psi_max) / (2.0 * psi_max / n_psi))
    return int(min(max(c, 0), n_psi - 1))


@njit(cache=True, inline="always")
def route_coords(C, k, sig):
    """Route Frenet (s, l) of arc length ``sig`` on lane k from the sampled map (1 m spacing),
    and whether the lane runs along the route there."""
    mp_s = C.mp_s
    mp_l = C.mp_l
    mp_ok = C.mp_ok
    a = C.mp_off[k]
    n = C.mp_off[k + 1] - a
    q = int(math.floor(sig))
    s = 0.0
    l = 0.0
    ok = False
    if q >= 0 and q < n - 1 and mp_ok[a + q] == 1 and mp_ok[a + q + 1] == 1:
        f = sig - q
        s = mp_s[a + q] * (1 - f) + mp_s[a + q + 1] * f
        l = mp_l[a + q] * (1 - f) + mp_l[a + q + 1] * f
        ok = True
    return s, l, ok
