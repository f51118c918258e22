"""Replayable scenario files for sampled adversaries: ``extends`` the base scenario plus the
sampled ``[[pursuer]]`` table, so that ``occsim run FILE --planner P --seed S`` replays the
episode exactly (the loader merges tables key by key and replaces lists, so the file's one
pursuer replaces the base's)."""

from __future__ import annotations

import json
import math
from pathlib import Path

from occsim.campaign.space import PursuerSample
from occsim.batch.outputs import atomic_write_bytes


def _literal(value) -> str:
    """A TOML literal for the few value types a sample has."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"no TOML literal for {value}")
        return repr(value)  # shortest text that reads back to the same double
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a valid TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_literal(v) for v in value) + "]"
    raise TypeError(f"no TOML literal for {type(value).__name__}")


def file_stem(sample_id: str, planner: str) -> str:
    """``<scenario stem>__<planner>__<index>`` from the sample id ``label#index`` (the index
    of a search candidate reads ``it<k>-<j>``), restricted to [A-Za-z0-9_-]."""
    label, _, index = sample_id.rpartition("#")
    text = f"{Path(label).stem}__{planner}__{index}"
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in text)


def scenario_text(sample: PursuerSample, comments: list[str] = ()) -> str:
    """The scenario file of ``sample``: header comments, ``extends`` and the pursuer table."""
    lines = [f"# {c}" for c in comments]
    lines.append(f"extends = {_literal(sample.scenario)}")
    lines.append(f"variant = {_literal('sample ' + sample.sample_id)}")
    if sample.duration_s is not None:
        lines.append(f"duration_s = {_literal(float(sample.duration_s))}")
    # dotted keys merge into the base's tables (``ego.start_s`` keeps the rest of ``[ego]``)
    lines += [f"{key} = {_literal(value)}" for key, value in sample.fixed]
    lines += ["", "[[pursuer]]"]
    lines += [f"{key} = {_literal(value)}" for key, value in sample.pursuer_table().items()]
    return "\n".join(lines) + "\n"


def replay_command(path: Path, planner: str, seed: int) -> str:
    return f"occsim run {path} --planner {planner} --seed {seed}"


def write_replay(folder: Path, sample: PursuerSample, planner: str, note: str) -> Path:
    """Write ``folder/<stem>.toml`` for ``sample`` run by ``planner`` (atomically) and return it."""
    path = Path(folder) / f"{file_stem(sample.sample_id, planner)}.toml"
    comments = [note, f"sample {sample.sample_id}; reproduce with:",
                f"  {replay_command(path, planner, sample.seed)}"]
    atomic_write_bytes(path, scenario_text(sample, comments).encode())
    return path


def prune(folder: Path, keep: list[Path]) -> None:
    """Remove replay files in ``folder`` other than ``keep`` (left by an earlier campaign with
    other settings, they would no longer describe this one's results)."""
    keep_names = {Path(p).name for p in keep}
    for path in Path(folder).glob("*.toml"):
        if path.name not in keep_names:
            path.unlink()
