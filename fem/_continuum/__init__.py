"""Private implementation package; public names are re-exported by the parent package."""

from __future__ import annotations

__all__: list[str] = []
