"""Design families searched by the synthesis, with their closed-form starting points.

A family fixes the design type, orientation and layout; its continuous
unknowns are the flexible length ``L`` (``beam_length`` / ``length``) and
the width ``w`` of the beams, its integer unknowns the beams in series
``n`` and branches in parallel ``m`` (serpentines only).  Every other field
comes from a template design (gaps, connectors, pads, holes, fillets).

Closed forms for ideal beams turning about their own mid-points (rigid
connectors and pads; :func:`flexure.summarize` uses the same):

* bending across the axis: k_t = m E w t^3 / (12 n L),
  sigma = E t theta / (2 n L);
* torsion along the axis: k_t = m G J(w, t) / (n L),
  sigma_vM = sqrt(3) G b theta / (n L) with b = min(w, t) (the shear stress
  at the middle of the long side of a thin rectangle).

They give each integer combination's starting point (the stress limit fixes
n L, the stiffness then fixes w) and rank the combinations before the FE
search; the FE model decides.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

from scipy.optimize import brentq

from flexure._errors import DesignError
from flexure.design._materials import Material
from flexure.design._pivots import LeafPivot, PivotDesign, SerpentinePivot
from flexure.design._summary import rectangle_torsion_constant

__all__ = ["FAMILIES", "Family", "family"]


@dataclass(frozen=True)
class Family:
    """A searchable design family.

    Attributes
    ----------
    name : str
        ``"serpentine"`` (beams across the axis, centred layout: the paper's
        pivot), ``"serpentine-along"`` (torsion beams along the axis),
        ``"leaf-across"`` (one bending leaf), ``"leaf-along"`` (one torsion bar).
    kind : {"serpentine", "leaf"}
    orientation : {"across", "along"}
    """

    name: str
    kind: str
    orientation: Literal["across", "along"]

    @property
    def length_field(self) -> str:
        """Name of the flexible-length field."""
        return "beam_length" if self.kind == "serpentine" else "length"

    @property
    def width_field(self) -> str:
        """Name of the width field."""
        return "beam_width" if self.kind == "serpentine" else "width"

    def template(self, base: PivotDesign | None, material: Material,
                 thickness: float) -> PivotDesign:
        """The template design of this family (defaults, or ``base``'s other fields)."""
        t: PivotDesign
        if self.kind == "serpentine":
            t = base if isinstance(base, SerpentinePivot) else SerpentinePivot()
            return dataclasses.replace(t, orientation=self.orientation, layout="centred",
                                       material=material, thickness=thickness)
        t = base if isinstance(base, LeafPivot) else LeafPivot()
        return dataclasses.replace(t, orientation=self.orientation, material=material,
                                   thickness=thickness)

    def integer_combinations(self, max_beams: int, branches: Sequence[int],
                             beams: Sequence[int] | None = None) -> list[tuple[int, int]]:
        """(n_beams, n_branches) pairs to search; (1, 1) for the leaves.

        ``beams`` (explicit n_beams values) replaces ``1 .. max_beams``.
        """
        if self.kind == "leaf":
            return [(1, 1)]
        counts = range(1, max_beams + 1) if beams is None else beams
        for v in (*counts, *branches):
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise DesignError(f"n_beams / n_branches = {v!r} must be integers >= 1",
                                  field="beams")
        return [(int(n), int(m)) for m in branches for n in counts]

    def design(self, template: PivotDesign, length: float, width: float, n: int,
               m: int) -> PivotDesign:
        """The template with these dimensions (raises DesignError if invalid)."""
        changes: dict[str, Any] = {self.length_field: length, self.width_field: width}
        if self.kind == "serpentine":
            changes.update(n_beams=n, n_branches=m)
        return dataclasses.replace(template, **changes)

    def width_minimum(self, template: PivotDesign) -> float:
        """Smallest width the template allows (minimum feature, fillets), m."""
        w = template.min_feature
        if isinstance(template, SerpentinePivot):
            w = max(w, 2 * template.fillet_radius)
        return max(w, 1e-6)

    def closed_form(self, material: Material, thickness: float, n: int, m: int,
                    length: float, width: float, angle: float) -> tuple[float, float]:
        """Ideal (k_t in N*m/rad, peak stress in Pa) at ``angle`` rad."""
        t, e, g = thickness, material.youngs_modulus, material.shear_modulus
        if self.orientation == "across":
            return (m * e * width * t**3 / (12 * n * length),
                    e * t * angle / (2 * n * length))
        j = rectangle_torsion_constant(width, t)
        return (m * g * j / (n * length),
                math.sqrt(3) * g * min(width, t) * angle / (n * length))

    def starting_point(self, material: Material, thickness: float, n: int, m: int,
                       stiffness: float, stress: float, angle: float
                       ) -> tuple[float, float]:
        """(L, w) of the ideal design with k_t = stiffness and peak stress = stress, m."""
        t, e, g = thickness, material.youngs_modulus, material.shear_modulus
        if self.orientation == "across":
            length = e * t * angle / (2 * n * stress)
            return length, 12 * stiffness * n * length / (m * e * t**3)
        # Torsion: assume w >= t for the stress, then solve J(w) for the stiffness.
        length = math.sqrt(3) * g * t * angle / (n * stress)
        j_needed = stiffness * n * length / (m * g)

        def f(w: float) -> float:
            return math.log(rectangle_torsion_constant(w, t) / j_needed)

        lo, hi = 1e-7, 1.0
        if f(lo) > 0 or f(hi) < 0:
            return length, math.nan
        return length, float(brentq(f, lo, hi, xtol=1e-12))


#: The searchable families by name.
FAMILIES: dict[str, Family] = {
    "serpentine": Family("serpentine", "serpentine", "across"),
    "serpentine-along": Family("serpentine-along", "serpentine", "along"),
    "leaf-across": Family("leaf-across", "leaf", "across"),
    "leaf-along": Family("leaf-along", "leaf", "along"),
}


def family(name: str) -> Family:
    """Return the family called ``name``.

    Raises
    ------
    DesignError
        Unknown family (the message lists the known ones).
    """
    try:
        return FAMILIES[name]
    except KeyError:
        raise DesignError(f"family = {name!r} is not known (choose from: "
                          f"{', '.join(FAMILIES)})", field="families") from None
