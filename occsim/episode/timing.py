"""Where an episode's wall time goes: a stage clock for the tick loop and the per-episode
time budget it adds up to (``occsim bench``'s per-tick table, docs/DESIGN.md §6.3).

The loop reads ``time.perf_counter`` a few times per tick and adds the differences to named
stages; what no stage claims is ``rest``, so the parts always add up to the wall time. None
of it enters the trace or the summary: the budget is returned beside them
(``EpisodeResult.timings``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, fields

#: the timed stages of a tick, in the order of the bench's table; ``sumo_step``, ``snapshot``
#: and ``actuation`` are measured inside ``sim.harness.Harness.step``
STAGES = ("sumo_step", "actuation", "snapshot", "detection", "fov", "hidden_set", "tracking", "planning",
          "collision", "trace")


class StageClock:
    """Accumulates wall time [s] per stage of ``STAGES``.

    ``lap(stage, t0)`` adds the time since ``t0`` to the stage and returns now, so a run of
    stages costs one ``perf_counter`` call each: ``t = clock.lap("fov", t)``.
    """

    def __init__(self) -> None:
        self.seconds = dict.fromkeys(STAGES, 0.0)

    def lap(self, stage: str, t0: float) -> float:
        now = time.perf_counter()
        self.seconds[stage] += now - t0
        return now

    def add(self, stage: str, seconds: float) -> None:
        self.seconds[stage] += seconds


@dataclass(frozen=True)
class EpisodeTimings:
    """One episode's wall time, split by what it was spent on. The stages cover the ticks
    (and building the trace table); ``setup_s`` and ``finish_s`` are paid once.

    Attributes:
        ticks: trace rows (ticks) of the episode.
        wall_s: wall time of the whole episode [s] (``summary["wall_s"]``).
        setup_s: before the first tick [s]: network, SUMO start, contexts, the planner, the
            first snapshot, sensing and hidden set.
        finish_s: after the last tick [s]: closing SUMO and the summary.
        sumo_step_s: SUMO's ``simulationStep`` [s].
        actuation_s: the rest of the harness step [s]: spawning, the pursuers' speeds, the
            ego's ``moveToXY``, counting d_obs violations.
        snapshot_s: reading every vehicle back from SUMO [s].
        detection_s: which vehicles are detected (each one's axis against all others) [s].
        fov_s: lane-sample visibility and the cleared intervals for the tracker [s].
        hidden_set_s: the hidden set's update (propagation, observation, lost vehicles,
            pursuers spawned from it) [s].
        tracking_s: splitting detections into obstacles and adversaries and building the
            planner's observation [s].
        planning_s: the planner's ``tick`` [s] (the trace's ``plan_ms`` summed).
        collision_s: the footprint collision check and the gap to the pursuers [s].
        trace_s: the trace rows and the trace table [s].
        rest_s: the loop's time no stage claims [s] (Python glue, observers, GUI overlays):
            ``wall_s`` minus every other figure, so that the parts add up to the wall time.
    """

    ticks: int
    wall_s: float
    setup_s: float
    finish_s: float
    sumo_step_s: float
    actuation_s: float
    snapshot_s: float
    detection_s: float
    fov_s: float
    hidden_set_s: float
    tracking_s: float
    planning_s: float
    collision_s: float
    trace_s: float
    rest_s: float

    @staticmethod
    def from_parts(ticks: int, wall_s: float, setup_s: float, finish_s: float,
                   stages: dict[str, float]) -> "EpisodeTimings":
        """The budget from measured parts; ``rest_s`` is what they leave of ``wall_s``."""
        rest = wall_s - setup_s - finish_s - sum(stages[k] for k in STAGES)
        return EpisodeTimings(ticks=ticks, wall_s=wall_s, setup_s=setup_s, finish_s=finish_s, rest_s=rest,
                              **{f"{k}_s": float(stages[k]) for k in STAGES})

    def stage_s(self) -> dict[str, float]:
        """stage -> seconds over the ticks, ``STAGES`` then ``rest``."""
        out = {k: getattr(self, f"{k}_s") for k in STAGES}
        out["rest"] = self.rest_s
        return out

    @property
    def loop_s(self) -> float:
        """Wall time of the ticks [s]: every stage and the rest."""
        return self.wall_s - self.setup_s - self.finish_s

    def per_tick_ms(self) -> dict[str, float]:
        """stage -> mean milliseconds per tick (``stage_s`` over ``ticks``), and ``tick``: their
        sum, the loop's wall time per tick."""
        n = max(self.ticks, 1)
        out = {k: v * 1e3 / n for k, v in self.stage_s().items()}
        out["tick"] = self.loop_s * 1e3 / n
        return out

    @property
    def harness_s(self) -> float:
        """The loop's wall time without the planner [s]: what the harness costs."""
        return self.loop_s - self.planning_s

    def as_dict(self) -> dict[str, float]:
        return {f.name: getattr(self, f.name) for f in fields(self)}
