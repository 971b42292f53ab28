"""More mutant-killing tests of numerics.kde (kernels.py and estimate.py), against independent references.

* The order-s kernel is derived again here with sympy (moment system solved by ``LUsolve``, the
  moments by ``sympy.integrate``): its exact monomial coefficients give the reference values of
  kappa, kappa' (numpy ``polyder`` of the reference), the moments and the true sup |kappa^(m)|
  (at the endpoints and the real roots of kappa^(m+1)).
* The exact KDE evaluation is compared with a full direct sum written here (every sample, the
  reference kernel with its cut-off |t| < 1), with the memory-block budget ``_EXACT_BLOCK`` set to
  tiny values so that the blocking of ``KDE._exact`` actually splits the queries.
* kde()'s ``points_per_bandwidth`` range and the ``meets_rtol`` flag are checked against their
  documented definitions (the table cap is made small by monkeypatching ``MAX_TABLE_ENTRIES``).

``order_s_kernel`` caches its kernels; the autouse fixture clears that cache so that every test
builds its kernels afresh (the construction is then part of what each test exercises).
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import signal
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from numerics.kde.estimate import kde
from numerics.kde.kernels import MAX_KERNEL_ORDER, check_kernel_order, order_s_kernel

# ``numerics.kde`` is also the name of a function re-exported by ``numerics``: take the modules from importlib
kernels_mod = importlib.import_module("numerics.kde.kernels")
estimate_mod = importlib.import_module("numerics.kde.estimate")
binning_mod = importlib.import_module("numerics.kde.binning")

ORDERS = tuple(range(2, 13, 2))
P = np.polynomial.polynomial
EPS = np.finfo(float).eps

#: reference (monomial polyval) vs the code's factored Horner evaluation: each float evaluation of a
#: degree <= 14 polynomial on |t| <= 1 errs by at most ~(degree + 2) eps sum|coef|; 64 eps sum|coef| covers it
#: (per kernel term; a KDE value averages n1 such terms with weight 1/(n1 h^(1+deriv))).
EVAL_TOL_FACTOR = 64 * EPS
#: grid step of the sup bound's uniform grid (its docstring: max over a grid of spacing d plus (d/2) sup|p'|).
SUP_GRID_STEP = 2.0 / 20000
#: relative allowance for the bound's own float-rounding safety factor (a factor 1 + O(1e-12) in the code).
SUP_SAFETY = 1e-10
#: the pure-Python block loop of KDE._exact runs in milliseconds here; a broken loop that never advances
#: is stopped after this many seconds instead of hanging.
DEADLINE_S = 10.0


@pytest.fixture(autouse=True)
def _fresh_kernels():
    kernels_mod._kernel_cached.cache_clear()
    yield
    kernels_mod._kernel_cached.cache_clear()


@contextlib.contextmanager
def _deadline(seconds: float):
    def _raise(signum, frame):
        raise TimeoutError(f"did not finish within {seconds} s")

    old = signal.signal(signal.SIGALRM, _raise)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


# ----------------------------------------------------------------------------- independent kernel
_T = sp.symbols("t")


@functools.lru_cache(maxsize=None)
def _bump_moment_ref(m: int) -> sp.Rational:
    return sp.integrate(_T ** (2 * m) * (1 - _T**2) ** 2, (_T, -1, 1))


@functools.lru_cache(maxsize=None)
def ref_kernel(s: int) -> tuple[Fraction, ...]:
    """Exact monomial coefficients (degree 0..s+2) of P_s(t)(1 - t^2)^2 with int t^(2j) kappa = delta_j0, j < s/2."""
    r = s // 2
    A = sp.Matrix(r, r, lambda j, k: _bump_moment_ref(j + k))
    c = A.LUsolve(sp.Matrix([1] + [0] * (r - 1)))
    poly = sp.Poly(sp.expand(sum(c[k] * _T ** (2 * k) for k in range(r)) * (1 - _T**2) ** 2), _T)
    return tuple(Fraction(int(q.p), int(q.q)) for q in (sp.Rational(poly.coeff_monomial(_T**d)) for d in range(s + 3)))


def ref_coeffs(s: int, m: int = 0) -> np.ndarray:
    """Float monomial coefficients of the reference kappa^(m) (exact derivative, then rounded)."""
    c = list(ref_kernel(s))
    for _ in range(m):
        c = [d * a for d, a in enumerate(c)][1:] or [Fraction(0)]
    return np.array([float(a) for a in c])


def ref_eval(s: int, t: np.ndarray, m: int = 0) -> np.ndarray:
    """kappa^(m)(t) for |t| < 1, 0 otherwise (the kernel's support is [-1, 1])."""
    t = np.asarray(t, dtype=float)
    return np.where(np.abs(t) < 1.0, P.polyval(t, ref_coeffs(s, m)), 0.0)


def ref_true_sup(s: int, m: int) -> float:
    """sup_{[-1,1]} |kappa^(m)| (polynomial piece, one-sided limits at +-1): endpoints and critical points."""
    c = list(ref_kernel(s))
    for _ in range(m):
        c = [d * a for d, a in enumerate(c)][1:] or [Fraction(0)]
    dc = [d * a for d, a in enumerate(c)][1:]
    cand = [-1.0, 1.0]
    if any(dc):
        roots = np.roots([float(a) for a in reversed(dc)])
        cand += [float(z.real) for z in roots if abs(z.imag) < 1e-9 and abs(z.real) <= 1.0]

    def val(x: float) -> float:
        xf = Fraction(x)
        return abs(float(sum(a * xf**d for d, a in enumerate(c))))

    return max(val(x) for x in cand)


# ============================================================================= kernels.py
@pytest.mark.parametrize("s", ORDERS)
def test_kernel_polynomial_is_the_independent_derivation(s: int) -> None:
    """poly (degree s + 2, s + 3 coefficients) equals the sympy-derived P_s(t)(1 - t^2)^2 exactly."""
    k = order_s_kernel(s)
    assert k.poly == ref_kernel(s)
    assert k.degree == s + 2 and len(k.poly) == s + 3
    # the top Taylor row: kappa^(s+2) is the constant (s+2)! * leading coefficient
    assert np.array_equal(k.poly_derivative(s + 2), ref_coeffs(s, s + 2))


@pytest.mark.parametrize("s", ORDERS)
def test_kernel_moments_from_zero(s: int) -> None:
    """moments(jmax) for every jmax from 0: exact, against sympy integrals of the reference kernel."""
    k = order_s_kernel(s)
    assert k.moments(0) == (Fraction(1),)
    ref = sum(sp.Rational(a.numerator, a.denominator) * _T**d for d, a in enumerate(ref_kernel(s)))
    exact = tuple(sp.integrate(_T**j * ref, (_T, -1, 1)) for j in range(s + 3))
    got = k.moments(s + 2)
    assert [sp.Rational(g.numerator, g.denominator) for g in got] == list(exact)
    assert got[0] == 1 and all(g == 0 for g in got[1:s]) and got[s] != 0 and k.moment_s == got[s]
    with pytest.raises(ValueError):
        k.moments(-1)


def test_kernel_order_range_names_twelve() -> None:
    assert MAX_KERNEL_ORDER == 12
    assert check_kernel_order(12) == 12 and order_s_kernel(12).s == 12
    for bad in (0, 3, 13, 14):
        with pytest.raises(ValueError, match=r"even integer in \[2, 12\]"):
            order_s_kernel(bad)


@pytest.mark.parametrize("s", ORDERS)
def test_kernel_values_and_derivative_against_reference(s: int) -> None:
    """kappa, kappa' (both evaluators) on [-1, 1] including +-1 exactly, and 0 outside."""
    k = order_s_kernel(s)
    t = np.concatenate([np.linspace(-1.0, 1.0, 801), [-1.5, -1.0000001, 1.0000001, 3.0]])
    scale0, scale1 = np.sum(np.abs(ref_coeffs(s))), np.sum(np.abs(ref_coeffs(s, 1)))
    assert np.max(np.abs(k(t) - ref_eval(s, t))) <= EVAL_TOL_FACTOR * scale0
    assert np.max(np.abs(k.derivative(t) - ref_eval(s, t, 1))) <= EVAL_TOL_FACTOR * scale1
    inside = np.abs(t) <= 1.0  # the direct-sum windows: |t| <= 1 (+ rounding)
    near0, near1 = k._eval_near(t[inside].copy(), False), k._eval_near(t[inside].copy(), True)
    assert np.max(np.abs(near0 - ref_eval(s, t[inside]))) <= EVAL_TOL_FACTOR * scale0
    assert np.max(np.abs(near1 - ref_eval(s, t[inside], 1))) <= EVAL_TOL_FACTOR * scale1
    for e in (-1.0, 1.0):
        assert k(e) == 0.0 and k.derivative(e) == 0.0
    assert np.all(k(t[~inside]) == 0.0) and np.all(k.derivative(t[~inside]) == 0.0)


@pytest.mark.parametrize("s", ORDERS)
def test_sup_bound_is_rigorous_and_within_its_grid_slack(s: int) -> None:
    """true sup <= sup_abs(m) <= true sup + (d/2) sum|coef of kappa^(m+1)| (d = 1e-4), for m = 0..s+2.

    The reference sup is taken at the endpoints and the real critical points of the reference polynomial
    (exact rational evaluation); the lower side allows float rounding of the grid maximum only.
    """
    k = order_s_kernel(s)
    for m in range(s + 3):
        true = ref_true_sup(s, m)
        lip = float(np.sum(np.abs(ref_coeffs(s, m + 1)))) if m < s + 2 else 0.0
        rounding = EVAL_TOL_FACTOR * float(np.sum(np.abs(ref_coeffs(s, m))))
        got = k.sup_abs(m)
        assert got >= true - rounding, (m, got, true)
        assert got <= (true + 0.5 * SUP_GRID_STEP * lip + rounding) * (1 + SUP_SAFETY), (m, got - true, 0.5 * SUP_GRID_STEP * lip)


# ============================================================================= estimate.py: exact evaluation
def _direct_sum(sample: np.ndarray, h: float, s: int, b: np.ndarray, deriv: bool) -> np.ndarray:
    """1/(n1 h^(1+deriv)) sum over ALL samples of kappa^(deriv)((b - B_i)/h), reference kernel."""
    t = (np.asarray(b, dtype=float)[..., None] - sample) / h
    return ref_eval(s, t, int(deriv)).sum(axis=-1) / (sample.size * h ** (1 + int(deriv)))


def _queries(rng: np.random.Generator, sample: np.ndarray, h: float) -> np.ndarray:
    lo, hi = float(sample.min()), float(sample.max())
    q = np.concatenate(
        [
            rng.uniform(lo - 1.5 * h, hi + 1.5 * h, 60),  # overlapping windows, unsorted
            sample[::5],  # at samples
            sample[::7] + h,  # window edges exactly
            sample[::7] - h,
            lo - 10.0 - np.arange(9.0),  # far left: empty windows (several consecutive queries)
            hi + 10.0 + np.arange(9.0),  # far right
        ]
    )
    return rng.permutation(q)


@pytest.mark.parametrize("block", [1, 7, 64, None])
@pytest.mark.parametrize("s", [2, 4, 8, 12])
def test_exact_evaluation_with_small_blocks_is_the_full_direct_sum(s: int, block, monkeypatch: pytest.MonkeyPatch) -> None:
    """pdf_exact / dpdf_exact = the full double sum whatever the block budget (no sample skipped or counted twice)."""
    rng = np.random.default_rng(20240611 + s)
    sample = np.concatenate([rng.normal(1.0, 0.4, 37), [0.8, 0.8, 0.8]])  # a few ties
    h = 0.35
    est = kde(sample, h, s=s, points_per_bandwidth=4)
    if block is not None:
        monkeypatch.setattr(estimate_mod, "_EXACT_BLOCK", block)
    q = _queries(rng, sample, h)
    for deriv in (False, True):
        tol = EVAL_TOL_FACTOR * float(np.sum(np.abs(ref_coeffs(s, int(deriv))))) / h ** (1 + int(deriv))
        with _deadline(DEADLINE_S):
            got = est.dpdf_exact(q) if deriv else est.pdf_exact(q)
            got2d = est.dpdf_exact(q.reshape(2, -1)) if deriv else est.pdf_exact(q.reshape(2, -1))
        ref = _direct_sum(sample, h, s, q, deriv)
        assert got.shape == q.shape and got2d.shape == (2, q.size // 2)
        assert np.max(np.abs(got - ref)) <= tol
        assert np.max(np.abs(got2d.ravel() - ref)) <= tol
        far = np.abs(q - 1.0) > 9.0
        assert np.all(got[far] == 0.0)
        one = est.dpdf_exact(float(q[0])) if deriv else est.pdf_exact(float(q[0]))
        assert isinstance(one, float) and abs(one - ref[0]) <= tol


@pytest.mark.parametrize("side", [-1.0, 1.0])
def test_exact_evaluation_entirely_outside_the_sample_is_zero(side: float) -> None:
    """Every query beyond min B - h (or max B + h): empty windows, rho_hat = rho_hat' = 0."""
    est = kde(np.array([0.0, 0.1, 0.5]), 0.2)
    q = 0.25 + side * np.array([1.0, 2.0, 3.0, 5.0])
    assert np.all(est.pdf_exact(q) == 0.0) and np.all(est.dpdf_exact(q) == 0.0)
    assert est.pdf_exact(np.array([])).shape == (0,)


# ============================================================================= estimate.py: kde() arguments and flags
def test_points_per_bandwidth_accepts_the_cap_and_rejects_one_more(monkeypatch: pytest.MonkeyPatch) -> None:
    """M = m_cap builds, M = m_cap + 1 is a ValueError naming [2, m_cap]; m_cap for s + 3 Taylor rows.

    The table cap is lowered to 2^13 entries so that the largest admissible table is small; the
    table of kappa_s holds degree + 1 = s + 3 Taylor rows.
    """
    monkeypatch.setattr(binning_mod, "MAX_TABLE_ENTRIES", 2**13)
    sample = np.array([0.0, 0.3, 1.0, 2.0])
    h = 0.25
    for s in (2, 6):
        m_cap = binning_mod.table_cap(np.sort(sample), h, s + 3)
        assert m_cap == int((2**13 / (s + 3) - 8) / (2.0 / h + 2.0))  # the documented capacity
        assert m_cap > binning_mod.table_cap(np.sort(sample), h, s + 4)  # one row more would lower it
        est = kde(sample, h, s=s, points_per_bandwidth=m_cap)
        assert est.points_per_bandwidth == m_cap
        q = np.linspace(-0.3, 2.3, 53)
        assert np.max(np.abs(est.pdf(q) - _direct_sum(sample, h, s, q, False))) <= est.pdf_error_bound + 1e-12
        with pytest.raises(ValueError, match=rf"valid range: \[2, {m_cap}\]"):
            kde(sample, h, s=s, points_per_bandwidth=m_cap + 1)


def _rtol_for_equality(e: float, m: float) -> float:
    """A float r with r * (m - e) == e exactly (the boundary of the meets_rtol condition)."""
    d = m - e
    r = e / d
    for _ in range(64):
        if r * d == e:
            return r
        r = np.nextafter(r, np.inf) if r * d < e else np.nextafter(r, -np.inf)
    raise AssertionError("no float rtol on the boundary")  # pragma: no cover


def test_meets_rtol_is_its_documented_condition() -> None:
    """meets_rtol == (e0 <= rtol (m0 - e0)) and (e1 <= rtol (m1 - e1)), also on and just across the boundary."""
    sample = np.array([0.0, 0.05, 0.4, 1.0])
    h, M = 0.3, 3
    base = kde(sample, h, points_per_bandwidth=M)
    e0, e1 = base.pdf_error_bound, base.dpdf_error_bound
    m0, m1 = base.max_pdf_nodes, base.max_abs_dpdf_nodes
    assert 0 < e0 < m0 and 0 < e1 < m1
    r_eq = _rtol_for_equality(e1, m1)  # e1 == r (m1 - e1): the rho' condition holds with equality
    r_mid = e1 / m1  # e1 > r (m1 - e1) but e1 < r (m1 + e1): fails, just
    assert e0 <= r_mid * (m0 - e0)  # here the rho condition holds: the rho' one decides
    for rtol, expected in ((r_eq, True), (r_mid, False), (1.0, True), (e0 / m0, False)):
        est = kde(sample, h, rtol=rtol, points_per_bandwidth=M)
        assert (est.pdf_error_bound, est.dpdf_error_bound, est.max_pdf_nodes) == (e0, e1, m0)
        want = bool(e0 <= rtol * (m0 - e0) and e1 <= rtol * (m1 - e1))
        assert est.meets_rtol is want is expected, rtol
