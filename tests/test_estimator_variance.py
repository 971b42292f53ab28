"""Variance of the naive and paired estimators as eps -> 0 (thm:variance-scaling-naive-estimator,
prop:unbiased-variance-psi-tilde): exact moments by quadrature (numerics.estimators.estimator_moments)
against the leading constant pi rho(b_s)/(2|K|^3 eps) and the first-order expansion derived below.
"""

from __future__ import annotations

import math

import pytest

import numerics
from numerics.estimators import estimator_moments, paired_bounds

#: eps Var[psi](eps) at eps = 1e-8 vs pi rho(b_s)/(2|K|^3) (eq. variance_scaling): the O(1) remainder
#: shifts it by |R| eps / A ~ 1e-7 (log eps more at a kink); 1e-5 is 100x that.
VAR_ASYMPTOTIC_RTOL = 1e-5
#: Var[psi](1e-8)/Var[psi](1e-3) vs 1e5: to first order the ratio is 1e5 (1 - R(K) 1e-3 / A); 5e-2 allows |R|/A <= 50.
VAR_RATIO_RTOL = 5e-2
#: Var[psi~](1e-8)/Var[psi~](1e-3): bounded (paired) vs 1e5 (naive); the O(eps) change measures <= 0.11.
PAIRED_RATIO_TOL = 0.25
#: Var[psi~](eps) - Var[psi~](0) vs its first-order term (derived in the test); remainder is O(eps)
#: relative (7e-2 at eps = 1e-3, 7e-3 at 1e-4 on D1-D4), so 5e-2 at eps = 1e-4.
FIRST_ORDER_RTOL = 5e-2

# ------------------------------------------------------------------ variance as eps -> 0
OFF_CENTRE = [("D1", 0.9), ("D2", 0.93), ("D3", 1.1), ("D4", 0.95), ("D2", 1.3), ("D3", 0.7)]


@pytest.mark.parametrize("name, bs", OFF_CENTRE)
def test_naive_variance_grows_like_one_over_eps(name, bs):
    rho = numerics.paper_density(name)
    K = -1.0 / bs
    A = math.pi * float(rho.pdf(bs)) / (2.0 * abs(K) ** 3)
    v8 = estimator_moments("naive", rho, K, 1e-8).variance
    v3 = estimator_moments("naive", rho, K, 1e-3).variance
    assert 1e-8 * v8 == pytest.approx(A, rel=VAR_ASYMPTOTIC_RTOL)
    assert v8 / v3 == pytest.approx(1e5, rel=VAR_RATIO_RTOL)


@pytest.mark.parametrize("name, bs", OFF_CENTRE)
def test_paired_variance_bounded_as_eps_to_zero(name, bs):
    rho = numerics.paper_density(name)
    K = -1.0 / bs
    p8 = estimator_moments("paired", rho, K, 1e-8)
    p3 = estimator_moments("paired", rho, K, 1e-3)
    assert abs(p8.variance / p3.variance - 1.0) <= PAIRED_RATIO_TOL
    # first order: psi~_eps = psi~_0 K^2 s^2/(K^2 s^2 + eps^2), so with c = psi~_0(b_s) = 1/K - rho'/(rho K^2)
    # and m = E[psi~_0]:  Var(eps) - Var(0) = -(pi eps rho(b_s)/|K|) (3/2 c^2 - 2 m c) + o(eps)
    eps = 1e-4
    p4 = estimator_moments("paired", rho, K, eps)
    r0, r1 = float(rho.pdf(bs)), float(rho.dpdf(bs))
    c = 1.0 / K - r1 / (r0 * K * K)
    pred = -(math.pi * eps * r0 / abs(K)) * (1.5 * c * c - 2.0 * p8.mean * c)
    assert (p4.variance - p8.variance) == pytest.approx(pred, rel=FIRST_ORDER_RTOL)


@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4"])
def test_variance_contrast_at_k_star(name):
    """At K* (numerics.k_star): Var[psi] ~ pi rho/(2|K|^3 eps) while Var[psi~] stays put (eps 1e-3 -> 1e-8)."""
    rho = numerics.paper_density(name)
    K = numerics.k_star(rho).k_star
    bs = -1.0 / K
    A = math.pi * float(rho.pdf(bs)) / (2.0 * abs(K) ** 3)
    v8, v3 = (estimator_moments("naive", rho, K, e).variance for e in (1e-8, 1e-3))
    p8, p3 = (estimator_moments("paired", rho, K, e).variance for e in (1e-8, 1e-3))
    assert 1e-8 * v8 == pytest.approx(A, rel=VAR_ASYMPTOTIC_RTOL)
    assert v8 / v3 == pytest.approx(1e5, rel=VAR_RATIO_RTOL)
    assert abs(p8 / p3 - 1.0) <= PAIRED_RATIO_TOL
    assert p8 <= paired_bounds(rho, K).sigma2_bound
