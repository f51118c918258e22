"""Peak memory of ``occsim bench``: each figure is measured in a fresh Python process, so
nothing the bench itself has loaded counts.

The peak is the kernel's high-water mark of a process's resident set, ``VmHWM`` of
``/proc/<pid>/status``. ``getrusage``'s ``ru_maxrss`` is not used: Linux carries it over
``fork`` and ``execve``, so a process started from a large one reports at least its parent's
size (a child of a 200 MiB pytest reports 200 MiB before it has allocated anything).

- ``peak_rss_mb_episode``: a process that imports occsim and runs one hybrid episode;
  ``peak_rss_mb_imports`` the same process's peak after loading the scenario, before the
  episode (what the episode adds is the difference).
- ``peak_rss_mb_batch_parent``, ``peak_rss_mb_batch_worker_max``: a 2-worker batch in a fresh
  process: its own peak and the larger of its two workers' peaks (read while they live);
  ``peak_rss_mb_batch_2_workers_total`` is the parent's peak plus both workers': an upper
  bound on the batch's resident total at any moment.

Figures are MiB.
"""

from __future__ import annotations

import json
import multiprocessing
import subprocess
import sys
import tempfile
from pathlib import Path


def peak_rss_mb(pid: int | str = "self") -> float:
    """The high-water mark of the resident set of process ``pid`` [MiB] (``VmHWM``; Linux)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return float(line.split()[1]) / 1024.0      # reported in kB
    raise RuntimeError(f"no VmHWM for process {pid}")


def _touch(mib: int) -> dict:
    """Fill ``mib`` MiB and report the peak before and after: the probe that shows a fresh
    process's high-water mark sees what it allocates (tests/bench/test_budget.py)."""
    before = peak_rss_mb()
    buf = bytearray(b"\x01" * 4096) * (256 * mib)
    return {"before_mb": before, "peak_rss_mb": peak_rss_mb(), "filled": len(buf)}


def _episode_child(scenario: str, duration_s: float) -> dict:
    from occsim.episode.loop import run_episode
    from occsim.scenarios.loader import load_scenario

    sc = load_scenario(scenario, [f"duration_s={duration_s}"])
    imports = peak_rss_mb()
    run_episode(sc, "hybrid")
    return {"peak_rss_mb_imports": imports, "peak_rss_mb_episode": peak_rss_mb()}


def _batch_child(runs: int, duration_s: float) -> dict:
    from occsim.batch.grid import parse_experiment
    from occsim.batch.pool_runner import ProcessRunner
    from occsim.batch.runner import run_batch
    from occsim.bench.batch import bench_grid

    with tempfile.TemporaryDirectory(prefix="occsim_bench_mem_") as tmp:
        experiment = parse_experiment(bench_grid(runs, duration_s), Path(tmp) / "bench_mem.toml")
        with ProcessRunner(2) as runner:
            result = run_batch(experiment, Path(tmp) / "out", runner, progress=False, table_interval_s=1.0)
            # the pool's workers are this process's children until the runner closes
            workers = [peak_rss_mb(p.pid) for p in multiprocessing.active_children()]
    if result.errors:
        raise RuntimeError("memory benchmark runs failed")
    if len(workers) != 2:
        raise RuntimeError(f"expected 2 batch workers, found {len(workers)}")
    parent = peak_rss_mb()
    return {"peak_rss_mb_batch_parent": parent, "peak_rss_mb_batch_worker_max": max(workers),
            "peak_rss_mb_batch_2_workers_total": parent + sum(workers), "batch_runs_measured": runs}


def _fresh_process(call: str, out, err) -> subprocess.Popen:
    """A new interpreter running ``call`` (an expression over this module), which prints the
    dict it returns as JSON on its last line; its output goes to the files ``out`` and
    ``err`` (so that two running at once never block on a full pipe)."""
    code = f"import json, occsim.bench.memory as m; print(json.dumps(m.{call}))"
    return subprocess.Popen([sys.executable, "-c", code], stdout=out, stderr=err)


def _read(proc: subprocess.Popen, out, err) -> dict:
    proc.wait()
    out.seek(0)
    err.seek(0)
    if proc.returncode != 0:
        tail = (err.read().decode(errors="replace").strip().splitlines() or ["no output"])[-1]
        raise RuntimeError(f"memory benchmark process failed: {tail}")
    return json.loads(out.read().decode().strip().splitlines()[-1])


def _in_fresh_process(call: str) -> dict:
    """``call``'s dict, computed in a new interpreter."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        return _read(_fresh_process(call, out, err), out, err)


def bench_memory(quick: bool = False) -> dict:
    """Peak memory of one hybrid episode and of a 2-worker batch, each in a fresh process (the
    two at once: a process's high-water mark is its own, and most of their time is start-up)."""
    duration = 8.0 if quick else 40.0
    runs, run_s = (2, 2.0) if quick else (8, 6.0)
    files = [tempfile.TemporaryFile() for _ in range(4)]
    procs = []
    try:
        procs.append(_fresh_process(f"_episode_child('overtake_complete', {duration})", *files[:2]))
        procs.append(_fresh_process(f"_batch_child({runs}, {run_s})", *files[2:]))
        result = _read(procs[0], *files[:2])
        result.update(_read(procs[1], *files[2:]))
        return result
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        for f in files:
            f.close()
