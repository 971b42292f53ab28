"""Fast closed-form and boundary tests of the quadrature area (issue 17: mutants that survived).

Modules: numerics/pole_quadrature/* (objective and optimum: test_mutants_quadrature_optimum.py).  Every expected
value is a closed form (an elementary integral, an exact float identity) or a documented boundary
case, never the output of the code under test.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from numerics.pole_quadrature import pole_integral
from numerics.pole_quadrature.distance import one_plus_cK, pole_distances
from numerics.pole_quadrature.rules import composite_rule, gauss_legendre
from numerics.pole_quadrature.slots import log_rows, plain_rows

# ----------------------------------------------------------------------------- distance
def _exact_one_plus_cK(c: float, K: float) -> float:
    return float(1 + Fraction(c) * Fraction(K))  # exact rational, rounded once


def test_one_plus_cK_is_error_free_near_the_pole() -> None:
    """1 + cK within 2 ulp of the exact rational value for poles on (or one float off) c, over
    support points from 1e-3 to 1e3 (the Dekker product needs an exact Veltkamp split 2^27 + 1)."""
    rng = np.random.default_rng(20260417)
    cases = [(2.931670594782181, -0.34110244233435055), (2.8662519800800252, -0.34888767873509857), (0.7, -1.0 / 0.7)]
    for i in range(3000):
        c = float(rng.uniform(0.3, 3.0)) if i % 2 else float(10.0 ** rng.uniform(-3.0, 3.0))
        K = -1.0 / c
        cases.append((c, float(np.nextafter(K, 0.0)) if i % 3 == 0 else K))
    for c, K in cases:
        exact = _exact_one_plus_cK(c, K)
        got = float(one_plus_cK(c, np.array([K]))[0])
        assert abs(got - exact) <= 2.0 * np.spacing(abs(exact)), (c, K, got, exact)


def test_pole_distances_signs_and_values() -> None:
    """(b_sing - lo, hi - b_sing): both positive inside, one exactly 0 on an endpoint, one negative outside."""
    d_lo, d_hi = pole_distances(0.5, 2.0, np.array([-1.0, -2.0, -0.5, -0.25, -4.0]))  # poles 1, 0.5, 2, 4, 0.25
    assert np.array_equal(d_lo, [0.5, 0.0, 1.5, 3.5, -0.25])
    assert np.array_equal(d_hi, [1.0, 1.5, 0.0, -2.0, 1.75])
    assert d_lo[1] == 0.0 and d_hi[2] == 0.0


# ----------------------------------------------------------------------------- kernels
def test_kernel_table_closed_forms() -> None:
    """k(v) of the table in numerics.pole_quadrature.kernels at v = -2 and eps (or p) = 1/2 or 3."""
    from numerics.pole_quadrature.kernels import KERNELS

    v = np.array([-2.0])
    assert KERNELS["pv"](v, 0.0)[0] == -0.5
    assert KERNELS["reg"](v, 0.5)[0] == -2.0 / 4.25
    assert KERNELS["log"](v, 0.0)[0] == math.log(2.0)
    assert KERNELS["reglog"](v, 0.5)[0] == 0.5 * math.log(4.25)
    assert KERNELS["raw"](v, 0.5)[0] == (0.25 - 4.0) / 4.25**2
    assert KERNELS["abspow"](v, 3.0)[0] == 8.0 and KERNELS["abspow"](v, 0.5)[0] == math.sqrt(2.0)
    assert KERNELS["sgnpow"](v, 3.0)[0] == -8.0 and KERNELS["sgnpow"](-v, 0.5)[0] == math.sqrt(2.0)


# ----------------------------------------------------------------------------- rules
def test_composite_rule_graded_toward_both_ends_of_a_single_panel() -> None:
    """One panel graded toward 0 and 1 (each half toward its end): nodes in (0, 1], exact for
    polynomials, int_0^1 x^(-1/2) dx = 2 resolved at the left end, and mirror-symmetric."""
    x, w = composite_rule(1, 8, grade_left=True, grade_right=True)
    assert np.all((x > 0.0) & (x <= 1.0))  # nodes 2^-100 below 1 round to 1.0
    assert abs(float(w.sum()) - 1.0) < 1e-14
    assert abs(float(np.sum(w * x**3)) - 0.25) < 1e-14  # a polynomial: exact
    assert abs(float(np.sum(w * (1.0 - x) ** 7)) - 0.125) < 1e-14
    assert abs(float(np.sum(w / np.sqrt(x))) - 2.0) < 1e-12
    left = x < 0.5
    assert abs(float(w[left].sum()) - 0.5) < 1e-14  # half the mass on each half
    # symmetric about 1/2: the right half mirrors the left half
    assert np.allclose(np.sort(x), np.sort(1.0 - x), rtol=0, atol=1e-15)


def test_rule_sizes_are_the_documented_ones() -> None:
    """integral.py's docstring: the refined rule has 24 instead of 14 nodes per panel, 20 instead of
    12 on far slots, panels half as long in log t (unit panels by default), no polynomial shortcut."""
    from numerics.pole_quadrature.rules import DEFAULT_RULE, REFINED_RULE, Rule

    assert DEFAULT_RULE == Rule(panel_nodes=14, far_slot_nodes=12, log_panel=1.0, exact_polynomials=True)
    assert REFINED_RULE == Rule(panel_nodes=24, far_slot_nodes=20, log_panel=0.5, exact_polynomials=False)
    x, w = composite_rule(3)  # default: 14 nodes per panel
    assert x.shape == (42,) and abs(float(w.sum()) - 1.0) < 1e-15


def test_grading_reaches_two_to_the_minus_100() -> None:
    """Grading toward 0: 100 levels of ratio 1/2 plus the last piece [0, 2^-100], m nodes each."""
    x, w = composite_rule(1, 8, grade_left=True)
    x0 = gauss_legendre(8)[0]
    assert x.shape == (101 * 8,)
    assert abs(float(x.min()) / (2.0**-100 * float(x0[0])) - 1.0) < 1e-14
    assert abs(float(x.max()) - (0.5 + 0.5 * float(x0[-1]))) < 1e-15  # the top piece is [1/2, 1]


def test_gauss_legendre_two_points_closed_form() -> None:
    x, w = gauss_legendre(2)
    assert np.allclose(x, [0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)], rtol=0, atol=1e-16)
    assert np.allclose(w, [0.5, 0.5], rtol=0, atol=1e-16)


# ----------------------------------------------------------------------------- slots
def test_plain_rows_without_a_live_row_is_zero() -> None:
    """No row with b > a: the integral is 0 for every row (the integrand is never called)."""

    def phi_for(rows):
        raise AssertionError("phi must not be evaluated")

    out = plain_rows(phi_for, np.array([1.0, 2.0]), np.array([1.0, 0.5]), math.inf, 4)
    assert isinstance(out, np.ndarray) and out.shape == (2,)
    assert np.all(out == 0.0)


# ----------------------------------------------------------------------------- pole_integral, finite scale
#: cos(30 b) on [0.5, 1.5]: about five periods, so panels of length <= scale = 0.1 are needed for
#: full accuracy (two 14-node panels leave errors of 1e-8 .. 1e-5 with the pole near the support)
_W = 30.0


def _cos_reference(kernel: str, K: float, eps: float, lo: float = 0.5, hi: float = 1.5) -> float:
    """int_lo^hi cos(W b) k(1 + bK) db by mpmath (the PV with the pole's value subtracted)."""
    with mpmath.workdps(25):
        Km, a, c = mpmath.mpf(K), mpmath.mpf(lo), mpmath.mpf(hi)
        bs = -1 / Km
        g = lambda b: mpmath.cos(_W * b)  # noqa: E731
        if kernel == "pv" and a < bs < c:
            smooth = mpmath.quad(lambda b: (g(b) - g(bs)) / (b - bs), [a, bs, c])
            return float((smooth + g(bs) * mpmath.log((c - bs) / (bs - a))) / Km)
        kern = {
            "pv": lambda v: 1 / v,
            "log": lambda v: mpmath.log(abs(v)),
            "reg": lambda v: v / (v * v + eps**2),
            "reglog": lambda v: mpmath.log(v * v + eps**2) / 2,
        }[kernel]
        pts = {a, c}
        if a <= bs <= c:
            w = eps / abs(Km)
            pts |= {bs} | ({bs - w, bs + w, bs - 10 * w, bs + 10 * w} if eps > 0 else set())
        return float(mpmath.quad(lambda b: g(b) * kern(1 + b * Km), sorted(pts)))


@pytest.mark.parametrize("kernel, K, eps", [
    ("pv", -0.1, 0.0),          # pole far outside: Gauss-Legendre in b
    ("pv", -1.0 / 1.7, 0.0),    # pole near outside (right): logarithmic panels
    ("pv", -1.0 / 0.45, 0.0),   # pole near outside (left)
    ("pv", -1.0 / 0.8, 0.0),    # pole inside: the Cauchy fast path
    ("reg", -1.0 / 0.9, 1e-3),  # pole inside: paired shell + remainder
    ("log", -1.0 / 0.7, 0.0),
    ("log", -2.0, 0.0),         # pole on the endpoint b_min
    ("reglog", -1.0 / 1.2, 1e-3),
])
def test_finite_scale_resolves_an_oscillating_density(kernel: str, K: float, eps: float) -> None:
    val, err = pole_integral(lambda b: np.cos(_W * b), np.array([K]), 0.5, 1.5, (), kernel, eps, (False, False), 0.1,
                             error=True)
    exact = _cos_reference(kernel, K, eps)
    assert abs(val[0] - exact) <= 1e-13, (val[0], exact)
    # the estimate: small, and above the true error up to the rounding of O(1) partial integrals
    # (the documented blind spot of its relative term)
    assert abs(val[0] - exact) <= err[0] + 2e-15 and err[0] <= 1e-12


def _pv_reference(g, K: float, lo: float, hi: float, breaks: tuple[float, ...]) -> float:
    """PV int g(b)/(1 + bK) db = (1/K)[int (g(b) - g(b_s))/(b - b_s) db + g(b_s) log((hi - b_s)/(b_s - lo))]."""
    with mpmath.workdps(20):
        Km, a, c = mpmath.mpf(K), mpmath.mpf(lo), mpmath.mpf(hi)
        bs = -1 / Km
        pts = sorted({a, c, bs, *[mpmath.mpf(x) for x in breaks if abs(mpmath.mpf(x) - bs) > 1e-12]})
        smooth = mpmath.quad(lambda b: (g(b) - g(bs)) / (b - bs), pts)
        return float((smooth + g(bs) * mpmath.log((c - bs) / (bs - a))) / Km)


#: two kinks: poles left of both, between, on each kink, right of both, near each endpoint
_KINK_POLES = (0.6, 0.9, 1.0, 1.1, 1.25, 1.4, 1.6, 1.95)


@pytest.mark.parametrize("poly_degree, singular", [(None, (False, False)), (1, (False, False)), (None, (True, False)),
                                                   (None, (False, True))])
def test_principal_value_of_a_density_with_two_kinks(poly_degree, singular) -> None:
    """f = |b - 1| + |b - 1.4| + b on [0.5, 2]: the Cauchy fast path (kinks inside the shell, beyond
    it, exactly at the pole), the closed form for polynomial pieces, and the general shell (an
    endpoint flagged singular), each against mpmath's PV split at the kinks."""
    f = lambda b: np.abs(b - 1.0) + np.abs(b - 1.4) + b  # noqa: E731
    g = lambda b: abs(b - 1) + abs(b - mpmath.mpf(1.4)) + b  # noqa: E731
    K = np.array([-1.0 / p for p in _KINK_POLES])
    exact = np.array([_pv_reference(g, k, 0.5, 2.0, (1.0, 1.4)) for k in K])
    val, err = pole_integral(f, K, 0.5, 2.0, (1.0, 1.4), "pv", 0.0, singular, math.inf, poly_degree, error=True)
    assert np.all(np.abs(val - exact) <= 2e-14 * np.maximum(np.abs(exact), 1.0)), np.abs(val - exact)
    assert np.all(err <= 1e-12 * np.maximum(np.abs(exact), 1.0))


def test_pv_poly_coefficients_and_degree_range() -> None:
    """piece_coefficients: a_0..a_deg of f in t = (b - m)/w; b^2 on [0, 2] is (1 + t)^2 = 1 + 2t + t^2.
    pv_inside_poly takes degrees 0..MAX_DEGREE = 4 only."""
    from numerics.pole_quadrature.pv_poly import piece_coefficients, pv_inside_poly

    a = piece_coefficients(lambda b: b * b, 0.0, 2.0, 2)
    assert a.shape == (3,) and np.allclose(a, [1.0, 2.0, 1.0], rtol=0, atol=1e-14)
    assert piece_coefficients(lambda b: b * b, 0.0, 2.0, 4).shape == (5,)
    K = np.array([-1.0 / 0.8])
    f4 = lambda b: b**4  # noqa: E731
    exact = _pv_reference(lambda b: b**4, float(K[0]), 0.5, 1.5, ())
    assert abs(pv_inside_poly(f4, K, 0.5, 1.5, (), 4)[0] - exact) < 1e-13
    for deg in (5, -1):
        with pytest.raises(ValueError, match=r"deg must lie in \[0, 4\]"):
            pv_inside_poly(f4, K, 0.5, 1.5, (), deg)


# ----------------------------------------------------------------------------- near_cut
def test_near_cut_per_kernel() -> None:
    """End of the plain panel at the pole: the whole slot for the Cauchy kernel at eps = 0, b * 1e-20
    (T_FLOOR) for a log singularity, eps/(2|K|) for the regularized kernels, never below b * 1e-20."""
    from numerics.pole_quadrature.slots import near_cut

    K, b = np.array([-2.0, 4.0]), np.array([0.5, 1.0])
    assert np.array_equal(near_cut("pv", 0.0, K, b), b)
    assert np.array_equal(near_cut("log", 0.0, K, b), b * 1e-20)
    assert np.array_equal(near_cut("reg", 0.0, K, b), b * 1e-20)
    assert np.array_equal(near_cut("abspow", 0.5, K, b), b * 1e-20)
    assert np.array_equal(near_cut("reg", 1e-3, K, b), np.array([2.5e-4, 1.25e-4]))
    assert np.array_equal(near_cut("reglog", 8.0, K, b), b)  # eps/(2|K|) beyond the slot: the slot
    assert np.array_equal(near_cut("raw", 1e-30, K, b), b * 1e-20)  # floored at T_FLOOR


def test_plain_rows_panel_count_per_row() -> None:
    """Each row gets ceil(length/lam) panels: int_0^b cos(30 t) dt = sin(30 b)/30 for rows of
    lengths 0.1 and 3 (1 and 30 panels of 8 nodes), and for rows of equal length."""
    phi_for = lambda rows: (lambda t: np.cos(30.0 * t))  # noqa: E731
    for b in (np.array([0.1, 3.0]), np.array([3.0, 3.0]), np.array([3.0, 0.0])):
        out = plain_rows(phi_for, np.zeros(2), b, 0.1, 8)
        assert np.allclose(out, np.sin(30.0 * b) / 30.0, rtol=0, atol=1e-9), (b, out)
    seen = []

    def spy(rows):
        def phi(t):
            seen.append(t.shape)
            return np.ones_like(t)
        return phi

    plain_rows(spy, np.zeros(3), np.array([0.05, 0.1, 0.25]), 0.1, 8)  # 1, 1 and 3 panels
    assert sorted(seen) == [(1, 24), (2, 8)]
    seen.clear()
    plain_rows(spy, np.zeros(2), np.array([0.05, 7.0]), math.inf, 8)  # no length scale: one panel each
    assert seen == [(2, 8)]


def test_log_rows_use_ceil_length_over_log_panel_panels() -> None:
    """Rows of log-length 0.5, 1 and 2.5 with unit log panels: 1, 1 and 3 panels of 14 nodes."""
    from numerics.pole_quadrature.rules import DEFAULT_RULE

    seen = []

    def phi_for(rows):
        def phi(t):
            seen.append(t.shape)
            return 1.0 / t
        return phi

    b = np.exp(np.array([0.5, 1.0, 2.5]))
    out = log_rows(phi_for, np.ones(3), b, 1.0, DEFAULT_RULE)
    assert sorted(seen) == [(1, 42), (2, 14)]
    assert np.allclose(out, [0.5, 1.0, 2.5], rtol=0, atol=1e-14)
    seen.clear()
    out = log_rows(phi_for, np.ones(3), b, 0.5, DEFAULT_RULE)  # half-unit panels: 1, 2 and 5
    assert sorted(seen) == [(1, 14), (1, 28), (1, 70)]
    assert np.allclose(out, [0.5, 1.0, 2.5], rtol=0, atol=1e-14)


def test_segment_node_counts() -> None:
    """segment: 'plain' uses 2 panels when f has no length scale (at least 2, none longer than lam);
    'log' uses ceil(log(b/a)) unit panels up to min(b, lam), then plain panels of length <= lam."""
    from numerics.pole_quadrature.rules import DEFAULT_RULE
    from numerics.pole_quadrature.slots import segment

    seen = []

    def phi_for(rows):
        def phi(t):
            seen.append(t.shape[1])
            return 1.0 / t
        return phi

    a, b = np.array([1.0, 1.0]), np.array([math.exp(0.5), math.exp(0.25)])
    out = segment("plain", phi_for, a, b, rule=DEFAULT_RULE)
    assert seen == [28] and np.allclose(out, [0.5, 0.25], rtol=0, atol=1e-14)
    seen.clear()
    out = segment("log", phi_for, a, b, rule=DEFAULT_RULE)
    assert seen == [14] and np.allclose(out, [0.5, 0.25], rtol=0, atol=1e-15)
    seen.clear()
    out = segment("log", phi_for, a, np.array([4.0, 4.0]), lam=2.0, rule=DEFAULT_RULE)  # log on [1, 2], plain on [2, 4]
    assert seen == [14, 28] and np.allclose(out, [math.log(4.0)] * 2, rtol=0, atol=1e-14)


def test_log_rows_without_a_live_row_is_zero() -> None:
    """log_rows integrates only rows with b > a > 0: none here, so 0 everywhere (phi never called)."""
    from numerics.pole_quadrature.rules import DEFAULT_RULE

    def phi_for(rows):
        raise AssertionError("phi must not be evaluated")

    out = log_rows(phi_for, np.array([0.0, 1.0, 2.0]), np.array([1.0, 1.0, 0.5]), 1.0, DEFAULT_RULE)
    assert isinstance(out, np.ndarray) and out.shape == (3,) and np.all(out == 0.0)


def test_log_rows_skip_rows_at_the_pole() -> None:
    """A row starting at a = 0 (log t undefined) contributes 0; the others int_a^b dt/t = log(b/a)."""
    from numerics.pole_quadrature.rules import DEFAULT_RULE

    out = log_rows(lambda rows: (lambda t: 1.0 / t), np.array([0.0, 1e-6, 0.5]), np.array([1.0, 1.0, 4.0]), 1.0,
                   DEFAULT_RULE)
    assert out[0] == 0.0
    assert abs(out[1] - 6.0 * math.log(10.0)) < 1e-13 and abs(out[2] - math.log(8.0)) < 1e-14
