"""The layer rule of docs/DESIGN.md §3, read from the source: every ``occsim`` import (module
level or inside a function) goes to the same package or to a lower layer, no modules import
each other round a cycle, and the domain layers import neither SUMO, pandas nor matplotlib.

The checker is a plain function so that the tests can also show it failing on a planted
upward import."""

from __future__ import annotations

import ast
from pathlib import Path

import occsim

PACKAGE = Path(occsim.__file__).resolve().parent

#: Layers from the bottom up; a module may import its own layer and any layer below it.
#: ``occsim`` itself (the package's ``__init__``) is the public API on top of everything.
LAYERS = (
    ("errors", "odd"),
    ("road",),
    ("perception",),
    ("hidden",),
    ("game",),
    ("planning",),
    ("scenarios",),
    ("sim",),
    ("episode",),
    ("batch",),
    ("reporting",),
    ("campaign",),
    ("bench",),
    ("cli",),
    ("api",),
    ("__init__",),
)
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}
DOMAIN = ("road", "perception", "hidden", "game", "planning")
FORBIDDEN_IN_DOMAIN = ("libsumo", "traci", "pandas", "matplotlib")


def layer_of(module: str) -> str:
    """``occsim.game.kernels.reach`` -> ``game``; ``occsim`` -> ``__init__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(source: str, module: str, is_package: bool) -> list[tuple[str, int]]:
    """Every module this source imports (absolute name, line), relative imports resolved."""
    out = []
    base = module.split(".") if is_package else module.split(".")[:-1]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                pkg = ".".join(base[: len(base) - node.level + 1])
                target = f"{pkg}.{node.module}" if node.module else pkg
            else:
                target = node.module or ""
            out.append((target, node.lineno))
            # ``from occsim.game import closed_loop`` imports the submodule too
            out += [(f"{target}.{alias.name}", node.lineno) for alias in node.names]
    return out


def scan(root: Path) -> dict[str, list[tuple[str, int]]]:
    """module -> its imports, for every module under ``root``."""
    graph = {}
    for path in sorted(root.rglob("*.py")):
        name = module_name(path, root)
        graph[name] = imports_of(path.read_text(), name, path.name == "__init__.py")
    return graph


def violations(graph: dict[str, list[tuple[str, int]]]) -> list[str]:
    """Upward imports, imports of unknown layers, and forbidden imports in domain layers."""
    found = []
    for module, targets in graph.items():
        here = layer_of(module)
        for target, line in targets:
            top = target.split(".")[0]
            if here in DOMAIN and top in FORBIDDEN_IN_DOMAIN:
                found.append(f"{module}:{line} imports {target} (domain layer {here})")
            if top != "occsim" or target not in graph:
                continue
            there = layer_of(target)
            if there not in RANK or here not in RANK:
                found.append(f"{module}:{line} -> {target}: layer not in LAYERS")
            elif RANK[there] > RANK[here]:
                found.append(f"{module}:{line} imports {target}: {here} may not import {there}")
    return found


def cycles(graph: dict[str, list[tuple[str, int]]]) -> list[list[str]]:
    """Strongly connected groups of more than one module (Tarjan), over occsim imports only."""
    edges = {m: sorted({t for t, _ in ts if t in graph and t != m and not m.startswith(t + ".")})
             for m, ts in graph.items()}
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def test_every_package_is_a_known_layer():
    packages = {layer_of(m) for m in scan(PACKAGE)}
    assert packages <= set(RANK), sorted(packages - set(RANK))


def test_no_import_runs_up_the_layers():
    assert violations(scan(PACKAGE)) == []


def test_no_import_cycles():
    assert cycles(scan(PACKAGE)) == []


def test_the_checker_catches_a_planted_upward_import_and_cycle(tmp_path):
    root = tmp_path / "occsim"
    for rel, body in {
        "__init__.py": "",
        "road/__init__.py": "",
        "road/lanes.py": "from occsim.planning.astar import search\n",
        "planning/__init__.py": "",
        "planning/astar.py": "def search():\n    from occsim.planning import hybrid\n",
        "planning/hybrid.py": "from occsim.planning.astar import search\nimport pandas\n",
        "game/__init__.py": "",
        "game/odd_user.py": "import libsumo\n",
    }.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(body)
    graph = scan(root)
    found = violations(graph)
    assert any("occsim.road.lanes:1 imports occsim.planning.astar" in v for v in found), found
    assert any("occsim.planning.hybrid" in v and "pandas" in v for v in found), found
    assert any("occsim.game.odd_user" in v and "libsumo" in v for v in found), found
    assert cycles(graph) == [["occsim.planning.astar", "occsim.planning.hybrid"]]
