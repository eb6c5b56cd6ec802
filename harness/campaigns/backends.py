"""Where campaign runs execute: a local process pool (the default, nothing to start) or a Dask
distributed cluster. Both are a ``concurrent.futures.Executor`` (Dask's through ``Client.get_executor``),
so the sweep drives them with one code path: submit, wait for the first finished, submit the next.

Runs are not thread-safe (JSBSim instances, matplotlib's pyplot, rerun recordings), so every executor
runs one run per process at a time: local workers are processes (spawned, not forked: a fork would
copy the parent's HiGHS and JSBSim state), and Dask workers must have one thread each.
"""
from __future__ import annotations

import concurrent.futures as cf
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from harness.campaigns.spec import CampaignError
from harness.campaigns.worker import one_line
from harness.sim.child_processes import spawn_pool

DASK_MISSING = "--dask needs Dask distributed, which is not installed: pip install -e '.[dask]'"


@dataclass
class Backend:
    """An open executor. slots: runs that execute at once; window: runs kept submitted (a little more
    than slots on Dask, to hide the scheduler round trip); restart: a fresh executor after a worker
    process died (None when the executor recovers by itself, as Dask's scheduler does)."""

    executor: cf.Executor
    slots: int
    window: int
    description: str
    restart: Callable[[], cf.Executor] | None = None
    _close: list[Callable[[], Any]] = field(default_factory=list)

    def close(self, cancel: bool = False) -> None:
        try:
            self.executor.shutdown(wait=not cancel, cancel_futures=cancel) if isinstance(
                self.executor, cf.ProcessPoolExecutor) else self.executor.shutdown(wait=not cancel)
        finally:
            for fn in reversed(self._close):
                fn()


def check_backend_args(workers: int, dask: str | None) -> None:
    """The executor arguments, checked before anything is written: --workers, --dask's form, Dask."""
    if workers < 1:
        raise CampaignError(f"--workers {workers}: needs at least 1")
    if dask is None:
        return
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise CampaignError(DASK_MISSING) from None
    if dask.startswith("local:"):
        n = dask.removeprefix("local:")
        if not n.isdigit() or int(n) < 1:
            raise CampaignError(f"--dask {dask}: expected local:N with N >= 1 workers, or a scheduler address")


def local_backend(workers: int) -> Backend:
    check_backend_args(workers, None)
    def make() -> cf.Executor:
        return spawn_pool(workers)

    # window = slots: a worker that dies then takes down only runs that were executing, so a run that
    # kills its process can be told apart (exactly, with one worker) from runs merely queued behind it
    return Backend(make(), workers, workers, f"{workers} local worker process{'es' if workers > 1 else ''}", make)


def dask_backend(address: str, connect_timeout_s: float = 20.0) -> Backend:
    """A Dask client: ``local:N`` starts a LocalCluster of N one-thread worker processes; anything else
    is a scheduler address (``tcp://127.0.0.1:8786``) of a cluster the user started."""
    check_backend_args(1, address)
    import distributed

    closers: list[Callable[[], Any]] = []
    if address.startswith("local:"):
        n = int(address.removeprefix("local:"))
        cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
        client = distributed.Client(cluster)
        closers = [cluster.close, client.close]
        where = f"a local Dask cluster of {n} worker{'s' if n > 1 else ''}"
    else:
        try:
            client = distributed.Client(address, timeout=connect_timeout_s)
        except Exception as exc:  # noqa: BLE001 - distributed fails in many ways (even MemoryError) on a bad peer
            raise CampaignError(f"--dask {address}: cannot reach a Dask scheduler there ({one_line(exc)}); "
                                "start one with `dask scheduler` and workers with `dask worker ADDRESS --nthreads 1`") from None
        closers = [client.close]
        where = f"the Dask scheduler at {address}"
    try:
        client.wait_for_workers(1, timeout=connect_timeout_s)
    except (TimeoutError, OSError):
        for fn in reversed(closers):
            fn()
        raise CampaignError(f"--dask {address}: the scheduler has no workers; start one with "
                            f"`dask worker {address} --nthreads 1`") from None
    threads = client.nthreads()
    many = sorted(w for w, t in threads.items() if t > 1)
    if many:
        for fn in reversed(closers):
            fn()
        raise CampaignError(f"--dask {address}: worker {many[0]} has {threads[many[0]]} threads; runs are not "
                            "thread-safe: start workers with `dask worker ADDRESS --nthreads 1`")
    slots = sum(threads.values())
    # pure=False: every submission is a run to execute, never a result to share by hashing its inputs
    return Backend(client.get_executor(pure=False), slots, 2 * slots, f"{where} ({slots} worker threads)",
                   None, closers)


def open_backend(workers: int, dask: str | None) -> Backend:
    return dask_backend(dask) if dask else local_backend(workers)


def is_worker_death(exc: BaseException) -> bool:
    """The worker process died under the run (a crash, not an exception the run raised)."""
    if isinstance(exc, cf.process.BrokenProcessPool):
        return True
    return type(exc).__name__ == "KilledWorker"
