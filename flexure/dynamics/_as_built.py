"""The stroke of the transmission at one of three levels: ideal hinge, reduced, frame.

:func:`as_built_stroke` runs the paper's transmission (m_r at arm L, wing at L_w, base
driven by z(t) = z_max sin ωt, b from eq. 2) on one pivot design with

* ``"ideal"``: eq. 1, the pivot an ideal hinge with its torque curve T(θ)
  (:func:`~flexure.dynamics.resonance`);
* ``"reduced"``: the pivot a 6-DOF nonlinear spring at the output pad
  (:func:`~flexure.dynamics.reduced_stroke`; well under a second);
* ``"frame"``: the pivot's co-rotational beam network integrated in time to the periodic
  steady state (:func:`~flexure.dynamics.frame_stroke_response`; the reference, tens of s),

and returns the same few figures for each, beside eq. 1's amplitude.
"""

from __future__ import annotations

from dataclasses import dataclass

from flexure._errors import DesignError
from flexure.design._pivots import PivotDesign
from flexure.dynamics._loads import MOUNTINGS
from flexure.dynamics._resonance import ResonanceOptions

__all__ = ["STROKE_MODELS", "AsBuiltStroke", "as_built_stroke"]

STROKE_MODELS = ("ideal", "reduced", "frame")


@dataclass(frozen=True)
class AsBuiltStroke:
    """Steady-state stroke of the transmission by one model (SI).

    Attributes
    ----------
    model : {"ideal", "reduced", "frame"}
    mounting : str
        ``"drive-normal"`` or ``"drive-in-plane"`` (no effect on ``"ideal"``).
    frequency : float, Hz
        Drive frequency.
    stroke_amplitude : float, rad
    ideal_amplitude : float, rad
        Eq. 1's amplitude with the same pivot and set-up.
    ideal_pivot_amplitude_error : float
        ``ideal_amplitude / stroke_amplitude - 1`` (0 for ``"ideal"``).
    peak_wander : float or None, m
        Peak displacement of the axis point (None for the ideal hinge).
    peak_von_mises : float or None, Pa
        The frame model's peak stress over the last cycle (beam network); None otherwise.
    note : str
    """

    model: str
    mounting: str
    frequency: float
    stroke_amplitude: float
    ideal_amplitude: float
    ideal_pivot_amplitude_error: float
    peak_wander: float | None
    peak_von_mises: float | None
    note: str = ""


def as_built_stroke(design: PivotDesign, model: str = "reduced",
                    mounting: str = "drive-normal",
                    resonance_options: ResonanceOptions | None = None) -> AsBuiltStroke:
    """The stroke of ``design`` in the paper's transmission by ``model`` (module docstring).

    Parameters
    ----------
    design : PivotDesign
    model : {"ideal", "reduced", "frame"}
    mounting : {"drive-normal", "drive-in-plane"}
    resonance_options : ResonanceOptions, optional
        z_max, m_r, L, L_w and the drive frequency (default: the natural frequency with
        the pivot's inertia); ``target_amplitude`` is ignored.

    Raises
    ------
    DesignError
        Unknown model or mounting.
    fem.ConvergenceError
        A model did not converge (no number is returned).
    """
    if model not in STROKE_MODELS:
        raise DesignError(f"model = {model!r} must be one of {', '.join(STROKE_MODELS)}",
                          field="model")
    if mounting not in MOUNTINGS:
        raise DesignError(f"mounting = {mounting!r} must be one of {', '.join(MOUNTINGS)}",
                          field="mounting")
    from flexure.dynamics._frame_stroke import _pivot_setup, frame_stroke_response

    bm, params, pad, ideal = _pivot_setup(design, resonance_options, None)
    freq = float(params.frequency or 0.0)
    if model == "ideal":
        return AsBuiltStroke("ideal", mounting, freq, ideal, ideal, 0.0, None, None,
                             "eq. 1: the pivot as an ideal hinge with its T(theta)")
    if model == "reduced":
        from flexure.dynamics._reduced import reduced_stroke

        r = reduced_stroke(design, params, mounting)
        return AsBuiltStroke("reduced", mounting, r.frequency, r.stroke_amplitude, ideal,
                             ideal / r.stroke_amplitude - 1, r.peak_wander, None, r.note)
    f = frame_stroke_response(bm, params, mounting, pad_inertia=pad, ideal_amplitude=ideal)
    return AsBuiltStroke("frame", mounting, f.frequency, f.stroke_amplitude, ideal,
                         ideal / f.stroke_amplitude - 1, f.peak_wander, f.peak_von_mises,
                         f"generalized-alpha, {f.steps_per_cycle} steps per cycle, "
                         f"{f.cycles} cycles (amplitude change {f.amplitude_change:.1e})")

