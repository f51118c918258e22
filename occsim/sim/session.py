"""A SUMO simulation as a context manager, on one of three backends chosen at the start:
libsumo (in-process, the default), the ``traci`` module with a headless ``sumo``, or
``traci`` with ``sumo-gui``. The two modules have the same API, so everything above the
session is one code path (docs/DESIGN.md §4.2). One session per process: libsumo.start twice
silently replaces the first, so a second concurrent session is refused."""

from __future__ import annotations

import contextlib
import io
import os
import socket
import sys
import tempfile
from enum import Enum
from pathlib import Path
from types import ModuleType

from occsim.errors import OccsimInputError
from occsim.scenarios.sumo_home import sumo_home

STEP_LENGTH_S = 0.1
_open_sessions = 0  # libsumo has a single global simulation per process


class Backend(str, Enum):
    """How occsim talks to SUMO."""

    LIBSUMO = "libsumo"   # SUMO inside this process (fastest)
    TRACI = "traci"       # a headless ``sumo`` process over a TraCI socket
    GUI = "gui"           # ``sumo-gui`` over a TraCI socket (needs a display)


def check_backend(backend: Backend) -> None:
    """Raise :class:`OccsimInputError` (one line) when ``backend`` cannot start here: no
    ``sumo-gui`` binary, or no display for it."""
    if backend is not Backend.GUI:
        return
    binary = sumo_home() / "bin" / "sumo-gui"
    if not binary.exists():
        raise OccsimInputError(f"--gui: no sumo-gui binary at {binary} (install the eclipse-sumo wheel "
                               "with its GUI, or set SUMO_HOME)")
    if not sys.platform.startswith("linux") or os.environ.get("WAYLAND_DISPLAY"):
        return
    display = os.environ.get("DISPLAY", "")
    if not display:
        raise OccsimInputError("--gui: no display (DISPLAY is unset); on a headless machine run under a "
                               "virtual display, e.g. xvfb-run -a occsim run ... --gui")
    if not x_display_reachable(display):
        raise OccsimInputError(f"--gui: cannot reach the display DISPLAY={display!r} (is its X server running?)")


def x_display_reachable(display: str, timeout_s: float = 2.0) -> bool:
    """Whether an X server accepts connections at ``display`` (``:N``, ``host:N`` or
    ``unix:N``, screen suffix allowed): its Unix socket or TCP port 6000 + N."""
    host, _, rest = display.rpartition(":")
    number = rest.split(".")[0]
    if not number.isdigit():
        return False
    try:
        if host in ("", "unix"):
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
                sock.settimeout(timeout_s)
                sock.connect(f"/tmp/.X11-unix/X{number}")
        else:
            socket.create_connection((host, 6000 + int(number)), timeout=timeout_s).close()
    except OSError:
        return False
    return True


def _sumo_errors(text: str) -> list[str]:
    """SUMO's own errors (``Error: ...``, with their indented continuation lines joined) in
    what it wrote to stderr."""
    errors: list[str] = []
    open_error = False
    for line in text.splitlines():
        if line.startswith("Error:"):
            errors.append(line.strip())
            open_error = True
        elif open_error and line[:1].isspace() and line.strip():
            errors[-1] += " " + line.strip()
        else:
            open_error = False
    return errors


def start_libsumo(module: ModuleType, command: list[str]) -> None:
    """``libsumo.start`` with SUMO's stderr captured: a start-up that SUMO refuses (a file it
    cannot load, an id defined twice, an option it cannot parse) raises
    :class:`OccsimInputError` with SUMO's first error line instead of libsumo's bare
    "Process Error". What SUMO writes while starting normally is passed on to stderr.

    SUMO writes to file descriptor 2 from C++, so the capture swaps that descriptor for a
    temporary file for the duration of the call."""
    sys.stderr.flush()
    saved = os.dup(2)
    failure = None
    with tempfile.TemporaryFile() as captured:
        os.dup2(captured.fileno(), 2)
        try:
            module.start(command)
        except module.TraCIException as exc:
            failure = exc
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        captured.seek(0)
        text = captured.read().decode(errors="replace")
    if failure is None:
        sys.stderr.write(text)
        return
    errors = _sumo_errors(text)
    said = errors[0].removeprefix("Error:").strip() if errors else (str(failure).strip().splitlines() or ["no message"])[0]
    more = f" (and {len(errors) - 1} more error{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
    raise OccsimInputError(f"SUMO refused to start: {said}{more}") from None


class SumoSession:
    """Starts SUMO with occsim's options and closes it on exit.

    Options: 0.1 s steps, ``--seed``, collisions reported but not acted upon and checked in
    junctions with no minimum gap (a cross-check of the footprint test, docs/DESIGN.md §4.3).
    With ``Backend.GUI`` sumo-gui starts running at once, waits ``gui_delay_ms`` per step
    (100 ms: real time) and quits at the end.
    """

    def __init__(self, net_file: Path, additional_files: tuple[Path, ...] = (),
                 route_files: tuple[Path, ...] = (), seed: int = 0,
                 extra_args: tuple[str, ...] = (), backend: Backend = Backend.LIBSUMO,
                 gui_delay_ms: float = 100.0):
        self.net_file = Path(net_file)
        self.additional_files = tuple(additional_files)
        self.route_files = tuple(route_files)
        self.seed = int(seed)
        self.extra_args = tuple(extra_args)
        self.backend = Backend(backend)
        self.gui_delay_ms = float(gui_delay_ms)
        self.traci: ModuleType | None = None

    def command(self) -> list[str]:
        binary = "sumo"
        if self.backend is not Backend.LIBSUMO:
            # a TraCI backend starts this executable itself
            binary = str(sumo_home() / "bin" / ("sumo-gui" if self.backend is Backend.GUI else "sumo"))
        cmd = [binary, "-n", str(self.net_file), "--step-length", str(STEP_LENGTH_S),
               "--seed", str(self.seed), "--no-step-log", "true", "--no-warnings", "true",
               "--collision.action", "warn", "--collision.mingap-factor", "0",
               "--collision.check-junctions", "true", "--time-to-teleport", "-1",
               "--default.action-step-length", str(STEP_LENGTH_S)]
        if self.additional_files:
            cmd += ["-a", ",".join(str(p) for p in self.additional_files)]
        if self.route_files:
            cmd += ["-r", ",".join(str(p) for p in self.route_files)]
        if self.backend is Backend.GUI:
            cmd += ["--start", "true", "--quit-on-end", "true", "--delay", str(self.gui_delay_ms),
                    "--window-size", "1000,700"]
        return cmd + list(self.extra_args)

    def __enter__(self) -> ModuleType:
        global _open_sessions
        if _open_sessions:
            raise RuntimeError("a SUMO session is already open in this process (libsumo allows one)")
        check_backend(self.backend)
        sumo_home()
        if self.backend is Backend.LIBSUMO:
            import libsumo as module  # lazy: importing occsim never loads SUMO

            start_libsumo(module, self.command())
        else:
            import traci as module

            self._start_traci(module)
        _open_sessions += 1
        self.traci = module
        return module

    def _start_traci(self, module: ModuleType) -> None:
        # traci prints " Retrying in 1 seconds" while the server opens its port: not ours to show
        from sumolib.miscutils import getFreeSocketPort

        try:
            # a fixed port: one attempt (traci otherwise starts SUMO again on 60 other ports)
            with contextlib.redirect_stdout(io.StringIO()):
                module.start(self.command(), port=getFreeSocketPort())
        except (module.TraCIException, module.FatalTraCIError) as exc:
            if self.backend is Backend.GUI:
                raise OccsimInputError(f"--gui: sumo-gui did not start ({exc}); is DISPLAY="
                                       f"{os.environ.get('DISPLAY', '')!r} a working display?") from None
            raise

    def __exit__(self, *exc) -> None:
        global _open_sessions
        if self.traci is not None:
            self.traci.close()
            self.traci = None
            _open_sessions -= 1
