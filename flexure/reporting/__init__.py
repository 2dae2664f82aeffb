"""The design report: every check on one design, its verdicts, and the files that show them.
"""

from __future__ import annotations

from flexure.reporting._files import report_json, write_report
from flexure.reporting._report import (
    DesignReport,
    ModelComparison,
    compare_models,
    report,
    versions,
)

__all__ = [
    "DesignReport",
    "ModelComparison",
    "compare_models",
    "report",
    "report_json",
    "versions",
    "write_report",
]
