"""Fixtures of the dynamics tests."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def paper_stroke():
    """Steady state of the paper's stroke set-up (computed once per session)."""
    from flexure.dynamics import StrokeParameters, steady_state

    return steady_state(StrokeParameters())
