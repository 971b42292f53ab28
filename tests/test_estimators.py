"""Gradient estimators of section 4: psi, the pairing estimator psi~, the plug-in psi~_{rho_hat,R}.

References: numerics.grad (the lead's parity-shell PV engine, a different integrand and method),
scipy.integrate.quad, literal transcriptions of the definitions written here, mpmath at 40 digits,
the asymptotics of thm:variance-scaling-naive-estimator, and Monte Carlo with seeded streams.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
import scipy.integrate
from hypothesis import given
from hypothesis import strategies as st
from strategies import channels, inside_gains, outside_gains

import numerics
from numerics.estimators import (
    estimator_moments,
    naive_psi,
    paired_bounds,
    paired_psi,
    pairing_weight,
    pairing_zone,
    plugin_paired_psi,
    sup_paired_variance,
    weight_discrepancy,
)
from numerics.streams import ClosedLoopStream, DirectStream

#: E[psi~] by quadrature vs numerics.grad: the brief's 1e-10 (relative to max(1, |grad|)).
GRAD_TOL = 1e-10
#: graded Gauss-Legendre vs scipy quad (requested 1e-13) for eps >= 1e-3.
SCIPY_TOL = 1e-10
#: s-form vs the literal definition: the literal form's cancellation costs <= u |b| /(K s)^2 ~ 1e-12 for |s| >= 1e-2.
LITERAL_TOL = 1e-10
#: Delta(2 b_s - b) = -Delta(b): exact antisymmetry up to re-rounding s = b - b_s (a few ulp).
ODD_TOL = 1e-13
#: |psi~| <= M_S(K): the sup/min behind M_S are refined to ~1e-12; slack for that.
BOUND_RTOL = 1e-9
#: s-form vs 40-digit mpmath at eps = 1e-8, |s| <= 1e-7: the float pole -1/K is off by ~1e-16, and
#: psi~ varies on the scale eps, so ~1e-16/eps = 1e-8 is the float floor.
NEAR_POLE_TOL = 1e-6
#: Monte Carlo means: |mean_hat - mean| <= 5 sd / sqrt(n) (two-sided p ~ 6e-7), sd from quadrature.
MC_N_SD = 5.0
#: paired_bounds vs numerics.sigma_star_sq_bound (grid-only sup/min, 2001 points): grid error.
SIGMA_CROSS_RTOL = 1e-6

eps_st = st.floats(-8.0, 0.0).map(lambda x: 10.0**x)


@st.composite
def channel_and_gain(draw, where=("inside", "outside")):
    rho = draw(channels())
    w = draw(st.sampled_from(where))
    K = draw(inside_gains(rho, margin=0.02)) if w == "inside" else draw(outside_gains(rho))
    return rho, K


def _perturbed(rho, amp=0.3, freq=7.0):
    """A positive, non-symmetric 'estimate' rho_hat (not normalized: the weights do not care)."""
    return lambda b: rho.pdf(b) * (1.0 + amp * np.sin(freq * np.asarray(b) + 1.0))


def _literal_paired(B, K, eps, rho):
    """def:symmetric-pairing-estimator transcribed literally (psi at B and at 2 b_s - B)."""
    bs = -1.0 / K
    d = min(bs - rho.lo, rho.hi - bs)
    psi = lambda b: b * (1 + b * K) / ((1 + b * K) ** 2 + eps**2)
    Bb = 2 * bs - B
    rB, rBb = rho.pdf(B), rho.pdf(Bb)
    with np.errstate(invalid="ignore"):  # 0/0 where rho(B) = rho(B_bar) = 0 (a null set; excluded below)
        paired = (rB * psi(B) + rBb * psi(Bb)) / (rB + rBb)
    paired = np.where(rB + rBb > 0, paired, psi(B))
    return np.where(np.abs(B - bs) <= d, paired, psi(B))


# ------------------------------------------------------------------ unbiasedness
@given(channel_and_gain(), eps_st)
def test_paired_mean_equals_grad(cg, eps):
    rho, K = cg
    g = float(numerics.grad(rho, K, eps))
    paired = estimator_moments("paired", rho, K, eps)
    naive = estimator_moments("naive", rho, K, eps)
    tol = GRAD_TOL * max(1.0, abs(g))
    assert abs(paired.mean - g) <= tol, f"{rho.name}, K={K}, eps={eps}: E[psi~]={paired.mean!r}, grad={g!r}"
    assert abs(naive.mean - g) <= tol, f"{rho.name}, K={K}, eps={eps}: E[psi]={naive.mean!r}, grad={g!r}"


@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4"])
@pytest.mark.parametrize("bs, eps", [(0.93, 1e-3), (1.2, 1e-2), (1.7, 1e-3), (0.6, 0.3)])
def test_moments_match_scipy_quad(name, bs, eps):
    """E[psi], E[psi^2] by an independent adaptive quadrature (eps >= 1e-3 so QUADPACK is reliable)."""
    rho = numerics.paper_density(name)
    K = -1.0 / bs
    pts = sorted({rho.lo, rho.hi, *rho.kinks, *([bs] if rho.lo < bs < rho.hi else [])})
    psi = lambda b: b * (1 + b * K) / ((1 + b * K) ** 2 + eps**2)

    def quad(f):
        tot = 0.0
        for a, b in zip(pts[:-1], pts[1:]):
            tot += scipy.integrate.quad(lambda x: f(x) * float(rho.pdf(np.array(x))), a, b,
                                        epsabs=1e-13, epsrel=1e-13, limit=500)[0]
        return tot

    m = estimator_moments("naive", rho, K, eps)
    mean, second = quad(psi), quad(lambda x: psi(x) ** 2)
    assert abs(m.mean - mean) <= SCIPY_TOL * max(1.0, abs(mean))
    assert abs(m.second_moment - second) <= SCIPY_TOL * max(1.0, second)
    assert m.error_estimate <= SCIPY_TOL


@given(channel_and_gain(), st.floats(0.02, 1.0), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_paired_equals_literal_definition(cg, eps, us):
    rho, K = cg
    B = rho.lo + np.asarray(us) * (rho.hi - rho.lo)
    bs = -1.0 / K
    if rho.lo < bs < rho.hi:
        B = np.where(np.abs(B - bs) < 1e-2, bs + 1e-2, B)  # keep |s| >= 1e-2 (the literal form's range)
        B = np.clip(B, rho.lo, rho.hi)
    want = _literal_paired(B, K, eps, rho)
    got = paired_psi(B, K, eps, rho)
    assert np.max(np.abs(got - want)) <= LITERAL_TOL * max(1.0, np.max(np.abs(want)))
    if not rho.lo < bs < rho.hi:
        assert np.array_equal(got, naive_psi(B, K, eps)) or np.allclose(got, naive_psi(B, K, eps), rtol=1e-14)


def test_paired_stable_near_pole_vs_mpmath():
    """At eps = 1e-8 and |s| <= 1e-7 the s-form matches a 40-digit evaluation of the definition;
    the literal float formula (two O(1/eps) terms cancelling) is off by O(1) there."""
    rho = numerics.paper_density("D2")
    K, eps = -1.0 / 0.93, 1e-8
    s = np.array([1e-9, -3e-9, 1e-8, -2.5e-8, 7e-8, 1e-7, 3e-10])
    B = -1.0 / K + s

    def ref(b):
        with mpmath.workdps(40):
            k, e, x = mpmath.mpf(K), mpmath.mpf(eps), mpmath.mpf(float(b))
            bs = -1 / k
            rho_mp = lambda y: 6 * (y - mpmath.mpf("0.5")) * (mpmath.mpf("1.5") - y)
            psi = lambda y: y * (1 + y * k) / ((1 + y * k) ** 2 + e**2)
            xb = 2 * bs - x
            return float((rho_mp(x) * psi(x) + rho_mp(xb) * psi(xb)) / (rho_mp(x) + rho_mp(xb)))

    want = np.array([ref(b) for b in B])
    got = paired_psi(B, K, eps, rho)
    assert np.max(np.abs(got - want)) <= NEAR_POLE_TOL
    literal = _literal_paired(B, K, eps, rho)
    assert np.max(np.abs(literal - want)) > 1e3 * NEAR_POLE_TOL  # why the s-form is used


@given(channel_and_gain(where=("inside",)), eps_st, st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_paired_matches_closed_form_tildepsi_s(cg, eps, us):
    """eq. (tildepsi_s): K s [h(b_s+s) - h(b_s-s)] / ((K^2 s^2 + eps^2)(rho(b_s+s) + rho(b_s-s)))."""
    rho, K = cg
    bs, d, _ = (float(v) for v in pairing_zone(K, rho))
    # stay 1e-12 inside S_K: at |s| = delta_K exactly, whether B is paired depends on the rounding of
    # b_sing = -1/K (the two edge distances differ by an ulp when the pole is at the centre) -- a null set
    s = (2.0 * np.asarray(us) - 1.0) * d * (1.0 - 1e-12)
    s = np.where(np.abs(s) < 1e-6 * d, 1e-6 * d, s)
    h = lambda b: b * rho.pdf(np.clip(b, rho.lo, rho.hi))
    rp, rm = rho.pdf(np.clip(bs + s, rho.lo, rho.hi)), rho.pdf(np.clip(bs - s, rho.lo, rho.hi))
    ok = (rp + rm) > 0
    want = K * s * (h(bs + s) - h(bs - s)) / ((K * K * s * s + eps**2) * (rp + rm))
    got = paired_psi(np.clip(bs + s, rho.lo, rho.hi), K, eps, rho)
    # the h-difference cancels: absolute error ~ u |K s| h / ((K s)^2 + eps^2) / rho <= u/(|K s| rho)
    scale = 1e-15 / (np.abs(K * s) * np.maximum(rp + rm, 1e-300)) + 1e-12
    assert np.all(np.abs(got - want)[ok] <= 100 * scale[ok])


# ------------------------------------------------------------------ parity and bias (section 4.5)
@given(channel_and_gain(where=("inside",)), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30))
def test_weight_discrepancy_is_odd(cg, us):
    rho, K = cg
    rho_hat = _perturbed(rho)
    bs, d, _ = (float(v) for v in pairing_zone(K, rho))
    s = np.asarray(us) * d
    dp = weight_discrepancy(bs + s, K, rho, rho_hat)
    dm = weight_discrepancy(bs - s, K, rho, rho_hat)
    assert np.all(np.abs(dp + dm) <= ODD_TOL), f"{rho.name}, K={K}: max |Delta(b)+Delta(b_bar)| = {np.max(np.abs(dp + dm)):.2e}"
    # Delta is w_rho_hat - w_rho (section 4.5), each computed separately here
    direct = pairing_weight(bs + s, K, rho_hat) - pairing_weight(bs + s, K, rho)
    pos = (rho.pdf(bs + s) + rho.pdf(np.clip(bs - s, rho.lo, rho.hi))) > 0
    assert np.allclose(dp[pos], direct[pos], rtol=0, atol=ODD_TOL)
    # w(b) + w(b_bar) = 1
    w = pairing_weight(bs + s, K, rho_hat) + pairing_weight(bs - s, K, rho_hat)
    assert np.allclose(w, 1.0, rtol=0, atol=ODD_TOL)


@pytest.mark.parametrize("name, bs, R, eps", [("D2", 0.93, 0.2, 1e-2), ("D3", 1.1, 0.15, 1e-3), ("D1", 0.8, 0.3, 3e-2)])
def test_plugin_bias_is_the_odd_part_integral(name, bs, R, eps):
    """Bias of psi~_{rho_hat,R} = int_{-R}^{R} Delta psi_o rho~ ds (proof of prop:uniform-bias-bound):
    only the odd part psi_o = -s/(K^2 s^2 + eps^2) survives, the even part integrates to zero."""
    rho = numerics.paper_density(name)
    K = -1.0 / bs
    rho_hat = _perturbed(rho)
    bias = estimator_moments("plugin", rho, K, eps, rho_hat=rho_hat, R=R).mean - float(numerics.grad(rho, K, eps))

    def delta(s):
        return float(weight_discrepancy(np.array(bs + s), K, rho, rho_hat))

    rt = lambda s: float(rho.pdf(np.array(bs + s)) + rho.pdf(np.array(bs - s)))
    odd = lambda s: delta(s) * (-s / (K * K * s * s + eps * eps)) * rt(s)
    even = lambda s: delta(s) * (K * s * s / (K * K * s * s + eps * eps)) * rt(s)
    q = lambda f: sum(scipy.integrate.quad(f, a, b, epsabs=1e-13, epsrel=1e-12, limit=400)[0] for a, b in [(-R, 0), (0, R)])
    assert abs(q(even)) <= 1e-12
    assert bias == pytest.approx(q(odd), rel=1e-8, abs=1e-11)
    assert abs(bias) > 1e-4  # a real bias, so the check is not 0 == 0


# ------------------------------------------------------------------ bounds (prop 4.2)
@given(channel_and_gain(where=("inside",)), eps_st)
def test_paired_bounded_by_M_S_on_S_K(cg, eps):
    rho, K = cg
    bs, d, _ = (float(v) for v in pairing_zone(K, rho))
    s = np.concatenate([np.linspace(-d, d, 4001), np.geomspace(1e-12, d, 400), -np.geomspace(1e-12, d, 400)])
    vals = np.abs(paired_psi(np.clip(bs + s, rho.lo, rho.hi), K, eps, rho))
    for over in ("support", "S_K"):
        pb = paired_bounds(rho, K, h_prime_over=over)
        assert np.max(vals) <= pb.M_S * (1.0 + BOUND_RTOL), f"{rho.name}, K={K}, eps={eps}, over={over}"
    # the sup over S_K is a sup over a subset: never larger (up to the rounding of the two searches)
    assert paired_bounds(rho, K, "S_K").M_S <= paired_bounds(rho, K, "support").M_S * (1.0 + 1e-13)


@given(channel_and_gain(), eps_st)
def test_paired_variance_below_sigma2_bound(cg, eps):
    rho, K = cg
    pb = paired_bounds(rho, K)
    var = estimator_moments("paired", rho, K, eps).variance
    assert var <= pb.sigma2_bound * (1.0 + BOUND_RTOL)
    if pb.case == 1 and math.isfinite(pb.sigma2_bound):
        lead = float(np.asarray(numerics.sigma_star_sq_bound(rho, K)).ravel()[0])
        assert lead == pytest.approx(pb.sigma2_bound, rel=SIGMA_CROSS_RTOL)


def test_paired_bounds_known_values():
    """D1 at K = -1 (pole at the centre): h' = rho = 1, rho_min = 1, M_S = 1, A_K empty."""
    pb = paired_bounds(numerics.paper_density("D1"), -1.0)
    assert (pb.M_S, pb.rho_min, pb.delta_K, pb.prob_S, pb.sup_A) == (1.0, 1.0, 0.5, 1.0, 0.0)
    # D4, pole at 0.9: delta = 0.4, rho_min at s = 0.4: (rho(0.5)+rho(1.3))/2 = 0.4; sup|h'| = 6 at the apex
    pb4 = paired_bounds(numerics.paper_density("D4"), -1.0 / 0.9)
    assert pb4.rho_min == pytest.approx(0.4, rel=1e-12)
    assert pb4.h_prime_sup == pytest.approx(6.0, rel=1e-9)
    assert pb4.sup_A == pytest.approx(1.3 / (0.4 / 0.9), rel=1e-12)
    out = paired_bounds(numerics.paper_density("D1"), 0.5)
    assert out.case == 2 and out.sigma2_bound == pytest.approx((1.5 / 1.75) ** 2, rel=1e-14)


# ------------------------------------------------------------------ Monte Carlo with streams
@pytest.mark.parametrize("source", ["direct", "closed_loop"])
@pytest.mark.parametrize("kind, eps", [("paired", 1e-3), ("naive", 1e-2), ("plugin", 1e-3)])
def test_monte_carlo_mean(source, kind, eps):
    rho = numerics.paper_density("D3")
    K, n, seeds = -1.0 / 0.93, 50_000, 4
    rho_hat, R = _perturbed(rho, amp=0.1), 0.1
    stream = DirectStream(rho, 2024, n_seeds=seeds) if source == "direct" else ClosedLoopStream(rho, 1.2, K, 2024, n_seeds=seeds)
    stream.set_gain(K)
    B = stream.draw(n)
    if kind == "paired":
        est = paired_psi(B, K, eps, rho)
    elif kind == "naive":
        est = naive_psi(B, K, eps, support=rho)
    else:
        est = plugin_paired_psi(B, K, eps, rho_hat, R, support=rho, tau=0.4)
    m = estimator_moments(kind, rho, K, eps, rho_hat=rho_hat, R=R)
    tol = MC_N_SD * math.sqrt(m.variance / n)
    assert np.all(np.abs(est.mean(axis=1) - m.mean) <= tol), (est.mean(axis=1), m.mean, tol)
    assert stream.samples_used == n


# ------------------------------------------------------------------ conventions, vectorization
def test_plugin_with_true_density_is_the_paired_estimator():
    rho = numerics.paper_density("D2")
    B = rho.sample(np.random.default_rng(1), 2000)
    for bs in (0.8, 1.0, 1.2):
        K = -1.0 / bs
        d = min(bs - rho.lo, rho.hi - bs)
        ref = paired_psi(B, K, 1e-4, rho)
        assert np.array_equal(plugin_paired_psi(B, K, 1e-4, rho.pdf, d, rho), ref)
        assert np.array_equal(plugin_paired_psi(B, K, 1e-4, rho, 5.0, (rho.lo, rho.hi)), ref)  # R > delta_K -> delta_K
    # pole outside: no pairing at all
    for K in (0.4, -1.0 / 1.7, -1.0 / 0.3):
        assert np.array_equal(plugin_paired_psi(B, K, 1e-3, rho, 0.1, rho), paired_psi(B, K, 1e-3, rho))
        assert np.allclose(paired_psi(B, K, 1e-3, rho), naive_psi(B, K, 1e-3), rtol=1e-13, atol=0)
    # a smaller R pairs less: the samples outside S_K(R) are plain psi
    K, R = -1.0 / 0.9, 0.05
    got = plugin_paired_psi(B, K, 1e-4, rho, R, rho)
    far = np.abs(B - 0.9) > R
    assert np.allclose(got[far], naive_psi(B[far], K, 1e-4), rtol=1e-12, atol=0)


def test_zero_density_denominator_convention():
    """D2 vanishes at both ends: with the pole at the centre, rho(B) + rho(B_bar) = 0 at B = b_min, b_max."""
    rho = numerics.paper_density("D2")
    K = -1.0
    B = np.array([0.5, 1.5])
    assert np.allclose(paired_psi(B, K, 1e-3, rho), naive_psi(B, K, 1e-3), rtol=1e-14)
    # pole at 0.9: S_K = [0.5, 1.3]; at B = 1.3 the partner is b_min where rho = 0 -> psi(B)
    K = -1.0 / 0.9
    assert paired_psi(np.array([1.3]), K, 1e-3, rho) == pytest.approx(naive_psi(1.3, K, 1e-3), rel=1e-12)
    assert pairing_weight(np.array([0.5, 1.5]), -1.0, rho).tolist() == [1.0, 1.0]


def test_vectorized_over_gains_and_seeds():
    rho = numerics.paper_density("D4")
    B = DirectStream(rho, 5, n_seeds=5).draw(300)
    K = np.array([-1.0 / 0.7, -1.0, -1.0 / 1.2, 0.3, -1.0 / 1.6])[:, None]
    for f in (lambda b, k: paired_psi(b, k, 1e-5, rho), lambda b, k: naive_psi(b, k, 1e-5),
              lambda b, k: plugin_paired_psi(b, k, 1e-5, _perturbed(rho), 0.1, rho)):
        full = f(B, K)
        assert full.shape == B.shape
        for i in range(B.shape[0]):
            assert np.array_equal(full[i], f(B[i], float(K[i, 0])))
    ks = K.ravel()
    mv = estimator_moments("paired", rho, ks, 1e-6)
    for i, k in enumerate(ks):
        ms = estimator_moments("paired", rho, float(k), 1e-6)
        assert mv.mean[i] == pytest.approx(ms.mean, rel=1e-13, abs=1e-14)
        assert mv.variance[i] == pytest.approx(ms.variance, rel=1e-12, abs=1e-14)


@pytest.mark.parametrize("kind", ["paired", "plugin"])
def test_sup_paired_variance_is_the_grid_max(kind):
    """The sup helper returns max_K Var over linspace(K* - delta, K* + delta, n) and its argmax, bit for bit."""
    rho = numerics.paper_density("D2")
    ks, delta, eps, n = numerics.k_star(rho).k_star, 0.14, 1e-3, 9
    kw = {} if kind == "paired" else {"rho_hat": rho, "R": 0.1, "tau": 0.4}
    grid = np.linspace(ks - delta, ks + delta, n)
    var = np.asarray(estimator_moments(kind, rho, grid, eps, **kw).variance)
    sv = sup_paired_variance(rho, ks, delta, eps, n, kind=kind, **kw)
    assert (sv.value, sv.k_argmax, sv.n_grid) == (float(np.max(var)), float(grid[int(np.argmax(var))]), n)


# ------------------------------------------------------------------ bad inputs
D1 = numerics.paper_density("D1")


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: naive_psi(1.0, -1.0, 0.0), r"eps must lie in \(0, inf\)"),
        (lambda: naive_psi(1.0, -1.0, -1e-3), r"eps must lie in \(0, inf\)"),
        (lambda: paired_psi(1.0, -1.0, float("nan"), D1), r"eps must be finite"),
        (lambda: paired_psi(np.array([1.0, np.nan]), -1.0, 1e-3, D1), r"B \(samples\) must be finite"),
        (lambda: paired_psi(np.array([1.0, 1.6]), -1.0, 1e-3, D1), r"must lie in the support \[b_min, b_max\] = \[0.5, 1.5\], got 1.6"),
        (lambda: naive_psi(0.2, -1.0, 1e-3, support=D1), r"must lie in the support"),
        (lambda: paired_psi(1.0, 0.0, 1e-3, D1), r"K = 0 is not allowed"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, D1.pdf, 0.0, D1), r"R \(pairing radius\) must be a finite positive number"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, D1.pdf, -0.1, D1), r"R \(pairing radius\) must be a finite positive"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, D1.pdf, 0.3, D1, tau=0.4), r"R must lie in \(0, tau/2\] = \(0, 0.2\], got R = 0.3"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, D1.pdf, 0.1, D1, tau=-1.0), r"tau must be a finite positive number"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, lambda b: b - 1.2, 0.3, D1), r"rho_hat must be nonnegative"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, lambda b: b * np.nan, 0.3, D1), r"rho_hat returned a non-finite"),
        (lambda: plugin_paired_psi(1.0, -1.0, 1e-3, D1.pdf, 0.1, (1.5, 0.5)), r"support must satisfy 0 < b_min < b_max"),
        (lambda: estimator_moments("bogus", D1, -1.0, 1e-3), r"kind must be 'naive', 'paired' or 'plugin'"),
        (lambda: estimator_moments("plugin", D1, -1.0, 1e-3), r"kind='plugin' needs rho_hat"),
        (lambda: estimator_moments("paired", D1, -1.0, 0.0), r"eps must lie in \(0, inf\)"),
        (lambda: paired_bounds(D1, -1.0, h_prime_over="everywhere"), r"h_prime_over must be 'support' or 'S_K'"),
        (lambda: paired_bounds(D1, np.array([-1.0, -0.9])), r"paired_bounds takes one gain"),
    ],
)
def test_bad_inputs(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_closed_loop_rounding_is_inside_the_support_slack():
    """Recovered gains may sit an ulp outside [b_min, b_max]; the estimators accept them."""
    B = np.array([0.5 * (1 - 4e-16), 1.5 * (1 + 4e-16)])
    assert np.all(np.isfinite(paired_psi(B, -1.0, 1e-3, D1)))
