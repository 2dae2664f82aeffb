"""Running sweep points: in-process, in a process pool, or on a Dask cluster.

All three run the same top-level :func:`~flexure.studies.sweeps._point.run_point` on
picklable tasks and hand each finished record to a callback in the calling
process as soon as it arrives (the sweep caches it there), so completion
order does not matter: the sweep puts the rows back in point order.

Pool and cluster workers get the points in chunks (:func:`run_points`, up to
:data:`MAX_CHUNK` points per task): one submission, one pickled base design
and settings and one result message per chunk instead of per point.  Pool
workers load, once, the modules a point imports on first use
(:func:`warm_up`, their initializer), so no point pays for them.
"""

from __future__ import annotations

import concurrent.futures as cf
import importlib
import re
from collections.abc import Callable, Sequence
from typing import Any

from flexure._errors import DesignError
from flexure.studies._workers import ignore_interrupt
from flexure.studies.sweeps._point import PointTask, run_point

__all__ = ["MAX_CHUNK", "check_scheduler_address", "chunked", "execute", "run_points",
           "warm_up"]

Done = Callable[[int, dict[str, Any]], None]

#: Largest number of points per worker task.
MAX_CHUNK = 16

#: Modules the analysis of a point imports inside functions (pint loads dask, ~1 s).
_LAZY_MODULES = ("pint", "scipy.sparse.csgraph", "scipy.sparse.linalg", "scipy.linalg.lapack",
                 "flexure.models._beam", "flexure.dynamics._resonance")


def warm_up() -> None:
    """Import what a point imports on first use (worker initializer; idempotent)."""
    from flexure._units import _registry
    from flexure.fem._frame._nonlinear import load_compiled

    for name in _LAZY_MODULES:
        importlib.import_module(name)
    _registry()  # pint's unit registry (plain quantities need none; anything else does)
    load_compiled()  # the compiled Newton loop (compiled here once after an install)


def _init_worker() -> None:
    ignore_interrupt()
    warm_up()


def run_points(tasks: Sequence[PointTask]) -> list[dict[str, Any]]:
    """:func:`run_point` on each task, in order (one worker task for a chunk of points)."""
    return [run_point(task) for task in tasks]


def chunked(items: Sequence[tuple[int, PointTask]], workers: int
            ) -> list[list[tuple[int, PointTask]]]:
    """Consecutive chunks of ``items``: about 8 per worker (load balance), 1-16 points each."""
    size = max(1, min(MAX_CHUNK, len(items) // (8 * max(1, workers))))
    return [list(items[i:i + size]) for i in range(0, len(items), size)]


def _serial(items: Sequence[tuple[int, PointTask]], done: Done) -> None:
    for index, task in items:
        done(index, run_point(task))


def _pool(items: Sequence[tuple[int, PointTask]], jobs: int, done: Done) -> None:
    warm_up()  # once here: forked workers inherit the modules (others load them at start)
    with cf.ProcessPoolExecutor(max_workers=jobs, initializer=_init_worker) as pool:
        futures = {pool.submit(run_points, [t for _, t in chunk]): [i for i, _ in chunk]
                   for chunk in chunked(items, jobs)}
        try:
            for fut in cf.as_completed(futures):
                for index, record in zip(futures[fut], fut.result(), strict=True):
                    done(index, record)
        except BaseException:  # Ctrl-C: the running chunks finish (and are cached)
            pool.shutdown(wait=True, cancel_futures=True)
            raise


_ADDRESS = re.compile(r"^(?:(?:tcp|tls|ws|wss|ucx)://)?(?:\[[0-9A-Fa-f:.]+\]|[^\s:/\[\]]+)"
                      r":(\d{1,5})$")


def check_scheduler_address(address: str) -> None:
    """Raise :class:`DesignError` unless ``address`` reads as ``[scheme://]host:port``.

    Checked before the sweep starts (connecting takes seconds, and a refused
    connection is only found then); the schemes are those of ``distributed``.
    """
    m = _ADDRESS.match(address.strip())
    if m is None or not 0 < int(m.group(1)) < 65536:
        raise DesignError(f"scheduler {address!r} is not a Dask scheduler address "
                          "(tcp://host:8786)", field="scheduler")


def _dask(items: Sequence[tuple[int, PointTask]], scheduler: Any, done: Done) -> None:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        raise DesignError(
            "scheduler needs dask.distributed: pip install 'flexure[distributed]'",
            field="scheduler") from None
    own = isinstance(scheduler, str)
    try:
        client = Client(scheduler) if own else scheduler
    except (ValueError, TypeError) as exc:  # a malformed address (a refused one is OSError)
        raise DesignError(f"scheduler {scheduler!r} is not a Dask scheduler address "
                          f"(tcp://host:8786): {exc}", field="scheduler") from None
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        chunks = chunked(items, n_workers)
        futures = client.map(run_points, [[t for _, t in c] for c in chunks], pure=False)
        index_of = {f.key: [i for i, _ in c] for f, c in zip(futures, chunks, strict=True)}
        try:
            for fut in as_completed(futures):
                for index, record in zip(index_of[fut.key], fut.result(), strict=True):
                    done(index, record)
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        if own:
            client.close()


def execute(items: Sequence[tuple[int, PointTask]], done: Done, *, jobs: int = 1,
            scheduler: Any = None) -> None:
    """Run every ``(index, task)``; call ``done(index, record)`` in this process as each finishes.

    Parameters
    ----------
    items : sequence of (int, PointTask)
    done : callable
        Called once per point, in completion order.
    jobs : int
        Worker processes (1: in this process).  Ignored with ``scheduler``.
    scheduler : str or dask.distributed.Client, optional
        Address of a Dask scheduler (``"tcp://host:8786"``) or a client;
        the points then run on its workers.
    """
    if not items:
        return
    if scheduler is not None:
        _dask(items, scheduler, done)
    elif jobs == 1 or len(items) == 1:
        _serial(items, done)
    else:
        _pool(items, min(jobs, len(items)), done)
