"""Runs on local worker processes (spawn context; each worker runs one SUMO at a time)."""

from __future__ import annotations

import multiprocessing as mp
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Iterator

from occsim.batch.grid import RunSpec
from occsim.batch.worker import STATUS_ERROR, RunOutcome, execute, parameter_row, warm_up

# A run whose worker dies this many times (a crash inside SUMO, say) becomes an error row.
MAX_CRASHES_PER_RUN = 2


def exit_with_parent(parent_pid: int, poll_s: float = 0.2) -> None:
    """Worker initializer: leave as soon as the batch process is gone.

    A worker holds both ends of its task queue, so it never sees end-of-file when its parent
    is killed (SIGKILL runs no clean-up); without this it would wait forever."""

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        os._exit(70)

    threading.Thread(target=watch, name="occsim-parent-watch", daemon=True).start()


class ProcessRunner:
    """A pool of ``workers`` spawned processes.

    At most ``workers`` runs are in flight, so a dying worker can only take down runs that were
    actually executing; the pool is then rebuilt and those runs retried. Entering it again
    while open reuses the pool (workers keep their compiled kernels between batches).
    """

    def __init__(self, workers: int):
        if workers < 1:
            raise ValueError("workers must be >= 1")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None
        self._depth = 0

    def __enter__(self) -> "ProcessRunner":
        if self._depth == 0:
            self._pool = self._new_pool()
        self._depth += 1
        return self

    def __exit__(self, *exc) -> None:
        self._depth -= 1
        if self._depth == 0 and self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def _new_pool(self) -> ProcessPoolExecutor:
        # spawn, not fork: a forked child would inherit the parent's libsumo state and threads
        return ProcessPoolExecutor(max_workers=self.workers, mp_context=mp.get_context("spawn"),
                                   initializer=exit_with_parent, initargs=(os.getpid(),))

    def warm_up(self, spec: RunSpec | None = None) -> None:
        """Start every worker and run a short episode (``spec``) there, so later timings
        exclude start-up. (A cold warm-up takes seconds, so concurrent ones land on different
        workers.)"""
        futures = [self._pool.submit(warm_up, spec) for _ in range(self.workers)]
        for f in futures:
            f.result()

    def run(self, specs: list[RunSpec]) -> Iterator[RunOutcome]:
        """Yield one outcome per spec, in completion order."""
        pending = list(reversed(specs))
        in_flight: dict[Future, RunSpec] = {}
        crashes: dict[str, int] = {}
        while pending or in_flight:
            while pending and len(in_flight) < self.workers:
                # a run that was in flight when a worker died runs alone, so a second death
                # is surely its own and innocent neighbours are not blamed
                if any(s.run_id in crashes for s in in_flight.values()):
                    break
                if pending[-1].run_id in crashes and in_flight:
                    break
                spec = pending.pop()
                in_flight[self._pool.submit(execute, spec)] = spec
            done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
            broken = False
            for future in done:
                spec = in_flight.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    broken = True
                    crashes[spec.run_id] = crashes.get(spec.run_id, 0) + 1
                    if crashes[spec.run_id] >= MAX_CRASHES_PER_RUN:
                        row = parameter_row(spec)
                        row.update(status=STATUS_ERROR, error="worker process died while running it "
                                                              f"({crashes[spec.run_id]} times)")
                        yield RunOutcome(row, None)
                    else:
                        pending.append(spec)
            if broken:
                # the other in-flight runs fail with the same exception: collect and retry them
                for future, spec in list(in_flight.items()):
                    try:
                        outcome = future.result()
                    except BrokenProcessPool:
                        pending.append(spec)
                    else:
                        yield outcome
                in_flight.clear()
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = self._new_pool()
