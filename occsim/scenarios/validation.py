"""Checking configuration input, shared by scenario, experiment and campaign files and the
``--set key=value`` overrides: reading a TOML file, typed field readers, unknown-key and
missing-key detection, override parsing and assignment, planner lists.

Every check raises :class:`OccsimInputError` with one line that names the offending key by
its path in the file (``pursuer.0.spawn_time_s``), prefixed by the file when the caller
knows it (see :class:`Where`).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Any

from occsim.errors import OccsimInputError
from occsim.planning.registry import parse_planner


@dataclass(frozen=True)
class Where:
    """Where a value sits, for messages.

    Attributes:
        source: what the table came from, e.g. a file path ("" when the caller adds its own
            context, as the scenario loader does).
        path: the dotted key path inside it ("" for the top-level table).
    """

    source: str = ""
    path: str = ""

    def __truediv__(self, key: str | int) -> Where:
        return Where(self.source, f"{self.path}.{key}" if self.path else str(key))

    def __str__(self) -> str:
        return ": ".join(part for part in (self.source, self.path) if part)

    def prefix(self) -> str:
        """``"<source>: "`` or ""; messages about a key of this table name the key's full path after it."""
        return f"{self.source}: " if self.source else ""


def _at(where: Where | str) -> Where:
    return where if isinstance(where, Where) else Where("", where)


# ---- files and overrides -------------------------------------------------------------------

def read_toml(path: Path, what: str = "scenario") -> dict:
    """A TOML file as a table; a missing or malformed file is a one-line input error."""
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise OccsimInputError(f"{what} file not found: {path}") from None
    except tomllib.TOMLDecodeError as exc:
        raise OccsimInputError(f"malformed TOML in {path}: {exc}") from None


def parse_value(text: str) -> Any:
    """A ``--set`` value: a TOML literal (number, bool, string, list) or else a bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_assignment(item: str) -> tuple[str, Any]:
    """``"key=value"`` (a ``--set`` argument) -> (key, typed value)."""
    if "=" not in item:
        raise OccsimInputError(f"override must be key=value, got {item!r}")
    key, value = item.split("=", 1)
    return key.strip(), parse_value(value.strip())


def apply_override(raw: dict, key: str, value: Any) -> None:
    """Set ``a.b.0.c = value`` in the raw table; list items are addressed by index. Missing
    tables on the way are created (a list when the next part is an index), so that the
    schema check that follows names an unknown key instead of failing here."""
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


def flatten(table: dict, prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` -> ``{"a.b": 1}``; non-table values are leaves. (TOML nests an
    unquoted dotted key; override tables are written either way.)"""
    out: dict[str, Any] = {}
    for key, value in table.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, dict):
            out.update(flatten(value, path))
        else:
            out[path] = value
    return out


# ---- tables --------------------------------------------------------------------------------

def table(value: Any, where: Where | str) -> dict:
    if not isinstance(value, dict):
        raise OccsimInputError(f"{where} must be a table")
    return value


def check_keys(value: Any, allowed: set[str] | dict, where: Where | str = Where()) -> dict:
    """``value`` as a table whose keys are all in ``allowed``; the first unknown key (in the
    file's order) is named by its full path."""
    at = _at(where)
    table(value, at)
    for key in value:
        if key not in allowed:
            raise OccsimInputError(f"{at.prefix()}unknown key {(at / key).path!r} "
                                   f"(allowed: {', '.join(sorted(allowed))})")
    return value


def require(value: dict, keys: tuple[str, ...], where: Where | str = Where()) -> None:
    """Every one of ``keys`` is present in the table."""
    at = _at(where)
    for key in keys:
        if key not in value:
            raise OccsimInputError(f"{at.prefix()}missing required key {(at / key).path!r}")


# ---- fields --------------------------------------------------------------------------------

def _bound(lo: float | None, hi: float | None, open_lo: bool) -> str:
    parts = []
    if lo is not None:
        parts.append(f"{'>' if open_lo else '>='} {lo:g}")
    if hi is not None:
        parts.append(f"<= {hi:g}")
    return " and ".join(parts)


def _is_number(value: Any) -> bool:
    # TOML booleans are Python ints; they are never numbers here
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def number(value: Any, where: object, lo: float | None = None, hi: float | None = None,
           open_lo: bool = False) -> float:
    """A finite number in [lo, hi] (or (lo, hi] with ``open_lo``); ints are accepted."""
    bound = _bound(lo, hi, open_lo)
    if not _is_number(value) or not math.isfinite(value):
        raise OccsimInputError(f"{where} must be a finite number{' ' + bound if bound else ''}, got {value!r}")
    if (lo is not None and (value <= lo if open_lo else value < lo)) or (hi is not None and value > hi):
        raise OccsimInputError(f"{where} must be {bound}, got {value!r}")
    return float(value)


def integer(value: Any, where: object, lo: int | None = None) -> int:
    """An integer >= lo (a TOML boolean is not one)."""
    if not isinstance(value, int) or isinstance(value, bool) or (lo is not None and value < lo):
        raise OccsimInputError(f"{where} must be an integer{f' >= {lo}' if lo is not None else ''}, got {value!r}")
    return value


def boolean(value: Any, where: object) -> bool:
    if not isinstance(value, bool):
        raise OccsimInputError(f"{where} must be true or false, got {value!r}")
    return value


def string(value: Any, where: object) -> str:
    if not isinstance(value, str):
        raise OccsimInputError(f"{where} must be a string, got {value!r}")
    return value


def array(value: Any, where: object) -> list:
    if not isinstance(value, list):
        raise OccsimInputError(f"{where} must be a list, got {value!r}")
    return value


def strings(value: Any, where: object, what: str) -> tuple[str, ...]:
    """A non-empty list of strings (``what`` names them in the message: "edge ids")."""
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise OccsimInputError(f"{where} must be a non-empty list of {what}, got {value!r}")
    return tuple(value)


def choice(value: Any, where: object, options: type[Enum]) -> Enum:
    """A member of a string-valued enum, by value."""
    try:
        return options(value)
    except ValueError:
        raise OccsimInputError(f"{where} must be one of {', '.join(o.value for o in options)}, "
                               f"got {value!r}") from None


def choice_list(value: Any, where: object, options: type[Enum]) -> tuple[Enum, ...]:
    """A non-empty list of enum values, duplicates dropped, in the file's order."""
    allowed = [o.value for o in options]
    if not isinstance(value, list) or not value or not all(v in allowed for v in value):
        raise OccsimInputError(f"{where} must be a non-empty list of {', '.join(allowed)}; got {value!r}")
    return tuple(dict.fromkeys(options(v) for v in value))


def interval(value: Any, where: object, lo: float | None = None, hi: float | None = None) -> tuple[float, float]:
    """A ``[low, high]`` pair within [lo, hi]."""
    if not isinstance(value, list) or len(value) != 2:
        raise OccsimInputError(f"{where} must be a [low, high] pair, got {value!r}")
    a, b = (number(v, where, lo, hi) for v in value)
    if a > b:
        raise OccsimInputError(f"{where}: low {a} is above high {b}")
    return a, b


def planner_list(value: Any, where: object) -> tuple[str, ...]:
    """A non-empty list of planner names (built-in kinds, entry points of ``occsim.planners``,
    ``package.module:ClassName``), each checked, duplicates dropped, in the file's order."""
    if not isinstance(value, list) or not value or not all(isinstance(p, str) for p in value):
        raise OccsimInputError(f"{where}: planners must be a non-empty list of names, got {value!r}")
    return tuple(dict.fromkeys(parse_planner(p) for p in value))
