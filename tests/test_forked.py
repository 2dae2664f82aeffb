"""flexure._forked.ForkedCall: a call in a forked process, its result or its failure.

Reference: the same call made in this process (its value, its exception), and the
child's exit status as the operating system reports it.
"""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

from flexure._forked import ChildDied, ForkedCall

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")


def _start(function: object, *args: object) -> ForkedCall:
    call = ForkedCall.start(function, *args)  # type: ignore[arg-type]
    assert call is not None
    return call


def test_the_value_comes_back_and_the_arguments_are_not_pickled() -> None:
    offset = 3.0
    call = _start(lambda x: np.arange(4) * x + offset, 2.0)  # a lambda does not pickle
    np.testing.assert_array_equal(call.result(), np.arange(4) * 2.0 + 3.0)


def test_the_childs_exception_is_raised_here() -> None:
    call = _start(int, "not a number")
    with pytest.raises(ValueError, match="invalid literal") as info:
        call.result()
    with pytest.raises(ValueError) as here:
        int("not a number")
    assert str(info.value) == str(here.value)


def test_a_child_that_dies_is_child_died_with_its_exit_code() -> None:
    call = _start(os._exit, 7)
    with pytest.raises(ChildDied) as info:
        call.result()
    assert info.value.exitcode == 7


def test_a_large_result_does_not_wait_for_this_process_to_ask() -> None:
    # 8 MB, far more than a pipe holds: the child ends while this process sleeps.
    call = _start(np.ones, 1_000_000)
    deadline = time.monotonic() + 60
    while not call.done() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert call.done()
    call._proc.join(timeout=10)
    assert call._proc.exitcode == 0
    assert call.result().sum() == 1_000_000


def test_stop_ends_a_running_child_at_once() -> None:
    call = _start(time.sleep, 60)
    assert not call.done()
    start = time.monotonic()
    call.stop()
    assert time.monotonic() - start < 10
    assert call._proc.exitcode is not None and call._proc.exitcode < 0  # by a signal
