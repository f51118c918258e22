"""Reading scenario TOML files into :class:`Scenario`, with ``--set`` overrides and one-line
errors that name the offending key (docs/DESIGN.md §5.3)."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from occsim.errors import OccsimInputError
from occsim.odd import ODD
from occsim.scenarios.model import (Behaviour, EgoSpec, FlowSpec, ParkedSpec, PlannerSpec,
                                    PursuerSpec, Scenario, SensorSpec, VehicleSpec)
from occsim.scenarios import catalogue
from occsim.scenarios.additional_files import NamedFile, check_additional_files
from occsim.scenarios.validation import (apply_override, array, boolean, check_keys, choice, integer, number,
                                         parse_assignment, read_toml, require, string, strings, table)

# key -> kind of value; "list" items of the tables below are tables with their own schema.
_NUM, _INT, _STR, _LIST, _TABLE, _ROUTE, _BOOL = "number", "integer", "string", "list", "table", "route", "bool"
_TOP = {"extends": _STR, "name": _STR, "variant": _STR, "network": _STR, "additional": _LIST,
        "route_files": _LIST, "duration_s": _NUM, "horizon_steps": _INT, "ego": _TABLE, "sensor": _TABLE,
        "odd": _TABLE, "planner": _TABLE, "parked": _LIST, "vehicle": _LIST, "pursuer": _LIST, "traffic": _TABLE}
_EGO = {"route": _ROUTE, "start_s": _NUM, "start_speed_mps": _NUM, "goal_s": _NUM,
        "length_m": _NUM, "width_m": _NUM}
_SENSOR = {"range_m": _NUM, "height_m": _NUM, "sample_spacing_m": _NUM, "offset_m": _NUM}
_ODD = {"a_max": _NUM, "d_max": _NUM, "v_tol": _NUM, "l_min": _NUM, "h_min": _NUM, "d_obs": _NUM,
        "hidden_obey_signals": _BOOL}
_PLANNER = {"horizon_steps": _INT, "step_s": _NUM}
_PARKED = {"lane": _STR, "pos_m": _NUM, "length_m": _NUM, "width_m": _NUM}
_VEHICLE = {"route": _ROUTE, "pos_m": _NUM, "speed_mps": _NUM, "length_m": _NUM, "width_m": _NUM}
_PURSUER = {"route": _ROUTE, "lane": _STR, "pos_m": _NUM, "speed_mps": _NUM, "spawn_time_s": _NUM,
            "behaviour": _STR, "trigger_s": _NUM, "length_m": _NUM, "width_m": _NUM,
            "pos_frac": _NUM, "speed_frac": _NUM}
_TRAFFIC = {"flow": _LIST, "density_scale": _NUM}
_FLOW = {"route": _ROUTE, "rate_vph": _NUM, "speed_mps": _NUM, "density_vpkm": _NUM}
_REQUIRED_TOP = ("network", "ego")
_REQUIRED_EGO = ("route", "start_s", "start_speed_mps", "goal_s")
# Quantities that must be strictly positive / non-negative / fractions.
_POSITIVE = {"duration_s", "horizon_steps", "length_m", "width_m", "range_m", "height_m",
             "sample_spacing_m", "a_max", "d_max", "l_min", "h_min", "step_s"}
_NON_NEGATIVE = {"start_s", "start_speed_mps", "goal_s", "pos_m", "speed_mps", "spawn_time_s",
                 "trigger_s", "rate_vph", "v_tol", "density_scale", "d_obs", "density_vpkm"}
_FRACTION = {"pos_frac", "speed_frac"}


def _check_field(key: str, kind: str, value: Any, where: str) -> None:
    """One value of a scenario table (checked only: the values are converted by ``build_scenario``)."""
    if kind == _NUM:
        if key in _FRACTION:
            number(value, where, 0.0, 1.0)
        else:
            number(value, where, 0.0 if key in _POSITIVE | _NON_NEGATIVE else None, open_lo=key in _POSITIVE)
    elif kind == _INT:
        integer(value, where, 1 if key in _POSITIVE else None)
    elif kind == _STR:
        string(value, where)
    elif kind == _BOOL:
        boolean(value, where)
    elif kind == _LIST:
        array(value, where)
    elif kind == _TABLE:
        table(value, where)
    else:
        strings(value, where, "edge ids")


def _check_table(raw: Any, schema: dict, where: str) -> None:
    check_keys(raw, schema, where)
    for key, value in raw.items():
        _check_field(key, schema[key], value, f"{where}.{key}" if where else key)


def _check_items(items: list, schema: dict, where: str) -> None:
    for i, item in enumerate(items):
        _check_table(item, schema, f"{where}.{i}")


def validate_raw(raw: dict) -> None:
    """Structural validation: known keys, types, signs."""
    _check_table(raw, _TOP, "")
    require(raw, _REQUIRED_TOP)
    _check_table(raw["ego"], _EGO, "ego")
    require(raw["ego"], _REQUIRED_EGO, "ego")
    for key, schema in (("sensor", _SENSOR), ("odd", _ODD), ("planner", _PLANNER), ("traffic", _TRAFFIC)):
        if key in raw:
            _check_table(raw[key], schema, key)
    for key, schema in (("parked", _PARKED), ("vehicle", _VEHICLE), ("pursuer", _PURSUER)):
        if key in raw:
            _check_items(raw[key], schema, key)
    _check_items(raw.get("traffic", {}).get("flow", []), _FLOW, "traffic.flow")
    for i, p in enumerate(raw.get("pursuer", [])):
        # a pursuer placed by fractions of its hidden interval needs no absolute position
        require(p, ("lane", "route") if "pos_frac" in p else ("lane", "pos_m", "speed_mps", "route"), f"pursuer.{i}")
        if "behaviour" in p:
            choice(p["behaviour"], f"pursuer.{i}.behaviour", Behaviour)
    for i, p in enumerate(raw.get("parked", [])):
        require(p, ("lane", "pos_m"), f"parked.{i}")
    for i, v in enumerate(raw.get("vehicle", [])):
        require(v, ("route", "pos_m", "speed_mps"), f"vehicle.{i}")
    for i, f in enumerate(raw.get("traffic", {}).get("flow", [])):
        require(f, ("route", "rate_vph"), f"traffic.flow.{i}")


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


def locate_scenario(spec: str, base: Path) -> str:
    """What a batch worker loads for a scenario named in a file: the built-in name, or the
    absolute path of a TOML file (relative paths are relative to ``base``, the naming file's folder)."""
    if spec in catalogue.builtin_names():
        return spec
    path = Path(spec)
    path = path if path.is_absolute() else (base / path).resolve()
    if not path.is_file():
        raise OccsimInputError(f"unknown scenario {spec!r}: not a built-in ({', '.join(catalogue.builtin_names())}) "
                               f"and no such file {path}")
    return str(path)


def _network_files(network: str, base: Path) -> tuple[Path, tuple[NamedFile, ...]]:
    """(.net.xml, additional files it loads) for a built-in network name, a .net.xml or a .sumocfg."""
    if network in catalogue.builtin_networks():
        net_file, extra = catalogue.builtin_network(network)
        return net_file, tuple(NamedFile(p, f"the built-in network {network!r}") for p in extra)
    path = Path(network)
    if not path.is_absolute():
        path = (base / path).resolve()
    if not path.exists():
        raise OccsimInputError(f"network file not found: {network}")
    if path.suffix == ".sumocfg":
        net_file, extra = catalogue.read_sumocfg(path)
        return net_file, tuple(NamedFile(p, path.name) for p in extra)
    if not path.name.endswith(".net.xml"):
        raise OccsimInputError(f"network must be a built-in name, a .net.xml or a .sumocfg: {network}")
    return path, ()


def _sumocfg_routes(network: str, base: Path) -> tuple[Path, ...]:
    """The route files of the network's .sumocfg (none for a built-in name or a .net.xml)."""
    if network in catalogue.builtin_networks():
        return ()
    path = Path(network)
    path = path if path.is_absolute() else (base / path).resolve()
    return catalogue.sumocfg_route_files(path) if path.suffix == ".sumocfg" else ()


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
    own = _files(raw.get("additional", []), base, "additional")
    # SUMO stops at start-up on a file loaded twice or an id defined twice: say so before
    check_additional_files(cfg_additional + tuple(NamedFile(p, f"additional.{i}") for i, p in enumerate(own)))
    additional = tuple(f.path for f in cfg_additional) + own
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
        odd = ODD(**{k: v if isinstance(v, bool) else float(v) for k, v in raw.get("odd", {}).items()})
    except ValueError as exc:
        raise OccsimInputError(str(exc)) from None
    return Scenario(
        name=str(raw.get("name", default_name)), variant=str(raw.get("variant", "")),
        net_file=net_file, additional_files=additional,
        # the .sumocfg's own route files run as background traffic, before the scenario's
        route_files=_sumocfg_routes(raw["network"], base) + _files(raw.get("route_files", []), base, "route_files"),
        duration_s=float(raw.get("duration_s", 30.0)), ego=ego,
        sensor=SensorSpec(**{k: float(v) for k, v in raw.get("sensor", {}).items()}),
        odd=odd, planner=PlannerSpec(**planner_raw),
        parked=tuple(ParkedSpec(**p) for p in raw.get("parked", [])),
        vehicles=tuple(VehicleSpec(**{**v, "route": tuple(v["route"])}) for v in raw.get("vehicle", [])),
        pursuers=tuple(PursuerSpec(**{"pos_m": 0.0, "speed_mps": 0.0, **p, "route": tuple(p["route"]),
                                      "behaviour": Behaviour(p.get("behaviour", "constant"))})
                       for p in raw.get("pursuer", [])),
        flows=tuple(FlowSpec(route=tuple(f["route"]), rate_vph=float(f["rate_vph"]) * density,
                             speed_mps=float(f.get("speed_mps", 10.0)),
                             density_vpkm=float(f["density_vpkm"]) * density if "density_vpkm" in f else None)
                    for f in raw.get("traffic", {}).get("flow", [])),
        source=source,
    )


def load_scenario(spec: str, overrides: list[str] | tuple[str, ...] = ()) -> Scenario:
    """A built-in name or TOML path, with ``key=value`` overrides, fully validated against its
    network. Raises :class:`OccsimInputError` with a one-line message on any bad input."""
    raw, source, name = resolve_raw(spec)
    raw = copy.deepcopy(raw)
    for item in overrides:
        apply_override(raw, *parse_assignment(item))
    scenario = build_scenario(raw, source, name)
    from occsim.scenarios.network_check import check_against_network
    check_against_network(scenario)
    return scenario
