"""prop:non-lebesgue-gradient and Lemma SM1.1 (lem:pv_directional_derivative): the principal-value gradient.

dJ/dK = PV int rho(b) b/(1 + bK) db is not a Lebesgue integral: int_{|b - b_s| > h} |phi_K| grows like
2 rho(b_s)|b_s|/|K| log(1/h) (prop (a), eq. phi_limit), yet the PV equals both one-sided directional
derivatives of J (prop (b), Lemma SM1.1: the moving pole b_h = -1/(K + h)).  Checked:

* exactly (sympy): the closed forms I_0, I_1 of Lemma SM1.1, their derivatives at 0, the pole shift
  Delta b = h/(K(K+h)), and the limits of the constant and linear terms;
* at 25 digits (mpmath, Richardson in h): the log slope, and PV = lim (J(K+h) - J(K))/h from both sides;
* numerics.grad at eps = 0 against the mpmath subtraction PV (the gradient contract).

Example
-------
>>> check_sm1_I0_derivative().passed
True
"""

from __future__ import annotations

from fractions import Fraction

import mpmath
import sympy as sp
from mpmath import mpf

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.eps_limits import ASYM_DPS, LEVELS, LIMIT_RTOL, Channel, channel, fmt, kstar, rel_err, richardson
from proofs_checks.result import CheckResult
from proofs_checks.symbolic import (METHOD_LIMIT, METHOD_SIMPLIFY, Kneg, Kreal, c, definite, delta, exact_check, h,
                                    is_identically_zero, make_result, y)

__all__ = [
    "check_sm1_I0_closed_form",
    "check_sm1_I0_derivative",
    "check_sm1_I1_closed_form",
    "check_sm1_I1_derivative",
    "check_sm1_pole_shift",
    "check_sm1_constant_term_limit",
    "check_sm1_linear_term_limit",
    "check_nonlebesgue_log_slope",
    "check_pv_directional_derivative",
    "check_pv_numerics",
]


def _I0_exact() -> sp.Expr:
    # log|1 - c/y| = log|y - c| - log|y|, split where the arguments change sign (0 < c < delta)
    part = definite(sp.log(c - y), y, -delta, c) + definite(sp.log(y - c), y, c, delta)
    return part - 2 * definite(sp.log(y), y, 0, delta)


def _I0_printed() -> sp.Expr:
    return (delta - c) * sp.log(delta - c) + (delta + c) * sp.log(delta + c) - 2 * delta * sp.log(delta)


def _I1_printed() -> sp.Expr:
    return sp.Rational(1, 2) * (delta**2 - c**2) * sp.log((delta - c) / (delta + c)) - c * delta


def check_sm1_I0_closed_form() -> CheckResult:
    """Lemma SM1.1: ``I_0(c) = int_{-d}^{d} log|1-c/y| dy = (d-c)log(d-c) + (d+c)log(d+c) - 2d log d`` (0<c<d)."""
    gap = sp.Symbol("p", positive=True)  # delta = c + p encodes 0 < c < delta
    e = sp.expand_log((_I0_exact() - _I0_printed()).subs(delta, c + gap), force=True)  # all log args > 0
    return make_result("identity.sm1_I0_closed_form", "Lemma SM1.1 (constant term)", _I0_printed(),
                   sp.simplify(_I0_exact()), is_identically_zero(e),
                   "sympy: integrate log|y-c| - log|y| piecewise (delta = c + p), compare", "")


def check_sm1_I0_derivative() -> CheckResult:
    """``I_0'(0) = log 1 = 0`` (Lemma SM1.1)."""
    d0 = sp.limit(sp.diff(_I0_printed(), c), c, 0, "+")
    return exact_check("identity.sm1_I0_derivative", "Lemma SM1.1", sp.Integer(0), d0)


def check_sm1_I1_closed_form() -> CheckResult:
    """``I_1(c) = int y log|1-c/y| dy = (1/2)(d^2-c^2) log((d-c)/(d+c)) - c d`` (Lemma SM1.1, linear term)."""
    exact = (definite(y * sp.log(c - y), y, -delta, c) + definite(y * sp.log(y - c), y, c, delta)
             - definite(y * sp.log(y), y, 0, delta) - definite(y * sp.log(-y), y, -delta, 0))
    gap = sp.Symbol("p", positive=True)  # delta = c + p encodes 0 < c < delta
    e = sp.expand_log((exact - _I1_printed()).subs(delta, c + gap), force=True)  # all log args > 0
    return make_result("identity.sm1_I1_closed_form", "Lemma SM1.1 (linear term)", _I1_printed(), sp.simplify(exact),
                   is_identically_zero(e), "sympy: integrate y(log|y-c| - log|y|) piecewise (delta = c + p), compare", "")


def check_sm1_I1_derivative() -> CheckResult:
    """``I_1'(0) = -2 delta`` (Lemma SM1.1)."""
    d0 = sp.limit(sp.diff(_I1_printed(), c), c, 0, "+")
    return exact_check("identity.sm1_I1_derivative", "Lemma SM1.1", -2 * delta, d0)


def check_sm1_pole_shift() -> CheckResult:
    """``Delta b = b_h - b_0 = h/(K(K+h))``, ``1 + b(K+h) = (K+h)(y - Delta b)``, and the log split (Lemma SM1.1)."""
    K = Kreal
    b0, bh = -1 / K, -1 / (K + h)
    dB = h / (K * (K + h))
    e1 = (bh - b0) - dB
    e2 = (1 + (b0 + y) * (K + h)) - (K + h) * (y - dB)
    # ratio inside the log: (1+b(K+h))/(1+bK) = (1 + h/K)(1 - Delta b / y)
    e3 = (1 + (b0 + y) * (K + h)) / (1 + (b0 + y) * K) - (1 + h / K) * (1 - dB / y)
    dB_over_h = sp.limit(dB / h, h, 0)
    ok = all(is_identically_zero(e) for e in (e1, e2, e3)) and is_identically_zero(dB_over_h - 1 / K**2)
    return make_result("identity.sm1_pole_shift", "Lemma SM1.1 (pole shift)",
                   "b_h - b_0 = h/(K(K+h)); 1+b(K+h) = (K+h)(y - Delta b); Delta b/h -> 1/K^2",
                   f"residuals {[sp.simplify(e) for e in (e1, e2, e3)]}, Delta b/h -> {dB_over_h}", ok,
                   METHOD_SIMPLIFY, "sign of the pole shift as printed is correct")


def check_sm1_constant_term_limit() -> CheckResult:
    """Constant term: ``2d rho0 h^-1 log(1+h/K) + rho0 h^-1 I_0(Delta b) -> 2 d rho0/K = PV int rho0 (b0+y)/(Ky) dy``."""
    K = Kneg
    r0 = sp.Symbol("rho_0", positive=True)
    dB = h / (K * (K + h))
    I0 = _I0_printed().subs(c, dB)  # I_0 is even in c, so the closed form holds for either sign of Delta b
    lim = sp.limit(2 * delta * r0 * sp.log(1 + h / K) / h + r0 * I0 / h, h, 0)
    b0 = -1 / K
    # PV int_{-d}^{d} (b0 + y)/(K y) dy = (1/K)[b0 * PV int dy/y + 2d] = 2d/K
    pv = r0 / K * (b0 * 0 + definite(sp.Integer(1), y, -delta, delta))
    ok = is_identically_zero(lim - 2 * delta * r0 / K) and is_identically_zero(pv - 2 * delta * r0 / K)
    gap = sp.Symbol("p", positive=True)
    even = is_identically_zero(sp.expand_log((_I0_printed().subs(c, -c) - _I0_printed()).subs(delta, c + gap), force=True))
    return make_result("identity.sm1_constant_term_limit", "Lemma SM1.1 (constant term)", "2*delta*rho_0/K",
                   f"limit {sp.simplify(lim)}; PV {sp.simplify(pv)}; I_0 even in c: {even}", ok and even,
                   METHOD_LIMIT, "")


def check_sm1_linear_term_limit() -> CheckResult:
    """Linear term: ``h^-1 I_1(Delta b) -> -2d/K^2`` and ``PV int rho1 y(b0+y)/(Ky) dy = 2 d b0 rho1/K = -2 d rho1/K^2``."""
    K = Kneg
    r1 = sp.Symbol("rho_1", real=True)
    dB = h / (K * (K + h))
    I1 = _I1_printed().subs(c, dB)  # I_1 is odd in c (check below), valid for either sign
    lim = sp.limit(I1 / h, h, 0)
    b0 = -1 / K
    pv = r1 * definite((b0 + y) / K, y, -delta, delta)  # the y's cancel: no singularity left
    gap = sp.Symbol("p", positive=True)
    odd = is_identically_zero(sp.expand_log((_I1_printed().subs(c, -c) + _I1_printed()).subs(delta, c + gap), force=True))
    ok = (is_identically_zero(lim + 2 * delta / K**2) and is_identically_zero(pv - 2 * delta * b0 * r1 / K)
          and is_identically_zero(pv + 2 * delta * r1 / K**2) and odd)
    return make_result("identity.sm1_linear_term_limit", "Lemma SM1.1 (linear term)",
                   "h^-1 I_1(Delta b) -> -2 delta/K^2; PV = 2 delta b0 rho1/K = -2 delta rho1/K^2",
                   f"limit {sp.simplify(lim)}; PV {sp.simplify(pv)}; I_1 odd in c: {odd}", ok, METHOD_LIMIT, "")


def _interior_gain(md: mpr.MpDensity) -> mpf:
    with mpmath.workdps(ASYM_DPS + 10):
        return -1 / (md.lo + (md.hi - md.lo) * mpf("0.3"))


def check_nonlebesgue_log_slope(density: Channel) -> CheckResult:
    """int_{|b-b_s|>h} |phi_K| db grows like c log(1/h), c = 2 rho(b_s)|b_s|/|K| (prop:non-lebesgue-gradient(a)).

    |phi_K(b_s+s)| = rho(b_s+s)|b_s+s|/(|K||s|) -> rho(b_s)|b_s|/(|K||s|) on both sides.
    Measured: S_k = (A(h_{k+1}) - A(h_k))/log 2 for h_k = 1e-5 2^-k, Richardson in h.  K = K*.
    """
    md, _, label = channel(density)
    ks = kstar(md)
    hs = [Fraction(1, 10**5 * 2**k) for k in range(LEVELS + 1)]
    A = [mpr.abs_gradient_truncated(md, ks.k_star, h, ASYM_DPS + 5) for h in hs]
    with mpmath.workdps(ASYM_DPS + 5):
        S = [(A[i + 1] - A[i]) / mpmath.log(2) for i in range(LEVELS)]
        pred = 2 * md.pdf(ks.b_sing) * abs(ks.b_sing) / abs(ks.k_star)
    lim, est = richardson(S)
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.nonlebesgue_log_slope[{label}]", ref="prop:non-lebesgue-gradient(a), eq. (phi_limit)",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="mpmath: Richardson of the slope of int_{|s|>h}|phi_K| against log(1/h), h = 1e-5*2^-k", error_kind="rel",
        reason="6-level Richardson on 41-digit data", detail=f"estimate {fmt(est, 3)}; A(1e-3) = {fmt(A[0], 12)}",
    )


def check_pv_directional_derivative(density: Channel) -> CheckResult:
    """PV int phi_K = lim_{h↓0} (J(K+h)-J(K))/h = lim_{h↑0} (prop:non-lebesgue-gradient(b), Lemma SM1.1).

    K with b_s = b_min + 0.3 (b_max - b_min) (not stationary); h = +-1e-4 2^-k, Richardson in h.
    """
    md, _, label = channel(density)
    k = _interior_gain(md)
    pv = mpr.grad(md, k, 0, ASYM_DPS)
    j0 = mpr.cost(md, k, 0, ASYM_DPS + 10)
    lims = {}
    for sgn in (+1, -1):
        seq = []
        for j in range(LEVELS):
            with mpmath.workdps(ASYM_DPS + 10):
                h = sgn * mpf(1) / (10**4 * 2**j)
                kh = k + h
            jh = mpr.cost(md, kh, 0, ASYM_DPS + 10)
            with mpmath.workdps(ASYM_DPS + 10):
                seq.append((jh - j0) / h)
        lims[sgn] = richardson(seq)[0]
    err = max(rel_err(lims[1], pv), rel_err(lims[-1], pv))
    return CheckResult(
        name=f"asymptotics.pv_directional_derivative[{label}]", ref="prop:non-lebesgue-gradient(b); Lemma SM1.1",
        reference=fmt(pv), value=f"h>0: {fmt(lims[1])}; h<0: {fmt(lims[-1])}", error=err, tolerance=LIMIT_RTOL,
        passed=err <= LIMIT_RTOL, method="Richardson of mpmath difference quotients of J (no PV in them)", error_kind="rel",
        reason="6-level Richardson on 42-digit J values", detail=f"K = {fmt(k, 16)}",
    )


def check_pv_numerics(density: Channel) -> CheckResult:
    """numerics.grad at eps = 0 (PV) vs the mpmath subtraction PV at K* and at the interior gain (contract)."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_pv_numerics needs a numerics density")
    worst, where = 0.0, ""
    for k in (float(kstar(md).k_star), float(_interior_gain(md))):
        a, b = numerics.grad(nd, k), float(mpr.grad(md, k, 0, 30))
        e = abs(a - b)
        scaled = min(e / 1e-14, e / (1e-13 * abs(b)) if b else float("inf"))
        if scaled >= worst:
            worst, where = scaled, f"K = {k!r}: {a!r} vs {b!r} (abs err {e:.3g})"
    return CheckResult(
        name=f"asymptotics.pv_numerics[{label}]", ref="prop:non-lebesgue-gradient(b)", reference="mpmath PV by subtraction",
        value=where, error=worst, tolerance=1.0, passed=worst <= 1.0, method="numerics.grad(rho, K) vs mp_reference.grad",
        error_kind="contract ratio (err / max(1e-14, 1e-13 |ref|))", reason="the issue's eps = 0 gradient contract",
    )
