"""Drawing items in a small pool of worker processes, results in item order.

Figures cost CPU, not I/O, so threads would not help (the GIL); two worker processes halve
the wall time of a big report on a two-core machine. Workers are forked: a forked child
needs no importable main module (spawn and forkserver re-run the caller's script, which
breaks a script without a main guard) and starts without re-importing matplotlib. Fork is
used only on platforms that have it and from a process running no other Python thread (a
thread holding a lock at the fork would leave the child deadlocked on it); the native
threads of OpenBLAS and Arrow re-initialise themselves in a forked child. Anything else, or
a pool that breaks, draws serially in this process. The output is the same bytes either
way, because each figure is drawn independently of the ones before it.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import TypeVar

MAX_WORKERS = 2  # the CI machine's cores; more would only compete with other jobs
MIN_JOBS_PER_WORKER = 2  # below this a pool costs more than it saves

Job = TypeVar("Job")
Result = TypeVar("Result")


def available_cpus() -> int:
    """CPUs this process may run on (the affinity mask, which containers narrow)."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def worker_count(jobs: int, requested: int | None = None) -> int:
    """How many processes to draw `jobs` items with; 1 means serially, in this process.

    requested: an upper bound (None: MAX_WORKERS); never more than the CPUs available.
    """
    limit = MAX_WORKERS if requested is None else requested
    if "fork" not in multiprocessing.get_all_start_methods() or threading.active_count() > 1:
        return 1
    return max(1, min(limit, available_cpus(), jobs // MIN_JOBS_PER_WORKER))


def pool_map(
    work: Callable[[Job], Result], jobs: Sequence[Job], workers: int
) -> list[Result] | None:
    """[work(j) for j in jobs] computed by `workers` forked processes, in job order.

    `work` must be a module-level function, jobs and results picklable; a worker keeps its
    module state between jobs (a figure cache, say). An exception raised by `work`
    propagates as from a loop. None when the pool could not do the work: the caller then
    does it itself.
    """
    try:
        with (
            warnings.catch_warnings(),
            ProcessPoolExecutor(
                max_workers=workers, mp_context=multiprocessing.get_context("fork")
            ) as pool,
        ):
            # Python 3.12+ warns at every fork from a process with native threads; ours
            # are OpenBLAS's and Arrow's, which re-initialise in the child (module doc)
            warnings.filterwarnings(
                "ignore", r".*multi-threaded, use of fork\(\)", DeprecationWarning
            )
            # one job at a time: items differ several-fold in cost, so a worker that
            # finishes early takes the next one rather than waiting with a fixed share
            return list(pool.map(work, jobs, chunksize=1))
    except (BrokenProcessPool, OSError):
        # a worker killed, or fork refused (process limits); an OSError of the work
        # itself is raised again when the caller redoes the work
        return None
