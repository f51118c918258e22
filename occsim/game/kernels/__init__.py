"""numba kernels of the closed-loop game, one module per stage.

Stages, each using only the ones above it:

- ``records``: named columns and capacities of the workspace records (plain ints, so numba
  reads them as compile-time constants and Python code uses the same names);
- ``context``: the scenario context and workspace StructRefs, the parameter and grid slots,
  grid-cell and route-coordinate lookups;
- ``geometry``: rectangles, oriented boxes and poses along polylines;
- ``kinematics``: the ego's longitudinal and lateral motion in closed form;
- ``occupancy``: ego-to-lane occupancy tables and their range queries per rollout step;
- ``omega``: the invariant safe set Ω (InvSafeState);
- ``lateral``: timing of a lateral move (duration, wait behind observed vehicles);
- ``collision``: rollouts against the observed vehicles' constant-speed predictions;
- ``rollout``: the manoeuvre family rolled out into the workspace;
- ``reach``: how far a pursuer can get (and an observed vehicle shielding it);
- ``box_danger``: can some pursuer of a box of states catch a rollout;
- ``plan_safe``: PlanSafe, PlayClosedLoop's verdicts and point-state danger.

Small helpers called in inner loops are inlined (``inline="always"``): numba passes every
array argument by value as a struct, which made a call with a dozen arrays cost ~200 ns.
The scenario arrays and the workspace travel as one StructRef each and are passed whole;
reading a field is a pointer load.

The slow references live beside the public wrappers and tests check that both agree:
``occupancy.reference_interval`` (shapely) for the tables, ``manoeuvres.Manoeuvre.states``
(closed form) for the rollouts, ``safe_set.inv_safe_state_reference`` (shapely) for Ω and
``danger_reference.box_danger_reference`` (plain Python) for the danger test. Every kernel compiles
lazily on first call (cache=True).
"""
