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


def test_the_newton_loops_first_load_holds_an_interrupt_back(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # The beam network's first compile (seconds after an install) runs whole although a
    # Ctrl-C arrives during it; the interrupt follows, and a later call loads again
    # (nothing was recorded as loaded).  The real compile, interrupted on an empty
    # Numba cache, is test_cli_progress.py's slow test of the beam report.
    from flexure.fem._frame import _nonlinear

    pytest.importorskip("numba")
    ran: list[str] = []

    def load() -> None:
        signal.raise_signal(signal.SIGINT)
        ran.append("loaded")

    monkeypatch.setattr(_nonlinear, "_load_compiled", load)
    monkeypatch.setattr(_nonlinear, "_LOADED", [])
    with pytest.raises(KeyboardInterrupt):
        _nonlinear.load_compiled()
    assert ran == ["loaded"]
    monkeypatch.setattr(_nonlinear, "_load_compiled", lambda: ran.append("again"))
    _nonlinear.load_compiled()
    _nonlinear.load_compiled()  # once per process
    assert ran == ["loaded", "again"]


def test_the_beam_model_loads_the_newton_loop_first(monkeypatch: pytest.MonkeyPatch) -> None:
    import flexure
    from flexure.fem._frame import _nonlinear
    from flexure.models._beam_model import build_beam_model

    calls: list[str] = []
    monkeypatch.setattr(_nonlinear, "load_compiled", lambda: calls.append("load"))
    build_beam_model(flexure.bhushan_tomlin())
    assert calls == ["load"]
