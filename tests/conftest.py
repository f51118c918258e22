"""Small experiment grids for the batch tests (short episodes, naive planner)."""

from pathlib import Path

import pytest


def write_experiment(folder: Path, body: str, name: str = "exp.toml") -> Path:
    path = folder / name
    path.write_text(body)
    return path


@pytest.fixture
def experiment_file(tmp_path):
    """``experiment_file(body, name="exp.toml")`` writes an experiment TOML into tmp_path."""
    return lambda body, name="exp.toml": write_experiment(tmp_path, body, name)


# The planners search under a wall-clock budget, so a busy machine can change their plans;
# on the open summit the naive plan (hold the limit) is found by the first incumbent whatever
# the budget, which makes its rows a fair test of the runners themselves.
SMALL_GRID = """
name = "small"
planners = ["naive"]
seeds = [0, 1]
traces = "first_seed"
scenarios = ["summit_traffic"]

[set]
duration_s = 3.0

[sweep]
"traffic.density_scale" = [0.5, 2.0]

[[scenario]]
name = "doomed.toml"
seeds = [0]
sweep = {}
"""

# A scenario file of its own, valid when the grid is validated; the tests break it afterwards
# so that its run fails inside the worker (an error row, the batch going on).
DOOMED = 'extends = "summit"\nduration_s = 2.0\n'


@pytest.fixture
def small_grid(tmp_path):
    """(experiment path, doomed scenario path): 4 good runs + 1 that fails at run time."""
    doomed = tmp_path / "doomed.toml"
    doomed.write_text(DOOMED)
    return write_experiment(tmp_path, SMALL_GRID), doomed
