"""def:cauchy-regularized-log-growth-cost and prop:properties-J-epsilon: the regularized objective J_eps.

J_eps(K) = E[(1/2) log((1 + BK)^2 + eps^2)] (eq. reg_cost) is smooth, dJ_eps/dK = E[B(1+BK)/((1+BK)^2+eps^2)]
(prop (a)), and its bias is J_eps(K) - J(K) = pi rho(b_sing)/|K| eps + O(eps^2) (prop (c), eq. Jeps_bias;
App. B.1 and SM3 through the Frullani-type integral int_R (1/2) log(1 + 1/t^2) dt = pi).  Checked:

* exactly (sympy): the Frullani integral and its tail, the quadratic remainder, prop (a), the bias for a
  uniform density, the eps-uniform kernel bounds; the orders of the App. B.1 / SM3 remainder chains;
* at 25 digits (mpmath, Richardson in eps): (J_eps(K*) - J(K*))/eps and (J_eps* - J*)/eps -> pi rho(b*)/|K*|;
* numerics' float64 cost against mpmath at eps = 1e-3.

Example
-------
>>> r = check_frullani_integral()
>>> r.passed, r.value
(True, 'pi')
"""

from __future__ import annotations

import mpmath
import sympy as sp
from mpmath import mpf

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.eps_limits import (ASYM_DPS, LEVELS, LIMIT_RTOL, NUM_ABS, NUM_EPS, Channel, bias_seq, channel, digits,
                                      eps_list, fmt, keps_seq, kstar, over_eps, prediction_bias, prediction_persistence, rel_err,
                                      richardson)
from proofs_checks.exponent_algebra import METHOD_EXP, log_slope
from proofs_checks.result import CheckResult
from proofs_checks.symbolic import (METHOD_LIMIT, METHOD_SIMPLIFY, Kneg, Kpos, Kreal, T, b, definite, eps, exact_check,
                                    is_identically_zero, make_result, pole_factor, s, t, u, verified_antiderivative)

__all__ = [
    "check_frullani_integral",
    "check_frullani_tail",
    "check_t2_log_integral",
    "check_grad_eps_formula",
    "check_bias_uniform_exact",
    "check_pointwise_bounds",
    "check_appB1_quadratic_order",
    "check_sm3_quadratic_order",
    "check_bias_at_kstar",
    "check_bias_at_optimum",
    "check_bias_numerics",
]


def check_frullani_integral(claimed: sp.Expr = sp.pi) -> CheckResult:
    """``I_inf = int_R (1/2) log(1 + 1/t^2) dt = pi`` (App. B.1, SM3 "Frullani-type identity")."""
    value = sp.integrate(sp.log(1 + 1 / t**2) / 2, (t, -sp.oo, sp.oo))
    return exact_check("identity.frullani_integral", "App. B.1 / SM3 (I_inf)", claimed, value,
                       method="sympy integrate over R", detail_pass="I_inf = pi exactly")


def _frullani_tail_exact() -> sp.Expr:
    F = verified_antiderivative(sp.log(1 + 1 / t**2), t)  # = t log(1+1/t^2) + 2 atan t
    return sp.limit(F, t, sp.oo) - F.subs(t, T)  # two-sided tail of (1/2)log = one side of log


def check_frullani_tail(claimed_leading: sp.Expr = 1 / T) -> CheckResult:
    """``int_{|t|>T} (1/2)log(1+1/t^2) dt = 1/T + O(T^-3)`` (SM3, tail estimate)."""
    tail = _frullani_tail_exact()
    ser = sp.series(tail, T, sp.oo, 6).removeO()
    lead_ok = sp.limit(tail / claimed_leading, T, sp.oo) == 1
    next_finite = sp.limit((tail - claimed_leading) * T**3, T, sp.oo)
    passed = bool(lead_ok and next_finite.is_finite and next_finite != 0)
    return make_result(
        "identity.frullani_tail", "SM3 Step 1 (tail estimate)",
        f"{claimed_leading} + O(T**-3)", f"{sp.simplify(tail)} = {ser} + O(T**-7)", passed,
        METHOD_LIMIT,
        f"exact two-sided tail = pi - 2 atan(T) - T log(1+1/T^2); T^3 (tail - 1/T) -> {next_finite}",
    )


def check_t2_log_integral() -> CheckResult:
    """``int_{-T}^{T} t^2 log(1+1/t^2) dt = 2T + O(1)`` (SM3, quadratic remainder)."""
    val = definite(t**2 * sp.log(1 + 1 / t**2), t, -T, T)
    ser = sp.series(val, T, sp.oo, 2).removeO()
    lim = sp.limit(val - 2 * T, T, sp.oo)
    return make_result("identity.t2_log_integral", "SM3 Step 1 (quadratic remainder)", "2*T + O(1)",
                   f"{ser} + O(1/T**2)", bool(lim.is_finite), METHOD_LIMIT,
                   f"exact: int - 2T -> {lim} (finite), so 2T + O(1) holds")


def check_grad_eps_formula() -> CheckResult:
    """``d/dK (1/2)log((1+bK)^2+eps^2) = b(1+bK)/((1+bK)^2+eps^2)`` (prop:properties-J-epsilon (a))."""
    integrand = sp.log(pole_factor() ** 2 + eps**2) / 2
    return exact_check("identity.grad_eps_formula", "prop:properties-J-epsilon (a)",
                       b * pole_factor() / (pole_factor() ** 2 + eps**2), sp.diff(integrand, Kreal))


def check_bias_uniform_exact() -> CheckResult:
    """prop:properties-J-epsilon (c) for a uniform density, exactly: ``J_eps(K) - J(K) = pi rho eps/|K| + O(eps^2)``.

    Holds at every K whose pole lies inside ``[b_min, b_max]`` (K < 0, 1 + b_min K > 0 > 1 + b_max K).
    """
    u1, u2 = sp.Symbol("u_1", positive=True), sp.Symbol("u_2", negative=True)  # 1 + b_min K, 1 + b_max K
    K = Kneg
    rho0 = sp.Symbol("rho_0", positive=True)  # = 1/(b_max - b_min)
    F = verified_antiderivative(sp.log(1 + eps**2 / u**2) / 2, u)
    gap = rho0 / K * (F.subs(u, u2) - F.subs(u, u1))
    c1 = sp.simplify(sp.limit(gap / eps, eps, 0, "+"))
    c2 = sp.simplify(sp.limit((gap - c1 * eps) / eps**2, eps, 0, "+"))
    ok = is_identically_zero(c1 - sp.pi * rho0 / sp.Abs(K)) and bool(c2.is_finite)
    return make_result("identity.bias_uniform_exact", "prop:properties-J-epsilon (c), eq. (Jeps_bias)",
                   "pi*rho_0/|K| * eps + O(eps^2)", f"{c1} * eps + ({c2}) * eps**2 + ...", ok, METHOD_LIMIT,
                   "exact for uniform rho at any K with the pole inside the support (u_1 = 1 + b_min K, u_2 = 1 + b_max K)")


def check_pointwise_bounds() -> CheckResult:
    """Exact gaps of three eps-uniform bounds (prop (c), App. A):

    ``1/|K| - |K|s^2/(K^2s^2+eps^2) = eps^2/(|K|(K^2s^2+eps^2)) >= 0``;
    ``1/|v| - |v|/(v^2+eps^2) = eps^2/(|v|(v^2+eps^2)) >= 0``;
    ``|s|/K^2 - |s|^3/(K^2s^2+eps^2) = |s| eps^2/(K^2(K^2s^2+eps^2)) >= 0``.
    """
    v = sp.Symbol("v", real=True, nonzero=True)
    res = []
    for K in (Kpos, Kneg):
        D = K**2 * s**2 + eps**2
        res.append(1 / sp.Abs(K) - sp.Abs(K) * s**2 / D - eps**2 / (sp.Abs(K) * D))
        res.append(sp.Abs(s) / K**2 - sp.Abs(s) ** 3 / D - sp.Abs(s) * eps**2 / (K**2 * D))
    res.append(1 / sp.Abs(v) - sp.Abs(v) / (v**2 + eps**2) - eps**2 / (sp.Abs(v) * (v**2 + eps**2)))
    ok = all(is_identically_zero(r) for r in res)
    return make_result("identity.pointwise_bounds", "prop:unbiased-variance-psi-tilde (c); App. A Step 1",
                   "gaps are eps^2/(|K|D), |s|eps^2/(K^2 D), eps^2/(|v|(v^2+eps^2)) (all >= 0)",
                   f"residuals {[sp.simplify(r) for r in res]}", ok, METHOD_SIMPLIFY,
                   "all three bounds hold with an explicit nonnegative gap")


def check_appB1_quadratic_order(claimed: sp.Expr = sp.Integer(2)) -> CheckResult:
    """App. B.1: 'The quadratic remainder is O(eps) * eps/|K*| * int_{-T}^{T} t^2 log(1+1/t^2) dt = O(eps^2)'."""
    printed_chain = log_slope(eps * eps * (1 / eps), eps)  # O(eps) * eps * O(T) with T ~ 1/eps
    correct_chain = log_slope(eps**2 * eps * (1 / eps), eps)  # (eps t/K)^2 prefactor is O(eps^2)
    passed = is_identically_zero(printed_chain - claimed)
    detail = "" if passed else (
        f"FINDING (typo-level): as printed, O(eps) x eps x O(1/eps) = O(eps^{printed_chain}), not O(eps^2). "
        "The Taylor prefactor is (1/2)(eps t/K*)^2 rho'' = O(eps^2) (as SM3 writes it), giving "
        f"eps^2 x eps x O(1/eps) = O(eps^{correct_chain}); the conclusion O(eps^2) is right.")
    return make_result("exponent.appB1_quadratic_order", "App. B.1 (quadratic remainder)", f"eps^{claimed}",
                       f"printed chain eps^{printed_chain}; corrected chain eps^{correct_chain}", passed, METHOD_EXP, detail)


def check_sm3_quadratic_order(claimed: sp.Expr = sp.Integer(2)) -> CheckResult:
    """SM3: ``int t^2 log(1+1/t^2) = O(1/eps)`` times ``eps^3/|K*|^3`` is ``O(eps^2)``."""
    return exact_check("exponent.sm3_quadratic_order", "SM3 Step 1 (quadratic remainder)", claimed,
                       log_slope(eps**3 * (1 / eps), eps), method=METHOD_EXP)


def check_bias_at_kstar(density: Channel) -> CheckResult:
    """(J_eps(K*) - J(K*))/eps -> pi rho(b*)/|K*| (Prop 3.2(c), eq. Jeps_bias_at_Kstar)."""
    md, _, label = channel(density)
    seq = bias_seq(md)
    lim, est = richardson(seq)
    pred = prediction_bias(md)
    with mpmath.workdps(ASYM_DPS):
        corr = [(a - lim) / (mpf(e.numerator) / e.denominator) for a, e in zip(seq, eps_list())]
    c2, _ = richardson(corr[:-1])
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.bias_at_kstar[{label}]", ref="prop:properties-J-epsilon(c); App. B.1 eq. (Jeps_bias_at_Kstar)",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method=f"Richardson over eps = 1e-5*2^-k (k<{LEVELS}) of mpmath (J_eps(K*)-J(K*))/eps at {ASYM_DPS} digits",
        reason="6-level Richardson on 36-digit data: truncation < 1e-30", error_kind="rel",
        detail=f"digits of agreement {digits(err):.1f}; Richardson error estimate {fmt(est, 3)}; "
        f"measured O(eps) correction coefficient c2 = {fmt(c2, 20)}",
    )


def check_bias_at_optimum(density: Channel) -> CheckResult:
    """(J_eps* - J*)/eps -> pi rho(b*)/|K*| with J_eps* = J_eps(K_eps*) (Prop 3.2(c), eq. Jeps_bias)."""
    md, _, label = channel(density)
    ks = kstar(md)
    seq = over_eps([r.j_eps_star for r in keps_seq(md)], ks.j_star)
    lim, est = richardson(seq)
    pred = prediction_bias(md)
    corr = over_eps(seq, lim, dps=ASYM_DPS)
    c2, _ = richardson(corr[:-1])
    lp, _ = prediction_persistence(md)
    c2_k, _ = richardson([(a - lim) * e.denominator / e.numerator for a, e in zip(bias_seq(md), eps_list())][:-1])
    with mpmath.workdps(ASYM_DPS):
        c2_pred = c2_k - lp**2 / (2 * ks.hessian)
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.bias_at_optimum[{label}]", ref="prop:properties-J-epsilon(c), eq. (Jeps_bias); SM3",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of (J_eps(K_eps*)-J(K*))/eps; K_eps* by the secant method on the mpmath dJ_eps/dK",
        reason="6-level Richardson on 36-digit data", error_kind="rel",
        detail=f"digits {digits(err):.1f}; estimate {fmt(est, 3)}; O(eps) coefficient {fmt(c2, 20)} "
        f"(= c2 at K* - limit_pers^2/(2H) = {fmt(c2_pred, 20)})",
    )


def check_bias_numerics(density: Channel) -> CheckResult:
    """numerics (cost(K*, eps) - cost(K*))/eps at eps = NUM_EPS vs mpmath at the same float K*."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_bias_numerics needs a numerics density")
    kf = float(kstar(md).k_star)
    val = (numerics.cost(nd, kf, NUM_EPS) - numerics.cost(nd, kf)) / NUM_EPS
    with mpmath.workdps(ASYM_DPS):
        ref = (mpr.cost(md, kf, NUM_EPS, 30) - mpr.cost(md, kf, 0, 30)) / mpf(NUM_EPS)
    err = abs(val - float(ref))
    tol = 2 * NUM_ABS / NUM_EPS
    return CheckResult(
        name=f"asymptotics.bias_numerics[{label}]", ref="prop:properties-J-epsilon(c)", reference=fmt(ref, 17),
        value=repr(val), error=err, tolerance=tol, passed=err <= tol, method="numerics.cost vs mpmath at float K*, eps = 1e-3",
        reason="two float64 costs, each 1e-14 absolute, divided by eps", error_kind="abs",
        detail=f"numerics.bias_coefficient(K*) = {float(numerics.bias_coefficient(nd, kf))!r} vs mpmath "
        f"pi rho(b*)/|K*| = {fmt(prediction_bias(md), 20)}",
    )
