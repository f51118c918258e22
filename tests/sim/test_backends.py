"""The TraCI backends: headless sumo gives the libsumo trace exactly; sumo-gui draws the
overlays and takes its own screenshot (where a display exists or Xvfb can make one)."""

import os
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from occsim.cli import main
from occsim.episode.loop import GuiOptions, run_episode
from occsim.scenarios.loader import load_scenario
from occsim.sim.gui import LAYERS, GuiView
from occsim.sim.session import Backend, x_display_reachable

TIMING = ("plan_ms",)


def _timing_free(summary: dict) -> dict:
    """The summary without its timing fields, NaN as None (NaN != NaN)."""
    return {k: None if isinstance(v, float) and np.isnan(v) else v for k, v in summary.items()
            if k != "wall_s" and "_ms_" not in k}


@pytest.fixture(scope="module")
def libsumo_run():
    return run_episode(load_scenario("junction_pass"), "hybrid", seed=0)


def _same_trace(a, b) -> None:
    cols = [c for c in a.columns if c not in TIMING]
    assert list(a.columns) == list(b.columns)
    differ = [c for c in cols if c != "plan" and not a[c].equals(b[c])]
    assert differ == []
    # plan waypoints are lists in memory and arrays once read back from parquet
    assert [tuple(p) for p in a["plan"]] == [tuple(p) for p in b["plan"]]
    assert sum(len(p) for p in a["plan"]) > 0


def test_traci_trace_is_the_libsumo_trace(libsumo_run):
    lib = libsumo_run
    tra = run_episode(load_scenario("junction_pass"), "hybrid", seed=0, backend=Backend.TRACI)
    assert len(lib.trace) > 100 and lib.summary["goal_reached"]
    assert lib.trace["replanned"].sum() > 10  # the hybrid planner really planned
    _same_trace(lib.trace, tra.trace)
    assert _timing_free(lib.summary) == _timing_free(tra.summary)


def test_cli_traci_writes_the_same_trace(tmp_path, libsumo_run):
    import pandas as pd

    assert main(["run", "junction_pass", "--planner", "hybrid", "--traci", "--out", str(tmp_path)]) == 0
    _same_trace(libsumo_run.trace, pd.read_parquet(tmp_path / "trace.parquet"))


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("occsim: error: ")
    return err[0]


def test_gui_without_display_is_an_input_error(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["run", "junction_pass", "--gui", "--out", str(tmp_path / "a")]) == 2
    assert "no display (DISPLAY is unset)" in _one_error_line(capsys)
    monkeypatch.setenv("DISPLAY", ":987")  # nothing listens there
    assert main(["run", "junction_pass", "--gui", "--out", str(tmp_path / "b")]) == 2
    assert "cannot reach the display DISPLAY=':987'" in _one_error_line(capsys)
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def test_gui_without_sumo_gui_binary_is_an_input_error(tmp_path, capsys, monkeypatch):
    (tmp_path / "sumo" / "bin").mkdir(parents=True)
    monkeypatch.setenv("SUMO_HOME", str(tmp_path / "sumo"))
    assert main(["run", "junction_pass", "--gui", "--out", str(tmp_path / "out")]) == 2
    assert "no sumo-gui binary at" in _one_error_line(capsys)
    assert not (tmp_path / "out").exists()


def test_gui_options_need_gui_and_known_layers(tmp_path, capsys, monkeypatch):
    assert main(["run", "junction_pass", "--screenshot", "x.png"]) == 2
    assert "--screenshot needs --gui" in _one_error_line(capsys)
    monkeypatch.setenv("DISPLAY", ":987")
    assert main(["run", "junction_pass", "--gui", "--gui-layers", "fov,fog"]) == 2
    assert "unknown layer 'fog'" in _one_error_line(capsys)


class _FakePolygons:
    def __init__(self):
        self.shown: dict[str, dict] = {}

    def add(self, pid, shape, color, fill, polygonType, layer, lineWidth):
        assert pid not in self.shown
        self.shown[pid] = {"shape": shape, "color": color, "type": polygonType, "layer": layer}

    def remove(self, pid):
        del self.shown[pid]


class _FakeTraci:
    def __init__(self):
        self.polygon = _FakePolygons()


def test_gui_view_replaces_layers_and_skips_disabled_ones():
    fake = _FakeTraci()
    view = GuiView(fake, ("fov", "danger"))
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert view.draw("fov", [square, square + 5]) == 2
    assert view.draw("hidden", [square]) == 0          # toggled off: nothing drawn
    assert view.draw("danger", [square, np.zeros((0, 2))]) == 1   # degenerate outlines skipped
    assert view.draw("fov", [square]) == 1             # the previous tick's polygons are gone
    types = sorted(p["type"] for p in fake.polygon.shown.values())
    assert types == ["occsim_danger", "occsim_fov"]
    assert {p["layer"] for p in fake.polygon.shown.values()} == {LAYERS["fov"].layer, LAYERS["danger"].layer}


def _free_display() -> str | None:
    for n in range(90, 140):
        if not Path(f"/tmp/.X11-unix/X{n}").exists() and not Path(f"/tmp/.X{n}-lock").exists():
            return f":{n}"
    return None


@pytest.fixture
def display(monkeypatch):
    """A reachable X display: the session's own, or an Xvfb started for the test."""
    if os.environ.get("DISPLAY") and x_display_reachable(os.environ["DISPLAY"]):
        yield os.environ["DISPLAY"]
        return
    xvfb = shutil.which("Xvfb")
    name = _free_display()
    if xvfb is None or name is None:
        pytest.skip("no X display and no Xvfb to make one (apt-get install xvfb)")
    proc = subprocess.Popen([xvfb, name, "-screen", "0", "1280x900x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            if x_display_reachable(name):
                break
            time.sleep(0.05)
        else:
            pytest.skip(f"Xvfb did not come up on {name}")
        monkeypatch.setenv("DISPLAY", name)
        yield name
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def _blend_on_white(rgba) -> np.ndarray:
    c, a = np.array(rgba[:3], dtype=float), rgba[3] / 255
    return c * a + 255 * (1 - a)


def test_gui_draws_every_layer_and_takes_a_screenshot(display, tmp_path, libsumo_run):
    from PIL import Image

    shot = tmp_path / "gui.png"
    gui = GuiOptions(delay_ms=0.0, screenshot=shot, screenshot_t=5.0)
    res = run_episode(load_scenario("junction_pass"), "hybrid", seed=0, backend=Backend.GUI, gui=gui)
    _same_trace(libsumo_run.trace, res.trace)          # drawing changes nothing in the episode
    assert min(Image.open(shot).size) >= 400
    pixels = _layer_pixels(shot)
    assert all(n > 1000 for n in pixels.values()), pixels   # every layer drawn, in its own colour


def _layer_pixels(path: Path) -> dict[str, int]:
    from PIL import Image

    img = np.asarray(Image.open(path).convert("RGB")).astype(float)
    out = {}
    for name, style in LAYERS.items():
        colour = np.array(style.color[:3], float) if not style.fill else _blend_on_white(style.color)
        out[name] = int((np.abs(img - colour).max(axis=2) <= 3).sum())
    return out


def test_cli_gui_draws_only_the_chosen_layers(display, tmp_path):
    shot = tmp_path / "fov_only.png"
    assert main(["run", "junction_pass", "--planner", "hybrid", "--gui", "--gui-layers", "fov", "--gui-delay", "0",
                 "--screenshot", str(shot), "--screenshot-at", "5", "--out", str(tmp_path / "out")]) == 0
    pixels = _layer_pixels(shot)
    assert pixels["fov"] > 1000 and pixels["hidden"] == 0 and pixels["danger"] == 0, pixels
    assert (tmp_path / "out" / "trace.parquet").exists()
