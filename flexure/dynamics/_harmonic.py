"""Periodic steady states by harmonic balance (Fourier collocation) with Newton.

The periodic orbit θ(τ) of a driven oscillator θ̈ = f(τ, θ, θ̇; ω) in the
drive phase τ = ωt is represented by its values θ_j at n equispaced phases
τ_j = 2πj/n (n even), i.e. by its band-limited trigonometric interpolant
(harmonics 0..n/2).  Collocating the equation of motion at the τ_j gives n
equations

    R(θ) = D₂ θ − f(τ, θ, ω D₁ θ; ω) / ω² = 0,

solved by Newton with the dense Jacobian ``D₂ − diag(∂f/∂θ)/ω² −
diag(∂f/∂θ̇)/ω · D₁``.  D₁ and D₂ are the Fourier spectral differentiation
matrices of Trefethen, *Spectral Methods in MATLAB* (SIAM 2000), ch. 3
(the band-limited interpolant, half weight on the Nyquist mode).  The
resolution is doubled (64 → 512 points) until the harmonics above n/4 carry
less than the Newton tolerance: for a smooth spring the coefficients decay
fast and 64 points suffice.

The Floquet monodromy is the state-transition matrix of the variational
equation x' = A(τ) x along the converged orbit over one period, integrated
with the 4-stage Gauss–Legendre collocation method (order 8; Hairer, Nørsett
& Wanner, *Solving ODEs I*, §II.7).  The equation is linear, so the step
propagators of all steps are independent linear solves, done at once as a
batch, and then multiplied.  The work integrals use the periodic trapezoid
rule on the interpolant (spectrally accurate for periodic integrands).
Everything is numpy over arrays: no Python call per time step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from flexure._errors import DesignError
from flexure.dynamics._options import IntegrationOptions
from flexure.fem import ConvergenceError

__all__ = ["FourierOrbit", "HarmonicBalance", "UnresolvedOrbit", "harmonic_balance",
           "harmonic_monodromy", "harmonic_works"]

TWO_PI = 2.0 * math.pi
#: Collocation points of the first and of the finest resolution.
FIRST_POINTS, MAX_POINTS = 64, 512
#: Gauss–Legendre steps per period of the monodromy integration.
MONODROMY_STEPS = 128


class VectorOscillator(Protocol):
    """The vectorised part of an eq. (1) / eq. (4) oscillator (see StrokeOscillator)."""

    kind: str

    def partials_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                       v: NDArray[np.float64], omega: float
                       ) -> tuple[NDArray[np.float64], ...]: ...

    def powers_array(self, tau: NDArray[np.float64], th: NDArray[np.float64],
                     v: NDArray[np.float64], omega: float
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...


class UnresolvedOrbit(ConvergenceError):
    """Newton converged but :data:`MAX_POINTS` points do not resolve the orbit (rough spring)."""


@lru_cache(maxsize=8)
def _fourier_matrices(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Spectral first and second derivative matrices (n, n) on τ_j = 2πj/n, n even.

    Trefethen (2000), ch. 3: D₁[i, k] = ½ (−1)^(i−k) cot((i−k)h/2) (0 on the
    diagonal), D₂[i, k] = −½ (−1)^(i−k) / sin²((i−k)h/2), diagonal −π²/(3h²) − 1/6.
    """
    h = TWO_PI / n
    j = np.arange(1, n)
    sign = np.where(j % 2 == 0, 1.0, -1.0)
    col1 = np.concatenate(([0.0], 0.5 * sign / np.tan(j * h / 2.0)))
    col2 = np.concatenate(([-math.pi**2 / (3.0 * h * h) - 1.0 / 6.0],
                           -0.5 * sign / np.sin(j * h / 2.0) ** 2))
    idx = (np.arange(n)[:, None] - np.arange(n)[None, :]) % n
    d1, d2 = col1[idx], col2[idx]
    d1.setflags(write=False)
    d2.setflags(write=False)
    return d1, d2


@dataclass(frozen=True, eq=False)
class FourierOrbit:
    """A periodic orbit θ(τ) as the trigonometric interpolant of n samples.

    Attributes
    ----------
    omega : float
        Drive angular frequency in rad/s (θ̇ = ω dθ/dτ).
    samples : ndarray, shape (n,)
        θ in rad at τ_j = 2πj/n.
    """

    omega: float
    samples: NDArray[np.float64]

    @property
    def points(self) -> int:
        """n, the number of collocation points."""
        return int(self.samples.size)

    def coefficients(self) -> NDArray[np.complex128]:
        """Weighted complex harmonics w_k c_k, shape (n/2 + 1,), θ = Re Σ w_k c_k e^{ikτ}."""
        n = self.points
        c = np.fft.rfft(self.samples) / n
        c[1:n // 2] *= 2.0
        c[n // 2] = c[n // 2].real  # the Nyquist mode as cos(nτ/2), as D₁ and D₂ assume
        return c

    def tail(self) -> float:
        """Σ of the harmonic amplitudes (rad) from n/4 up: what n/2 points would miss.

        For a decaying spectrum this overestimates the truncation error at n points.
        """
        c = self.coefficients()
        return float(np.sum(np.abs(c[self.points // 4:])))

    def derivatives(self, tau: NDArray[np.float64] | float, order: int = 2
                    ) -> NDArray[np.float64]:
        """θ and its τ-derivatives up to ``order`` at phases ``tau`` (rad), shape (order+1, m)."""
        t = np.atleast_1d(np.asarray(tau, dtype=float))
        c = self.coefficients()
        k = np.arange(c.size, dtype=float)
        arg = np.outer(t, k)
        cos, sin = np.cos(arg), np.sin(arg)   # real arithmetic: θ = Σ a_k cos kτ + b_k sin kτ
        a, b = c.real, -c.imag
        out = np.empty((order + 1, t.size))
        for p in range(order + 1):
            out[p] = cos @ a + sin @ b
            a, b = k * b, -k * a  # d/dτ (a cos + b sin) = k b cos − k a sin
        return out

    def grid(self, m: int, order: int = 1, shift: float = 0.0) -> NDArray[np.float64]:
        """θ and its τ-derivatives at τ_j = shift + 2πj/m, j < m, by FFT: shape (order+1, m)."""
        n = self.points
        q = n // m + 1                       # evaluate on q·m > n points, keep every q-th
        big = q * m
        c = self.coefficients()
        k = np.arange(c.size)
        spec = np.zeros(big // 2 + 1, dtype=complex)
        out = np.empty((order + 1, m))
        phase = c * np.exp(1j * k * shift)
        for p in range(order + 1):
            spec[:c.size] = phase * (1j * k) ** p
            spec[0] *= 2.0                   # irfft halves nothing at k = 0
            out[p] = np.fft.irfft(spec, big)[::q] * (big / 2.0)
        return out

    def __call__(self, tau: NDArray[np.float64] | float) -> NDArray[np.float64]:
        """(θ rad, θ̇ rad/s) at phase(s) τ: shape (2,) for a scalar, (2, m) for an array."""
        d = self.derivatives(tau, 1)
        d[1] *= self.omega
        return d[:, 0] if np.ndim(tau) == 0 else d

    def resampled(self, n: int) -> FourierOrbit:
        """The same interpolant sampled at n points (a warm start at another resolution)."""
        if n == self.points:
            return self
        if n > self.points:
            return FourierOrbit(self.omega, self.grid(n, 0)[0])
        tau = np.arange(n, dtype=np.float64) * (TWO_PI / n)
        return FourierOrbit(self.omega, self.derivatives(tau, 0)[0])

    @classmethod
    def from_state(cls, x0: NDArray[np.float64], omega: float,
                   n: int = FIRST_POINTS) -> FourierOrbit:
        """One-harmonic orbit θ = θ₀ cos τ + (θ̇₀/ω) sin τ through the state (θ₀, θ̇₀) at τ = 0."""
        tau = np.arange(n, dtype=np.float64) * (TWO_PI / n)
        return cls(omega, float(x0[0]) * np.cos(tau) + float(x0[1]) / omega * np.sin(tau))


@dataclass(frozen=True, eq=False)
class HarmonicBalance:
    """A converged harmonic-balance orbit.

    Attributes
    ----------
    orbit : FourierOrbit
    iterations : int
        Newton iterations over all resolutions.
    residual : float
        max(last Newton correction, spectral tail of :meth:`FourierOrbit.tail`) in rad:
        the estimated error of the orbit, comparable to the shooting residual.
    """

    orbit: FourierOrbit
    iterations: int
    residual: float


def _newton(osc: VectorOscillator, orbit: FourierOrbit, options: IntegrationOptions
            ) -> tuple[FourierOrbit, int, float]:
    """Newton on the collocation equations at fixed resolution; raise if it does not converge."""
    omega = orbit.omega
    n = orbit.points
    d1, d2 = _fourier_matrices(n)
    tau = np.arange(n, dtype=np.float64) * (TWO_PI / n)
    theta = orbit.samples.astype(float, copy=True)
    diag = np.arange(n)
    step = math.inf
    for it in range(1, options.max_newton + 1):
        dth = d1 @ theta
        acc, a_th, a_v = osc.partials_array(tau, theta, omega * dth, omega)
        r = d2 @ theta - acc / omega**2
        jac = d2 - (a_v / omega)[:, None] * d1
        jac[diag, diag] -= a_th / omega**2
        try:
            delta = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            break
        step = float(np.max(np.abs(delta)))
        if not math.isfinite(step):
            break
        if step > 0.5:  # damp large Newton steps (0.5 rad), as the shooting does
            delta *= 0.5 / step
        theta += delta
        if step <= options.newton_tol:
            return FourierOrbit(omega, theta), it, step
    raise ConvergenceError(
        f"{osc.kind}: harmonic balance did not converge at {omega / TWO_PI:.6g} Hz with "
        f"{n} points (last correction {step:.3g} rad, tolerance {options.newton_tol:.3g} rad)")


def harmonic_balance(osc: VectorOscillator, omega: float, options: IntegrationOptions,
                     guess: FourierOrbit) -> HarmonicBalance:
    """Periodic orbit at ω (rad/s) by Fourier collocation and Newton, from the orbit ``guess``.

    Raises
    ------
    fem.ConvergenceError
        Newton failed; :class:`UnresolvedOrbit` (a subclass) if the orbit is not
        resolved to ``options.newton_tol`` with :data:`MAX_POINTS` points (a
        rough spring, e.g. a kink in the torque curve's second derivative where
        a table is extrapolated).  No number is returned.
    """
    n = max(FIRST_POINTS, guess.points)
    orbit = FourierOrbit(omega, guess.resampled(n).samples)
    total, previous = 0, math.inf
    while True:
        try:
            orbit, it, step = _newton(osc, orbit, options)
        except DesignError as exc:  # an iterate left a torque curve's range
            raise ConvergenceError(f"{osc.kind}: harmonic balance left the spring's range "
                                   f"({exc})") from exc
        total += it
        tail = orbit.tail()
        if tail <= options.newton_tol:
            return HarmonicBalance(orbit, total, max(step, tail))
        # the tail's decay per doubling, extrapolated to MAX_POINTS: stop early if it
        # will not get there (an algebraically decaying spectrum of a rough spring)
        rate = previous / tail if tail > 0.0 else math.inf
        doublings = math.log2(MAX_POINTS / orbit.points)
        hopeless = rate <= 1.0 or tail / rate**doublings > options.newton_tol
        previous = tail
        if orbit.points >= MAX_POINTS or (math.isfinite(rate) and hopeless):
            raise UnresolvedOrbit(
                f"{osc.kind}: harmonic balance not resolved at {omega / TWO_PI:.6g} Hz with "
                f"{orbit.points} points (harmonics above n/4 carry {tail:.3g} rad, tolerance "
                f"{options.newton_tol:.3g} rad)")
        orbit = orbit.resampled(2 * orbit.points)


@lru_cache(maxsize=4)
def _gauss_legendre(stages: int) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                          NDArray[np.float64]]:
    """Nodes c (s,), matrix a (s, s) and weights b (s,) of s-stage Gauss–Legendre collocation."""
    x, w = np.polynomial.legendre.leggauss(stages)
    c, b = (x + 1.0) / 2.0, w / 2.0
    powers = np.arange(stages)
    vander = c[:, None] ** powers[None, :]                         # V[i, m] = c_i^m
    integral = c[:, None] ** (powers + 1) / (powers + 1)           # ∫₀^{c_i} t^m dt
    a = integral @ np.linalg.inv(vander)                           # ∫₀^{c_i} l_j(t) dt
    return c, a, b


def harmonic_monodromy(osc: VectorOscillator, orbit: FourierOrbit,
                       steps: int = MONODROMY_STEPS) -> NDArray[np.float64]:
    """Monodromy (2, 2) of the state (θ rad, θ̇ rad/s) over one period along ``orbit``.

    The variational equation of x̂ = (θ, θ̇/ω) in τ, x̂' = Â(τ) x̂ with
    Â = [[0, 1], [∂f/∂θ / ω², ∂f/∂θ̇ / ω]], is integrated with ``steps``
    steps of 4-stage Gauss–Legendre collocation (each step's propagator
    I + h Σ bᵢ Kᵢ from one linear solve for the stage slopes), and mapped
    back with diag(1, ω).
    """
    omega = orbit.omega
    c, a, b = _gauss_legendre(4)
    s = c.size
    h = TWO_PI / steps
    tau = ((np.arange(steps)[:, None] + c[None, :]) * h).ravel()     # (steps·s,)
    d = np.stack([orbit.grid(steps, 1, shift=ci * h) for ci in c], axis=2).reshape(2, -1)
    _, a_th, a_v = osc.partials_array(tau, d[0], omega * d[1], omega)
    amat = np.zeros((steps, s, 2, 2))
    amat[..., 0, 1] = 1.0
    amat[..., 1, 0] = (a_th / omega**2).reshape(steps, s)
    amat[..., 1, 1] = (a_v / omega).reshape(steps, s)
    # stage equations K_i = Â_i (x + h Σ_j a_ij K_j) for x = e_1, e_2: G K = Â
    g = np.zeros((steps, s, 2, s, 2))
    g[:, :, :, :, :] = -h * a[None, :, None, :, None] * amat[:, :, :, None, :]
    idx = np.arange(s)
    g[:, idx, :, idx, :] += np.eye(2)
    k = np.linalg.solve(g.reshape(steps, 2 * s, 2 * s), amat.reshape(steps, 2 * s, 2))
    prop = np.eye(2) + h * np.einsum("i,mixy->mxy", b, k.reshape(steps, s, 2, 2))
    while prop.shape[0] > 1:  # ordered product Φ_{m-1} ··· Φ_0, pairwise
        if prop.shape[0] % 2:
            prop = np.concatenate((prop, np.eye(2)[None]), axis=0)
        prop = prop[1::2] @ prop[0::2]
    phi = prop[0]
    scale = np.array([1.0, omega])
    return np.asarray(phi * scale[:, None] / scale[None, :], dtype=np.float64)


def harmonic_works(osc: VectorOscillator, orbit: FourierOrbit) -> tuple[float, float]:
    """(input work, dissipated work) over one period in J, periodic trapezoid rule on 4n points."""
    omega = orbit.omega
    m = 4 * orbit.points
    tau = np.arange(m, dtype=np.float64) * (TWO_PI / m)
    d = orbit.grid(m, 1)
    p_in, p_d = osc.powers_array(tau, d[0], omega * d[1], omega)
    period = TWO_PI / omega
    return float(np.mean(p_in)) * period, float(np.mean(p_d)) * period
