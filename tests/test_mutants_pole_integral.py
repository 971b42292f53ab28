"""The dispatcher pole_integral (numerics.pole_quadrature.integral) branch by branch, against references
independent of the code: closed forms for f = 1 (v = 1 + bK),

    PV int 1/v db = log|v(hi)/v(lo)| / K,     int log|v| db = [v log|v| - v] / K,
    int v/(v^2 + eps^2) db = [log(v^2 + eps^2)] / (2K),     int |v|^0 db = hi - lo,

and mpmath.quad at 30 digits (mpmath.workdps), split at the pole, the kinks and the endpoints (tanh-sinh
handles the algebraic and logarithmic endpoint singularities there), a principal value by subtracting
f(b_s).  The paths: a pole exactly on an endpoint (lo = 0.5, hi = 2 and K = -2 or -0.5: exact), poles
outside near and far, kinks, endpoint_singular with an f like sqrt(b - lo), eps > 0 kernels, a support
that contains b = 0, a vector of gains mixing the branches, and the error=True estimate, which must
bound the true error.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from numerics.pole_quadrature import pole_integral

#: the pole quadrature's accuracy target (issue 14: agreement with QUADPACK's cauchy weight <= 1e-13),
#: relative to max(1, |reference|)
TOL = 1e-13
#: the rounding of the partial integrals, which the error estimate does not see (module docstring: "an
#: estimate, not a bound"; measured up to ~25 ulps of max(1, |I|) here), relative to max(1, |reference|)
ROUNDING = 1e-14
LO, HI = 0.5, 2.0  # K = -1/LO = -2 and K = -1/HI = -0.5 put the pole exactly on an endpoint
K_LO, K_HI = -2.0, -0.5


def one(b):
    return np.ones_like(b)


def _close(got, ref, tol: float = TOL) -> None:
    got, ref = np.asarray(got, dtype=float), np.asarray(ref, dtype=float)
    assert np.all(np.abs(got - ref) <= tol * np.maximum(1.0, np.abs(ref))), (got, ref, got - ref)


def _bounds(val, err, ref) -> None:
    """error=True: the estimate bounds the true error up to the rounding it does not see (and is small: the
    rule converged)."""
    val, err, ref = (np.asarray(x, dtype=float) for x in (val, err, ref))
    assert np.all(np.abs(val - ref) <= err + ROUNDING * np.maximum(1.0, np.abs(ref))), (val - ref, err)
    assert np.all(err <= TOL * np.maximum(1.0, np.abs(ref))), err


def _mp_quad(g, points) -> float:
    """int g over the sorted, distinct points, 30 digits."""
    with mpmath.workdps(30):
        pts = sorted({mpmath.mpf(p) for p in points})
        return float(mpmath.quad(g, pts))


def _mp_pv(F, K: float, lo: float, hi: float, kinks=()) -> float:
    """PV int F(b)/(1 + bK) db = (1/K)[int (F - F(b_s))/(b - b_s) db + F(b_s) log((hi - b_s)/(b_s - lo))]."""
    with mpmath.workdps(30):
        k = mpmath.mpf(K)
        s = -1 / k
        fs = F(s)
        g = lambda b: (F(b) - fs) / (b - s) if b != s else mpmath.mpf(0)  # noqa: E731 (a node on b_s: weight ~0)
        pts = sorted({mpmath.mpf(p) for p in (lo, hi, *kinks)} | {s})
        val = mpmath.quad(g, pts) + fs * mpmath.log((hi - s) / (s - lo))
        return float(val / k)


def _log_closed(K: float, lo: float = LO, hi: float = HI) -> float:
    """int_lo^hi log|1 + bK| db (also with v = 0 at an endpoint: v log|v| -> 0)."""
    def F(b):
        v = 1.0 + b * K
        return (v * math.log(abs(v)) - v if v != 0.0 else 0.0) / K
    return F(hi) - F(lo)


def _pv_closed(K: float, lo: float = LO, hi: float = HI) -> float:
    return math.log(abs((1.0 + hi * K) / (1.0 + lo * K))) / K


# ----------------------------------------------------------------------------- defaults and the error floor

def test_default_eps_is_zero() -> None:
    """Without eps the reg kernel v/(v^2 + eps^2) is the Cauchy kernel 1/v and abspow |v|^p is |v|^0 = 1."""
    K = np.array([-1.25, -0.8, 0.3])  # poles at 0.8 and 1.25 inside, -3.3 outside
    _close(pole_integral(one, K, LO, HI, (), "reg"), [_pv_closed(k) for k in K])
    _close(pole_integral(one, K, LO, HI, (), "abspow"), np.full(3, HI - LO))


def test_error_estimate_floor_is_eight_ulps() -> None:
    """A far pole with f = 1: both rules resolve 1/(1 + bK) to the last bits, so err is the documented rounding
    term 8 ulps of |I| plus |I_default - I_refined| (measured <= 1.5 ulps here): <= 11 ulps, and it still bounds
    the true error (a few ulps)."""
    K = np.array([-0.1, -0.2, 3.0, -0.05])  # poles at 10, 5, -1/3, 20: all at least L from [0.5, 2]
    val, err = pole_integral(one, K, LO, HI, (), "pv", error=True)
    ref = np.array([_pv_closed(k) for k in K])
    assert np.all(np.abs(val - ref) <= err)
    assert np.all(err <= 11 * 2.0**-52 * np.abs(val)), err / (2.0**-52 * np.abs(val))


# ----------------------------------------------------------------------------- pole exactly on an endpoint

@pytest.mark.parametrize("kernel, eps", [("log", 0.0), ("reglog", 0.0), ("abspow", 0.5), ("sgnpow", 0.5)])
def test_pole_on_either_endpoint_closed_form(kernel, eps) -> None:
    """f = 1, the pole on lo and on hi, with a gain inside and one outside in the same call.  (p >= 0: below
    T_FLOOR = 1e-20 of the slot the rule does not resolve t^p, an error ~ T_FLOOR^(1 + p), 4e-12 for p = -1/2.)"""
    K = np.array([K_LO, K_HI, -1.0, 0.4])
    got, err = pole_integral(one, K, LO, HI, (), kernel, eps, error=True)
    if kernel in ("log", "reglog"):
        ref = [_log_closed(k) for k in K]
    else:  # int |v|^p db and int sign(v) |v|^p db: antiderivative sign(v) |v|^(p+1) / ((p+1) K), |v|^(p+1) / ...
        p = eps

        def F(b, k):
            v = 1.0 + b * k
            return (abs(v) ** (p + 1) * (math.copysign(1.0, v) if kernel == "abspow" else 1.0)) / ((p + 1) * k)

        ref = [F(HI, k) - F(LO, k) for k in K]
    _close(got, ref)
    _bounds(got, err, ref)


def test_pv_on_an_endpoint_where_f_vanishes() -> None:
    """The improper principal value with the pole on an endpoint exists when f vanishes there:
    f = (b - lo)^1.5 with K = -1/lo gives int -lo sqrt(b - lo) = -(2/3) lo L^1.5; f = (hi - b)^1.5 with
    K = -1/hi gives int hi sqrt(hi - b) = (2/3) hi L^1.5.  The sqrt(t) at the pole needs the logarithmic
    panels.  (f = sqrt(b - lo) would not do: b - lo is rounded to ulps of lo, and f/t blows that up near t = 0.)"""
    L = HI - LO
    got = pole_integral(lambda b: np.maximum(b - LO, 0.0) ** 1.5, np.array([K_LO]), LO, HI, (), "pv")
    _close(got, [-2.0 / 3.0 * LO * L**1.5])
    got = pole_integral(lambda b: np.maximum(HI - b, 0.0) ** 1.5, np.array([K_HI]), LO, HI, (), "pv")
    _close(got, [2.0 / 3.0 * HI * L**1.5])


def _kinked(b):
    return 1.0 + np.abs(b - 1.0)


def _kinked_mp(b):
    return 1 + abs(b - 1)


@pytest.mark.parametrize("kernel, eps", [("log", 0.0), ("reg", 0.5), ("reglog", 0.5), ("raw", 0.5)])
def test_pole_on_an_endpoint_with_a_kink(kernel, eps) -> None:
    """f = 1 + |b - 1| declared kinked at 1: slot 0 [0, 0.5] from the pole to the kink (plain panel to the
    analytic cut eps/(2|K|) = 0.125, then logarithmic), slot 1 [0.5, 1.5] from the kink on."""
    kern = {
        "log": lambda v: mpmath.log(abs(v)),
        "reg": lambda v: v / (v * v + eps * eps),
        "reglog": lambda v: mpmath.log(v * v + eps * eps) / 2,
        "raw": lambda v: (eps * eps - v * v) / (v * v + eps * eps) ** 2,
    }[kernel]
    K = np.array([K_LO, K_HI])
    got, err = pole_integral(_kinked, K, LO, HI, (1.0,), kernel, eps, error=True)
    ref = [_mp_quad(lambda b, k=k: _kinked_mp(b) * kern(1 + b * k), (LO, 1.0, HI)) for k in K]
    _close(got, ref)
    _bounds(got, err, ref)


@pytest.mark.parametrize("at_lo", [True, False])
def test_pole_on_an_endpoint_singular_far_end(at_lo) -> None:
    """Pole on one endpoint, f with a sqrt singularity at the other one (flagged): the far end is graded."""
    if at_lo:
        K, f, fm, sing = K_LO, (lambda b: np.sqrt(np.maximum(HI - b, 0.0))), (lambda b: mpmath.sqrt(HI - b)), (False, True)
    else:
        K, f, fm, sing = K_HI, (lambda b: np.sqrt(np.maximum(b - LO, 0.0))), (lambda b: mpmath.sqrt(b - LO)), (True, False)
    for kernel, eps in [("log", 0.0), ("reg", 0.5)]:
        kern = (lambda v: mpmath.log(abs(v))) if kernel == "log" else (lambda v: v / (v * v + eps * eps))
        got, err = pole_integral(f, np.array([K]), LO, HI, (), kernel, eps, sing, error=True)
        ref = [_mp_quad(lambda b: fm(b) * kern(1 + b * K), (LO, HI))]
        _close(got, ref)
        _bounds(got, err, ref)


def test_pole_rounding_onto_lo_from_below() -> None:
    """A pole just below lo whose rounded -1/K equals lo (lo = 0.8, K = -1.25: the pole is 4.4e-17 below
    0.8) is outside: its side is read from the error-free distance (it crashed with a NaN slot before)."""
    lo, hi, K = 0.8, 2.0, -1.25
    assert -1.0 / K == lo and 1 + Fraction(lo) * Fraction(K) < 0  # the float 0.8 is above 1/1.25: pole below lo
    got = pole_integral(lambda b: 1.0 + b, np.array([K]), lo, hi, (), "log")  # f not symmetric about the pole
    _close(got, [_mp_quad(lambda b: (1 + b) * mpmath.log(abs(1 + b * mpmath.mpf(K))), (lo, hi))])


# ----------------------------------------------------------------------------- endpoint_singular flags

@pytest.mark.parametrize("kernel, eps", [("pv", 0.0), ("log", 0.0), ("reg", 0.01)])
def test_inside_with_a_singular_left_endpoint(kernel, eps) -> None:
    """f = sqrt(b - lo) (1 + b), endpoint_singular = (True, False), poles inside near either end and in the
    middle: the shell or the remainder reaching lo must be graded (the Cauchy fast path does not grade).
    (reg: eps/(2|K|) < 0.01, below the shell radius; see the xfail test below for a larger eps.)"""
    f = lambda b: np.sqrt(np.maximum(b - LO, 0.0)) * (1.0 + b)  # noqa: E731
    fm = lambda b: mpmath.sqrt(b - LO) * (1 + b)  # noqa: E731
    poles = np.array([0.51, 0.7, 1.3, 1.9])
    K = -1.0 / poles
    got, err = pole_integral(f, K, LO, HI, (), kernel, eps, (True, False), error=True)
    if kernel == "pv":
        ref = [_mp_pv(fm, k, LO, HI) for k in K]
    elif kernel == "log":
        ref = [_mp_quad(lambda b, k=k: fm(b) * mpmath.log(abs(1 + b * mpmath.mpf(k))), (LO, -1 / mpmath.mpf(k), HI))
               for k in K]
    else:
        ref = [_mp_quad(lambda b, k=k: fm(b) * (1 + b * k) / ((1 + b * k) ** 2 + eps * eps), (LO, -1 / mpmath.mpf(k), HI))
               for k in K]
    _close(got, ref)
    _bounds(got, err, ref)


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="bug: _general_shell grades the plain panel at the pole only for the Cauchy kernel "
                          "(gr and cauchy); when eps/(2|K|) >= r the plain panel reaches the singular endpoint "
                          "and nothing is graded: error 8e-8 (eps = 0.05, pole 0.01 from lo), the estimate 6e-8")
def test_inside_singular_endpoint_within_the_analytic_cut() -> None:
    f = lambda b: np.sqrt(np.maximum(b - LO, 0.0))  # noqa: E731
    eps, pole = 0.05, 0.51
    k = -1.0 / pole
    got, err = pole_integral(f, np.array([k]), LO, HI, (), "reg", eps, (True, False), error=True)
    ref = [_mp_quad(lambda b: mpmath.sqrt(b - LO) * (1 + b * k) / ((1 + b * k) ** 2 + eps * eps), (LO, pole, HI))]
    _close(got, ref)
    _bounds(got, err, ref)


@pytest.mark.parametrize("side", ["left", "right"])
def test_far_pole_singular_endpoint_with_a_kink(side) -> None:
    """Pole far outside (composite Gauss-Legendre in b), f with a sqrt singularity at one endpoint (flagged)
    and a kink at 1.2 (two pieces): only the piece touching the singular endpoint is graded, at that end."""
    c = 1.2
    if side == "left":
        f = lambda b: np.sqrt(np.maximum(b - LO, 0.0)) * (1.0 + np.abs(b - c))  # noqa: E731
        fm = lambda b: mpmath.sqrt(b - LO) * (1 + abs(b - c))  # noqa: E731
        sing = (True, False)
    else:
        f = lambda b: np.sqrt(np.maximum(HI - b, 0.0)) * (1.0 + np.abs(b - c))  # noqa: E731
        fm = lambda b: mpmath.sqrt(HI - b) * (1 + abs(b - c))  # noqa: E731
        sing = (False, True)
    K = np.array([0.5, -0.2])  # poles at -2 and 5: more than L = 1.5 from the support
    for kinks in [(c,), ()]:
        if not kinks:  # no kink declared: f must then be smooth inside, use the sqrt factor alone
            f0 = (lambda b: np.sqrt(np.maximum(b - LO, 0.0))) if side == "left" else (lambda b: np.sqrt(np.maximum(HI - b, 0.0)))
            fm0 = (lambda b: mpmath.sqrt(b - LO)) if side == "left" else (lambda b: mpmath.sqrt(HI - b))
        else:
            f0, fm0 = f, fm
        got, err = pole_integral(f0, K, LO, HI, kinks, "pv", 0.0, sing, error=True)
        ref = [_mp_quad(lambda b, k=k: fm0(b) / (1 + b * k), (LO, c, HI)) for k in K]
        _close(got, ref)
        _bounds(got, err, ref)


# ----------------------------------------------------------------------------- a support containing b = 0

def test_support_around_zero_near_and_far_poles() -> None:
    """Support [-1, 1] (the near/far test measures distances from the endpoints, not from 0): poles 0.01
    outside either end and 0.5 outside (near: logarithmic panels), and far away (Gauss-Legendre in b)."""
    lo, hi = -1.0, 1.0
    poles = np.array([-1.01, 1.01, -1.5, 1.5, 3.5, -6.0])
    K = -1.0 / poles
    for kernel, closed in [("pv", _pv_closed), ("log", _log_closed)]:
        got, err = pole_integral(one, K, lo, hi, (), kernel, error=True)
        ref = [closed(k, lo, hi) for k in K]
        _close(got, ref)
        _bounds(got, err, ref)


def test_support_around_zero_finite_scale_far_pole() -> None:
    """f = cos(40 b) on [-1, 1] with scale 0.05: the far rule needs panels no longer than the scale."""
    lo, hi, W = -1.0, 1.0, 40.0
    K = np.array([-0.2, 0.25])  # poles at 5 and -4
    got, err = pole_integral(lambda b: np.cos(W * b), K, lo, hi, (), "log", 0.0, (False, False), 0.05, error=True)
    ref = [_mp_quad(lambda b, k=k: mpmath.cos(W * b) * mpmath.log(abs(1 + b * k)), np.linspace(lo, hi, 21)) for k in K]
    _close(got, ref)
    _bounds(got, err, ref)


# ----------------------------------------------------------------------------- many branches in one call

def test_vector_of_gains_mixing_branches() -> None:
    """One call with poles inside, on both endpoints, outside near on both sides and far: each row equals
    its closed form and the one-gain-at-a-time value."""
    poles = np.array([1.0, 0.5000001, 1.9999999, LO, HI, 0.45, 2.3, -3.0, 9.0])
    K = -1.0 / poles
    K[3], K[4] = K_LO, K_HI
    got, err = pole_integral(one, K, LO, HI, (), "log", error=True)
    ref = [_log_closed(k) for k in K]
    _close(got, ref)
    _bounds(got, err, ref)
    single = [float(pole_integral(one, np.array([k]), LO, HI, (), "log")[0]) for k in K]
    _close(single, ref)


# ----------------------------------------------------------------------------- high-degree polynomial, kinks

def test_high_degree_polynomial_with_a_kink_near_the_pole() -> None:
    """poly_degree = 20 (> the closed form's degree 4: the exact-polynomial quadrature of the fast path), f =
    (b/1.25)^20 below the kink 1.25 and 1 + (b - 1.25) above, poles 1e-8 .. 0.7 from the kink on either side:
    the slots beyond the kink's distance take logarithmic panels, which must stay short for e^(20 u)."""
    c, deg = 1.25, 20
    f = lambda b: np.where(b < c, (b / c) ** deg, 1.0 + (b - c))  # noqa: E731
    fm = lambda b: (b / c) ** deg if b < c else 1 + (b - c)  # noqa: E731
    off = np.logspace(-8, math.log10(0.7), 6)
    K = -1.0 / np.concatenate([c - off, c + off])
    got = pole_integral(f, K, LO, HI, (c,), "pv", poly_degree=deg)
    ref = [_mp_pv(fm, k, LO, HI, (c,)) for k in K]
    _close(got, ref)
