"""One function called in a forked process, its result sent back through a pipe.

The report runs its fillet check, and draws half of its pictures, in a second process.
A forked child starts the call at once, on the arguments it inherits: nothing is
pickled on the way there, and no thread of this process has to run first (a
``ProcessPoolExecutor`` hands the task over from its manager and queue-feeder threads,
which wait for the GIL while this process compiles or loads Numba code: the report's
worker started late, ``bench/RESULTS.md``, session 16).  Only the result is pickled, once;
a thread of this process reads it as soon as it comes (the child does not wait for this
process to ask, with its result in a pipe of 64 KiB).

The child ignores SIGINT: Ctrl-C is the parent's, which stops the child
(:meth:`ForkedCall.stop`) rather than wait for it.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from typing import Any

__all__ = ["ChildDied", "ForkedCall", "two_cores"]


class ChildDied(Exception):
    """The child ended without sending a result (killed, out of memory, ``os._exit``)."""

    def __init__(self, exitcode: int | None) -> None:
        super().__init__(f"exit code {exitcode}")
        self.exitcode = exitcode


def two_cores() -> bool:
    """Whether this process may run on at least two cores."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0)) >= 2
    return (os.cpu_count() or 1) >= 2  # pragma: no cover - no affinity on this platform


def _child(function: Callable[..., Any], args: tuple[Any, ...], conn: Any) -> None:
    """The forked process: send back ``("ok", function(*args))`` or ``("error", exc)``."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        conn.send(("ok", function(*args)))
    except BaseException as exc:  # sent to the parent, which raises it
        try:
            conn.send(("error", exc))
        except Exception:  # an exception that does not pickle: its text
            conn.send(("error", RuntimeError(f"{type(exc).__name__}: {exc}")))
    finally:
        conn.close()


class ForkedCall:
    """``function(*args)`` in a forked process (:meth:`start`), its result by :meth:`result`.

    Made by :meth:`start`, with the started process and the read end of its pipe.
    """

    def __init__(self, proc: Any, conn: Any) -> None:
        self._proc, self._conn = proc, conn
        self._message: tuple[str, Any] = ("died", None)
        self._reader = threading.Thread(target=self._receive, daemon=True)
        self._reader.start()

    def _receive(self) -> None:
        try:
            self._message = self._conn.recv()
        except (EOFError, OSError):  # the child ended without a result, or stop()
            pass
        finally:
            self._conn.close()

    @classmethod
    def start(cls, function: Callable[..., Any], *args: Any) -> ForkedCall | None:
        """Fork and call; None where this process cannot fork (no ``fork`` start method,
        a daemonic pool worker, or no memory or process slot for it).

        Parameters
        ----------
        function : callable
            Called in the child; its result must pickle.
        *args
            Inherited by the child as they are (not pickled).
        """
        import multiprocessing as mp

        if "fork" not in mp.get_all_start_methods() or mp.current_process().daemon:
            return None
        ctx = mp.get_context("fork")
        recv, send = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_child, args=(function, args, send), daemon=True)
        try:
            proc.start()
        except OSError:
            recv.close()
            return None
        finally:
            send.close()
        return cls(proc, recv)

    def done(self) -> bool:
        """Whether the result (or the child's end) is here."""
        return not self._reader.is_alive()

    def result(self) -> Any:
        """Wait for the child's result; raise what it raised, or :class:`ChildDied`."""
        self._reader.join()
        self._proc.join()
        status, payload = self._message
        if status == "ok":
            return payload
        if status == "error" and isinstance(payload, BaseException):
            raise payload
        raise ChildDied(self._proc.exitcode)

    def stop(self) -> None:
        """End the child if it still runs; wait for it."""
        if self._proc.is_alive():
            self._proc.terminate()
        self._proc.join()
        self._reader.join()
