"""Runs on a Dask distributed cluster: the same ``execute`` as the process pool, so the rows
are the same (timing fields aside). Workers need occsim installed and the scenario files at
the same paths (a shared file system) as the submitting machine."""

from __future__ import annotations

import logging
import socket
from typing import Iterator

from occsim.errors import OccsimInputError
from occsim.batch.grid import RunSpec
from occsim.batch.worker import STATUS_ERROR, RunOutcome, execute, one_line, parameter_row

LOCAL = "local"
# How long a scheduler may take to accept a TCP connection before it counts as not answering [s]
PROBE_TIMEOUT_S = 3.0
DEFAULT_PORT = 8786


def probe_scheduler(address: str, timeout_s: float = PROBE_TIMEOUT_S) -> None:
    """Raise :class:`OccsimInputError` (one line) unless a scheduler seems to answer at a
    ``tcp://`` or ``tls://`` address within ``timeout_s``: something accepts the connection
    and, over plain TCP, sends the greeting a Dask server sends first. distributed's own
    connect retries for its whole timeout, and then waits for that greeting without any
    (a silent listener would hang a batch for ever). Other schemes (``inproc://``,
    ``ws://``, ...) are left to distributed."""
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, location = parse_address(address, strict=False)
        if scheme not in ("tcp", "tls"):
            return
        host, port = parse_host_port(location, DEFAULT_PORT)
    except ValueError as exc:
        raise OccsimInputError(f"--dask: not a scheduler address {address!r} ({exc})") from None
    problem = None
    try:
        with socket.create_connection((host, port), timeout=timeout_s) as sock:
            if scheme == "tcp" and not sock.recv(1):
                problem = "it closed the connection without a Dask greeting"
    except TimeoutError:
        problem = f"no answer within {timeout_s:g} s"
    except OSError as exc:
        problem = exc.strerror or str(exc)
    if problem is not None:
        raise OccsimInputError(f"cannot reach the Dask scheduler at {address}: {problem}")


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
                probe_scheduler(self.address)
                self._client = Client(self.address, timeout="10s")
        except OccsimInputError:
            self._abandon()
            raise
        except (OSError, TimeoutError) as exc:
            self._abandon()
            raise OccsimInputError(f"cannot reach the Dask scheduler at {self.address}: {one_line(exc)}") from None
        except Exception as exc:
            if self.address == LOCAL:
                self._abandon()
                raise
            # something answered, but not as a scheduler (distributed fails in many ways then)
            self._abandon()
            raise OccsimInputError(f"no Dask scheduler at {self.address} (it answered, but the handshake "
                                   f"failed: {one_line(exc)})") from None
        return self

    def _abandon(self) -> None:
        """Close whatever a failed connection attempt opened."""
        self._depth = 1
        self.__exit__()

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
