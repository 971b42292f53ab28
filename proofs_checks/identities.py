"""Exact identities behind the proofs of the paper, checked with sympy.

Each ``check_*`` function re-derives one identity the paper uses (an integral, a
derivative, a parity statement, a limit) and compares it with the expression the
paper prints.  It returns a :class:`~proofs_checks.result.CheckResult` with

* ``reference`` -- the expression the paper states (what is expected),
* ``value``     -- what sympy derives (independently of ``numerics``),
* ``error``     -- ``None`` for an exact comparison, or a numeric residual,
* ``passed``    -- ``simplify(value - reference) == 0`` (or the stated limit holds).

A check whose identity does *not* hold as printed returns ``passed=False`` and
its ``detail`` says what is wrong and gives the corrected expression; these are
findings, not bugs of the check.

Conventions: symbols carry assumptions (``positive=True`` etc.).  The gain is
negative at every gain the paper cares about (``b_sing = -1/K`` lies in a support
contained in ``(0, inf)``), so sign-sensitive checks use ``K`` declared
``negative=True``; sign-agnostic ones are run for ``K > 0`` and ``K < 0``.
Every antiderivative sympy returns is differentiated back before use
(:func:`verified_antiderivative`): sympy 1.14 silently drops the log/arctan part
of ``integrate(b**3*(e**2-(1-b)**2)/((1-b)**2+e**2)**2, b)`` when ``e`` is declared
positive, so integrals of the Cauchy kernel are taken in ``u = 1 + bK`` where
its antiderivatives are correct, and verified.

Example
-------
>>> r = check_frullani_integral()
>>> r.passed, r.value
(True, 'pi')
"""

from __future__ import annotations

import functools
from typing import Callable, Optional

import mpmath
import sympy as sp

from proofs_checks.result import CheckResult

__all__ = [
    "ALL_CHECKS",
    "run_all",
    "is_identically_zero",
    "exact_check",
    "make_result",
    "verified_antiderivative",
    "check_frullani_integral",
    "check_frullani_tail",
    "check_cauchy_square_integral",
    "check_cauchy_square_tail",
    "check_t2_log_integral",
    "check_linear_term_antiderivative",
    "check_linear_term_limit",
    "check_variance_constant_term",
    "check_variance_linear_term_sign",
    "check_variance_quadratic_term_order",
    "check_variance_remainder_endpoint_behaviour",
    "check_variance_leading_algebra",
    "check_parity_odd_integral",
    "check_parity_linear_integral",
    "check_parity_s2_integral",
    "check_grad_eps_formula",
    "check_hess_raw_formula",
    "check_hess_ibp_pointwise",
    "check_hess_ibp_polynomial",
    "check_pole_factorization",
    "check_tildepsi_closed_form",
    "check_unbiasedness_symmetrization",
    "check_delta_oddness",
    "check_delta_numerator_derivative",
    "check_psi_odd_even_split",
    "check_bias_parity_products",
    "check_bias_representation",
    "check_sm1_I0_closed_form",
    "check_sm1_I0_derivative",
    "check_sm1_I1_closed_form",
    "check_sm1_I1_derivative",
    "check_sm1_pole_shift",
    "check_sm1_constant_term_limit",
    "check_sm1_linear_term_limit",
    "check_persistence_far_region",
    "check_persistence_C1",
    "check_persistence_quadratic_integral",
    "check_persistence_quadratic_bound",
    "check_pointwise_bounds",
    "check_unpaired_variance_integral",
    "check_bias_uniform_exact",
    "check_pl_proof_step",
    "check_sgd_cross_term_cancellation",
    "check_plug_and_solve_functional_variance",
]

CheckFn = Callable[[], CheckResult]

METHOD_SIMPLIFY = "sympy: simplify(value - reference) == 0"
METHOD_LIMIT = "sympy: exact closed form, then limit/series"

# Numeric cross-checks (mpmath) are smoke tests of an exact result; 1e-10 relative
# is far above the quadrature error at 30 digits and far below any real discrepancy.
MPMATH_DPS = 30
MPMATH_RTOL = 1e-10
# Terms of the moment series of the kernel's Hilbert transform used for |z| >= 2:
# the k-th term is <= 2^-k, so 60 terms give ~1e-18, below MPMATH_RTOL.
SERIES_TERMS = 60
# R(K) from the variance at eps = 1e-7 vs its exact eps -> 0 limit: the omitted terms are
# O(eps) ~ 1e-6 (times O(10) constants) and the quad error is ~1e-20; 1e-4 separates both.
REMAINDER_ABS_TOL = 1e-4

# ---------------------------------------------------------------------------
# symbols (assumptions declared once)
# ---------------------------------------------------------------------------
t = sp.Symbol("t", real=True)
s = sp.Symbol("s", real=True)
b = sp.Symbol("b", real=True)
u = sp.Symbol("u", real=True)
y = sp.Symbol("y", real=True)
T = sp.Symbol("T", positive=True)
eps = sp.Symbol("epsilon", positive=True)
R = sp.Symbol("R", positive=True)
h = sp.Symbol("h", real=True)
delta = sp.Symbol("delta", positive=True)
c = sp.Symbol("c", positive=True)
Kpos = sp.Symbol("K", positive=True)
Kneg = sp.Symbol("K", negative=True)
Kreal = sp.Symbol("K", real=True, nonzero=True)
s_plus = sp.Symbol("s_plus", positive=True)
s_minus_abs = sp.Symbol("m", positive=True)  # |s_-|
s_minus = -s_minus_abs
b_min = sp.Symbol("b_min", positive=True)
b_max = sp.Symbol("b_max", positive=True)
rho = sp.Function("rho")
rho_hat = sp.Function("rho_hat")


# ---------------------------------------------------------------------------
# machinery
# ---------------------------------------------------------------------------
def is_identically_zero(expr: sp.Expr) -> bool:
    """True iff sympy proves ``expr == 0`` (simplify, then log-expansion, then cancel).

    Only proofs count: a numeric near-zero is never accepted here.
    """
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    for transform in (
        lambda e: sp.cancel(sp.together(e)),
        sp.simplify,
        lambda e: sp.simplify(sp.expand(sp.expand_log(e))),
    ):
        try:
            if transform(expr) == 0:
                return True
        except (TypeError, NotImplementedError, ValueError):  # pragma: no cover
            continue
    return False


def exact_check(
    name: str,
    ref: str,
    reference: sp.Expr,
    value: sp.Expr,
    *,
    method: str = METHOD_SIMPLIFY,
    detail_pass: str = "",
    detail_fail: str = "",
) -> CheckResult:
    """Compare two exact expressions: passed iff ``simplify(value - reference) == 0``.

    ``reference`` is what the paper states, ``value`` what sympy derived.
    ``detail_fail`` (the finding) is reported when the identity does not hold.
    """
    passed = is_identically_zero(sp.sympify(value) - sp.sympify(reference))
    detail = detail_pass if passed else (
        detail_fail or f"value - reference = {sp.simplify(value - reference)} != 0"
    )
    return CheckResult(
        name=name,
        ref=ref,
        reference=str(reference),
        value=str(value),
        error=None,
        tolerance=None,
        passed=passed,
        method=method,
        reason="exact symbolic identity",
        error_kind="exact",
        detail=detail,
    )


def verified_antiderivative(f: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """An antiderivative of ``f`` in ``x``, proven by differentiating back.

    Rational integrands are split by partial fractions first.  Raises
    ``ArithmeticError`` if sympy's antiderivative does not differentiate back to
    ``f`` (see the module docstring for the sympy 1.14 failure this guards).
    """
    f = sp.sympify(f)
    if f.is_rational_function(x):
        terms = sp.Add.make_args(sp.expand(sp.apart(sp.together(f), x)))
    else:
        terms = (f,)
    F = sp.Add(*[_integrate_term(term, x) for term in terms])
    if F.has(sp.Integral) or not is_identically_zero(sp.diff(F, x) - f):
        raise ArithmeticError(f"sympy antiderivative of {f} in {x} does not differentiate back")
    return F


def _endpoint(F: sp.Expr, x: sp.Symbol, at: sp.Expr, side: str) -> sp.Expr:
    val = F.subs(x, at)
    if val.has(sp.nan, sp.zoo, sp.oo, -sp.oo):  # e.g. (c - y) log(c - y) at y = c: take the one-sided limit
        val = sp.limit(F, x, at, side)
    return val


@functools.lru_cache(maxsize=None)
def _integrate_factor(factor: sp.Expr, x: sp.Symbol) -> sp.Expr:
    return sp.integrate(factor, x)


def _integrate_term(term: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """Integrate one term, pulling out the x-independent coefficient (much faster for sympy)."""
    coeff, factor = term.as_independent(x, as_Add=False)
    return coeff * _integrate_factor(factor, x)


def _definite(f: sp.Expr, x: sp.Symbol, lo: sp.Expr, hi: sp.Expr) -> sp.Expr:
    """``int_lo^hi f dx`` from a verified antiderivative (one-sided limits at integrable endpoint singularities)."""
    F = verified_antiderivative(f, x)
    return _endpoint(F, x, hi, "-") - _endpoint(F, x, lo, "+")


def _cauchy_integral_in_b(f_b: sp.Expr, K: sp.Symbol, lo: sp.Expr, hi: sp.Expr) -> sp.Expr:
    """``int_lo^hi f(b) db`` for ``f`` rational in ``v = 1 + bK``: integrate in ``u = v``."""
    f_u = sp.together(f_b.subs(b, (u - 1) / K) / K)
    return _definite(f_u, u, 1 + lo * K, 1 + hi * K)


def make_result(
    name: str,
    ref: str,
    reference: object,
    value: object,
    passed: bool,
    method: str,
    detail: str,
    *,
    error: Optional[float] = None,
    tolerance: Optional[float] = None,
    reason: str = "exact symbolic identity",
    error_kind: str = "exact",
) -> CheckResult:
    """Build a :class:`CheckResult` (expressions stringified); ``passed`` is coerced to bool."""
    return CheckResult(
        name=name,
        ref=ref,
        reference=str(reference),
        value=str(value),
        error=error,
        tolerance=tolerance,
        passed=bool(passed),
        method=method,
        reason=reason,
        error_kind=error_kind,
        detail=detail,
    )


def _both_signs(name: str, ref: str, build: Callable[[sp.Symbol], tuple[sp.Expr, sp.Expr]],
                detail: str) -> CheckResult:
    """Run an identity for K > 0 and K < 0; ``build(K) -> (reference, value)``."""
    refs, vals, ok = [], [], True
    for K in (Kpos, Kneg):
        r_, v_ = build(K)
        refs.append(f"K>0: {r_}" if K is Kpos else f"K<0: {r_}")
        vals.append(f"K>0: {v_}" if K is Kpos else f"K<0: {v_}")
        ok = ok and is_identically_zero(v_ - r_)
    return make_result(name, ref, "; ".join(refs), "; ".join(vals), ok, METHOD_SIMPLIFY,
                   detail if ok else "identity fails for at least one sign of K")


# ---------------------------------------------------------------------------
# Frullani-type profile and the approximate-delta kernel (B.1, B.2, SM3, SM4)
# ---------------------------------------------------------------------------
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


def check_t2_log_integral() -> CheckResult:
    """``int_{-T}^{T} t^2 log(1+1/t^2) dt = 2T + O(1)`` (SM3, quadratic remainder)."""
    val = _definite(t**2 * sp.log(1 + 1 / t**2), t, -T, T)
    ser = sp.series(val, T, sp.oo, 2).removeO()
    lim = sp.limit(val - 2 * T, T, sp.oo)
    return make_result("identity.t2_log_integral", "SM3 Step 1 (quadratic remainder)", "2*T + O(1)",
                   f"{ser} + O(1/T**2)", bool(lim.is_finite), METHOD_LIMIT,
                   f"exact: int - 2T -> {lim} (finite), so 2T + O(1) holds")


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
    return _definite(s**k * K**2 * s**2 / (K**2 * s**2 + eps**2) ** 2, s, s_minus, s_plus)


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


# ---------------------------------------------------------------------------
# parity-shell integrals (section 3.2, App. A, lem:persistence, prop:uniform-bias-bound)
# ---------------------------------------------------------------------------
def _atan_term(K: sp.Symbol) -> sp.Expr:
    return sp.atan(sp.Abs(K) * R / eps)


def check_parity_odd_integral() -> CheckResult:
    """``int_{-R}^{R} K s/(K^2 s^2 + eps^2) ds = 0`` for either sign of K (App. A constant term)."""
    return _both_signs(
        "identity.parity_odd_integral", "App. A constant term; thm:hessian-decomposition proof",
        lambda K: (sp.Integer(0), _definite(K * s / (K**2 * s**2 + eps**2), s, -R, R)),
        "vanishes identically by odd parity, any eps > 0",
    )


def check_parity_linear_integral() -> CheckResult:
    """``int_{-R}^{R} K s^2/(K^2 s^2+eps^2) ds = (1/K)[2R - (2 eps/|K|) atan(|K|R/eps)]`` (App. A, (b.1))."""
    return _both_signs(
        "identity.parity_linear_integral", "App. A linear term; lem:persistence-regularized-minimizer (b.1)",
        lambda K: ((2 * R - 2 * eps / sp.Abs(K) * _atan_term(K)) / K,
                   _definite(K * s**2 / (K**2 * s**2 + eps**2), s, -R, R)),
        "closed form holds for K > 0 and K < 0",
    )


def check_parity_s2_integral() -> CheckResult:
    """``int_{-R}^{R} s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - (2 eps/|K|^3) atan(|K|R/eps)`` (prop:uniform-bias-bound)."""
    return _both_signs(
        "identity.parity_s2_integral", "prop:uniform-bias-bound proof",
        lambda K: (2 * R / K**2 - 2 * eps / sp.Abs(K) ** 3 * _atan_term(K),
                   _definite(s**2 / (K**2 * s**2 + eps**2), s, -R, R)),
        "closed form holds for K > 0 and K < 0; it is <= 2R/K^2 since the atan term is >= 0",
    )


# ---------------------------------------------------------------------------
# derivatives of J_eps and the Hessian decomposition (Prop 3.2(a), Thm 3.3)
# ---------------------------------------------------------------------------
def _v(K: sp.Expr = Kreal) -> sp.Expr:
    return 1 + b * K


def check_grad_eps_formula() -> CheckResult:
    """``d/dK (1/2)log((1+bK)^2+eps^2) = b(1+bK)/((1+bK)^2+eps^2)`` (prop:properties-J-epsilon (a))."""
    integrand = sp.log(_v() ** 2 + eps**2) / 2
    return exact_check("identity.grad_eps_formula", "prop:properties-J-epsilon (a)",
                       b * _v() / (_v() ** 2 + eps**2), sp.diff(integrand, Kreal))


def check_hess_raw_formula() -> CheckResult:
    """``d^2/dK^2 (1/2)log(v^2+eps^2) = b^2 (eps^2 - v^2)/(v^2+eps^2)^2`` (eq. hess_raw)."""
    integrand = sp.log(_v() ** 2 + eps**2) / 2
    return exact_check("identity.hess_raw_formula", "eq. (hess_raw)",
                       b**2 * (eps**2 - _v() ** 2) / (_v() ** 2 + eps**2) ** 2, sp.diff(integrand, Kreal, 2))


def check_hess_ibp_pointwise() -> CheckResult:
    """Thm 3.3 proof: raw integrand ``= rho b^2 K^-1 d_b[v/(v^2+eps^2)]`` and the product rule behind B + I = raw.

    With ``g = d/db[rho b^2] = 2 b rho + b^2 rho'``:
    ``d/db[rho b^2 v/(v^2+eps^2)]/K = g v/(v^2+eps^2)/K + rho b^2 (eps^2-v^2)/(v^2+eps^2)^2``,
    so integrating over [b_min, b_max] gives ``raw = B_eps + I_eps`` for every C^1 rho.
    """
    v = _v()
    kern = v / (v**2 + eps**2)
    raw_integrand = rho(b) * b**2 * (eps**2 - v**2) / (v**2 + eps**2) ** 2
    e1 = raw_integrand - rho(b) * b**2 * sp.diff(kern, b) / Kreal
    g = 2 * b * rho(b) + b**2 * sp.diff(rho(b), b)
    e2 = g - sp.diff(rho(b) * b**2, b)  # g is d/db[rho b^2]
    e3 = sp.diff(rho(b) * b**2 * kern, b) / Kreal - (g * kern / Kreal + raw_integrand)
    ok = all(is_identically_zero(e) for e in (e1, e2, e3))
    return make_result("identity.hess_ibp_pointwise", "thm:hessian-decomposition proof (integration by parts)",
                   "rho b^2 (eps^2-v^2)/(v^2+eps^2)^2 = rho b^2 K^-1 d_b[v/(v^2+eps^2)]; product rule",
                   f"residuals: {sp.simplify(e1)}, {sp.simplify(e2)}, {sp.simplify(e3)}", ok, METHOD_SIMPLIFY,
                   "holds for a generic sympy Function rho (hence B_eps + I_eps = raw for every C^1 rho)")


def check_hess_ibp_polynomial(degree: int = 3) -> CheckResult:
    """``B_eps + I_eps == int rho b^2 (eps^2-v^2)/(v^2+eps^2)^2 db`` by exact integration.

    ``rho`` is a monomial basis ``b^k`` (k <= degree; the identity is linear in rho,
    so this covers every polynomial of that degree); ``K < 0``, ``eps > 0``,
    ``b_min, b_max > 0`` all symbolic.  Integrals taken in ``u = 1 + bK``, verified.
    """
    K = Kneg
    v = 1 + b * K
    residuals = []
    for k in range(degree + 1):
        r_b = b**k
        raw = _cauchy_integral_in_b(r_b * b**2 * (eps**2 - v**2) / (v**2 + eps**2) ** 2, K, b_min, b_max)
        g = sp.diff(r_b * b**2, b)
        I_eps = -_cauchy_integral_in_b(g * v / (v**2 + eps**2), K, b_min, b_max) / K
        bt = r_b * b**2 * v / (v**2 + eps**2) / K
        B_eps = bt.subs(b, b_max) - bt.subs(b, b_min)
        diff = raw - B_eps - I_eps
        residuals.append(sp.Integer(0) if is_identically_zero(diff) else sp.simplify(diff))
    ok = all(r == 0 for r in residuals)
    return make_result("identity.hess_ibp_polynomial", "eqs. (hess_decomp), (hess_B), (hess_I), (hess_raw)",
                   "raw - B_eps - I_eps = 0", f"residuals for b^0..b^{degree}: {residuals}", ok,
                   "sympy exact definite integrals (u = 1 + bK, antiderivatives verified by differentiation)",
                   f"holds for every polynomial rho of degree <= {degree}, symbolic K<0, eps, b_min, b_max")


# ---------------------------------------------------------------------------
# symmetric pairing: closed form, parity, bias representation (section 4.2, 4.5, 4.6)
# ---------------------------------------------------------------------------
def _psi(B: sp.Expr, K: sp.Expr = Kreal) -> sp.Expr:
    """psi(B;K,eps) = B(1+BK)/((1+BK)^2+eps^2) (section 4.1)."""
    return B * (1 + B * K) / ((1 + B * K) ** 2 + eps**2)


def check_pole_factorization() -> CheckResult:
    """``1 + (b_sing +- s) K = +- K s`` with ``b_sing = -1/K``."""
    bs = -1 / Kreal
    e_plus = 1 + (bs + s) * Kreal - Kreal * s
    e_minus = 1 + (bs - s) * Kreal + Kreal * s
    ok = is_identically_zero(e_plus) and is_identically_zero(e_minus)
    return make_result("identity.pole_factorization", "prop:unbiased-variance-psi-tilde (b) proof; prop:non-lebesgue-gradient",
                   "1 + (b_sing +- s)K = +-Ks", f"residuals {sp.simplify(e_plus)}, {sp.simplify(e_minus)}",
                   ok, METHOD_SIMPLIFY, "")


def check_tildepsi_closed_form() -> CheckResult:
    """eq. (tildepsi_s): the paired estimator on the symmetric zone, generic rho (sympy Function)."""
    bs = -1 / Kreal
    bp, bm = bs + s, bs - s
    paired = (rho(bp) * _psi(bp) + rho(bm) * _psi(bm)) / (rho(bp) + rho(bm))
    hfun = lambda x: x * rho(x)  # noqa: E731  h(b) := b rho(b)
    printed = Kreal * s * (hfun(bp) - hfun(bm)) / ((Kreal**2 * s**2 + eps**2) * (rho(bp) + rho(bm)))
    return exact_check("identity.tildepsi_closed_form", "eq. (tildepsi_s), prop:unbiased-variance-psi-tilde (b)",
                       printed, paired, detail_pass="closed form holds for arbitrary rho")


def _sym(expr: sp.Expr) -> sp.Expr:
    """Symmetrization in s: ``F(s) + F(-s)``; equal symmetrizations => equal integrals over [-R, R]."""
    return expr + expr.subs(s, -s, simultaneous=True)


def check_unbiasedness_symmetrization() -> CheckResult:
    """prop:unbiased-variance-psi-tilde (a): ``int_S N rho = int_S rho psi`` via the reflection ``b -> 2b_s - b``."""
    bs = -1 / Kreal
    B = bs + s
    Bbar = bs - s
    N = (rho(B) * _psi(B) + rho(Bbar) * _psi(Bbar)) / (rho(B) + rho(Bbar))
    e = _sym(N * rho(B)) - _sym(rho(B) * _psi(B))
    return exact_check("identity.unbiasedness_symmetrization", "prop:unbiased-variance-psi-tilde (a)",
                       sp.Integer(0), e, method="sympy: symmetrized integrands agree (integrals over S_K equal)",
                       detail_pass="E[tilde psi] = E[psi] on the symmetric zone for arbitrary rho")


def _weights(x: sp.Expr, xbar: sp.Expr) -> sp.Expr:
    """Delta = w_rho_hat - w_rho at x (section 4.5)."""
    return rho_hat(x) / (rho_hat(x) + rho_hat(xbar)) - rho(x) / (rho(x) + rho(xbar))


def check_delta_oddness() -> CheckResult:
    """lem:parity-weight-discrepancy: ``Delta(2 b_s - b) = -Delta(b)`` and its numerator identity."""
    bs = sp.Symbol("b_s", real=True)
    bbar = 2 * bs - b
    e_odd = _weights(bbar, 2 * bs - bbar) + _weights(b, bbar)
    num_lhs = rho_hat(b) * (rho(b) + rho(bbar)) - rho(b) * (rho_hat(b) + rho_hat(bbar))
    num_rhs = rho_hat(b) * rho(bbar) - rho(b) * rho_hat(bbar)
    ok = is_identically_zero(e_odd) and is_identically_zero(num_lhs - num_rhs)
    return make_result("identity.delta_oddness", "lem:parity-weight-discrepancy",
                   "Delta(bbar) + Delta(b) = 0; numerator = rho_hat(b) rho(bbar) - rho(b) rho_hat(bbar)",
                   f"residuals {sp.simplify(e_odd)}, {sp.simplify(num_lhs - num_rhs)}", ok, METHOD_SIMPLIFY,
                   "exact oddness for arbitrary rho, rho_hat")


def check_delta_numerator_derivative() -> CheckResult:
    """lem:pointwise-bound-delta: ``N'(b)`` of ``N = f(b) rho(bbar) - f(bbar) rho(b)``, ``bbar = 2b_s - b``."""
    bs = sp.Symbol("b_s", real=True)
    f = sp.Function("f")
    bbar = 2 * bs - b
    N = f(b) * rho(bbar) - f(bbar) * rho(b)
    fp = lambda x: sp.Subs(sp.Derivative(f(y), y), y, x).doit()  # noqa: E731
    rp = lambda x: sp.Subs(sp.Derivative(rho(y), y), y, x).doit()  # noqa: E731
    printed = fp(b) * rho(bbar) - f(b) * rp(bbar) + fp(bbar) * rho(b) - f(bbar) * rp(b)
    e = sp.diff(N, b).doit() - printed
    ok = is_identically_zero(e) and is_identically_zero(N.subs(b, bs))
    return make_result("identity.delta_numerator_derivative", "lem:pointwise-bound-delta proof",
                   "N' = f'(b)rho(bbar) - f(b)rho'(bbar) + f'(bbar)rho(b) - f(bbar)rho'(b); N(b_s) = 0",
                   f"residual {sp.simplify(e)}", ok, METHOD_SIMPLIFY, "")


def check_psi_odd_even_split() -> CheckResult:
    """prop:uniform-bias-bound: ``psi(b_s+s) = psi_o + psi_e`` with ``psi_o = -s/(K^2s^2+eps^2)``, ``psi_e = K s^2/(...)``."""
    bs = -1 / Kreal
    D = Kreal**2 * s**2 + eps**2
    psi_o, psi_e = -s / D, Kreal * s**2 / D
    e_split = _psi(bs + s) - (psi_o + psi_e)
    e_odd = psi_o + psi_o.subs(s, -s)
    e_even = psi_e - psi_e.subs(s, -s)
    # psi_o, psi_e must be the odd/even parts of psi(b_s + s):
    e_oddpart = psi_o - (_psi(bs + s) - _psi(bs - s)) / 2
    ok = all(is_identically_zero(e) for e in (e_split, e_odd, e_even, e_oddpart))
    return make_result("identity.psi_odd_even_split", "prop:uniform-bias-bound proof (psi = psi_o + psi_e)",
                   "psi(b_s+s) = -s/(K^2s^2+eps^2) + K s^2/(K^2s^2+eps^2)",
                   f"residuals {[sp.simplify(e) for e in (e_split, e_odd, e_even, e_oddpart)]}", ok, METHOD_SIMPLIFY,
                   "exact for either sign of K; psi_o is exactly the odd part, psi_e the even part")


def check_bias_parity_products() -> CheckResult:
    """(odd)(odd)(even) = even and (odd)(even)(even) = odd, with generic odd Delta and even rho-tilde."""
    G, P = sp.Function("G"), sp.Function("P")
    Delta = G(s) - G(-s)  # generic odd function
    rho_t = P(s) + P(-s)  # generic even function
    D = Kreal**2 * s**2 + eps**2
    a = Delta * (-s / D) * rho_t
    bb = Delta * (Kreal * s**2 / D) * rho_t
    e1 = a - a.subs(s, -s)  # even
    e2 = bb + bb.subs(s, -s)  # odd
    ok = is_identically_zero(e1) and is_identically_zero(e2)
    return make_result("identity.bias_parity_products", "prop:uniform-bias-bound proof (parity bullets)",
                   "Delta psi_o rho~ even; Delta psi_e rho~ odd", f"residuals {sp.simplify(e1)}, {sp.simplify(e2)}",
                   ok, METHOD_SIMPLIFY, "both parity claims hold")


def check_bias_representation() -> CheckResult:
    """Bias of the plug-in estimator: ``E[tilde psi_hat] - E[tilde psi] = int_S Delta psi (rho(b)+rho(bbar))`` on S_K(R).

    Checked at the level of symmetrized integrands (equal over every symmetric [-R, R]),
    with ``Delta`` defined from arbitrary ``rho``, ``rho_hat``.
    """
    bs = -1 / Kreal
    B, Bbar = bs + s, bs - s
    w_hat = lambda x, xb: rho_hat(x) / (rho_hat(x) + rho_hat(xb))  # noqa: E731
    w = lambda x, xb: rho(x) / (rho(x) + rho(xb))  # noqa: E731
    est_hat = w_hat(B, Bbar) * _psi(B) + w_hat(Bbar, B) * _psi(Bbar)
    est = w(B, Bbar) * _psi(B) + w(Bbar, B) * _psi(Bbar)
    lhs = (est_hat - est) * rho(B)
    rhs = _weights(B, Bbar) * _psi(B) * (rho(B) + rho(Bbar))
    e = _sym(lhs) - _sym(rhs)
    return exact_check("identity.bias_representation", "prop:uniform-bias-bound proof (beta(K))",
                       sp.Integer(0), e, method="sympy: symmetrized integrands agree",
                       detail_pass="beta(K) = int_{S_K(R)} Delta psi [rho(b) + rho(2b_s - b)] db holds for arbitrary rho, rho_hat")


# ---------------------------------------------------------------------------
# Lemma SM1.1 (PV = directional derivative at a moving pole)
# ---------------------------------------------------------------------------
def _I0_exact() -> sp.Expr:
    # log|1 - c/y| = log|y - c| - log|y|, split where the arguments change sign (0 < c < delta)
    part = _definite(sp.log(c - y), y, -delta, c) + _definite(sp.log(y - c), y, c, delta)
    return part - 2 * _definite(sp.log(y), y, 0, delta)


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
    exact = (_definite(y * sp.log(c - y), y, -delta, c) + _definite(y * sp.log(y - c), y, c, delta)
             - _definite(y * sp.log(y), y, 0, delta) - _definite(y * sp.log(-y), y, -delta, 0))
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
    pv = r0 / K * (b0 * 0 + _definite(sp.Integer(1), y, -delta, delta))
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
    pv = r1 * _definite((b0 + y) / K, y, -delta, delta)  # the y's cancel: no singularity left
    gap = sp.Symbol("p", positive=True)
    odd = is_identically_zero(sp.expand_log((_I1_printed().subs(c, -c) + _I1_printed()).subs(delta, c + gap), force=True))
    ok = (is_identically_zero(lim + 2 * delta / K**2) and is_identically_zero(pv - 2 * delta * b0 * r1 / K)
          and is_identically_zero(pv + 2 * delta * r1 / K**2) and odd)
    return make_result("identity.sm1_linear_term_limit", "Lemma SM1.1 (linear term)",
                   "h^-1 I_1(Delta b) -> -2 delta/K^2; PV = 2 delta b0 rho1/K = -2 delta rho1/K^2",
                   f"limit {sp.simplify(lim)}; PV {sp.simplify(pv)}; I_1 odd in c: {odd}", ok, METHOD_LIMIT, "")


# ---------------------------------------------------------------------------
# Lemma persistence (b.1): far region, C_1, quadratic remainder
# ---------------------------------------------------------------------------
def check_persistence_far_region() -> CheckResult:
    """``rho b v/(v^2+eps^2) - rho b/v = -eps^2 rho b/(v (v^2+eps^2))`` (lem:persistence (b.1))."""
    r_, v = sp.Symbol("rho", positive=True), sp.Symbol("v", real=True, nonzero=True)
    lhs = r_ * b * v / (v**2 + eps**2) - r_ * b / v
    return exact_check("identity.persistence_far_region", "lem:persistence-regularized-minimizer (b.1) far region",
                       -eps**2 * r_ * b / (v * (v**2 + eps**2)), lhs)


def check_persistence_C1() -> CheckResult:
    """Exact O(eps) coefficient of ``dJ_eps/dK(K*)`` from the near region, compared with ``C_1 = pi|f'(0)|/K*^2``.

    For ``f(s) = a0 + a1 s + a2 s^2 + a3 s^3`` on ``[-R, R]``,
    ``int f(s) K s/(K^2 s^2+eps^2) ds - PV int f(s)/(K s) ds = c1 eps + O(eps^2)``.
    """
    K = Kneg
    a = sp.symbols("a0:4", real=True)
    near = sum(a[i] * _definite(s**i * K * s / (K**2 * s**2 + eps**2), s, -R, R) for i in range(4))
    # PV at eps = 0: a0 term vanishes by symmetric cutoff, the others are regular
    pv = sum(a[i] * _definite(s ** (i - 1) / K, s, -R, R) for i in range(1, 4))
    dev = sp.simplify(near - pv)
    c1 = sp.simplify(sp.limit(dev / eps, eps, 0, "+"))
    c2 = sp.limit((dev - c1 * eps) / eps**2, eps, 0, "+")
    signed_pred = -sp.pi * a[1] / (K * sp.Abs(K))
    ok_signed = is_identically_zero(c1 - signed_pred)
    mag_ok = is_identically_zero(sp.Abs(c1) - sp.pi * sp.Abs(a[1]) / K**2)
    detail = (
        f"exact near-region deviation = c1 eps + O(eps^2) with c1 = {c1} (= -pi f'(0)/(K|K|) = +pi f'(0)/K^2 for K<0), "
        f"eps^2 coefficient finite ({sp.simplify(c2)}). |c1| = pi|f'(0)|/K*^2 = C_1 as printed (correct as a magnitude). "
        "Signed consequence: (K*_eps - K*)/eps -> -c1/H = -pi f'(0)/(K*^2 H) with H = d2J/dK2(K*) (K*<0); "
        "|.| <= C_1/mu0 <= C_K/2, consistent with C_K = 2 C_1/mu0."
    )
    return make_result("identity.persistence_C1", "lem:persistence-regularized-minimizer (b.1), C_1 and C_K",
                   "C_1 = pi |f'(0)| / K*^2", f"c1 = {c1}", ok_signed and mag_ok, METHOD_LIMIT, detail)


def check_persistence_quadratic_integral() -> CheckResult:
    """``int_{-R}^{R} |s|^3/((K*)^2 s^2) ds = R^2/(K*)^2`` exactly (the integral as printed)."""
    K = Kneg
    val = 2 * _definite(s**3 / (K**2 * s**2), s, 0, R)
    return exact_check("identity.persistence_quadratic_integral", "lem:persistence (b.1) quadratic remainder",
                       R**2 / K**2, val, detail_pass="the printed integral equals R^2/(K*)^2 exactly")


def check_persistence_quadratic_bound() -> CheckResult:
    """Is ``|int r(s) K s/(K^2 s^2+eps^2) ds| <= ||f''|| R^2 / (2 K^2)`` (as printed) valid?

    ``|r(s) K s| <= (||f''||/2)|K||s|^3``, so the valid bound is ``||f''|| R^2/(2|K|)``.
    Counterexample to the printed bound: ``r(s) = s^3`` (``||f''||_inf = 6R`` on [-R, R]) at eps = 0.
    """
    K = Kneg
    M = sp.Symbol("M", positive=True)
    # |r K s/(K^2 s^2 + eps^2)| <= (M/2)|K||s|^3/(K^2 s^2) (eps = 0 is the largest), integrated:
    correct_bound = 2 * _definite((M / 2 * sp.Abs(K) * s**3 / (K**2 * s**2)), s, 0, R)
    printed_bound = M * R**2 / (2 * K**2)
    # counterexample: r(s) = s^3, ||f''|| = 6R; exact integral at eps = 0
    actual = _definite(s**3 * K * s / (K**2 * s**2), s, -R, R)
    ratio = sp.simplify(sp.Abs(actual) / printed_bound.subs(M, 6 * R))
    passed = is_identically_zero(correct_bound - printed_bound)
    detail = (
        "" if passed else
        f"FINDING: the printed middle step drops the factor |K*| of the integrand K* s: the valid bound is "
        f"||f''|| R^2/(2|K*|) = {sp.simplify(correct_bound)} (printed ||f''|| R^2/(2 K*^2)). Explicit violation: "
        f"r(s) = s^3 gives |integral| / printed bound = {ratio} > 1 whenever |K*| > 9/2. Harmless for the O(eps) "
        "conclusion (any eps-uniform bound suffices)."
    )
    return make_result("identity.persistence_quadratic_bound", "lem:persistence-regularized-minimizer (b.1) quadratic remainder",
                   str(printed_bound), str(sp.simplify(correct_bound)), passed, METHOD_SIMPLIFY, detail)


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


def check_unpaired_variance_integral() -> CheckResult:
    """prop:uniform-variance-bound: ``int_{R<=|s|<=d} ds/(K^2 s^2) = (2/K^2)(1/R - 1/d)``."""
    K = Kneg
    d = sp.Symbol("delta_K", positive=True)
    val = 2 * _definite(1 / (K**2 * s**2), s, R, R + d)  # delta_K = R + d > R
    return exact_check("identity.unpaired_variance_integral", "prop:uniform-variance-bound proof (I_A)",
                       2 / K**2 * (1 / R - 1 / (R + d)), val)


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


# ---------------------------------------------------------------------------
# optimization proof steps (thm:uniform-epsilon-pl-inequality; thm:total..., Step 3)
# ---------------------------------------------------------------------------
def check_pl_proof_step() -> CheckResult:
    """thm:uniform-epsilon-pl-inequality proof: last step ``(mu0^2/2)(K-K*)^2 >= mu0 (J - J*)``.

    The proof has only ``J - J* >= (mu0/2)(K-K*)^2`` (a lower bound), which cannot give
    this step.  Test on ``J = (L/2) x^2`` (mu0 = any value <= L is a valid curvature
    lower bound): the step requires ``mu0 >= L``.
    """
    x = sp.Symbol("x", positive=True)
    mu, L = sp.Symbol("mu_0", positive=True), sp.Symbol("L_0", positive=True)
    J = L / 2 * x**2
    step_gap = sp.factor(mu**2 / 2 * x**2 - mu * J)  # must be >= 0 for the printed step
    pl_gap = sp.factor(sp.diff(J, x) ** 2 / 2 - mu * J)  # the theorem's conclusion
    # with mu = L/2: step fails, conclusion holds
    step_at = sp.simplify(step_gap.subs(mu, L / 2))
    pl_at = sp.simplify(pl_gap.subs(mu, L / 2))
    passed = bool((step_at >= 0) == sp.true)
    detail = (
        "" if passed else
        f"FINDING (proof step, conclusion true): for J = (L/2)x^2 and mu0 = L/2, the printed step "
        f"(mu0^2/2)x^2 >= mu0 J has gap {step_at} < 0, while the PL inequality itself has gap {pl_at} >= 0. "
        "The printed chain uses J - J* <= (mu0/2)(K-K*)^2, the reverse of what Taylor gives. Correct argument: "
        "strong convexity J* >= J(K) + J'(K)(K*-K) + (mu0/2)(K*-K)^2 >= J(K) - J'(K)^2/(2 mu0)."
    )
    return make_result("identity.pl_proof_step", "thm:uniform-epsilon-pl-inequality proof (last inequality)",
                   "(mu0^2/2)(K-K*)^2 >= mu0 (J - J*)", f"gap at mu0=L/2: {step_at}", passed,
                   "sympy: exact counterexample J = (L/2) x^2", detail)


def check_sgd_cross_term_cancellation() -> CheckResult:
    """Step 3 of thm:total-sample-complexity-pl-basin: with ``g = grad + beta + zeta``, ``E zeta = 0``,
    ``-grad E[g]/L + E[g^2]/(2L) = -grad^2/(2L) + beta^2/(2L) + E[zeta^2]/(2L)`` (cross term cancels)."""
    gr, be, L = sp.symbols("nabla beta L_0", real=True)
    z1, z2 = sp.symbols("Ezeta Ezeta2", real=True)  # E[zeta] and E[zeta^2]
    g_mean = gr + be + z1
    g_sq = (gr + be) ** 2 + 2 * (gr + be) * z1 + z2
    expr = (-gr * g_mean / L + g_sq / (2 * L)).subs(z1, 0)
    return exact_check("identity.sgd_cross_term_cancellation", "thm:total-sample-complexity-pl-basin Step 3, eq. (step3-recursion)",
                       -gr**2 / (2 * L) + be**2 / (2 * L) + z2 / (2 * L), expr,
                       detail_pass="the nabla*beta cross term cancels exactly")


def check_plug_and_solve_functional_variance() -> CheckResult:
    """prop:plug-and-solve-rate, '(Variance) Var[F(K*, rho_hat)] = O(1/n1)' with a bounded phi_{K*,h}.

    For ``w(b) = b/(1+bK)`` and a kernel ``kappa`` on [-1, 1]:
    ``phi_h(B) = PV int w(B + h u) kappa(u) du = 1/K + (b_s/(K h)) H((B - b_s)/h)``,
    ``H(z) = PV int kappa(u)/(z+u) du``.  By Plancherel ``int H^2 = pi^2 ||kappa||_2^2``, so
    ``h E[phi_h(B)^2] -> pi^2 ||kappa||^2 rho(b_s) b_s^2/K^2 > 0``: ``phi_h`` is unbounded as
    ``h -> 0`` and ``Var[F] = Var[phi_h]/n1 = Theta(1/(n1 h))``.  Checked for the C^1 biweight
    kernel ``(15/16)(1-u^2)^2``: sympy closed form of H (verified antiderivative), mpmath for
    ``int_R H^2``.
    """
    z = sp.Symbol("z", real=True)
    kappa = sp.Rational(15, 16) * (1 - u**2) ** 2
    # kappa(u)/(z+u) = q(u) + kappa(-z)/(z+u); PV of the second part gives kappa(-z) log|(z+1)/(z-1)|
    q, r_ = sp.div(sp.Poly(kappa, u), sp.Poly(u + z, u))
    Q = verified_antiderivative(q.as_expr(), u)
    H = sp.expand(Q.subs(u, 1) - Q.subs(u, -1)) + r_.as_expr() * sp.log(sp.Abs((z + 1) / (z - 1)))
    # check the decomposition (polynomial division) exactly
    e_div = sp.simplify(q.as_expr() + r_.as_expr() / (z + u) - kappa / (z + u))
    H_f = sp.lambdify(z, H, "mpmath")
    # |z| > 2: the closed form cancels catastrophically; use the moment series
    # H(z) = sum_k (-1)^k m_k z^(-k-1) (m_k = int u^k kappa), which converges like 2^-k there.
    moments = [sp.integrate(u**k * kappa, (u, -1, 1)) for k in range(SERIES_TERMS)]
    with mpmath.workdps(MPMATH_DPS):
        mom = [mpmath.mpf(sp.Rational(m_).p) / sp.Rational(m_).q for m_ in moments]
        H_far = lambda x: mpmath.fsum((-1) ** k * mom[k] * x ** (-k - 1) for k in range(SERIES_TERMS))  # noqa: E731
        norm_H = (mpmath.quad(lambda x: H_f(x) ** 2, [-2, -1, 0, 1, 2])
                  + 2 * mpmath.quad(lambda x: H_far(x) ** 2, [2, mpmath.inf]))
        kappa_sq = mpmath.mpf(sp.Rational(sp.integrate(kappa**2, (u, -1, 1))).p) / sp.Rational(
            sp.integrate(kappa**2, (u, -1, 1))).q
        plancherel = mpmath.pi**2 * kappa_sq
        rel = float(abs(norm_H - plancherel) / plancherel)
        # the series and the closed form must agree where both are valid (guards the series)
        agree = float(abs(H_f(mpmath.mpf(3)) - H_far(mpmath.mpf(3))))
    ok_numeric = rel <= MPMATH_RTOL and e_div == 0 and agree <= MPMATH_RTOL
    passed = False  # the printed claim (bounded phi, Var = O(1/n1)) is contradicted when ok_numeric
    detail = (
        "FINDING: phi_{K*,h} is not bounded uniformly in h and Var[F(K*, rho_hat)] = Theta(1/(n1 h)), not O(1/n1): "
        f"int_R H(z)^2 dz = {mpmath.nstr(norm_H, 15)} = pi^2 ||kappa||_2^2 = {mpmath.nstr(plancherel, 15)} "
        f"(rel. diff {rel:.1e}), hence h * Var[phi_h] -> pi^2 ||kappa||^2 rho(b_s)/K*^4 > 0. The rate stated in the "
        "proposition is unaffected: with the corrected variance the MSE is O(h^{2s} + 1/(n1 h)), which is exactly the "
        "balance h^{2s} ~ 1/(n1 h) the proof then invokes, giving n1^{-2s/(2s+1)}. (Taken literally, the printed "
        "O(h^{2s} + 1/n1) would be minimized by h -> 0 and give the parametric 1/n1, inconsistent with the stated rate.)"
    ) if ok_numeric else "machinery failure: Plancherel cross-check did not reproduce"
    return make_result("identity.plug_and_solve_functional_variance", "prop:plug-and-solve-rate proof, (Variance)",
                   "phi_{K*,h} bounded; Var[F] = O(1/n1)",
                   f"int H^2 = {mpmath.nstr(norm_H, 15)}; Var[F] ~ pi^2||kappa||^2 rho b_s^2/(K^2 n1 h)",
                   passed, "sympy closed form of H + mpmath quadrature (Plancherel constant)", detail,
                   error=rel, tolerance=MPMATH_RTOL, reason="mpmath cross-check of the Plancherel constant",
                   error_kind="rel")


ALL_CHECKS: tuple[CheckFn, ...] = (
    check_frullani_integral,
    check_frullani_tail,
    check_cauchy_square_integral,
    check_cauchy_square_tail,
    check_t2_log_integral,
    check_linear_term_antiderivative,
    check_linear_term_limit,
    check_variance_constant_term,
    check_variance_linear_term_sign,
    check_variance_quadratic_term_order,
    check_variance_remainder_endpoint_behaviour,
    check_variance_leading_algebra,
    check_parity_odd_integral,
    check_parity_linear_integral,
    check_parity_s2_integral,
    check_grad_eps_formula,
    check_hess_raw_formula,
    check_hess_ibp_pointwise,
    check_hess_ibp_polynomial,
    check_pole_factorization,
    check_tildepsi_closed_form,
    check_unbiasedness_symmetrization,
    check_delta_oddness,
    check_delta_numerator_derivative,
    check_psi_odd_even_split,
    check_bias_parity_products,
    check_bias_representation,
    check_sm1_I0_closed_form,
    check_sm1_I0_derivative,
    check_sm1_I1_closed_form,
    check_sm1_I1_derivative,
    check_sm1_pole_shift,
    check_sm1_constant_term_limit,
    check_sm1_linear_term_limit,
    check_persistence_far_region,
    check_persistence_C1,
    check_persistence_quadratic_integral,
    check_persistence_quadratic_bound,
    check_pointwise_bounds,
    check_unpaired_variance_integral,
    check_bias_uniform_exact,
    check_pl_proof_step,
    check_sgd_cross_term_cancellation,
    check_plug_and_solve_functional_variance,
)


def run_all() -> list[CheckResult]:
    """Run every identity check, in order."""
    return [check() for check in ALL_CHECKS]
