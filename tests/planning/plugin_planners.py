"""Plug-in planners for the tests (importable once tests/planning is on the path)."""

from occsim.planning import Decision, Mode, Planner, integrate


class Reckless(Planner):
    """Holds its speed whatever it sees, and claims to be safe: the campaign must catch it."""

    claims_safe = True

    def __init__(self, context):
        super().__init__(context.limits)

    def tick(self, obs, dt):
        return Decision(next_state=integrate(obs.ego, 0.0, 0.0, dt), a_lon=0.0, a_lat=0.0, mode=Mode.OPEN_LOOP)


NOT_A_PLANNER = 42
