"""Manufacturing tolerances: sensitivities against beam-theory scaling, spread of the stroke."""

from __future__ import annotations

import math

import pytest

import flexure
from flexure import DesignError


@pytest.fixture(scope="module")
def paper_tolerance() -> flexure.ToleranceAnalysis:
    return flexure.tolerance_analysis(flexure.bhushan_tomlin(),
                                      {"thickness": 2e-6, "kerf": 5e-6, "youngs_modulus": 10e9},
                                      n_samples=500, grid=15)


def test_sensitivities_follow_beam_scaling(paper_tolerance: flexure.ToleranceAnalysis) -> None:
    d = flexure.bhushan_tomlin()
    e = {x.name: x for x in paper_tolerance.effects}
    k = paper_tolerance.stiffness
    # Beams in bending (E w t^3 / 12 L) and connectors in torsion (G beta b t^3) both scale
    # as t^3: dk/dt = 3 k / t; with E: dk/dE = k / E exactly (G = E / 2(1 + nu)).
    assert e["thickness"].d_stiffness == pytest.approx(3 * k / d.thickness, rel=0.03)
    assert e["youngs_modulus"].d_stiffness == pytest.approx(k / d.material.youngs_modulus,
                                                            rel=1e-4)
    # Kerf thins beams (k ~ w) and connectors: dk/dkerf ~ -k / w, within 15 % (the
    # connectors' torsion constant depends on their width less than linearly).
    assert e["kerf"].d_stiffness == pytest.approx(-k / d.beam_width, rel=0.15)
    # f = sqrt(k / I) / 2 pi with I = m_r L^2 + I_pivot and I_pivot ~ rho t:
    # df/f = dk / 2k - dI / 2I, dI/dt = I_pivot / t.
    f = paper_tolerance.frequency
    i_pivot = flexure.analyze(d, options=flexure.AnalysisOptions(n_modes=0)).rotary_inertia
    assert i_pivot is not None
    i = 2e-6 * 2.5e-3**2 + i_pivot
    expected = f * (e["thickness"].d_stiffness / (2 * k) - i_pivot / d.thickness / (2 * i))
    assert e["thickness"].d_frequency == pytest.approx(expected, rel=1e-3)


def test_off_resonance_pivots_stroke_less(paper_tolerance: flexure.ToleranceAnalysis) -> None:
    t = paper_tolerance
    # The nominal pivot is driven at its own resonance: any error moves it off the peak
    # (a linearisation would have reported zero spread there).
    assert t.amplitude_p95 <= t.amplitude * (1 + 1e-6)
    assert t.amplitude_mean < t.amplitude
    assert t.amplitude_std > 0
    assert 0 < t.amplitude_p05 < t.amplitude_p95
    # Nominal: the paper's transmission with this pivot (k_t 7 % below the paper's 20
    # uN*m/rad, stroke ~ k at resonance): a few degrees short of +-60 deg.
    assert 54.0 < math.degrees(t.amplitude) < 58.5


def test_bad_tolerances() -> None:
    with pytest.raises(DesignError, match="colour"):
        flexure.tolerance_analysis(flexure.bhushan_tomlin(), {"colour": 1e-6})
    with pytest.raises(DesignError, match="> 0"):
        flexure.tolerance_analysis(flexure.bhushan_tomlin(), {"kerf": -1e-6})
