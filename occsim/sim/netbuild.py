"""Rebuilding the built-in networks from their committed plain-XML sources with netconvert."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from occsim.sim.sumo_home import sumo_binary

#: Options every built-in network is built with (docs/DESIGN.md §4.4): opposite lanes share the
#: centre line, no U-turn connections, coordinates kept exactly as written.
NETCONVERT_OPTIONS = (
    "--opposites.guess", "true",
    "--no-turnarounds", "true",
    "--offset.disable-normalization", "true",
    "--no-warnings", "true",
)

_HEADER = re.compile(r"<!--.*?-->", re.DOTALL)


def nets_dir() -> Path:
    """The repository's ``sumo_nets`` folder."""
    return Path(__file__).resolve().parents[2] / "sumo_nets"


def network_names(root: Path | None = None) -> list[str]:
    root = root or nets_dir()
    return sorted(p.name for p in root.iterdir() if p.is_dir() and (p / f"{p.name}.nod.xml").exists())


def build_network(name: str, src_root: Path | None = None, out_dir: Path | None = None) -> Path:
    """Run netconvert on ``src_root/name``; write ``name.net.xml`` into ``out_dir`` (default: in place)."""
    src = (src_root or nets_dir()) / name
    out_dir = out_dir or src
    out_dir.mkdir(parents=True, exist_ok=True)
    out = out_dir / f"{name}.net.xml"
    cmd = [sumo_binary("netconvert"), "--node-files", str(src / f"{name}.nod.xml"),
           "--edge-files", str(src / f"{name}.edg.xml")]
    con = src / f"{name}.con.xml"
    if con.exists():
        cmd += ["--connection-files", str(con)]
    cmd += ["--output-file", str(out), *NETCONVERT_OPTIONS]
    # Relative paths keep the generated header free of machine-specific folders.
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=src)
    if proc.returncode != 0:
        raise RuntimeError(f"netconvert failed for {name}: {proc.stderr.strip().splitlines()[-1:]}")
    return out


def strip_generated_header(text: str) -> str:
    """The net file without netconvert's dated comment header (the only non-reproducible part)."""
    return _HEADER.sub("", text, count=1)


def build_all(src_root: Path | None = None, out_root: Path | None = None) -> list[Path]:
    src_root = src_root or nets_dir()
    return [build_network(n, src_root, (out_root / n) if out_root else None)
            for n in network_names(src_root)]
