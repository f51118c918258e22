"""The built-in scenarios (TOML files shipped in the package) and built-in networks."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from occsim.errors import OccsimInputError
from occsim.sim.netbuild import nets_dir

_BUILTIN = Path(__file__).resolve().parent / "builtin"


def builtin_names() -> list[str]:
    return sorted(p.stem for p in _BUILTIN.glob("*.toml"))


def builtin_path(name: str) -> Path:
    return _BUILTIN / f"{name}.toml"


def builtin_networks() -> list[str]:
    root = nets_dir()
    return sorted(p.name for p in root.iterdir() if (p / f"{p.name}.sumocfg").exists()) if root.exists() else []


def builtin_network(name: str) -> tuple[Path, tuple[Path, ...]]:
    return read_sumocfg(nets_dir() / name / f"{name}.sumocfg")


def read_sumocfg(cfg: Path) -> tuple[Path, tuple[Path, ...]]:
    """(net file, additional files) named by a .sumocfg, resolved relative to it."""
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
    for p in nets + values("additional-files"):
        if not p.exists():
            raise OccsimInputError(f"file named in {cfg.name} not found: {p}")
    return nets[0], tuple(values("additional-files"))
