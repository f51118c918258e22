"""A libsumo simulation as a context manager: one per process (libsumo.start twice silently
replaces the first, so a second concurrent session is refused)."""

from __future__ import annotations

from pathlib import Path
from types import ModuleType

from occsim.scenarios.sumo_home import sumo_home

STEP_LENGTH_S = 0.1
_open_sessions = 0  # libsumo has a single global simulation per process


class SumoSession:
    """Starts SUMO with occsim's options and closes it on exit.

    Options: 0.1 s steps, ``--seed``, collisions reported but not acted upon and checked in
    junctions with no minimum gap (a cross-check of the footprint test, docs/DESIGN.md §4.3).
    """

    def __init__(self, net_file: Path, additional_files: tuple[Path, ...] = (),
                 route_files: tuple[Path, ...] = (), seed: int = 0,
                 extra_args: tuple[str, ...] = ()):
        self.net_file = Path(net_file)
        self.additional_files = tuple(additional_files)
        self.route_files = tuple(route_files)
        self.seed = int(seed)
        self.extra_args = tuple(extra_args)
        self.traci: ModuleType | None = None

    def command(self) -> list[str]:
        cmd = ["sumo", "-n", str(self.net_file), "--step-length", str(STEP_LENGTH_S),
               "--seed", str(self.seed), "--no-step-log", "true", "--no-warnings", "true",
               "--collision.action", "warn", "--collision.mingap-factor", "0",
               "--collision.check-junctions", "true", "--time-to-teleport", "-1",
               "--default.action-step-length", str(STEP_LENGTH_S)]
        if self.additional_files:
            cmd += ["-a", ",".join(str(p) for p in self.additional_files)]
        if self.route_files:
            cmd += ["-r", ",".join(str(p) for p in self.route_files)]
        return cmd + list(self.extra_args)

    def __enter__(self) -> ModuleType:
        global _open_sessions
        if _open_sessions:
            raise RuntimeError("a SUMO session is already open in this process (libsumo allows one)")
        sumo_home()
        import libsumo  # lazy: importing occsim never loads SUMO

        libsumo.start(self.command())
        _open_sessions += 1
        self.traci = libsumo
        return libsumo

    def __exit__(self, *exc) -> None:
        global _open_sessions
        if self.traci is not None:
            self.traci.close()
            self.traci = None
            _open_sessions -= 1
