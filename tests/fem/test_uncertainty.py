"""Grid-convergence uncertainty (Roache's GCI) on manufactured convergence sequences.

Reference: the manufactured sequence ``f(h) = f0 + a h^p (+ b h^(p+1))`` itself, whose
limit f0 and order p are known exactly (Roache 1998, *Verification and Validation in
Computational Science and Engineering*, section 5; Celik et al. 2008, J. Fluids Eng.
130:078001, the procedure implemented).
"""

from __future__ import annotations

import numpy as np
import pytest

from flexure.fem._continuum._convergence import discretisation_uncertainty
from flexure.fem._errors import ModelError

#: Non-constant refinement ratios (1.6, then 1.75), coarsest first.
H = np.array([0.08, 0.05, 0.02857142857142857])


@pytest.mark.parametrize("p", [0.7, 1.0, 2.0, 3.5])
def test_exact_power_law_recovers_order_and_limit(p: float) -> None:
    # Exactly f0 + a h^p: the observed order and the extrapolated value are exact to
    # root-finding / rounding accuracy (1e-9), and the band (1.25 times the finest
    # error) contains f0 and the finest value.
    f0, a = 800e6, -300e6
    f = f0 + a * H**p
    u = discretisation_uncertainty(H, f, formal_order=p)
    assert u.asymptotic
    assert u.observed_order == pytest.approx(p, rel=1e-9)
    assert u.estimate == pytest.approx(f0, rel=1e-12)
    assert u.uncertainty == pytest.approx(1.25 * abs(f[-1] - f0), rel=1e-9)
    assert u.lower <= f0 <= u.upper and u.lower <= f[-1] <= u.upper


def test_higher_order_term_is_within_the_band() -> None:
    # f0 + a h + b h^2 with b h / a up to 0.08 on these sizes: the observed order from
    # three sizes is 1 + O(b h / a) -- within 0.1 here (1.09) --, the extrapolation
    # removes at least 90 % of the finest error (the remainder is O(b h^2)), and the
    # GCI band still holds f0 (its 1.25 factor covers the remainder).  Unordered input.
    f0, a, b = 1.0, 0.5, 0.5
    f = f0 + a * H + b * H**2
    order = [2, 0, 1]
    u = discretisation_uncertainty(H[order], f[order], formal_order=1.0)
    assert u.asymptotic
    assert abs(u.observed_order - 1.0) < 0.1
    assert abs(u.estimate - f0) < 0.1 * abs(f[-1] - f0)
    assert u.lower <= f0 <= u.upper
    np.testing.assert_array_equal(u.sizes, H)  # coarsest first


def test_only_the_three_finest_decide() -> None:
    # A fourth, coarse level far off the power law does not change the estimate.
    f = 2.0 + 0.3 * H**2
    with_coarse = discretisation_uncertainty([0.5, *H], [10.0, *f], formal_order=2.0)
    alone = discretisation_uncertainty(H, f, formal_order=2.0)
    assert with_coarse.estimate == pytest.approx(alone.estimate, rel=1e-12)
    assert with_coarse.values.size == 4


def test_oscillating_sequence_gets_the_wide_band() -> None:
    # 1.0, 1.1, 1.05: the changes +0.1, -0.05 differ in sign.  Finest value, half-width
    # Roache's GCI with Fs = 3 and the formal order 1 on the larger change:
    # 3 x 0.1 / (1.75 - 1).
    u = discretisation_uncertainty(H, [1.0, 1.1, 1.05], formal_order=1.0)
    assert not u.asymptotic and "oscillating" in u.note
    assert np.isnan(u.observed_order)
    assert u.estimate == 1.05 and u.safety_factor == 3.0
    assert u.uncertainty == pytest.approx(0.3 / 0.75)


def test_growing_differences_are_diverging() -> None:
    # Constant ratio 2, changes 0.029 then 0.032 (the plate's fillet peaks of issue 11,
    # 0.721 / 0.750 / 0.782 GPa): growing changes need a negative order.
    h = [4.0, 2.0, 1.0]
    u = discretisation_uncertainty(h, [0.721e9, 0.750e9, 0.782e9], formal_order=1.0)
    assert not u.asymptotic and "diverging" in u.note
    assert u.estimate == 0.782e9
    assert u.uncertainty == pytest.approx(3 * 0.032e9 / (2.0**1 - 1))
    # With non-constant ratios the test is against the p -> 0 limit, not 1: changes
    # shrinking by 1.2 while the sizes shrink by 1.6 then 1.75 still need p <= 0 ...
    g0 = np.log(H[0] / H[1]) / np.log(H[1] / H[2])
    d = 0.1
    u = discretisation_uncertainty(H, [0.0, d, d + d / (0.99 * g0)], formal_order=1.0)
    assert not u.asymptotic and "diverging" in u.note
    # ... and just above it a small positive order: outside the sane range (0.5-2).
    u = discretisation_uncertainty(H, [0.0, d, d + d / (1.01 * g0)], formal_order=1.0)
    assert not u.asymptotic and "outside" in u.note
    assert 0 < u.observed_order < 0.5


def test_order_outside_the_range_of_the_formal_order() -> None:
    # Order 3.5 data judged against a formal order 1: not asymptotic; the same data
    # against formal order 2 (range 1-4) is.
    f = 1.0 + H**3.5
    assert not discretisation_uncertainty(H, f, formal_order=1.0).asymptotic
    assert discretisation_uncertainty(H, f, formal_order=2.0).asymptotic


def test_reason_given_by_the_caller() -> None:
    # A clean order-1 sequence the caller knows to be unreliable (e.g. the peak moved to
    # another fillet): finest value, Fs = 3 band 3 |e32| / (1.75^1 - 1), reason kept.
    f = 1.0 + H
    u = discretisation_uncertainty(H, f, formal_order=1.0, not_asymptotic="peak moved")
    assert not u.asymptotic and "peak moved" in u.note
    assert u.estimate == f[-1]
    assert u.uncertainty == pytest.approx(3 * (f[1] - f[2]) / 0.75)
    assert u.lower <= 1.0 <= u.upper


def test_bad_input() -> None:
    with pytest.raises(ModelError):
        discretisation_uncertainty([1.0, 0.5], [1.0, 2.0], formal_order=1.0)
    with pytest.raises(ModelError):
        discretisation_uncertainty([1.0, 1.0, 0.5], [1.0, 2.0, 3.0], formal_order=1.0)
    with pytest.raises(ModelError):
        discretisation_uncertainty([1.0, 0.7, 0.5], [1.0, 2.0, 3.0], formal_order=0.0)
