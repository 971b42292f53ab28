"""Quadrature accuracy of numerics.estimators.moments where its panel layout matters (mutation survivors, issue 17).

A singular Beta endpoint (graded panels), a narrow law far from the pole (the panel-width cap) and a
steep gain (grading down to the peak width eps/|K|): closed forms or scipy.integrate.quad as references.
"""

from __future__ import annotations

import numpy as np
import pytest

import numerics


def _psi(b, k, eps):
    """psi(B; K, eps) = B(1+BK)/((1+BK)^2 + eps^2) of section 4.1, written out."""
    u = 1.0 + b * k
    return b * u / (u * u + eps * eps)


def test_moments_grade_toward_a_singular_endpoint():
    """Beta(3/2, 2) and Beta(2, 3/2): rho ~ sqrt at one end; the panels graded toward it give E psi to
    ~1e-15 (without the grading the same rule is off by ~1e-6).  Reference: scipy.integrate.quad split at b_s."""
    import warnings

    import scipy.integrate

    from numerics.estimators import estimator_moments

    K, eps = -1.0 / 1.2, 0.1
    for a_, b_ in ((1.5, 2.0), (2.0, 1.5)):
        rho = numerics.beta(a_, b_, 0.5, 1.5)
        f = lambda b: float(_psi(b, K, eps) * rho.pdf(np.array([b]))[0])  # noqa: E731
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref = sum(scipy.integrate.quad(f, lo, hi, limit=500, epsabs=1e-15, epsrel=1e-14)[0] for lo, hi in ((0.5, 1.2), (1.2, 1.5)))
        assert estimator_moments("naive", rho, K, eps).mean == pytest.approx(ref, rel=1e-12)


def test_moments_of_a_narrow_law_far_from_the_pole():
    """N(1.3, 0.02^2) on [1/2, 3/2], pole at 1: the panels are capped at 1/16 of the support, so the narrow
    peak is resolved (moments module docstring).  Reference: scipy.integrate.quad with the peak as a break."""
    import warnings

    import scipy.integrate

    from numerics.estimators import estimator_moments

    rho, K, eps = numerics.truncated_normal(1.3, 0.02, 0.5, 1.5), -1.0, 1e-2
    f = lambda b: float(_psi(b, K, eps) * rho.pdf(np.array([b]))[0])  # noqa: E731
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = scipy.integrate.quad(f, 1.1, 1.5, points=[1.3], limit=500, epsabs=1e-15, epsrel=1e-14)[0]
    assert estimator_moments("naive", rho, K, eps).mean == pytest.approx(ref, rel=1e-11)


def test_naive_moments_at_a_steep_gain_closed_form():
    """U[0.05, 0.15], K = -10, eps = 1e-6: with u = 1 + BK the moments are elementary integrals in u,
    E psi = [u - e atan(u/e) - log(u^2+e^2)/2] / (w K^2), E psi^2 = [G4 - 2 G3 + G2] / (w K^3)
    (G_k an antiderivative of u^k/(u^2+e^2)^2); the grading must reach the peak width eps/|K| = 1e-7."""
    from numerics.estimators import estimator_moments

    lo, hi, K, e = 0.05, 0.15, -10.0, 1e-6
    u1, u2 = 1.0 + lo * K, 1.0 + hi * K
    F = lambda u: u - e * np.arctan(u / e) - 0.5 * np.log(u * u + e * e)  # noqa: E731
    H = lambda u: ((u - 1.5 * e * np.arctan(u / e) + e * e * u / (2 * (u * u + e * e)))  # noqa: E731
                   - 2.0 * (0.5 * np.log(u * u + e * e) + e * e / (2 * (u * u + e * e)))
                   + (np.arctan(u / e) / (2 * e) - u / (2 * (u * u + e * e))))
    m = estimator_moments("naive", numerics.uniform(lo, hi), K, e)
    assert m.mean == pytest.approx((F(u2) - F(u1)) / ((hi - lo) * K * K), rel=1e-12)
    assert m.second_moment == pytest.approx((H(u2) - H(u1)) / ((hi - lo) * K**3), rel=1e-12)


def test_paired_moments_break_at_the_reflected_kink():
    """D4 (kink at 1), pole at 0.9: psi~ involves rho(2 b_s - B), kinked at B = 0.8; the panels break there.
    Reference: scipy.integrate.quad of psi~ rho with the kink, its reflection and the pole as breaks."""
    import warnings

    import scipy.integrate

    from numerics.estimators import estimator_moments, paired_psi

    rho, K, eps = numerics.paper_density("D4"), -1.0 / 0.9, 1e-2
    f = lambda b: float(paired_psi(np.array([b]), K, eps, rho)[0] * rho.pdf(np.array([b]))[0])  # noqa: E731
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = scipy.integrate.quad(f, 0.5, 1.5, points=[0.8, -1.0 / K, 1.0, 1.3], limit=500, epsabs=1e-15, epsrel=1e-14)[0]
    assert estimator_moments("paired", rho, K, eps).mean == pytest.approx(ref, rel=1e-11)
