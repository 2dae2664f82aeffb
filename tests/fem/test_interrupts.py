"""Ctrl-C held back while Numba compiles (fem._interrupts.interrupts_deferred).

Reference: the block's own record of what ran, and Python's default SIGINT handler
(which raises KeyboardInterrupt).  The end-to-end check, an interrupt during the first
compile of the solid's assembly, is tests/test_cli_progress.py's Ctrl-C test.
"""

from __future__ import annotations

import signal
import threading

import pytest

from flexure.fem._interrupts import interrupts_deferred


def test_an_interrupt_in_the_block_is_raised_after_it() -> None:
    ran = []
    with pytest.raises(KeyboardInterrupt):
        with interrupts_deferred():
            signal.raise_signal(signal.SIGINT)
            ran.append("after the signal")  # the block is not cut short
    assert ran == ["after the signal"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_no_interrupt_no_exception_and_other_threads_run_as_they_are() -> None:
    with interrupts_deferred():
        pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    seen = []

    def worker() -> None:
        with interrupts_deferred():  # not the main thread: no handler can be set
            seen.append(signal.getsignal(signal.SIGINT))

    t = threading.Thread(target=worker)
    t.start()
    t.join()
    assert seen == [signal.default_int_handler]
