"""Ctrl-C held back while Numba compiles.

An interrupt that lands inside Numba's compiler (seconds, the first time a compiled
function runs after an install) leaves it half done: the process may crash (SIGSEGV),
or a later call fail with Numba's "no compiled object yet".  :func:`interrupts_deferred`
records a SIGINT that arrives during its block and raises :class:`KeyboardInterrupt`
once the block is done, outside Numba.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["interrupts_deferred"]


@contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Run the block with SIGINT recorded instead of raised; raise it after the block.

    Only the main thread receives signals and may set their handlers: elsewhere, or
    where the handler cannot be set, the block runs as it is.  The handler that was in
    place is restored and, if a SIGINT arrived, called (Python's default raises
    :class:`KeyboardInterrupt`); an ignored or default-action SIGINT is left to that
    setting.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []

    def hold(signum: int, _frame: FrameType | None) -> None:
        pending.append(signum)

    try:
        previous = signal.signal(signal.SIGINT, hold)
    except (ValueError, OSError):  # pragma: no cover - not the main interpreter
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if pending and callable(previous):
            previous(signal.SIGINT, None)
        elif pending and previous == signal.SIG_DFL:
            signal.raise_signal(signal.SIGINT)
