"""thm:variance-scaling-naive-estimator, exactly: the kernel integrals of E[psi^2] (App. B.2, SM4).

With t = K s/eps, E[psi^2] = (1/(eps K)) int_{T_-}^{T_+} f(s) t^2/(1+t^2)^2 dt (f = rho b^2): the constant
term gives pi rho/(2|K|^3 eps) (eq. variance_scaling), the linear term f_1/K^2 log|s_+/s_-| (the paper prints
sgn(K) f_1/K^2: a finding), the quadratic remainder is O(1), not O(eps) (a finding).  Each integral is taken
exactly (sympy) and the eps -> 0 limits compared with the printed expressions; a finding says what is wrong
and gives the corrected expression in ``detail``.

Example
-------
>>> check_cauchy_square_integral().passed
True
"""

from __future__ import annotations

import mpmath
import sympy as sp

from proofs_checks.exponent_algebra import METHOD_EXP, eta, log_slope, mu0
from proofs_checks.result import CheckResult
from proofs_checks.symbolic import (MPMATH_DPS, METHOD_LIMIT, METHOD_SIMPLIFY, T, Kneg, Kpos, definite, eps, exact_check,
                                    is_identically_zero, make_result, s, s_minus, s_minus_abs, s_plus, t,
                                    verified_antiderivative)

__all__ = [
    "REMAINDER_ABS_TOL",
    "check_cauchy_square_integral",
    "check_cauchy_square_tail",
    "check_linear_term_antiderivative",
    "check_linear_term_limit",
    "check_variance_constant_term",
    "check_variance_linear_term_sign",
    "check_variance_quadratic_term_order",
    "check_variance_remainder_endpoint_behaviour",
    "check_variance_leading_algebra",
    "check_naive_batch_size",
    "check_sm4_quadratic_order",
]


# R(K) from the variance at eps = 1e-7 vs its exact eps -> 0 limit: the omitted terms are
# O(eps) ~ 1e-6 (times O(10) constants) and the quad error is ~1e-20; 1e-4 separates both.
REMAINDER_ABS_TOL = 1e-4


def check_cauchy_square_integral(claimed: sp.Expr = sp.pi / 2) -> CheckResult:
    """``int_R t^2/(1+t^2)^2 dt = pi/2`` (Theorem 4.1 proof, SM4)."""
    value = sp.integrate(t**2 / (1 + t**2) ** 2, (t, -sp.oo, sp.oo))
    return exact_check("identity.cauchy_square_integral", "thm:variance-scaling-naive-estimator proof / SM4",
                       claimed, value, method="sympy integrate over R")


def check_cauchy_square_tail(claimed_two_sided: sp.Expr = 2 / T) -> CheckResult:
    """``int_{|t|>T} t^2/(1+t^2)^2 dt = 2/T + O(T^-3)`` -- both tails together (SM4)."""
    F = verified_antiderivative(t**2 / (1 + t**2) ** 2, t)
    one_side = sp.limit(F, t, sp.oo) - F.subs(t, T)
    two_sided = 2 * one_side  # the integrand is even
    ser = sp.series(two_sided, T, sp.oo, 6).removeO()
    lead_ok = sp.limit(two_sided / claimed_two_sided, T, sp.oo) == 1
    nxt = sp.limit((two_sided - claimed_two_sided) * T**3, T, sp.oo)
    passed = bool(lead_ok and nxt.is_finite)
    one_lead = sp.limit(one_side * T, T, sp.oo)
    return make_result(
        "identity.cauchy_square_tail", "SM4 constant term (tail), App. B.2 (i) 'O(2/T)'",
        f"{claimed_two_sided} + O(T**-3) (both tails)", f"{ser} + O(T**-7)", passed, METHOD_LIMIT,
        f"each one-sided tail is {one_lead}/T + O(T^-3); the paper's 2/T is the two-sided tail "
        f"(correct). For asymmetric limits T_-, T_+ the correction is 1/|T_+| + 1/|T_-| + O(T^-3).",
    )


def check_linear_term_antiderivative() -> CheckResult:
    """``d/dt (1/2)[log(1+t^2) + 1/(1+t^2)] = t^3/(1+t^2)^2`` (App. B.2 (ii), SM4)."""
    F = (sp.log(1 + t**2) + 1 / (1 + t**2)) / 2
    return exact_check("identity.linear_term_antiderivative", "App. B.2 (ii) / SM4 linear-in-t term",
                       t**3 / (1 + t**2) ** 2, sp.diff(F, t), method="sympy diff of the printed antiderivative")


def check_linear_term_limit() -> CheckResult:
    """``int_{T_-}^{T_+} t^3/(1+t^2)^2 dt -> log|s_+/s_-|`` with ``T_pm = K s_pm/eps`` (SM4)."""
    F = (sp.log(1 + t**2) + 1 / (1 + t**2)) / 2
    integral = F.subs(t, Kneg * s_plus / eps) - F.subs(t, Kneg * s_minus / eps)
    lim = sp.limit(integral, eps, 0, "+")
    claimed = sp.log(s_plus / s_minus_abs)
    rest = (1 / (1 + t**2)).subs(t, Kneg * s_plus / eps) - (1 / (1 + t**2)).subs(t, Kneg * s_minus / eps)
    rest_order = sp.limit(rest / eps**2, eps, 0, "+")
    passed = is_identically_zero(lim - claimed) and bool(rest_order.is_finite)
    return make_result("identity.linear_term_limit", "SM4 linear-in-t term", str(claimed), str(sp.simplify(lim)),
                   passed, METHOD_LIMIT,
                   f"the 1/(1+t^2) part is O(eps^2) (eps^-2 x it -> {sp.simplify(rest_order)}); "
                   "the limit of the oriented integral from T_- to T_+ is log|s_+/s_-| as printed")


def _kernel_moment(k: int, K: sp.Symbol) -> sp.Expr:
    """``int_{s_-}^{s_+} s^k K^2 s^2/(K^2 s^2+eps^2)^2 ds`` exactly (integrated in s)."""
    return definite(s**k * K**2 * s**2 / (K**2 * s**2 + eps**2) ** 2, s, s_minus, s_plus)


def check_variance_constant_term() -> CheckResult:
    """Constant term of E[psi^2]: ``int kernel = pi/(2|K| eps) + O(1)`` (Thm 4.1 proof, SM4)."""
    m0 = _kernel_moment(0, Kneg)
    lead = sp.pi / (2 * sp.Abs(Kneg) * eps)
    lim = sp.simplify(sp.limit(m0 - lead, eps, 0, "+"))
    tail_pred = -(1 / Kneg**2) * (1 / s_plus + 1 / (-s_minus))
    passed = bool(lim.is_finite) and is_identically_zero(lim - tail_pred)
    return make_result("identity.variance_constant_term", "thm:variance-scaling-naive-estimator; SM4 constant term",
                   f"{lead} + O(1)", f"{lead} + ({lim}) + o(1)", passed, METHOD_LIMIT,
                   "O(1) correction = -(1/K^2)(1/s_+ + 1/|s_-|), i.e. minus the two one-sided tails "
                   "1/|T_+| + 1/|T_-| times 1/(eps|K|), as the SM4 tail estimate implies")


def check_variance_linear_term_sign(claimed_factor: sp.Expr = sp.sign(Kneg) / Kneg**2) -> CheckResult:
    """Linear term of E[psi^2] (eq. R-form, App. B.2 (ii), SM4): coefficient of ``f_1 log|s_+/s_-|``.

    The paper prints ``R(K) = sgn(K) f_1/K^2 log|s_+/s_-| + O(1)``.  Computed exactly
    (no change of variable): ``int_{s_-}^{s_+} s K^2 s^2/(K^2 s^2+eps^2)^2 ds -> log|s_+/s_-|/K^2``.
    """
    m1 = _kernel_moment(1, Kneg)
    lim = sp.simplify(sp.limit(m1, eps, 0, "+"))
    logratio = sp.log(s_plus / s_minus_abs)
    derived_factor = sp.simplify(sp.expand_log(lim, force=True) / sp.expand_log(logratio, force=True))
    passed = is_identically_zero(derived_factor - claimed_factor)
    # independent numeric cross-check (mpmath) at K=-1, s_+=0.3, s_-=-0.7, eps=1e-4
    with mpmath.workdps(MPMATH_DPS):
        Kv, sp_v, sm_v, ev = mpmath.mpf(-1), mpmath.mpf("0.3"), mpmath.mpf("-0.7"), mpmath.mpf("1e-4")
        f = lambda x: x * Kv**2 * x**2 / (Kv**2 * x**2 + ev**2) ** 2  # noqa: E731
        num = mpmath.quad(f, [sm_v, -100 * ev, -ev, 0, ev, 100 * ev, sp_v])
        pred_correct = mpmath.log(sp_v / -sm_v) / Kv**2
        rel = float(abs(num - pred_correct) / abs(pred_correct))
    detail = (
        "" if passed else
        "FINDING: the log|s_+/s_-| coefficient is f_1/K^2, not sgn(K) f_1/K^2. For every gain of interest "
        "K < 0 (b_sing = -1/K > 0), so the printed R(K) has the wrong sign: correct leading remainder is "
        "R(K) = (f_1(K)/K^2) log|s_+/s_-| + O(1). Cause: SM4 substitutes t = K s/eps with ds = eps dt/|K| but "
        "keeps the oriented limits T_- -> T_+ (for K<0, T_- > 0 > T_+); the correct oriented form is "
        "E[psi^2] = (1/(eps K)) int_{T_-}^{T_+} f t^2/(1+t^2)^2 dt, whose linear term is (f_1/K^2) int t^3/(1+t^2)^2. "
        f"mpmath (K=-1, s_+=0.3, s_-=-0.7, eps=1e-4): integral = {mpmath.nstr(num, 12)} vs "
        f"log|s_+/s_-|/K^2 = {mpmath.nstr(pred_correct, 12)} (rel. diff {rel:.2e}); the printed sign predicts "
        f"{mpmath.nstr(-pred_correct, 12)}."
    )
    return make_result("identity.variance_linear_term_sign", "eq. (R-form); App. B.2 (ii); SM4 linear-in-t term",
                   f"{claimed_factor} * f_1 * log|s_+/s_-|", f"{derived_factor} * f_1 * log|s_+/s_-|",
                   passed, METHOD_LIMIT + " + mpmath quad cross-check", detail)


def check_variance_quadratic_term_order() -> CheckResult:
    """Quadratic remainder of E[psi^2] (App. B.2 (iii), SM4): the paper claims it is O(eps).

    With ``f(s) = f_0 + f_1 s + (f''/2) s^2`` the s^2 part contributes
    ``(f''/2) int s^2 K^2 s^2/(K^2 s^2+eps^2)^2 ds -> (f''/2)(s_+ - s_-)/K^2``: order 1.
    """
    m2 = _kernel_moment(2, Kneg)
    lim = sp.simplify(sp.limit(m2, eps, 0, "+"))
    passed = is_identically_zero(lim)  # O(eps) would mean the eps -> 0 limit is 0
    detail = (
        "" if passed else
        f"FINDING: the quadratic remainder is O(1), not O(eps): int s^2 * kernel -> {lim} != 0, so it "
        "contributes (f''/2)(s_+ - s_-)/K^2 (1 + o(1)) (exactly rho (b_max - b_min)/K^2 for uniform rho, "
        "f = rho b^2). The bookkeeping eps^2 * O(1/eps) / (eps |K|) is eps^0, not eps^1. Theorem 4.1 survives "
        "(its R(K) carries '+ O(1)'), but the claimed closed form of the remainder is incomplete."
    )
    return make_result("identity.variance_quadratic_term_order", "App. B.2 (iii); SM4 quadratic remainder",
                   "O(eps) (limit 0)", f"limit {lim}", passed, METHOD_LIMIT, detail)


def check_variance_remainder_endpoint_behaviour() -> CheckResult:
    """Thm 4.1: '|R(K)| -> oo logarithmically as b_sing(K) approaches a support endpoint'.

    Uniform density (``rho = rho_0``; ``f(s) = rho_0 (b_s + s)^2`` is exactly quadratic, so the
    three-term split is exact): ``R(K) = f0 m0 + f1 m1 + f2 m2 - (dJ/dK)^2`` with the eps -> 0
    limits ``m_k`` of the kernel moments.  As ``s_- -> 0^-`` the constant-term tail
    ``-(rho_0/K^4)/|s_-|`` dominates: a power-law divergence, not a logarithmic one.
    """
    K = Kneg
    r0 = sp.Symbol("rho_0", positive=True)
    bs = -1 / K
    f0, f1, f2 = r0 * bs**2, 2 * r0 * bs, r0
    m0 = sp.limit(_kernel_moment(0, K) - sp.pi / (2 * sp.Abs(K) * eps), eps, 0, "+")
    m1 = sp.limit(_kernel_moment(1, K), eps, 0, "+")
    m2 = sp.limit(_kernel_moment(2, K), eps, 0, "+")
    # PV dJ/dK = PV int rho0 (b_s + s)/(K s) ds over [s_-, s_+]
    grad = r0 / K * (s_plus + s_minus_abs + bs * sp.log(s_plus / s_minus_abs))
    Rk = sp.simplify(f0 * m0 + f1 * m1 + f2 * m2 - grad**2)
    lead = sp.limit(Rk * s_minus_abs, s_minus_abs, 0, "+")
    vs_log = sp.limit(Rk / sp.log(s_minus_abs), s_minus_abs, 0, "+")
    # mpmath cross-check of R(K) (uniform on [1/2, 3/2], K = -5/4: s_+ = 0.7, s_- = -0.3)
    vals = {K: sp.Rational(-5, 4), r0: 1, s_plus: sp.Rational(7, 10), s_minus_abs: sp.Rational(3, 10)}
    R_exact = sp.N(Rk.subs(vals), 20)
    with mpmath.workdps(MPMATH_DPS):
        Kv, ev = mpmath.mpf(-5) / 4, mpmath.mpf("1e-7")
        psi2 = lambda bb: (bb * (1 + bb * Kv) / ((1 + bb * Kv) ** 2 + ev**2)) ** 2  # noqa: E731
        psi1 = lambda bb: bb * (1 + bb * Kv) / ((1 + bb * Kv) ** 2 + ev**2)  # noqa: E731
        pole = mpmath.mpf("0.8")
        brk = [mpmath.mpf("0.5"), pole - 1000 * ev, pole - ev, pole, pole + ev, pole + 1000 * ev, mpmath.mpf("1.5")]
        var = mpmath.quad(psi2, brk) - mpmath.quad(psi1, brk) ** 2
        R_num = var - mpmath.pi / (2 * abs(Kv) ** 3 * ev)
        err = float(abs(R_num - mpmath.mpf(str(R_exact))))
    numeric_ok = err <= REMAINDER_ABS_TOL
    passed = bool(vs_log.is_finite) and numeric_ok
    detail = (
        f"R(K) exact (uniform rho) = {Rk}; mpmath at K=-5/4, rho=1 on [1/2,3/2], eps=1e-7: "
        f"{mpmath.nstr(R_num, 10)} vs exact {sp.N(R_exact, 10)} (|diff| {err:.1e}). "
        + ("" if passed else
           f"FINDING: |s_-| R(K) -> {lead} as s_- -> 0, i.e. R(K) ~ -rho(b_sing)/(K^4 |s_-|): the remainder diverges "
           "like 1/dist(b_sing, endpoint), not logarithmically, and the leading O(1) remainder does not vanish in the "
           "symmetric case (the term -(rho/K^4)(1/s_+ + 1/|s_-|) from the finite limits survives; only the log term "
           "vanishes). sup over N_delta of |R| is still finite.")
    )
    return make_result("identity.variance_remainder_endpoint_behaviour", "thm:variance-scaling-naive-estimator (R(K) remarks)",
                       "|R(K)| ~ log as b_sing -> endpoint", f"|s_-| R(K) -> {lead}", passed,
                       METHOD_LIMIT + " + mpmath quad cross-check", detail,
                       error=err, tolerance=REMAINDER_ABS_TOL, reason="mpmath variance at eps=1e-7 vs exact eps->0 limit",
                       error_kind="abs")


def check_variance_leading_algebra() -> CheckResult:
    """``f_0 = rho(b_s) b_s^2 = rho/K^2``; ``f_0 pi/(2 eps|K|) = pi rho/(2|K|^3 eps)``; ``f_1/(K|K|) = sgn(K) f_1/K^2``."""
    r0, f1 = sp.symbols("rho_0 f_1", positive=True)
    ok, parts = True, []
    for K in (Kpos, Kneg):
        bs = -1 / K
        f0 = r0 * bs**2
        e1 = f0 - r0 / K**2
        e2 = f0 * sp.pi / (2 * eps * sp.Abs(K)) - sp.pi * r0 / (2 * sp.Abs(K) ** 3 * eps)
        e3 = f1 / (K * sp.Abs(K)) - sp.sign(K) * f1 / K**2
        ok = ok and all(is_identically_zero(e) for e in (e1, e2, e3))
        parts.append(f"{'K>0' if K is Kpos else 'K<0'}: residuals {sp.simplify(e1)}, {sp.simplify(e2)}, {sp.simplify(e3)}")
    return make_result("identity.variance_leading_algebra", "Thm 4.1 proof; App. B.2 (i); SM4",
                   "f0 = rho/K^2; pi rho/(2|K|^3 eps); sgn(K) f1/K^2", "; ".join(parts), ok, METHOD_SIMPLIFY,
                   "algebra as printed holds (the sign issue is the orientation, see variance_linear_term_sign)")


def check_naive_batch_size(claimed: sp.Expr = sp.Integer(-2)) -> CheckResult:
    """Thm 4.1 'Consequence': Var ~ 1/eps with eps = eta forces ``N = Omega(Var/(mu0 eta)) = Omega(eta^-2)``."""
    var = 1 / eta  # pi rho/(2|K|^3 eps) at eps = eta, constants dropped
    return exact_check("exponent.naive_batch_size", "thm:variance-scaling-naive-estimator (Consequence)",
                       claimed, log_slope(var / (mu0 * eta)), method=METHOD_EXP)


def check_sm4_quadratic_order(claimed: sp.Expr = sp.Integer(1)) -> CheckResult:
    """SM4 / App. B.2 (iii): 'O(1/eps) ... multiplied by eps^2 and divided by eps|K|, the contribution is O(eps)'."""
    order = log_slope(eps**2 * (1 / eps) / eps, eps)
    passed = is_identically_zero(order - claimed)
    detail = "" if passed else (
        f"FINDING: eps^2 x O(1/eps) / eps = O(eps^{order}) = O(1), not O(eps): the quadratic Taylor remainder of "
        "E[psi^2] contributes at order one (exactly: see identity.variance_quadratic_term_order).")
    return make_result("exponent.sm4_quadratic_order", "SM4 quadratic remainder; App. B.2 (iii)", f"eps^{claimed}",
                       f"eps^{order}", passed, METHOD_EXP, detail)
