"""Where a sweep's runs execute: in this process, a local process pool, or a Ray cluster.

Contract: `execute(specs, engine, jobs, address)` yields the rows of `runner.run_one` as the runs
finish, in whatever order they finish (the caller orders them by `index`). ``engine="local"``
uses a `concurrent.futures.ProcessPoolExecutor` of `jobs` workers (``jobs == 1`` runs in this
process, which is also what tests and debuggers want); ``engine="ray"`` submits each run as a Ray
task, joining the cluster at `address` or, without one, starting a local Ray instance that is shut
down afterwards. Ray is optional: `EngineUnavailable` says how to install it. Nothing here knows
what a run computes, so the rows are the same whatever the engine and the number of workers.
"""

from __future__ import annotations

import os
from collections.abc import Iterator

from .grid import RunSpec
from .runner import run_one

ENGINES = ("local", "ray")


class EngineUnavailable(RuntimeError):
    """The chosen engine cannot run here (Ray not installed, or the cluster cannot be reached)."""


def default_jobs() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def execute(specs: list[RunSpec], engine: str = "local", jobs: int | None = None,
            address: str | None = None) -> Iterator[dict]:
    if engine == "local":
        yield from _local(specs, jobs or default_jobs())
    elif engine == "ray":
        yield from _ray(specs, address, jobs)
    else:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}; got {engine!r}")


def _local(specs: list[RunSpec], jobs: int) -> Iterator[dict]:
    if jobs == 1 or len(specs) <= 1:
        for spec in specs:
            yield run_one(spec)
        return
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    with ProcessPoolExecutor(max_workers=min(jobs, len(specs))) as pool:
        pending = {pool.submit(run_one, s) for s in specs}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    yield future.result()
        finally:
            for future in pending:
                future.cancel()


def _ray(specs: list[RunSpec], address: str | None, jobs: int | None) -> Iterator[dict]:
    try:
        import ray
    except ImportError:
        raise EngineUnavailable("the ray engine needs Ray: pip install -e '.[ray]' (or pip install 'ray>=2.9')") from None
    started_here = not ray.is_initialized()
    if started_here:
        options = {"include_dashboard": False, "log_to_driver": False, "configure_logging": False}
        try:
            if address:
                ray.init(address=address, **options)
            else:
                ray.init(num_cpus=jobs or default_jobs(), **options)
        except Exception as error:  # Ray reports connection problems with several exception types
            where = f"the Ray cluster at {address}" if address else "a local Ray instance"
            raise EngineUnavailable(f"cannot start or join {where}: {error}") from None
    try:
        task = ray.remote(run_one)
        pending = [task.remote(s) for s in specs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        if started_here:
            ray.shutdown()
