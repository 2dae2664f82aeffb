"""flexure: design, solve and verify planar compliant pivots.

The domain layer and public face of the project: materials, pivot designs,
design files, the analysis pipeline (design -> geometry -> FE models ->
results), the lumped stroke and pitch dynamics, sweeps and synthesis.
SI units everywhere (m, N, Pa, kg, rad, s); unit strings only at the edges.
"""

from __future__ import annotations

from fem import ConvergenceError
from flexure._errors import DesignError, FlexureError, UnitError
from flexure._units import format_quantity, parse_quantity, to_unit

__version__ = "0.1.0"

__all__ = [
    "ConvergenceError",
    "DesignError",
    "FlexureError",
    "UnitError",
    "__version__",
    "format_quantity",
    "parse_quantity",
    "to_unit",
]
