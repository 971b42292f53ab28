"""Tests of numerics.kde: order-s kernels, the KDE of section 4.3, the binned-FFT scheme
of section 5.6, the bandwidths of Algorithm 2 / lem:uniform-kde-rates, and the sup-norm errors
(the rate experiment is tested in tests/test_kde_rates.py).

References are independent of the code under test: kernels are re-derived with sympy,
moments integrated by sympy and by Gauss-Legendre quadrature of the float evaluator,
the KDE is compared with a plain-Python double sum of closed-form kernels, the
binned scheme with the direct sum, derivatives with central differences, and the
bandwidth with ``statistics.stdev``.
"""

from __future__ import annotations

import math
import statistics

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from numerics import paper_density
from numerics.kde import (
    DEFAULT_RTOL,
    MAX_KERNEL_ORDER,
    KDE,
    algorithm2_bandwidth,
    kde,
    lemma_bandwidth,
    order_s_kernel,
    sup_errors,
)
from numerics.kde.binning import BinnedGrid

ORDERS = tuple(range(2, MAX_KERNEL_ORDER + 1, 2))
D2 = paper_density("D2")

#: float moments by Gauss-Legendre of the float evaluator: the polynomial is integrated
#: exactly by the rule, so only float64 rounding of kappa's evaluation remains (coefficients <= ~4e3 at s = 12).
MOMENT_FLOAT_TOL = 1e-14 * 4e3
#: plain-Python double sum vs vectorized direct sum: both sum n1 float terms; relative rounding.
NAIVE_REL_TOL = 1e-12
#: int rho_hat = 1 by piecewise Gauss-Legendre (exact for polynomials): only rounding remains.
INTEGRAL_TOL = 1e-12
#: the binned-vs-exact requirement of the brief, relative to the max over the queries
#: (max over queries <= sup, so this is at least as strict as relative to sup rho_hat).
BINNED_RTOL = DEFAULT_RTOL


def _gl_on_pieces(breaks: np.ndarray, npts: int) -> tuple[np.ndarray, np.ndarray]:
    x0, w0 = np.polynomial.legendre.leggauss(npts)
    a, b = breaks[:-1, None], breaks[1:, None]
    return ((b - a) / 2 * x0 + (a + b) / 2).ravel(), ((b - a) / 2 * w0).ravel()


# =============================================================================
# kernels
# =============================================================================
@pytest.mark.parametrize("s", ORDERS)
def test_kernel_matches_independent_sympy_derivation(s: int) -> None:
    """Solve the moment system again with sympy's integrate/solve and compare exactly."""
    t = sp.symbols("t", real=True)
    a = sp.symbols(f"a0:{s // 2}")
    P = sum(a[k] * t ** (2 * k) for k in range(s // 2))
    kern = P * (1 - t**2) ** 2
    eqs = [sp.integrate(kern, (t, -1, 1)) - 1] + [sp.integrate(t ** (2 * j) * kern, (t, -1, 1)) for j in range(1, s // 2)]
    sol = sp.solve(eqs, a, dict=True)[0]
    k = order_s_kernel(s)
    assert [sp.Rational(c.numerator, c.denominator) for c in k.coeffs] == [sol[ai] for ai in a]


def test_low_order_kernels_are_the_textbook_ones() -> None:
    """s = 2: biweight 15/16 (1-t^2)^2; s = 4: 105/64 (1 - 3t^2)(1-t^2)^2 (fourth-order biweight)."""
    t = np.linspace(-1, 1, 101)
    assert np.allclose(order_s_kernel(2)(t), 15 / 16 * (1 - t**2) ** 2, rtol=0, atol=1e-15)
    assert np.allclose(order_s_kernel(4)(t), 105 / 64 * (1 - 3 * t**2) * (1 - t**2) ** 2, rtol=0, atol=1e-14)


@pytest.mark.parametrize("s", ORDERS)
def test_kernel_moments_exact_and_float(s: int) -> None:
    k = order_s_kernel(s)
    mom = k.moments(s + 1)
    assert mom[0] == 1
    assert all(m == 0 for m in mom[1:s]), mom
    assert mom[s] != 0 and k.moment_s == mom[s]
    # independent exact integration of the stored polynomial with sympy
    t = sp.symbols("t", real=True)
    poly = sum(sp.Rational(c.numerator, c.denominator) * t**d for d, c in enumerate(k.poly))
    for j in range(s + 1):
        assert sp.integrate(t**j * poly, (t, -1, 1)) == sp.Rational(mom[j].numerator, mom[j].denominator)
    # float moments of the float evaluator by Gauss-Legendre (exact for degree <= 2*40-1)
    x, w = np.polynomial.legendre.leggauss(40)
    fm = [float(np.sum(w * x**j * k(x))) for j in range(s)]
    assert abs(fm[0] - 1) <= MOMENT_FLOAT_TOL
    assert max(abs(v) for v in fm[1:]) <= MOMENT_FLOAT_TOL


@pytest.mark.parametrize("s", ORDERS)
def test_kernel_is_c1_not_c2_and_supported_on_unit_interval(s: int) -> None:
    k = order_s_kernel(s)
    # vanishes with its derivative at +-1 and outside
    for e in (-1.0, 1.0):
        assert k(e) == 0.0 and k.derivative(e) == 0.0
    out = np.array([-3.0, -1.0000001, 1.0000001, 2.0])
    assert np.all(k(out) == 0.0) and np.all(k.derivative(out) == 0.0)
    # approach from inside: kappa = O(d^2), kappa' = O(d) (C^1 at +-1); kappa'' -> 8 P(1) != 0 (not C^2)
    d = np.array([1e-4, 1e-5, 1e-6])
    jump = float(k.jump_second_derivative)
    assert jump != 0.0
    for sign in (-1.0, 1.0):
        t = sign * (1 - d)
        assert np.allclose(k(t) / d**2, jump / 2, rtol=1e-2)
        assert np.allclose(sign * k.derivative(t) / d, -jump, rtol=1e-2)
    # derivative vs central difference in the interior
    t = np.linspace(-0.99, 0.99, 397)
    step = 1e-6
    cd = (k(t + step) - k(t - step)) / (2 * step)
    # error <= step^2/6 sup|kappa'''| + 2 eps sup|kappa| / step
    tol = step**2 / 6 * k.sup_abs(3) + 4e-16 * k.sup_abs(0) / step
    assert np.max(np.abs(cd - k.derivative(t))) <= tol


@pytest.mark.parametrize("s", (2, 4, 6))
def test_kernel_roughness(s: int) -> None:
    k = order_s_kernel(s)
    x, w = np.polynomial.legendre.leggauss(40)
    assert abs(float(np.sum(w * k(x) ** 2)) - float(k.roughness)) <= 1e-13
    assert abs(float(np.sum(w * k.derivative(x) ** 2)) - float(k.derivative_roughness)) <= 1e-12
    if s == 2:
        assert k.roughness == sp.Rational(5, 7)  # biweight R(K) = 5/7 (textbook)


# =============================================================================
# exact KDE
# =============================================================================
def _naive(sample: list[float], h: float, b: float, s: int) -> tuple[float, float]:
    """Plain-Python double sum with closed-form kernels (no numpy, no numerics.kde)."""
    n = len(sample)
    vals, ders = [], []
    for bi in sample:
        t = (b - bi) / h
        if abs(t) >= 1:
            continue
        if s == 2:
            vals.append(15 / 16 * (1 - t * t) ** 2)
            ders.append(-15 / 4 * t * (1 - t * t))
        else:  # s == 4: 105/64 (1 - 3t^2)(1 - t^2)^2
            vals.append(105 / 64 * (1 - 3 * t * t) * (1 - t * t) ** 2)
            ders.append(105 / 64 * (-6 * t * (1 - t * t) ** 2 - 4 * t * (1 - 3 * t * t) * (1 - t * t)))
    return math.fsum(vals) / (n * h), math.fsum(ders) / (n * h * h)


@pytest.mark.parametrize("s", (2, 4))
def test_exact_kde_equals_naive_double_sum(rng: np.random.Generator, s: int) -> None:
    x = D2.sample(rng, 40)
    h = 0.13
    est = kde(x, h, s)
    qs = np.linspace(0.3, 1.7, 57)
    ref = np.array([_naive(x.tolist(), h, float(b), s) for b in qs])
    scale0, scale1 = np.max(np.abs(ref[:, 0])), np.max(np.abs(ref[:, 1]))
    assert np.max(np.abs(est.pdf_exact(qs) - ref[:, 0])) <= NAIVE_REL_TOL * scale0
    assert np.max(np.abs(est.dpdf_exact(qs) - ref[:, 1])) <= NAIVE_REL_TOL * scale1


@pytest.mark.parametrize("s", (2, 4, 6))
def test_exact_kde_integrates_to_one(rng: np.random.Generator, s: int) -> None:
    """rho_hat is a polynomial between consecutive breakpoints B_i +- h: GL is exact there."""
    x = D2.sample(rng, 60)
    h = 0.08
    est = kde(x, h, s)
    breaks = np.unique(np.concatenate([x - h, x + h]))
    nodes, w = _gl_on_pieces(breaks, (s + 4) // 2 + 1)
    assert abs(float(np.sum(w * est.pdf_exact(nodes))) - 1.0) <= INTEGRAL_TOL
    # and rho_hat' integrates to 0
    assert abs(float(np.sum(w * est.dpdf_exact(nodes)))) <= INTEGRAL_TOL / h


@pytest.mark.parametrize("s", (2, 6))
def test_exact_derivative_vs_central_difference(rng: np.random.Generator, s: int) -> None:
    x = D2.sample(rng, 500)
    h = algorithm2_bandwidth(x, s)
    est = kde(x, h, s)
    k = est.kernel
    b = np.linspace(0.45, 1.55, 301)
    step = 1e-6 * h
    cd = (est.pdf_exact(b + step) - est.pdf_exact(b - step)) / (2 * step)
    # rho_hat in C^1 with |rho_hat''| <= sup|kappa''| N / (n h^3) (N = samples within h + step):
    # central-difference error <= step * sup|rho_hat''| / 2, plus rounding 2 eps max rho_hat / step.
    nwin = int(np.max(np.searchsorted(est.sample, est.sample + 2 * (h + step), side="right") - np.arange(x.size)))
    tol = step * k.sup_abs(2) * nwin / (x.size * h**3) / 2 + 4e-16 * est.max_pdf_nodes / step * 4
    assert np.max(np.abs(cd - est.dpdf_exact(b))) <= tol


# =============================================================================
# binned vs exact
# =============================================================================
def _queries(est: KDE, rng: np.random.Generator, n_uniform: int, n_kink: int) -> np.ndarray:
    lo, hi = est.estimate_support
    x = est.sample
    pick = rng.choice(x, size=min(n_kink, x.size), replace=False)
    g = est.spacing
    return np.concatenate(
        [
            np.linspace(lo - 0.02, hi + 0.02, n_uniform),
            rng.uniform(lo, hi, n_uniform),
            pick + est.h * (1 - 1e-9),  # just inside a kernel breakpoint
            pick - est.h * (1 - 1e-9),
            pick + est.h + 0.5 * g,  # the cell beyond it
            pick,
        ]
    )


def _check_binned(est: KDE, q: np.ndarray) -> None:
    pe, de = est.pdf_exact(q), est.dpdf_exact(q)
    pb, db = est.pdf(q), est.dpdf(q)
    err0, err1 = np.max(np.abs(pb - pe)), np.max(np.abs(db - de))
    assert est.meets_rtol
    assert err0 <= est.pdf_error_bound, (err0, est.pdf_error_bound)  # the reported bound holds
    assert err1 <= est.dpdf_error_bound, (err1, est.dpdf_error_bound)
    assert err0 <= BINNED_RTOL * np.max(pe), f"pdf: rel err {err0 / np.max(pe):.3g} (n1={est.n1}, h={est.h}, s={est.s})"
    assert err1 <= BINNED_RTOL * np.max(np.abs(de)), f"dpdf: rel err {err1 / np.max(np.abs(de)):.3g} (n1={est.n1}, h={est.h}, s={est.s})"


@pytest.mark.parametrize("s", (2, 4, 6))
@pytest.mark.parametrize("n1", (100, 10_000))
def test_binned_matches_exact(rng: np.random.Generator, n1: int, s: int) -> None:
    x = D2.sample(rng, n1)
    est = kde(x, algorithm2_bandwidth(x, s), s, support=D2.support)
    _check_binned(est, _queries(est, rng, 1000, 200))


@pytest.mark.slow
@pytest.mark.parametrize("n1, s", [(1_000_000, 2), (100_000, 6)])
def test_binned_matches_exact_large(rng: np.random.Generator, n1: int, s: int) -> None:
    x = D2.sample(rng, n1)
    est = kde(x, algorithm2_bandwidth(x, s), s)
    _check_binned(est, _queries(est, rng, 40, 20))


@given(
    n1=st.integers(min_value=1, max_value=3000),
    c_h=st.floats(min_value=0.1, max_value=4.0),
    s=st.sampled_from((2, 4, 6)),
    seed=st.integers(min_value=0, max_value=2**32 - 1),
)
def test_binned_matches_exact_hypothesis(n1: int, c_h: float, s: int, seed: int) -> None:
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    x = D2.sample(rng, n1)
    h = algorithm2_bandwidth(x, s, c_h) if n1 >= 2 else c_h * 0.1
    est = kde(x, h, s)
    _check_binned(est, _queries(est, rng, 400, 50))


def test_binned_without_kink_correction_would_fail(rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch) -> None:
    """The exact correction on the cells holding b -+ h is what brings the derivative to 1e-6."""
    x = D2.sample(rng, 100)
    est = kde(x, algorithm2_bandwidth(x, 2), 2)
    q = _queries(est, rng, 500, 100)
    de = est.dpdf_exact(q)
    monkeypatch.setattr(BinnedGrid, "_kink_correction", lambda self, qq, k, u, deriv, **kw: np.zeros(k.size))
    assert np.max(np.abs(est.dpdf(q) - de)) > BINNED_RTOL * np.max(np.abs(de))


def test_binned_outside_and_shapes(rng: np.random.Generator) -> None:
    x = D2.sample(rng, 200)
    est = kde(x, 0.1, 2)
    lo, hi = est.estimate_support
    assert est.pdf(lo - 1e-9) == 0.0 and est.dpdf(hi + 1e-9) == 0.0 and est.pdf(1e6) == 0.0
    assert est.pdf_exact(lo - 1e-9) == 0.0
    assert isinstance(est.pdf(1.0), float) and isinstance(est.dpdf_exact(1.0), float)
    q = np.linspace(0.5, 1.5, 12).reshape(3, 4)
    assert est.pdf(q).shape == (3, 4) and est.dpdf_exact(q).shape == (3, 4)
    assert est.pdf(np.array([])).shape == (0,)
    with pytest.raises(ValueError):
        est.sample[0] = 0.0  # read-only


def test_explicit_grid_and_bound_scaling(rng: np.random.Generator) -> None:
    x = D2.sample(rng, 1000)
    h = algorithm2_bandwidth(x, 2)
    coarse = kde(x, h, 2, points_per_bandwidth=8)
    fine = kde(x, h, 2, points_per_bandwidth=16)
    assert coarse.points_per_bandwidth == 8 and not coarse.meets_rtol
    assert fine.pdf_error_bound == pytest.approx(coarse.pdf_error_bound / 4, rel=0.05)  # Delta^2 law
    q = _queries(coarse, rng, 500, 50)
    assert np.max(np.abs(coarse.dpdf(q) - coarse.dpdf_exact(q))) <= coarse.dpdf_error_bound


# =============================================================================
# bandwidths
# =============================================================================
@pytest.mark.parametrize("s", (2, 3, 4, 6))
def test_bandwidth_formulas(rng: np.random.Generator, s: int) -> None:
    x = D2.sample(rng, 777)
    n = x.size
    ref = 1.7 * statistics.stdev(x.tolist()) * (math.log(n) / n) ** (1 / (2 * s + 1))
    assert algorithm2_bandwidth(x, s, c_h=1.7) == pytest.approx(ref, rel=1e-13)
    assert lemma_bandwidth(n, s, 1.7) == pytest.approx(1.7 * (math.log(n) / n) ** (1 / (2 * s + 1)), rel=1e-15)
    assert algorithm2_bandwidth(3 * x, s) == pytest.approx(3 * algorithm2_bandwidth(x, s), rel=1e-13)


# =============================================================================
# sup errors and rates
# =============================================================================
class _Shifted:
    """A density-like object equal to rho_hat + c (known sup errors c and 0)."""

    def __init__(self, est: KDE, c: float) -> None:
        self.est, self.c = est, c

    def pdf(self, b: np.ndarray) -> np.ndarray:
        return self.est.pdf_exact(b) + self.c

    def dpdf(self, b: np.ndarray) -> np.ndarray:
        return self.est.dpdf_exact(b)


def test_sup_errors_known_answer(rng: np.random.Generator) -> None:
    x = D2.sample(rng, 3000)
    est = kde(x, algorithm2_bandwidth(x, 2), 2)
    nu, nup = sup_errors(est, _Shifted(est, 0.1), (0.7, 1.3), n_grid=501)
    assert nu == pytest.approx(0.1, abs=est.pdf_error_bound)
    assert nup <= est.dpdf_error_bound
    e = sup_errors(est, D2, (0.7, 1.3), n_grid=501, exact=True)
    t = np.linspace(0.7, 1.3, 501)
    assert e.nu == pytest.approx(float(np.max(np.abs(est.pdf_exact(t) - D2.pdf(t)))), rel=1e-15)
    assert 0.7 <= e.b_nu <= 1.3


# =============================================================================
# bad inputs
# =============================================================================
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(h=0.0), "h .bandwidth."),
        (dict(h=-1.0), "h .bandwidth."),
        (dict(h=float("nan")), "h .bandwidth."),
        (dict(s=3), "even integer"),
        (dict(s=0), "even integer"),
        (dict(s=2.0), "even integer"),
        (dict(s=MAX_KERNEL_ORDER + 2), "even integer"),
        (dict(sample=[]), "n1 = 0"),
        (dict(sample=[1.0, float("nan")]), "sample must be finite"),
        (dict(sample=[1.0, float("inf")]), "sample must be finite"),
        (dict(sample=[[1.0, 2.0]]), "one-dimensional"),
        (dict(sample=[0.4, 1.0], support=(0.5, 1.5)), "outside support"),
        (dict(support=(1.5, 0.5)), "support must satisfy"),
        (dict(rtol=0.0), "rtol"),
        (dict(points_per_bandwidth=1), "points_per_bandwidth"),
        (dict(h=1e-9), "too small"),
    ],
)
def test_kde_bad_inputs(kwargs: dict, match: str) -> None:
    args = dict(sample=[0.9, 1.0, 1.1], h=0.1, s=2)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        kde(**args)


def test_other_bad_inputs() -> None:
    with pytest.raises(ValueError, match="n1 must be an integer >= 2"):
        lemma_bandwidth(1, 2)
    with pytest.raises(ValueError, match="s .smoothness exponent."):
        lemma_bandwidth(100, 1)
    with pytest.raises(ValueError, match="c_h"):
        lemma_bandwidth(100, 2, c_h=0.0)
    with pytest.raises(ValueError, match="n1 .sample size."):
        algorithm2_bandwidth([1.0], 2)
    with pytest.raises(ValueError, match="constant"):
        algorithm2_bandwidth([1.0, 1.0, 1.0], 2)
    with pytest.raises(ValueError, match="sample must be finite"):
        algorithm2_bandwidth([1.0, float("nan")], 2)
    with pytest.raises(ValueError, match="even integer"):
        order_s_kernel(5)
    with pytest.raises(ValueError, match="jmax"):
        order_s_kernel(2).moments(-1)
    est = kde([0.9, 1.0, 1.1], 0.1)
    with pytest.raises(ValueError, match="b must be finite"):
        est.pdf([1.0, float("nan")])
    with pytest.raises(ValueError, match="b must be finite"):
        est.dpdf_exact(float("inf"))
    with pytest.raises(ValueError, match="interval"):
        sup_errors(est, D2, (1.2, 1.0))
    with pytest.raises(ValueError, match="n_grid"):
        sup_errors(est, D2, (0.9, 1.0), n_grid=1)


@pytest.mark.parametrize("refinements", [0, 1])
def test_grid_choice_reports_the_grid_it_built(monkeypatch: pytest.MonkeyPatch, refinements: int) -> None:
    """Refinements exhausted (bounds pinned at 0.5, rtol out of reach): M is the built grid's M."""
    from numerics.kde import binning

    monkeypatch.setattr(binning, "_MAX_REFINEMENTS", refinements)
    monkeypatch.setattr(binning, "binning_bounds", lambda xs, h, kernel, M: (0.5, 0.5))
    xs = np.sort(np.random.default_rng(5).uniform(0.5, 1.5, 400))
    M, grid = binning.choose_points_per_bandwidth(xs, 0.05, order_s_kernel(2), 1e-2, 2, 4096)
    assert M == grid.M < 4096
