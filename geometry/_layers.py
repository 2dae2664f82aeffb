"""``layer_levels``: the z levels of the element layers through a sheet's thickness.

Uniform layers, or layers graded geometrically from both surfaces toward the
mid-plane: the peak bending stress of a sheet sits at its surfaces, so thin layers
there resolve it, and thick ones in the middle (where the bending stress crosses
zero) save unknowns.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from flexure.geometry._errors import GeometryError

__all__ = ["MAX_LAYERS", "MAX_LAYER_GRADING", "layer_levels", "layer_thicknesses"]

#: Largest number of element layers through the thickness.
MAX_LAYERS = 16

#: Largest ratio of the thickest to the thinnest layer.
MAX_LAYER_GRADING = 100.0


def layer_thicknesses(thickness: float, layers: int, grading: float = 1.0
                      ) -> NDArray[np.float64]:
    """Thicknesses of the element layers, bottom (z = -t/2) to top, m.

    Layer ``k`` (``k = 0 .. L-1``) has thickness proportional to
    ``q ** min(k, L-1-k)``: thinnest at both surfaces, growing by the factor ``q``
    per layer toward the mid-plane, symmetric about it.  ``q = grading ** (1/e)``
    with ``e = floor((L-1)/2)``, so that the thickest (middle) layer is ``grading``
    times the thinnest (surface) one.  With ``L`` even the two middle layers are
    equal; ``grading = 1`` gives uniform layers.

    Parameters
    ----------
    thickness : float, m
        Sheet thickness, > 0.
    layers : int
        Number of layers ``L``, in [1, :data:`MAX_LAYERS`].
    grading : float
        Ratio of the thickest to the thinnest layer, in [1, :data:`MAX_LAYER_GRADING`];
        must be 1 with one or two layers (they are equal by symmetry).

    Returns
    -------
    ndarray, shape (L,), float64, m
        Summing to ``thickness``.

    Raises
    ------
    GeometryError
        A value outside its range.
    """
    t = float(thickness)
    if not (math.isfinite(t) and t > 0.0):
        raise GeometryError(f"thickness must be a finite length > 0 m, got {thickness!r}")
    if isinstance(layers, bool) or int(layers) != layers or not 1 <= layers <= MAX_LAYERS:
        raise GeometryError(f"layers must be an integer in [1, {MAX_LAYERS}], got {layers!r}")
    n = int(layers)
    g = float(grading)
    if not (math.isfinite(g) and 1.0 <= g <= MAX_LAYER_GRADING):
        raise GeometryError(
            f"layer grading must be a ratio in [1, {MAX_LAYER_GRADING:g}], got {grading!r}")
    e = (n - 1) // 2
    if e == 0 and g != 1.0:
        raise GeometryError(
            f"layer grading {g:g} needs at least 3 layers (with {n} the layers are equal "
            "by symmetry); use grading 1")
    k = np.arange(n)
    expo = np.minimum(k, n - 1 - k) / e if e else np.zeros(n)
    s = g ** expo
    return np.asarray(t * s / s.sum(), dtype=np.float64)


def layer_levels(thickness: float, layers: int, grading: float = 1.0
                 ) -> NDArray[np.float64]:
    """z levels of the layer interfaces, ``-t/2`` to ``t/2``, m.

    Parameters
    ----------
    thickness, layers, grading
        As :func:`layer_thicknesses`.

    Returns
    -------
    ndarray, shape (L + 1,), float64, m
        Increasing; exactly ``±t/2`` at the ends and symmetric about z = 0
        (``z[k] == -z[L-k]``).
    """
    h = layer_thicknesses(thickness, layers, grading)
    t = float(thickness)
    z = np.concatenate([[0.0], np.cumsum(h)]) - t / 2.0
    z = 0.5 * (z - z[::-1])  # exact mirror symmetry
    z[0], z[-1] = -t / 2.0, t / 2.0
    return np.asarray(z, dtype=np.float64)
