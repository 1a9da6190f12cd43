"""One way to share work between forked worker processes: results in order, Ctrl-C and errors stop every
worker at once.  Used by the claims' runner and by the build's renderers.

>>> list(fork_map(abs, [-1, 2, -3], jobs=1))
[1, 2, 3]
"""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar

T = TypeVar("T")
R = TypeVar("R")

_TASK: list[Callable[[Any], Any]] = []  # the function of the running map, inherited by the forked workers


def default_jobs(n_items: int, jobs: int | None = None, *, at_least: int = 20) -> int:
    """Worker processes: ``jobs`` when given (at least 1), else $DERIVATIONS_JOBS, else up to 2 on Linux (fork),
    1 for fewer than ``at_least`` items.

    >>> default_jobs(100, 0), default_jobs(100, 3)
    (1, 3)
    """
    if jobs is not None:
        return max(1, int(jobs))
    env = os.environ.get("DERIVATIONS_JOBS")
    if env:
        try:
            jobs = int(env)
        except ValueError:
            raise ValueError(f"DERIVATIONS_JOBS must be an integer, got {env!r}") from None
        return max(1, jobs)
    if sys.platform != "linux" or n_items < at_least:
        return 1
    return max(1, min(2, os.cpu_count() or 1))


def _worker_init() -> None:
    """Pool workers leave Ctrl-C to the parent (which terminates them) and die on SIGTERM."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _call(item: Any) -> Any:
    return _TASK[-1](item)


def fork_map(fn: Callable[[T], R], items: Sequence[T], *, jobs: int) -> Iterator[R]:
    """fn over items, in order, in ``jobs`` forked workers (in this process when jobs == 1).

    ``fn`` need not be picklable (the workers inherit it); the items and results are pickled.
    """
    if jobs <= 1 or len(items) <= 1:
        yield from (fn(x) for x in items)
        return
    _TASK.append(fn)
    pool = multiprocessing.get_context("fork").Pool(min(jobs, len(items)), initializer=_worker_init)
    try:
        yield from pool.imap(_call, items, chunksize=1)
    except BaseException:
        pool.terminate()  # SIGTERM to every worker, now: no waiting for the items they hold
        pool.join()
        raise
    finally:
        _TASK.pop()
    pool.close()
    pool.join()
