"""The SUMO additional files of a scenario, checked before SUMO starts: each file readable
XML, loaded once, and no object id defined twice among them.

SUMO refuses a second object of one kind with the same id ("Polygon 'bld_sw' already
exists") and stops at start-up; a scenario that lists in ``additional`` a file its
``.sumocfg`` already loads is the usual way to get there. Ids are per kind (the element's
tag): a ``<poly>`` and a ``<poi>`` may share one, as they may in SUMO.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from occsim.errors import OccsimInputError


@dataclass(frozen=True)
class NamedFile:
    """An additional file and where the scenario names it, for messages.

    Attributes:
        path: the resolved file.
        named_by: what lists it: ``"additional.0"`` (the scenario's own list) or the
            ``.sumocfg`` file's name.
    """

    path: Path
    named_by: str


def xml_problem(exc: ET.ParseError) -> str:
    """``malformed XML at line 3, column 8 (unclosed token)`` from a parser error."""
    line, column = getattr(exc, "position", (0, 0))
    reason = str(exc).split(":")[0]
    return f"malformed XML at line {line}, column {column} ({reason})"


def _object_ids(item: NamedFile) -> list[tuple[str, str]]:
    """(kind, id) of every top-level element of the file that carries an id."""
    try:
        root = ET.parse(item.path).getroot()
    except ET.ParseError as exc:
        raise OccsimInputError(f"{item.named_by}: cannot read {item.path.name}: {xml_problem(exc)}") from None
    except OSError as exc:
        raise OccsimInputError(f"{item.named_by}: cannot read {item.path}: {exc.strerror}") from None
    return [(child.tag, child.get("id")) for child in root if child.get("id") is not None]


def check_additional_files(files: list[NamedFile] | tuple[NamedFile, ...]) -> None:
    """Raise :class:`OccsimInputError` (one line) for a file listed twice, an unreadable one,
    or an object id that two of them define."""
    first_listing: dict[Path, NamedFile] = {}
    defined: dict[tuple[str, str], NamedFile] = {}
    for item in files:
        earlier = first_listing.get(item.path)
        if earlier is not None:
            raise OccsimInputError(f"{item.named_by}: {item.path.name} is already loaded by {earlier.named_by} "
                                   "(SUMO would load its shapes twice); list it once")
        first_listing[item.path] = item
        for kind, oid in _object_ids(item):
            other = defined.get((kind, oid))
            if other is not None:
                where = "twice in it" if other.path == item.path else \
                    f"also in {other.path.name} ({other.named_by})"
                raise OccsimInputError(f"{item.named_by}: {kind} {oid!r} of {item.path.name} is defined {where}; "
                                       "SUMO refuses duplicate ids")
            defined[(kind, oid)] = item
