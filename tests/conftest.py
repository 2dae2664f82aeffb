"""Collection order: the few tests that take minutes (``@pytest.mark.long``) first; a lock
for the tests that need most of the machine's memory (``machine_memory``).

pytest-xdist hands tests to its workers in collection order; a test of several minutes
collected last keeps one worker busy after the others have finished.  Started first, it
runs beside the rest of the suite.
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    items.sort(key=lambda item: item.get_closest_marker("long") is None)  # stable sort


@pytest.fixture
def machine_memory(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """Hold the machine's memory for this test alone: an exclusive lock on a file that
    every xdist worker of the run sees (their temporary folders' parent), so that the
    slow solid studies (up to ~19 GiB estimated each, 7 GB for the paper's pivot) run one
    after the other under ``-n 2`` instead of refusing for lack of memory."""
    import fcntl

    lock = tmp_path_factory.getbasetemp().parent / "flexure-machine-memory.lock"
    with open(lock, "w", encoding="ascii") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)
