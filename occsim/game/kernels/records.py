"""Layouts of the kernels' records: named columns and capacities.

Module-level ints are compile-time constants inside numba, so the kernels and the Python code
that allocates or reads the workspace (``context.GameContext.build``,
``manoeuvres.rollouts_from_work``) use the same names.
"""

# -- rollout status codes, W.mi[r, MI_STATUS] (mirrored by manoeuvres.RolloutStatus)
ST_FEASIBLE = 0
ST_OFF_ROAD = 1
ST_COLLISION = 2
ST_NO_OMEGA = 3
ST_HEADING = 4
ST_DUPLICATE = 5
ST_PENDING = -1   # not rolled out yet (rollout_prepare)

# -- W.mi[r, :]: integer record of rollout r
MI_STATUS = 0      # an ST_* code
MI_N_STEPS = 1     # states written (the last one stopped in Ω for a feasible rollout)
MI_OMEGA_STEP = 2  # first step in Ω (-1: none)
MI_ACCEL = 3       # index into the longitudinal profiles (C.acc)
MI_LATERAL = 4     # 1 when the rollout moves sideways
MI_SLOT = 5        # own-lane slot of Ω where it stops (-1: none)
N_MI = 6

# -- W.mf[r, :]: float record of rollout r
MF_A_EFF = 0       # longitudinal acceleration applied until Ω [m/s^2]
MF_L_TARGET = 1    # lateral target [m]
MF_DELAY = 2       # wait before the lateral move [s]
MF_T_LAT = 3       # duration of the lateral move [s]
MF_V_FLOOR = 4     # braking stops at this speed during the move [m/s]
N_MF = 5

# -- W.RF / W.RI: what every rollout from one ego state shares (rollout_prepare)
RF_S = 0           # start arc length [m]
RF_L = 1           # start lateral offset [m]
RF_VLON = 2        # start longitudinal speed [m/s]
RF_VLAT = 3        # start lateral speed [m/s]
N_RF = 4
RI_CELL = 0        # s-cell of the start (-1: off the grid)
RI_POSES = 1       # steps of observed poses computed so far
N_RI = 2

# -- lateral targets of one ego state (W.TG centre [m], W.TGO own direction, W.TGH half width [m])
MAX_TARGETS = 8

# -- W.WIN[r, k, :]: steps of rollout r that touch lane k
WIN_FIRST = 0
WIN_LAST = 1
N_WIN = 2

# -- W.EP[:, q]: the follower-rule record of path lane q while a box is tested against a rollout
EP_ACTIVE = 0      # 1.0 while the rule holds on the lane (ego certainly present, box behind)
EP_T = 1           # time the rule started [s]
EP_FRONT = 2       # highest pursuer front then [m, path coordinate]
EP_SPEED = 3       # highest pursuer speed then [m/s]
EP_ENTRANTS = 4    # 1.0 when pursuers may still enter the lane from behind
EP_ENTRANT_SPEED = 5  # highest speed of an entrant at the lane start [m/s]
EP_ENTRANT_T = 6   # earliest time an entrant gets there [s]
EP_ENTRY = 7       # where entrants enter: the start of the lane, or of the run it continues [m, path coordinate]
N_EP = 8

# -- boxes of pursuer states (shadow_boxes rows, the bisection stack W.STK rows)
BOX_P_LO = 0       # lowest rear [m, lane arc length]
BOX_P_HI = 1       # highest rear [m]
BOX_V_LO = 2       # lowest speed [m/s]
BOX_V_HI = 3       # highest speed [m/s]
N_BOX = 4
STK_DEPTH = 4      # bisection depth of a stacked box
N_STK = 5
MAX_SHADOW_BOXES = 2   # a shadow's body box and its open-rear entrants
STK_SLACK = 8      # stack rows beyond two per refinement level
