"""Runs on a Dask distributed cluster: the same ``execute`` as the process pool, so the rows
are the same (timing fields aside). Workers need occsim installed and the scenario files at
the same paths (a shared file system) as the submitting machine."""

from __future__ import annotations

import logging
from typing import Iterator

from occsim.errors import OccsimInputError
from occsim.batch.grid import RunSpec
from occsim.batch.worker import STATUS_ERROR, RunOutcome, execute, one_line, parameter_row

LOCAL = "local"


class DaskRunner:
    """``address`` is a scheduler address (``tcp://host:8786``) or ``"local"`` for a
    ``LocalCluster`` of two one-threaded worker processes (one SUMO per process)."""

    def __init__(self, address: str, local_workers: int = 2):
        self.address = address
        self.local_workers = local_workers
        self._cluster = None
        self._client = None
        self._depth = 0

    def __enter__(self) -> "DaskRunner":
        from distributed import Client, LocalCluster

        self._depth += 1
        if self._depth > 1:
            return self  # already connected: reuse the cluster
        try:
            if self.address == LOCAL:
                self._cluster = LocalCluster(n_workers=self.local_workers, threads_per_worker=1, processes=True,
                                             dashboard_address=None, silence_logs=logging.ERROR)
                self._client = Client(self._cluster)
            else:
                self._client = Client(self.address, timeout="10s")
        except (OSError, TimeoutError) as exc:
            self._depth = 1
            self.__exit__()
            raise OccsimInputError(f"cannot reach the Dask scheduler at {self.address}: {one_line(exc)}") from None
        return self

    def __exit__(self, *exc) -> None:
        self._depth -= 1
        if self._depth > 0:
            return
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    @property
    def workers(self) -> int:
        return len(self._client.scheduler_info().get("workers", {}))

    def warm_up(self, spec: RunSpec | None = None) -> None:
        from occsim.batch.worker import warm_up

        self._client.run(warm_up, spec)

    def run(self, specs: list[RunSpec]) -> Iterator[RunOutcome]:
        """Yield one outcome per spec, in completion order."""
        from distributed import as_completed

        # pure=False: a resumed batch must execute again, not reuse a result the scheduler kept
        futures = {self._client.submit(execute, spec, pure=False): spec for spec in specs}
        for future in as_completed(futures):
            spec = futures[future]
            try:
                yield future.result()
            except Exception as exc:  # the worker itself was lost (execute never raises)
                row = parameter_row(spec)
                row.update(status=STATUS_ERROR, error=f"Dask task failed: {one_line(exc)}")
                yield RunOutcome(row, None)
            finally:
                future.release()
