"""Reading scenario TOML files into :class:`Scenario`, with ``--set`` overrides and one-line
errors that name the offending key (docs/DESIGN.md §5.3)."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path
from typing import Any

from occsim.errors import OccsimInputError
from occsim.odd import ODD
from occsim.scenarios.model import (Behaviour, EgoSpec, FlowSpec, ParkedSpec, PlannerSpec,
                                    PursuerSpec, Scenario, SensorSpec, VehicleSpec)
from occsim.scenarios import catalogue

# key -> (type, minimum or None); "list" items are tables with their own schema.
_NUM = (int, float)
_TOP = {"extends": str, "name": str, "variant": str, "network": str, "additional": list, "route_files": list,
        "duration_s": _NUM, "horizon_steps": int, "ego": dict, "sensor": dict, "odd": dict,
        "planner": dict, "parked": list, "vehicle": list, "pursuer": list, "traffic": dict}
_EGO = {"route": list, "start_s": _NUM, "start_speed_mps": _NUM, "goal_s": _NUM,
        "length_m": _NUM, "width_m": _NUM}
_SENSOR = {"range_m": _NUM, "height_m": _NUM, "sample_spacing_m": _NUM}
_ODD = {"a_max": _NUM, "d_max": _NUM, "v_tol": _NUM, "l_min": _NUM, "h_min": _NUM}
_PLANNER = {"horizon_steps": int, "step_s": _NUM}
_PARKED = {"lane": str, "pos_m": _NUM, "length_m": _NUM, "width_m": _NUM}
_VEHICLE = {"route": list, "pos_m": _NUM, "speed_mps": _NUM, "length_m": _NUM, "width_m": _NUM}
_PURSUER = {"route": list, "lane": str, "pos_m": _NUM, "speed_mps": _NUM, "spawn_time_s": _NUM,
            "behaviour": str, "trigger_s": _NUM, "length_m": _NUM, "width_m": _NUM,
            "pos_frac": _NUM, "speed_frac": _NUM}
_TRAFFIC = {"flow": list, "density_scale": _NUM}
_FLOW = {"route": list, "rate_vph": _NUM, "speed_mps": _NUM}
_REQUIRED_TOP = ("network", "ego")
_REQUIRED_EGO = ("route", "start_s", "start_speed_mps", "goal_s")
# Quantities that must be strictly positive / non-negative.
_POSITIVE = {"duration_s", "horizon_steps", "length_m", "width_m", "range_m", "height_m",
             "sample_spacing_m", "a_max", "d_max", "l_min", "h_min", "step_s"}
_NON_NEGATIVE = {"start_s", "start_speed_mps", "goal_s", "pos_m", "speed_mps", "spawn_time_s",
                 "trigger_s", "rate_vph", "v_tol", "density_scale"}


def _check_table(table: Any, schema: dict, where: str) -> None:
    if not isinstance(table, dict):
        raise OccsimInputError(f"{where} must be a table")
    for key, value in table.items():
        path = f"{where}.{key}" if where else key
        if key not in schema:
            raise OccsimInputError(f"unknown key {path!r} (allowed: {', '.join(sorted(schema))})")
        want = schema[key]
        if want is _NUM:
            ok = isinstance(value, _NUM) and not isinstance(value, bool)
        elif want is int:
            ok = isinstance(value, int) and not isinstance(value, bool)
        else:
            ok = isinstance(value, want)
        if not ok:
            name = "number" if want is _NUM else want.__name__
            raise OccsimInputError(f"{path} must be a {name}, got {value!r}")
        if key in _POSITIVE and not value > 0:
            raise OccsimInputError(f"{path} must be > 0, got {value!r}")
        if key in _NON_NEGATIVE and value < 0:
            raise OccsimInputError(f"{path} must be >= 0, got {value!r}")
        if key == "route" and (not value or not all(isinstance(e, str) for e in value)):
            raise OccsimInputError(f"{path} must be a non-empty list of edge ids")


def _check_items(items: list, schema: dict, where: str) -> None:
    for i, item in enumerate(items):
        _check_table(item, schema, f"{where}.{i}")


def validate_raw(raw: dict) -> None:
    """Structural validation: known keys, types, signs."""
    _check_table(raw, _TOP, "")
    for key in _REQUIRED_TOP:
        if key not in raw:
            raise OccsimInputError(f"missing required key {key!r}")
    _check_table(raw["ego"], _EGO, "ego")
    for key in _REQUIRED_EGO:
        if key not in raw["ego"]:
            raise OccsimInputError(f"missing required key 'ego.{key}'")
    for key, schema in (("sensor", _SENSOR), ("odd", _ODD), ("planner", _PLANNER), ("traffic", _TRAFFIC)):
        if key in raw:
            _check_table(raw[key], schema, key)
    for key, schema in (("parked", _PARKED), ("vehicle", _VEHICLE), ("pursuer", _PURSUER)):
        if key in raw:
            _check_items(raw[key], schema, key)
    _check_items(raw.get("traffic", {}).get("flow", []), _FLOW, "traffic.flow")
    for i, p in enumerate(raw.get("pursuer", [])):
        needed = ("lane", "route") if "pos_frac" in p else ("lane", "pos_m", "speed_mps", "route")
        for key in needed:
            if key not in p:
                raise OccsimInputError(f"missing required key 'pursuer.{i}.{key}'")
        if "behaviour" in p and p["behaviour"] not in {b.value for b in Behaviour}:
            raise OccsimInputError(f"pursuer.{i}.behaviour must be one of "
                                   f"{', '.join(b.value for b in Behaviour)}, got {p['behaviour']!r}")
        for key in ("pos_frac", "speed_frac"):
            if key in p and not 0.0 <= p[key] <= 1.0:
                raise OccsimInputError(f"pursuer.{i}.{key} must be in [0, 1], got {p[key]!r}")
    for i, p in enumerate(raw.get("parked", [])):
        for key in ("lane", "pos_m"):
            if key not in p:
                raise OccsimInputError(f"missing required key 'parked.{i}.{key}'")
    for i, v in enumerate(raw.get("vehicle", [])):
        for key in ("route", "pos_m", "speed_mps"):
            if key not in v:
                raise OccsimInputError(f"missing required key 'vehicle.{i}.{key}'")
    for i, f in enumerate(raw.get("traffic", {}).get("flow", [])):
        for key in ("route", "rate_vph"):
            if key not in f:
                raise OccsimInputError(f"missing required key 'traffic.flow.{i}.{key}'")


def parse_value(text: str) -> Any:
    """A ``--set`` value: a TOML literal (number, bool, string, list) or else a bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_override(raw: dict, key: str, value: Any) -> None:
    """Set ``a.b.0.c = value`` in the raw table; list items are addressed by index."""
    parts = key.split(".")
    if not all(parts):
        raise OccsimInputError(f"bad override key {key!r}")
    node: Any = raw
    for i, part in enumerate(parts[:-1]):
        nxt_is_index = parts[i + 1].isdigit()
        if isinstance(node, list):
            idx = int(part)
            if idx >= len(node):
                raise OccsimInputError(f"override {key!r}: index {idx} out of range ({len(node)} items)")
            node = node[idx]
        else:
            if part not in node:
                node[part] = [] if nxt_is_index else {}
            node = node[part]
    last = parts[-1]
    if isinstance(node, list):
        idx = int(last) if last.isdigit() else -1
        if not 0 <= idx < len(node):
            raise OccsimInputError(f"override {key!r}: index out of range")
        node[idx] = value
    else:
        node[last] = value


def read_toml(path: Path, what: str = "scenario") -> dict:
    """A TOML file as a table; a missing or malformed file is a one-line input error."""
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise OccsimInputError(f"{what} file not found: {path}") from None
    except tomllib.TOMLDecodeError as exc:
        raise OccsimInputError(f"malformed TOML in {path}: {exc}") from None


def _merge(parent: dict, child: dict) -> dict:
    """Child tables merge into the parent's key by key; anything else (lists included)
    replaces the parent's value."""
    out = dict(parent)
    for key, value in child.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def resolve_raw(spec: str, base: Path | None = None, _depth: int = 0) -> tuple[dict, Path, str]:
    """(raw table, file, name) for a built-in name or a path to a TOML file; ``extends``
    chains are merged (the parent's ``name`` and ``variant`` are not inherited)."""
    if spec in catalogue.builtin_names():
        path = catalogue.builtin_path(spec)
        name = spec
    else:
        path = Path(spec)
        if base is not None and not path.is_absolute():
            path = base / path
        if not (path.suffix == ".toml" or path.exists()):
            raise OccsimInputError(f"unknown scenario {spec!r} (built-ins: {', '.join(catalogue.builtin_names())})")
        name = path.stem
    raw = read_toml(path)
    parent_spec = raw.pop("extends", None)
    if parent_spec is not None:
        if not isinstance(parent_spec, str):
            raise OccsimInputError(f"extends must be a scenario name or path in {path}")
        if _depth > 8:
            raise OccsimInputError(f"extends chain too deep at {path}")
        parent, _, _ = resolve_raw(parent_spec, path.parent, _depth + 1)
        parent.pop("name", None)
        parent.pop("variant", None)
        raw = _merge(parent, raw)
    return raw, path, name


def _network_files(network: str, base: Path) -> tuple[Path, tuple[Path, ...]]:
    """(.net.xml, additional files) for a built-in network name, a .net.xml or a .sumocfg."""
    if network in catalogue.builtin_networks():
        return catalogue.builtin_network(network)
    path = Path(network)
    if not path.is_absolute():
        path = (base / path).resolve()
    if not path.exists():
        raise OccsimInputError(f"network file not found: {network}")
    if path.suffix == ".sumocfg":
        return catalogue.read_sumocfg(path)
    if not path.name.endswith(".net.xml"):
        raise OccsimInputError(f"network must be a built-in name, a .net.xml or a .sumocfg: {network}")
    return path, ()


def _files(items: list, base: Path, key: str) -> tuple[Path, ...]:
    out = []
    for item in items:
        if not isinstance(item, str):
            raise OccsimInputError(f"{key} must be a list of file paths")
        p = Path(item)
        p = p if p.is_absolute() else (base / p).resolve()
        if not p.exists():
            raise OccsimInputError(f"{key} file not found: {item}")
        out.append(p)
    return tuple(out)


def build_scenario(raw: dict, source: Path, default_name: str) -> Scenario:
    """Validated raw table -> Scenario (network-level checks are in ``check_against_network``)."""
    validate_raw(raw)
    base = source.parent
    net_file, cfg_additional = _network_files(raw["network"], base)
    additional = cfg_additional + _files(raw.get("additional", []), base, "additional")
    e = raw["ego"]
    ego = EgoSpec(route=tuple(e["route"]), start_s=float(e["start_s"]),
                  start_speed_mps=float(e["start_speed_mps"]), goal_s=float(e["goal_s"]),
                  length_m=float(e.get("length_m", 4.5)), width_m=float(e.get("width_m", 1.8)))
    if ego.goal_s <= ego.start_s:
        raise OccsimInputError(f"ego.goal_s ({ego.goal_s}) must be beyond ego.start_s ({ego.start_s})")
    planner_raw = dict(raw.get("planner", {}))
    if "horizon_steps" in raw:
        planner_raw.setdefault("horizon_steps", raw["horizon_steps"])
    density = float(raw.get("traffic", {}).get("density_scale", 1.0))
    try:
        odd = ODD(**{k: float(v) for k, v in raw.get("odd", {}).items()})
    except ValueError as exc:
        raise OccsimInputError(str(exc)) from None
    return Scenario(
        name=str(raw.get("name", default_name)), variant=str(raw.get("variant", "")),
        net_file=net_file, additional_files=additional,
        route_files=_files(raw.get("route_files", []), base, "route_files"),
        duration_s=float(raw.get("duration_s", 30.0)), ego=ego,
        sensor=SensorSpec(**{k: float(v) for k, v in raw.get("sensor", {}).items()}),
        odd=odd, planner=PlannerSpec(**planner_raw),
        parked=tuple(ParkedSpec(**p) for p in raw.get("parked", [])),
        vehicles=tuple(VehicleSpec(**{**v, "route": tuple(v["route"])}) for v in raw.get("vehicle", [])),
        pursuers=tuple(PursuerSpec(**{"pos_m": 0.0, "speed_mps": 0.0, **p, "route": tuple(p["route"]),
                                      "behaviour": Behaviour(p.get("behaviour", "constant"))})
                       for p in raw.get("pursuer", [])),
        flows=tuple(FlowSpec(route=tuple(f["route"]), rate_vph=float(f["rate_vph"]) * density,
                             speed_mps=float(f.get("speed_mps", 10.0)))
                    for f in raw.get("traffic", {}).get("flow", [])),
        source=source,
    )


def load_scenario(spec: str, overrides: list[str] | tuple[str, ...] = ()) -> Scenario:
    """A built-in name or TOML path, with ``key=value`` overrides, fully validated against its
    network. Raises :class:`OccsimInputError` with a one-line message on any bad input."""
    raw, source, name = resolve_raw(spec)
    raw = copy.deepcopy(raw)
    for item in overrides:
        if "=" not in item:
            raise OccsimInputError(f"override must be key=value, got {item!r}")
        key, value = item.split("=", 1)
        apply_override(raw, key.strip(), parse_value(value.strip()))
    scenario = build_scenario(raw, source, name)
    from occsim.scenarios.network_check import check_against_network
    check_against_network(scenario)
    return scenario
