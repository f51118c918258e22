"""Rebuilding the built-in networks with netconvert: from the plain-XML sources in the
checkout's ``sumo_nets/`` into the package's ``networks/`` folder."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

from occsim.errors import OccsimInputError
from occsim.scenarios.catalogue import networks_dir
from occsim.scenarios.sumo_home import sumo_binary

#: Options every built-in network is built with (docs/DESIGN.md §4.4): opposite lanes share the
#: centre line, no U-turn connections, coordinates kept exactly as written.
NETCONVERT_OPTIONS = (
    "--opposites.guess", "true",
    "--no-turnarounds", "true",
    "--offset.disable-normalization", "true",
    "--no-warnings", "true",
)

_HEADER = re.compile(r"<!--.*?-->", re.DOTALL)


def sources_dir() -> Path:
    """The checkout's ``sumo_nets`` folder of network sources. The sources are not package
    data (only the built networks are), so an installed copy has none: a one-line input
    error says so."""
    # The package sits at <checkout>/occsim/scenarios/; the sources are a sibling of occsim/.
    root = Path(__file__).resolve().parents[2] / "sumo_nets"
    if not root.is_dir():
        raise OccsimInputError(f"no network sources at {root}: `occsim nets` rebuilds the built-in networks "
                               "from a source checkout's sumo_nets/ (an installed copy ships only the built networks)")
    return root


def network_names(root: Path | None = None) -> list[str]:
    """The networks that have sources (a ``<name>/<name>.nod.xml``) under ``root``."""
    root = root or sources_dir()
    return sorted(p.name for p in root.iterdir() if p.is_dir() and (p / f"{p.name}.nod.xml").exists())


def run_netconvert(node_file: Path, edge_file: Path, out_file: Path, con_file: Path | None = None) -> Path:
    """Run netconvert with :data:`NETCONVERT_OPTIONS` on plain-XML sources, writing ``out_file``.
    Paths are passed relative to the output folder, which keeps the generated header free of
    machine-specific folders. Raises RuntimeError with netconvert's last error line."""
    out_dir = out_file.parent
    out_dir.mkdir(parents=True, exist_ok=True)

    def rel(path: Path) -> str:
        return os.path.relpath(path, out_dir)

    cmd = [sumo_binary("netconvert"), "--node-files", rel(node_file), "--edge-files", rel(edge_file)]
    if con_file is not None:
        cmd += ["--connection-files", rel(con_file)]
    cmd += ["--output-file", out_file.name, *NETCONVERT_OPTIONS]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=out_dir)
    if proc.returncode != 0:
        raise RuntimeError(f"netconvert failed for {out_file.name}: {proc.stderr.strip().splitlines()[-1:]}")
    return out_file


def build_network(name: str, src_root: Path | None = None, out_dir: Path | None = None) -> Path:
    """Run netconvert on ``src_root/name``; write ``name.net.xml`` into ``out_dir`` (default: the
    package's ``networks/name``)."""
    src = (src_root or sources_dir()) / name
    out_dir = out_dir or networks_dir() / name
    con = src / f"{name}.con.xml"
    return run_netconvert(src / f"{name}.nod.xml", src / f"{name}.edg.xml", out_dir / f"{name}.net.xml",
                          con if con.exists() else None)


def strip_generated_header(text: str) -> str:
    """The net file without netconvert's dated comment header (the only non-reproducible part)."""
    return _HEADER.sub("", text, count=1)


def build_all(src_root: Path | None = None, out_root: Path | None = None) -> list[Path]:
    """Build every network of ``src_root`` into ``out_root/<name>/`` (default: the package's
    ``networks/``)."""
    src_root = src_root or sources_dir()
    return [build_network(n, src_root, (out_root / n) if out_root else None)
            for n in network_names(src_root)]
