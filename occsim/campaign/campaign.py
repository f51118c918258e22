"""``occsim campaign``: adversarial pursuers sampled over the hidden set, every sample run by
every planner (paired), through the batch runner; a summary per scenario x planner and a
replayable scenario file for every collision.

Layout of the output folder::

    DIR/journal.jsonl, DIR/runs.parquet   the batch runner's durable record (resumable)
    DIR/campaign.parquet   one row per episode: sampled parameters + run row + summary
    DIR/summary.md, DIR/summary.csv       per scenario x planner
    DIR/failures/<scenario>__<planner>__<sample>.toml   one per collision (any planner)
    DIR/falsify/...        the falsification search, when asked for (see ``falsify.py``)
    DIR/generated/junction_<seed>/   the generated junctions, when the file names a family
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import pandas as pd

from occsim.batch.runner import BatchResult, run_batch
from occsim.campaign.config import CampaignConfig
from occsim.campaign.generated import materialise
from occsim.campaign.report import campaign_markdown, summarise_campaign
from occsim.campaign.runs import LabelInfo, check_spaces, run_specs
from occsim.campaign.space import PursuerSample, draw_samples
from occsim.campaign.replay import prune, write_replay
from occsim.batch.grid import Experiment, RunSpec
from occsim.batch.outputs import atomic_write_bytes
from occsim.batch.runs_table import write_runs_table
from occsim.scenarios.catalogue import experiment_path

CAMPAIGN_TOML = experiment_path("campaign")
DEFAULT_OUT = Path("results") / "campaign"
CAMPAIGN_TABLE = "campaign.parquet"
FAILURES = "failures"
SUMMARY_MD = "summary.md"
SUMMARY_CSV = "summary.csv"
SETTINGS = "campaign.json"


@dataclass(frozen=True, eq=False)
class CampaignResult:
    """Attributes:
        out_dir: the output folder.
        table: one row per episode (the ``campaign.parquet`` contents).
        summary: one row per scenario x planner (and per planner over all scenarios).
        markdown: the summary as Markdown.
        failures: the replay files written, one per collision.
        batch: the batch runner's result.
        labels: label -> what its runs share (see :class:`LabelInfo`).
    """

    out_dir: Path
    table: pd.DataFrame
    summary: pd.DataFrame
    markdown: str
    failures: tuple[Path, ...]
    batch: BatchResult
    labels: dict[str, LabelInfo]


def campaign_runs(config: CampaignConfig, infos: dict[str, LabelInfo]) -> dict[str, tuple[RunSpec, PursuerSample]]:
    """Every run of the campaign, in table order (``infos`` from :func:`check_spaces`)."""
    out: dict[str, tuple[RunSpec, PursuerSample]] = {}
    for label, space in zip(config.labels, config.spaces):
        samples = draw_samples(space, config.seed, config.episodes, label)
        out.update(run_specs(label, space, samples, config.planners, infos[label]))
    return out


def with_samples(table: pd.DataFrame, runs: dict[str, tuple[RunSpec, PursuerSample]]) -> pd.DataFrame:
    """The runs table with the sampled parameters in front (one row per episode)."""
    params = pd.DataFrame([{"run_id": rid, **sample.columns()} for rid, (_, sample) in runs.items()])
    merged = params.merge(table, on="run_id", how="inner")
    merged = merged.drop(columns=[c for c in merged.columns if c.startswith("param.")])
    first = ["run_id", "status", "error", "scenario", "planner", "seed", *params.columns[1:]]
    return merged[first + [c for c in merged.columns if c not in first]]


def save_failures(table: pd.DataFrame, runs: dict[str, tuple[RunSpec, PursuerSample]], folder: Path) -> list[Path]:
    """A replay file for every collision of any planner."""
    paths = []
    hits = table[(table["status"] == "ok") & (table["collided"] == True)]  # noqa: E712 (object column)
    for row in hits.itertuples(index=False):
        run, sample = runs[row.run_id]
        note = (f"{run.planner} collided with {row.collision_with} at t = {row.first_collision_time_s:.1f} s "
                f"(pursuer admissible: {row.pursuer_admissible})")
        paths.append(write_replay(folder, sample, run.planner, note))
    prune(folder, paths)
    return paths


def settings_json(config: CampaignConfig) -> bytes:
    """The effective settings (file < command line), for the record."""
    return json.dumps({"name": config.name, "episodes": config.episodes, "seed": config.seed,
                       "planners": list(config.planners), "source": str(config.source),
                       "scenarios": {label: asdict(space) for label, space in zip(config.labels, config.spaces)},
                       "falsify": asdict(config.falsify)}, indent=2, default=str).encode()


def run_campaign(config: CampaignConfig, out_dir: Path, runner, *, progress: bool = True,
                 fresh: bool = False, infos: dict[str, LabelInfo] | None = None) -> CampaignResult:
    """Run (or resume; ``fresh``: run again) the campaign into ``out_dir`` on ``runner`` and
    write its tables (``infos``: :func:`check_spaces` of ``config``, if already done). A
    generated-junction family is built into ``out_dir`` first."""
    out_dir = Path(out_dir)
    if infos is None:
        config, infos = _with_generated(config, out_dir, check_spaces(config))
    else:
        config = materialise(config, out_dir)
    runs = campaign_runs(config, infos)
    # the batch copies its source file beside the journal; a campaign built in code has none
    source = config.source if config.source is not None else out_dir / "no-source"
    experiment = Experiment(config.name, config.description, tuple(r for r, _ in runs.values()), (), source)
    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(out_dir / SETTINGS, settings_json(config))
    batch = run_batch(experiment, out_dir, runner, progress=progress, fresh=fresh)
    table = with_samples(batch.table, runs)
    write_runs_table(out_dir / CAMPAIGN_TABLE, table)
    summary = summarise_campaign(table, config.labels, list(config.planners))
    markdown = campaign_markdown(summary)
    atomic_write_bytes(out_dir / SUMMARY_CSV, summary.to_csv(index=False).encode())
    atomic_write_bytes(out_dir / SUMMARY_MD, markdown.encode())
    failures = save_failures(table, runs, out_dir / FAILURES)
    return CampaignResult(out_dir, table, summary, markdown, tuple(failures), batch, infos)


def _with_generated(config: CampaignConfig, out_dir: Path, infos: dict[str, LabelInfo]):
    """(config, infos) with the generated-junction family built into ``out_dir`` and checked."""
    full = materialise(config, out_dir)
    if full is config:
        return config, infos
    added = full.labels[len(config.labels):]
    only = replace(full, labels=added, spaces=full.spaces[len(config.labels):])
    return full, {**infos, **check_spaces(only)}


def run_with_search(config: CampaignConfig, out_dir: Path, runner, *, progress: bool = True, fresh: bool = False):
    """The campaign, then (with ``config.falsify.iterations``) the falsification search, on one
    pool: (CampaignResult, SearchResult or None)."""
    infos = check_spaces(config)  # bad input fails before anything is written or any worker starts
    config, infos = _with_generated(config, Path(out_dir), infos)
    with runner:
        result = run_campaign(config, out_dir, runner, progress=progress, fresh=fresh, infos=infos)
        search = None
        if config.falsify.iterations:
            from occsim.campaign.falsify import run_search

            search = run_search(config, result.labels, out_dir, runner, progress=progress, fresh=fresh)
    return result, search


def report_lines(result: CampaignResult, search) -> list[str]:
    """What ``occsim campaign`` prints after the tables: where things went, and every safe
    planner's collision with the command that reproduces it."""
    from occsim.campaign.report import safety_failures
    from occsim.campaign.replay import file_stem, replay_command

    out_dir = result.out_dir
    lines = [f"{len(result.table)} episodes ({result.batch.executed} run now, {result.batch.skipped} already done), "
             f"{result.batch.errors} errors -> {out_dir / CAMPAIGN_TABLE}",
             f"{len(result.failures)} collisions saved as replayable scenarios in {out_dir / FAILURES}"]
    if result.batch.errors:
        first = result.table.loc[result.table["status"] == "error", "error"].iloc[0]
        lines.append(f"first error: {first}")
    for row in safety_failures(result.table).itertuples(index=False):
        path = out_dir / FAILURES / f"{file_stem(row.sample_id, row.planner)}.toml"
        lines.append(f"SAFETY FAILURE: {row.planner} collided on {row.scenario} ({row.sample_id}): "
                     f"{replay_command(path, row.planner, int(row.seed))}")
    if search is not None:
        for row in _search_failures(search).itertuples(index=False):
            lines.append(f"SAFETY FAILURE (search): {row.planner} collided on {row.scenario}: "
                         f"{replay_command(Path(row.replay_file), row.planner, int(row.seed))}")
    return lines


def _search_failures(search) -> pd.DataFrame:
    """Search candidates a safe planner collided in (every search pursuer is admissible)."""
    from occsim.campaign.report import safe_planner_mask

    table = search.table
    if not len(table):
        return table
    return table[(table["collided"] == True) & safe_planner_mask(table)]  # noqa: E712


def safe_planner_collided(result: CampaignResult, search) -> bool:
    """Whether a planner that claims safety (hybrid, baseline, a plug-in with ``claims_safe``)
    collided in an admissible episode (campaign or search)."""
    from occsim.campaign.report import safety_failures

    return len(safety_failures(result.table)) > 0 or (search is not None and len(_search_failures(search)) > 0)
