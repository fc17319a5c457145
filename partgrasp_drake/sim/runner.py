"""Many independent tasks (simulated trials): in this process, on local processes, or on a
Dask cluster (``scheduler``: the address a ``distributed.Client`` connects to).

``run_tasks(fn, tasks)`` yields ``(index, result)`` as tasks finish; the
caller orders what it keeps. ``fn`` must be a module-level function (it is
sent to other processes); whatever it prepares once per process (a planner,
say) it keeps in ``process_cache``, so that no initializer is needed on any
engine.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context

_CACHE: dict = {}


def process_cache(key, make):
    """``make()`` once per process and ``key``; later calls return the same object."""
    if key not in _CACHE:
        _CACHE.clear()  # one prepared thing at a time: a worker serves one run
        _CACHE[key] = make()
    return _CACHE[key]


def run_tasks(fn, tasks, workers: int = 1, scheduler: str | None = None):
    """Yields ``(i, fn(tasks[i]))`` in completion order (see the module doc)."""
    tasks = list(tasks)
    if scheduler:
        from distributed import Client
        from distributed import as_completed as dask_completed

        with Client(scheduler) as client:
            futures = client.map(fn, tasks, pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for f in dask_completed(futures):
                yield index[f.key], f.result()
        return
    if workers <= 1 or len(tasks) <= 1:
        for i, t in enumerate(tasks):
            yield i, fn(t)
        return
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = {pool.submit(fn, t): i for i, t in enumerate(tasks)}
        for f in as_completed(futures):
            yield futures[f], f.result()
