"""The built-in scenarios, networks and experiment files: package data, found through
``importlib.resources`` so that an installed copy needs no checkout."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path

from occsim.errors import OccsimInputError


def _data_dir(name: str) -> Path:
    """A data folder of this package as a real path (SUMO and netconvert need files on disk,
    so occsim must be installed unzipped, as pip does)."""
    folder = resources.files("occsim.scenarios") / name
    if not isinstance(folder, Path):
        raise OccsimInputError(f"occsim's package data is not on the file system ({folder}); "
                               "install occsim unzipped (pip install)")
    return folder.resolve()


def scenarios_dir() -> Path:
    """The built-in scenario TOML files."""
    return _data_dir("builtin")


def networks_dir() -> Path:
    """The built networks, one folder each: ``<name>/<name>.net.xml``, ``<name>.sumocfg`` and
    any ``<name>.poly.add.xml`` (their plain-XML sources are in the checkout's ``sumo_nets/``)."""
    return _data_dir("networks")


def experiment_path(name: str) -> Path:
    """A built-in experiment or campaign file that a command defaults to (``paper``,
    ``density_sweep``, ``d_obs_sweep``, ``campaign``)."""
    return _data_dir("experiments") / f"{name}.toml"


def builtin_names() -> list[str]:
    return sorted(p.stem for p in scenarios_dir().glob("*.toml"))


def builtin_path(name: str) -> Path:
    return scenarios_dir() / f"{name}.toml"


def builtin_networks() -> list[str]:
    root = networks_dir()
    return sorted(p.name for p in root.iterdir() if (p / f"{p.name}.sumocfg").exists()) if root.exists() else []


def builtin_network(name: str) -> tuple[Path, tuple[Path, ...]]:
    return read_sumocfg(networks_dir() / name / f"{name}.sumocfg")


def read_sumocfg(cfg: Path) -> tuple[Path, tuple[Path, ...]]:
    """(net file, additional files) named by a .sumocfg, resolved relative to it."""
    net, additional, _ = read_sumocfg_files(cfg)
    return net, additional


def sumocfg_route_files(cfg: Path) -> tuple[Path, ...]:
    """The route files a .sumocfg names (its own traffic), resolved relative to it."""
    return read_sumocfg_files(cfg)[2]


def read_sumocfg_files(cfg: Path) -> tuple[Path, tuple[Path, ...], tuple[Path, ...]]:
    """(net file, additional files, route files) named by a .sumocfg, resolved relative to it;
    every one must exist."""
    try:
        root = ET.parse(cfg).getroot()
    except (ET.ParseError, OSError) as exc:
        raise OccsimInputError(f"cannot read {cfg}: {exc}") from None
    def values(tag: str) -> list[Path]:
        out = []
        for el in root.iter(tag):
            for item in el.get("value", "").replace(",", " ").split():
                out.append((cfg.parent / item).resolve())
        return out
    nets = values("net-file")
    if not nets:
        raise OccsimInputError(f"{cfg} names no net-file")
    for p in nets + values("additional-files") + values("route-files"):
        if not p.exists():
            raise OccsimInputError(f"file named in {cfg.name} not found: {p}")
    return nets[0], tuple(values("additional-files")), tuple(values("route-files"))
