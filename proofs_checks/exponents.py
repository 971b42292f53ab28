"""Rate exponents and budget algebra of the paper, checked exactly with sympy.

Every sample-complexity statement of sections 4-5 (and SM2) is a chain of
power-law manipulations in the accuracy ``eta``: ``R ~ eta^(1/(2s))``,
``n1 ~ eta^(-(2s+1)/(2s))``, ...  Each ``check_*`` function re-derives one link
with sympy (exponents as exact rational functions of the smoothness ``s``; ``s``
is an integer >= 2, encoded as ``s = k + 2`` with ``k`` a nonnegative integer) and
compares it with the exponent or constant the paper prints.

The exponent of a power law ``C * eta**p`` is read off as the log-slope
``p = d log(expr) / d log(eta)`` (:func:`log_slope`); for expressions with
logarithmic factors the slope is taken in the limit ``eta -> 0``.

A statement that does not hold as printed gives ``passed=False`` with the
corrected expression in ``detail`` (a finding).

Example
-------
>>> r = check_step6_optimal_R()
>>> r.passed, r.value
(True, '1/(2*(k + 2))')
"""

from __future__ import annotations

from typing import Callable

import sympy as sp

from proofs_checks.identities import exact_check, is_identically_zero, make_result
from proofs_checks.result import CheckResult

__all__ = [
    "ALL_CHECKS",
    "run_all",
    "log_slope",
    "check_step6_exponent_sum",
    "check_step6_eta_exponent",
    "check_step6_optimal_R",
    "check_step6_phase_balance",
    "check_alg2_n1_exponent",
    "check_alg2_n1_log_factor",
    "check_eps_over_R",
    "check_supnorm_remark",
    "check_naive_kde_compute",
    "check_step3_complement_threshold",
    "check_kde_rate_special_cases",
    "check_figure_slope",
    "check_plug_and_solve_rates",
    "check_parametric_n1_constant",
    "check_density_known_budget",
    "check_delta_init_bound",
    "check_step5_budgets",
    "check_regularization_budget_slack",
    "check_step4_unroll",
    "check_table_rows",
    "check_sm2_preliminary_cost",
    "check_naive_batch_size",
    "check_appB1_quadratic_order",
    "check_sm3_quadratic_order",
    "check_sm4_quadratic_order",
]

CheckFn = Callable[[], CheckResult]

METHOD_EXP = "sympy: exact exponent arithmetic (log-slopes in eta)"

k = sp.Symbol("k", integer=True, nonnegative=True)
s = k + 2  # smoothness exponent, an integer >= 2
eta = sp.Symbol("eta", positive=True)
x = sp.Symbol("x", real=True)  # an unknown exponent
# constants of the algorithm / proofs (all positive, eta-independent)
c_R, c_1, C, C_beta, C_sigma, mu0, L0, sigma2, Delta, Cb = sp.symbols(
    "c_R c_1 C C_beta C_sigma mu_0 L_0 sigma2 Delta Cbar_b", positive=True
)

# The numerals the paper prints for these special cases (2/5, 1/5, 4/9, 3/9, -0.80) live in the
# claim registry (verify/claims/rates.py), which compares them with the values derived here; a
# caller may pass them as ``printed`` to compare in place.


def log_slope(expr: sp.Expr, var: sp.Symbol = eta) -> sp.Expr:
    """``d log(expr)/d log(var)`` -- the exponent ``p`` of ``C var**p`` (exact, simplified)."""
    return sp.simplify(var * sp.diff(sp.expand_log(sp.log(expr), force=True), var))


def _slope_at_zero(expr: sp.Expr, var: sp.Symbol = eta) -> sp.Expr:
    """Exponent of ``expr`` as ``var -> 0`` (log factors contribute nothing)."""
    return sp.limit(var * sp.diff(sp.log(expr), var), var, 0, "+")


def _a() -> sp.Expr:
    """The KDE-phase exponent (2s+1)/(s-1) of Step 5."""
    return (2 * s + 1) / (s - 1)


# ---------------------------------------------------------------------------
# thm:total-sample-complexity-pl-basin, Step 6 (optimize R)
# ---------------------------------------------------------------------------
def check_step6_exponent_sum(claimed: sp.Expr = 3 * s / (s - 1)) -> CheckResult:
    """Step 6: ``(2s+1)/(s-1) + 1 = 3s/(s-1)``."""
    return exact_check("exponent.step6_exponent_sum", "thm:total-sample-complexity-pl-basin Step 6",
                       claimed, sp.together(_a() + 1), method=METHOD_EXP)


def check_step6_eta_exponent(claimed: sp.Expr = 3 / (2 * (s - 1))) -> CheckResult:
    """Step 6: ``(2s+1)/(2(s-1)) - 1 = 3/(2(s-1))``."""
    return exact_check("exponent.step6_eta_exponent", "thm:total-sample-complexity-pl-basin Step 6",
                       claimed, sp.together(_a() / 2 - 1), method=METHOD_EXP)


def _optimal_R_exponent() -> sp.Expr:
    """Solve ``(R/sqrt(eta))^a = 1/(R eta)`` for ``R = eta^x``: equate log-slopes."""
    R = eta**x
    n1 = (R / sp.sqrt(eta)) ** _a()
    N = 1 / (R * eta)
    sol = sp.solve(sp.Eq(log_slope(n1), log_slope(N)), x)
    if len(sol) != 1:
        raise ArithmeticError(f"expected one optimal exponent, got {sol}")
    return sp.simplify(sol[0])


def check_step6_optimal_R(claimed: sp.Expr = 1 / (2 * s)) -> CheckResult:
    """Step 6: the balance ``(R/sqrt eta)^((2s+1)/(s-1)) ~ 1/(R eta)`` gives ``R* ~ eta^(1/(2s))``."""
    return exact_check("exponent.step6_optimal_R", "thm:total-sample-complexity-pl-basin Step 6 (R*)",
                       claimed, _optimal_R_exponent(), method=METHOD_EXP + " (sympy.solve)")


def check_step6_phase_balance(claimed: sp.Expr = -(2 * s + 1) / (2 * s)) -> CheckResult:
    """At ``R* = c_R eta^(1/(2s))`` both phases are ``eta^(-(2s+1)/(2s))``; ``N = 1/(R eta) = eta^(-1-1/(2s))``."""
    R = c_R * eta ** (1 / (2 * s))
    p_n1 = log_slope((R / sp.sqrt(eta)) ** _a())
    p_N = log_slope(1 / (R * eta))
    ok = is_identically_zero(p_n1 - claimed) and is_identically_zero(p_N - claimed) and is_identically_zero(
        p_N - (-1 - 1 / (2 * s)))
    return make_result("exponent.step6_phase_balance", "thm:total-sample-complexity-pl-basin Step 6",
                       claimed, f"n1: {p_n1}; N: {p_N}", ok, METHOD_EXP, "both phases have the same exponent")


# ---------------------------------------------------------------------------
# Algorithm 2 parameters vs. the Step 5 requirements
# ---------------------------------------------------------------------------
def check_alg2_n1_exponent() -> CheckResult:
    """Algorithm 2's ``n1 = c1 eta^(-(2s+1)/(2s))`` has the exponent of the bias-floor requirement
    ``n1 >= C (R/sqrt eta)^((2s+1)/(s-1))`` at ``R = c_R eta^(1/(2s))``; the requirement itself follows
    from ``n1^(-(s-1)/(2s+1)) R <= c sqrt(eta)`` (log factors aside)."""
    R = c_R * eta ** (1 / (2 * s))
    required = C * (R / sp.sqrt(eta)) ** _a()
    alg = c_1 * eta ** (-(2 * s + 1) / (2 * s))
    # invert n1^(-(s-1)/(2s+1)) * R = sqrt(eta): n1 = (R/sqrt(eta))^((2s+1)/(s-1))
    n1_sym = sp.Symbol("n_1", positive=True)
    inv = sp.solve(sp.Eq(n1_sym ** (-(s - 1) / (2 * s + 1)) * R, sp.sqrt(eta)), n1_sym)
    ok = (is_identically_zero(log_slope(required) - log_slope(alg))
          and len(inv) == 1 and is_identically_zero(log_slope(inv[0]) - log_slope(required)))
    return make_result("exponent.alg2_n1_exponent", "alg:density-unknown-pg; Step 5 bias floor",
                       f"{log_slope(alg)}", f"{log_slope(required)}", ok, METHOD_EXP,
                       "the eta-exponents agree; see alg2_n1_log_factor for the missing logarithm")


def check_alg2_n1_log_factor(s_value: int = 2) -> CheckResult:
    """Does ``n1 = ceil(c1 eta^(-(2s+1)/(2s)))`` (no log) meet the bias floor ``(C_beta nu' R)^2/(2 mu0) <= eta/4``?

    With ``nu' = C (log n1/n1)^((s-1)/(2s+1))`` (lem:uniform-kde-rates) and ``R = c_R eta^(1/(2s))`` the
    eta-powers cancel exactly and the ratio (bias floor)/eta is ``const * (log n1)^(2(s-1)/(2s+1))``.
    """
    sv = sp.Integer(s_value)
    n1 = c_1 * eta ** (-(2 * sv + 1) / (2 * sv))
    R = c_R * eta ** (1 / (2 * sv))
    nu_p = C * (sp.log(n1) / n1) ** ((sv - 1) / (2 * sv + 1))
    ratio = (C_beta * nu_p * R) ** 2 / (2 * mu0) / eta
    # the pure-power part (log n1 -> 1) has eta-exponent 0:
    power_part = ((C_beta * C * (1 / n1) ** ((sv - 1) / (2 * sv + 1)) * R) ** 2 / (2 * mu0)) / eta
    p0 = log_slope(power_part)
    lim = sp.limit(ratio, eta, 0, "+")
    # with n1 = c1 eta^(-(2s+1)/(2s)) log(1/eta) the ratio stays bounded:
    n1_fix = n1 * sp.log(1 / eta)
    nu_fix = C * (sp.log(n1_fix) / n1_fix) ** ((sv - 1) / (2 * sv + 1))
    lim_fix = sp.limit((C_beta * nu_fix * R) ** 2 / (2 * mu0) / eta, eta, 0, "+")
    passed = bool(lim.is_finite)
    detail = (
        "" if passed else
        f"FINDING (log factor): at s={s_value} the eta-powers cancel (exponent {p0}) but (bias floor)/eta "
        f"= const * (log n1)^{2 * (sv - 1) / (2 * sv + 1)} -> {lim}, so Algorithm 2's n1 = ceil(c1 eta^(-(2s+1)/(2s))) "
        "violates the Step-5 budget for small eta whatever c1 is. Step 5 itself requires "
        "n1 >= C1 (R/sqrt eta)^((2s+1)/(s-1)) log(...); the algorithm (and thm:total-sample-complexity-pl-basin) "
        f"should use n1 = ceil(c1 eta^(-(2s+1)/(2s)) log(1/eta)), for which the ratio tends to {lim_fix} (finite). "
        "The O~ rate is unaffected."
    )
    return make_result("exponent.alg2_n1_log_factor", "alg:density-unknown-pg (n1) vs Step 5 bias floor",
                       "bias floor <= eta/4 with n1 = c1 eta^(-(2s+1)/(2s))", f"(bias floor)/eta -> {lim}",
                       passed, "sympy: limit eta -> 0 of the exact budget ratio", detail)


def check_eps_over_R(claimed: sp.Expr = 1 - 1 / (2 * s)) -> CheckResult:
    """``eps/R = Theta(eta^(1 - 1/(2s))) -> 0`` for ``eps = eta/(4 Cb)``, ``R = c_R eta^(1/(2s))``."""
    p = log_slope((eta / (4 * Cb)) / (c_R * eta ** (1 / (2 * s))))
    ok = is_identically_zero(p - claimed) and bool(sp.simplify(p > 0) == sp.true or (p.subs(k, 0) > 0))
    return make_result("exponent.eps_over_R", "section 5.3 (constraint eps <= |K|R); Step 6 note",
                       claimed, p, ok, METHOD_EXP, "exponent positive for s >= 2, so eps/R -> 0")


def check_supnorm_remark(claimed: sp.Expr = -(2 * s + 1) / (2 * (s - 1))) -> CheckResult:
    """rem:supnorm-suboptimal: ``|K-K*| ~ n1^(-(s-1)/(2s+1))``, gap ``~ |K-K*|^2 <= eta`` => ``n1 ~ eta^(-(2s+1)/(2(s-1)))``."""
    q = sp.Symbol("q", real=True)  # n1 = eta^q
    gap_exponent = 2 * (-(s - 1) / (2 * s + 1)) * q  # eta-exponent of |K-K*|^2
    sol = sp.solve(sp.Eq(gap_exponent, 1), q)
    return exact_check("exponent.supnorm_remark", "rem:supnorm-suboptimal", claimed, sp.simplify(sol[0]),
                       method=METHOD_EXP + " (sympy.solve)")


def check_naive_kde_compute(claimed: sp.Expr = -(2 * s + 1) / s) -> CheckResult:
    """par:compute-complexity: naive KDE costs ``n1`` per query, ``N n*`` queries: ``eta^(-(2s+1)/s)`` (log aside)."""
    n1 = c_1 * eta ** (-(2 * s + 1) / (2 * s))
    R = c_R * eta ** (1 / (2 * s))
    queries = C_sigma / (mu0 * R * eta)  # N; n* only adds log(1/eta)
    return exact_check("exponent.naive_kde_compute", "par:compute-complexity", claimed, log_slope(n1 * queries),
                       method=METHOD_EXP)


def check_step3_complement_threshold(claimed_threshold: sp.Expr = 6 * s / (2 * s + 1),
                                     printed_relation: str = ">=") -> CheckResult:
    """Step 3: complement event contributes ``O(eps^-2 n1^-c) = o(eta)`` 'for c >= 6s/(2s+1)'.

    With ``eps ~ eta`` and ``n1 ~ eta^(-(2s+1)/(2s))`` the contribution is ``eta^(c(2s+1)/(2s) - 2)``;
    ``o(eta)`` iff ``c(2s+1)/(2s) - 2 > 1`` iff ``c > 6s/(2s+1)``; at equality it is ``Theta(eta)``.
    """
    cc = sp.Symbol("c", positive=True)
    contrib = (eta / (4 * Cb)) ** (-2) * (c_1 * eta ** (-(2 * s + 1) / (2 * s))) ** (-cc)
    p = log_slope(contrib)
    thr = sp.solve(sp.Eq(p, 1), cc)
    thr_ok = len(thr) == 1 and is_identically_zero(thr[0] - claimed_threshold)
    at_equality = sp.simplify(p.subs(cc, claimed_threshold))
    passed = thr_ok and printed_relation == ">"
    detail = (
        f"exponent of the contribution = {p}; equals 1 (Theta(eta), not o(eta)) at c = {thr[0] if thr else '?'}. "
        + ("" if passed else
           "FINDING (minor): 'c >= 6s/(2s+1)' must be strict, c > 6s/(2s+1): at equality the complement event "
           f"contributes eta^{at_equality} = Theta(eta), which is not o(eta) (it would need its own share of the budget).")
    )
    return make_result("exponent.step3_complement_threshold", "thm:total-sample-complexity-pl-basin Step 3",
                       f"c {printed_relation} {claimed_threshold}", f"c > {thr[0] if thr else '?'}", passed,
                       METHOD_EXP + " (sympy.solve)", detail)


def check_kde_rate_special_cases(printed: dict[str, sp.Expr] | None = None) -> CheckResult:
    """lem:uniform-kde-rates: ``s/(2s+1)``, ``(s-1)/(2s+1)`` at ``s = 2`` and ``s = 4``; ratio exponent ``1/(2s+1)``.

    ``printed`` (keys kde_rate_s2, kde_deriv_rate_s2, kde_rate_s4, kde_deriv_rate_s4), if given, must
    equal the derived special cases; the registry makes that comparison with the paper's numerals.
    """
    f = lambda sv: sp.Rational(sv, 2 * sv + 1)  # noqa: E731
    g = lambda sv: sp.Rational(sv - 1, 2 * sv + 1)  # noqa: E731
    got = {"kde_rate_s2": f(2), "kde_deriv_rate_s2": g(2), "kde_rate_s4": f(4), "kde_deriv_rate_s4": g(4)}
    ratio_exp = sp.simplify(s / (2 * s + 1) - (s - 1) / (2 * s + 1))
    ok = is_identically_zero(ratio_exp - 1 / (2 * s + 1))
    if printed is not None:
        ok = ok and all(sp.Rational(printed[key]) == got[key] for key in got)
    deriv_pos = sp.simplify((s - 1) / (2 * s + 1)).subs(k, 0) > 0
    reference = {key: str(printed[key]) for key in got} if printed is not None else "s/(2s+1), (s-1)/(2s+1)"
    return make_result("exponent.kde_rate_special_cases", "lem:uniform-kde-rates",
                       reference, {key: str(v) for key, v in got.items()},
                       ok and bool(deriv_pos), METHOD_EXP,
                       f"nu/nu' ~ (log n1/n1)^{ratio_exp}; (s-1)/(2s+1) > 0 for s >= 2")


def check_figure_slope(printed: sp.Expr | None = None) -> CheckResult:
    """fig:plugin: ``N(eta) ~ eta^(-(2s+1)/(2s))`` <=> ``eta ~ N^(-2s/(2s+1))`` (derived at s = 2 too).

    ``printed`` (the caption's s = 2 value), if given, must equal the derived one; the registry makes
    that comparison with the paper's numeral.
    """
    Nsym = sp.Symbol("N", positive=True)
    inv = sp.solve(sp.Eq(Nsym, eta ** (-(2 * s + 1) / (2 * s))), eta)
    slope = log_slope(inv[0], Nsym)
    ok = is_identically_zero(slope + 2 * s / (2 * s + 1))
    if printed is not None:
        ok = ok and slope.subs(k, 0) == sp.Rational(printed)
    return make_result("exponent.figure_slope", "fig:plugin caption; thm:total-sample-complexity-pl-basin",
                       "slope(eta vs N) = -2s/(2s+1)" + (f" = {printed} at s=2" if printed is not None else ""),
                       f"N ~ eta^{-(2 * s + 1) / (2 * s)} => eta ~ N^{slope}; at s=2: {slope.subs(k, 0)}",
                       ok, METHOD_EXP, "both forms recorded: N ~ eta^(-5/4) and eta ~ N^(-4/5) at s = 2")


def check_plug_and_solve_rates() -> CheckResult:
    """prop:plug-and-solve-rate: balance ``h^(2s) ~ 1/(n1 h)`` => ``h ~ n1^(-1/(2s+1))``; then
    ``h^(2s) + 1/n1 = O(n1^(-2s/(2s+1)))`` (1/n1 is smaller) and ``n1 = eta^(-(2s+1)/(2s))``."""
    hx = sp.solve(sp.Eq(2 * s * x, -1 - x), x)[0]  # h = n1^x: exponents of h^(2s) and 1/(n1 h)
    mse_terms = (2 * s * hx, sp.Integer(-1))  # n1-exponents of h^(2s) and 1/n1
    dominant = sp.simplify(mse_terms[0])
    smaller = sp.simplify(mse_terms[1] - mse_terms[0])  # < 0 means 1/n1 is negligible
    q = sp.solve(sp.Eq(dominant * x, 1), x)[0]  # n1 = eta^x with n1^dominant = eta
    ok = (is_identically_zero(hx + 1 / (2 * s + 1)) and is_identically_zero(dominant + 2 * s / (2 * s + 1))
          and smaller.subs(k, 0) < 0 and is_identically_zero(sp.simplify(smaller + 1 / (2 * s + 1)))
          and is_identically_zero(q + (2 * s + 1) / (2 * s)))
    return make_result("exponent.plug_and_solve_rates", "prop:plug-and-solve-rate proof",
                       "h ~ n1^(-1/(2s+1)); MSE = O(n1^(-2s/(2s+1))); n1 = eta^(-(2s+1)/(2s))",
                       f"h exponent {hx}; MSE exponent {dominant}; 1/n1 smaller by n1^{smaller}; n1 = eta^{q}",
                       ok, METHOD_EXP,
                       "exponents hold; note the balance h^(2s) ~ 1/(n1 h) needs Var = O(1/(n1 h)) -- see "
                       "identity.plug_and_solve_functional_variance (the printed Var = O(1/n1) is wrong)")


def check_parametric_n1_constant(claimed: sp.Expr | None = None) -> CheckResult:
    """cor:parametric-special-case: ``|beta|^2 = (n1^(-1/2) R)^2 <= mu0 eta/2`` gives ``n1 >= 2 R^2/(mu0 eta)``."""
    R, n1 = sp.symbols("R n_1", positive=True)
    printed = R**2 / (mu0 * eta) if claimed is None else claimed
    sol = sp.solve(sp.Eq((n1 ** sp.Rational(-1, 2) * R) ** 2, mu0 * eta / 2), n1)[0]
    passed = is_identically_zero(sol - printed)
    detail = "" if passed else (
        f"FINDING (constant, minor): the budget |beta|^2 <= mu0 eta/2 with |beta| = n1^(-1/2) R gives n1 >= {sol}, "
        f"twice the printed {printed}; harmless for the O(1/eta) rate.")
    return make_result("exponent.parametric_n1_constant", "cor:parametric-special-case proof",
                       printed, sol, passed, "sympy.solve", detail)


# ---------------------------------------------------------------------------
# budgets of the two sample-complexity theorems
# ---------------------------------------------------------------------------
def check_density_known_budget() -> CheckResult:
    """thm:sample-complexity-density-known: N and n* give eta/3 each; ``gamma^n <= exp(-n mu0/L0)``; unroll."""
    N = 3 * sigma2 / (2 * mu0 * eta)
    var_term = sp.simplify(sigma2 / (2 * mu0 * N))
    n_star = L0 / mu0 * sp.log(3 * Delta / eta)
    contr = sp.simplify(sp.exp(-n_star * mu0 / L0) * Delta)
    z = sp.Symbol("z", nonnegative=True)
    # 1 - z <= exp(-z): f = exp(-z) - 1 + z has f(0) = 0 and f' = 1 - exp(-z) >= 0
    f = sp.exp(-z) - 1 + z
    mono = f.subs(z, 0) == 0 and sp.simplify(sp.diff(f, z) - (1 - sp.exp(-z))) == 0
    gam = 1 - mu0 / L0
    unroll = sp.simplify(sigma2 / (2 * L0 * sp.Symbol("N", positive=True)) / (1 - gam))
    ok = (is_identically_zero(var_term - eta / 3) and is_identically_zero(contr - eta / 3) and mono
          and is_identically_zero(unroll - sigma2 / (2 * mu0 * sp.Symbol("N", positive=True)))
          and is_identically_zero(1 / (1 - gam) - L0 / mu0))
    return make_result("exponent.density_known_budget", "thm:sample-complexity-density-known proof",
                       "eta/3, eta/3, 1/(1-gamma) = L0/mu0, sigma^2/(2 mu0 N)",
                       f"{var_term}, {contr}, {sp.simplify(1 / (1 - gam))}, {unroll}", ok, METHOD_EXP,
                       "all three budget lines hold exactly (gamma^n <= exp(-n mu0/L0) since 1 - z <= e^-z)")


def check_delta_init_bound() -> CheckResult:
    """Alg 1/2: 'Delta_init <= L0 delta^2/2'.  From ``J_eps(K0) - J_eps* <= (L0/2)(K0 - K_eps*)^2`` with
    ``K0 in N_delta`` and ``K_eps* = K* + d`` (``|d| <= C_K eps``), the sup over K0 is ``(L0/2)(delta + |d|)^2``."""
    dlt, dd = sp.symbols("delta d", positive=True)
    K0 = sp.Symbol("K_0", real=True)
    Kstar = sp.Integer(0)
    bound = L0 / 2 * (K0 - (Kstar + dd)) ** 2
    # the bound is convex in K0, so its sup over N_delta is at the endpoint farther from K_eps* = K* + d
    excess = sp.simplify(sp.expand(bound.subs(K0, Kstar - dlt) - L0 * dlt**2 / 2))
    passed = is_identically_zero(excess)
    detail = "" if passed else (
        f"FINDING (minor): sup over N_delta of (L0/2)(K0 - K_eps*)^2 is (L0/2)(delta + |K_eps* - K*|)^2, exceeding "
        f"L0 delta^2/2 by {sp.factor(excess)} whenever K_eps* != K*. Valid computable bound: "
        "Delta_init <= (L0/2)(delta + C_K eps)^2 <= 2 L0 delta^2. Only the log factor of n* changes.")
    return make_result("exponent.delta_init_bound", "alg:density-known-pg, alg:density-unknown-pg (Delta_init)",
                       "L0 delta^2/2", "(L0/2)(delta + |K_eps* - K*|)^2", passed, METHOD_EXP, detail)


def check_step5_budgets() -> CheckResult:
    """Step 5 (thm:total-sample-complexity-pl-basin): contraction, variance floor, bias floor each ``<= eta/4``."""
    N = 2 * C_sigma / (mu0 * sp.Symbol("R", positive=True) * eta)
    Rs = sp.Symbol("R", positive=True)
    var_term = sp.simplify(C_sigma / (2 * mu0 * Rs * N))
    n_star = L0 / mu0 * sp.log(4 * Delta / eta)
    contr = sp.simplify(sp.exp(-n_star * mu0 / L0) * Delta)
    nuR = sp.sqrt(mu0 * eta / (2 * C_beta**2))
    bias_term = sp.simplify((C_beta * nuR) ** 2 / (2 * mu0))
    ok = all(is_identically_zero(e - eta / 4) for e in (var_term, contr, bias_term))
    return make_result("exponent.step5_budgets", "thm:total-sample-complexity-pl-basin Step 5",
                       "eta/4 (contraction), eta/4 (variance), eta/4 (bias floor)",
                       f"{contr}, {var_term}, {bias_term}", ok, METHOD_EXP,
                       "each printed budget line is exact at its threshold; the regularization line: see "
                       "regularization_budget_slack")


def check_regularization_budget_slack(share: int = 4) -> CheckResult:
    """Step 5 / Thm density-known: ``eps = eta/(share*Cb)`` with bias ``Cb eps + c2 eps^2`` 'suffices' for ``<= eta/share``?"""
    c2 = sp.Symbol("c_2", positive=True)  # the O(eps^2) coefficient of prop:properties-J-epsilon (c), if positive
    e = eta / (share * Cb)
    excess = sp.simplify(Cb * e + c2 * e**2 - eta / share)
    passed = bool(sp.simplify(excess <= 0) == sp.true)
    detail = "" if passed else (
        f"FINDING (rigor, minor): with eps = eta/({share} Cb) the leading term already uses the whole share, so "
        f"Cb eps + c2 eps^2 - eta/{share} = {excess} > 0 whenever the eps^2 coefficient is positive and "
        "Cb = pi rho(b_sing(K*))/|K*| (Cb is a sup over N_delta, so equality is possible). 'Absorbing' the O(eps^2) "
        f"term needs slack, e.g. eps = eta/({2 * share} Cb), valid for eta <= {2 * share} Cb^2/c2, or state the bound as "
        f"eta/{share} + O(eta^2). Same for eps = eta/(3 Cb) in thm:sample-complexity-density-known.")
    return make_result("exponent.regularization_budget_slack", "thm:total-sample-complexity-pl-basin Step 5 (regularization bias)",
                       f"Cb eps + O(eps^2) <= eta/{share} at eps = eta/({share} Cb)", f"excess {excess}", passed,
                       METHOD_EXP, detail)


def check_step4_unroll() -> CheckResult:
    """Step 4: unrolling ``a_{n+1} <= gamma a_n + B`` with ``1/(1-gamma) = L0/mu0`` turns
    ``(C_beta nu' R)^2/(2 L0)`` and ``C_sigma/(2 L0 R N)`` into the ``/(2 mu0)`` forms; and PL gives gamma."""
    b_, Rs, N = sp.symbols("b R N", positive=True)
    gam = 1 - mu0 / L0
    t1 = sp.simplify(b_**2 / (2 * L0) / (1 - gam))
    t2 = sp.simplify(C_sigma / (2 * L0 * Rs * N) / (1 - gam))
    a_n = sp.Symbol("a_n", positive=True)
    step = sp.simplify(a_n - (2 * mu0 * a_n) / (2 * L0))  # a - grad^2/(2 L0) with grad^2 = 2 mu0 a
    ok = (is_identically_zero(t1 - b_**2 / (2 * mu0)) and is_identically_zero(t2 - C_sigma / (2 * mu0 * Rs * N))
          and is_identically_zero(step - gam * a_n))
    return make_result("exponent.step4_unroll", "thm:total-sample-complexity-pl-basin Step 4",
                       "b^2/(2 mu0), C_sigma/(2 mu0 R N), gamma a_n", f"{t1}, {t2}, {step}", ok, METHOD_EXP, "")


def check_table_rows() -> CheckResult:
    """tab:complexity_bounds_matched: every row's rate from its theorem's parameter choices."""
    rows: dict[str, tuple[sp.Expr, sp.Expr]] = {}
    # PG oracle: n* N = (L0/mu0) log(3 L0 delta^2/(2 eta)) * 3 sigma^2/(2 mu0 eta)
    dlt = sp.Symbol("delta", positive=True)
    pg = L0 / mu0 * sp.log(3 * L0 * dlt**2 / (2 * eta)) * 3 * sigma2 / (2 * mu0 * eta)
    rows["PG oracle O~(1/eta)"] = (sp.Integer(-1), _slope_at_zero(pg))
    # Newton: C e_{k+1} = (C e_k)^2 => C e_k = (C e_0)^(2^k); accuracy eta in J needs e_k <= sqrt(eta)
    q0 = sp.Rational(1, 2)  # C e_0 < 1
    kk = sp.log(sp.log(1 / sp.sqrt(eta)) / sp.log(1 / q0), 2)  # iterations to reach C e_k = sqrt(eta)
    newton_ratio = sp.limit(kk / sp.log(sp.log(1 / eta)), eta, 0, "+")
    rows["Newton O(loglog 1/eta) (ratio k/loglog)"] = (1 / sp.log(2), newton_ratio)
    # KDE PG and plug-and-solve
    R = c_R * eta ** (1 / (2 * s))
    kde = c_1 * eta ** (-(2 * s + 1) / (2 * s)) + C_sigma / (mu0 * R * eta) * L0 / mu0 * sp.log(4 * Delta / eta)
    kde_p = sp.simplify(_slope_at_zero(kde.subs(k, 0)))  # s = 2 instance (limit with symbolic s is slow)
    rows["KDE PG O~(eta^-(2s+1)/(2s)) at s=2"] = (sp.Rational(-5, 4), kde_p)
    n1_ps = sp.solve(sp.Eq(sp.Symbol("n_1", positive=True) ** (-2 * s / (2 * s + 1)), eta), sp.Symbol("n_1", positive=True))[0]
    rows["plug-and-solve n1 exponent"] = (-(2 * s + 1) / (2 * s), log_slope(n1_ps))
    # MLE PG: n1 = c1/eta, N = c_N/(R eta) with R constant, n* ~ log(1/eta)
    mle = c_1 / eta + C / (c_R * eta) * sp.log(1 / eta)
    rows["MLE PG O~(1/eta)"] = (sp.Integer(-1), _slope_at_zero(mle))
    ok = all(is_identically_zero(v - r_) for r_, v in rows.values())
    return make_result("exponent.table_rows", "tab:complexity_bounds_matched",
                       {key: str(r_) for key, (r_, _) in rows.items()}, {key: str(v) for key, (_, v) in rows.items()},
                       ok, METHOD_EXP + " (limits eta -> 0)", "every row of the table follows from its parameters")


def check_sm2_preliminary_cost(claimed_d0_exponent: sp.Expr = sp.Integer(-4)) -> CheckResult:
    """SM2 / par:prelim-phase-pointer: ``T0 N0`` with ``T0 ~ (L1/mu1) log``, ``N0 = sigma1^2/(mu1^2 delta^4)``,
    ``mu1 = Omega(d0^2)``, ``L1 = O(d0^-2)``, ``sigma1 = O(1)`` (|psi(B;K,1)| <= b/2)."""
    d0 = sp.Symbol("d_0", positive=True)
    mu1, L1 = d0**2, d0**-2  # worst cases allowed by the printed orders
    T0 = L1 / mu1
    N0 = 1 / mu1**2
    p_T0, p_N0, p = log_slope(T0, d0), log_slope(N0, d0), log_slope(T0 * N0, d0)
    passed = is_identically_zero(p - claimed_d0_exponent)
    detail = "" if passed else (
        f"FINDING: T0 = O(d0^{p_T0} log) iterations and N0 = O(d0^{p_N0}) samples per iteration, so the preliminary "
        f"phase costs T0 N0 = O(d0^{p} log(|K0|/delta)), not O(d0^{claimed_d0_exponent} log(...)) as printed "
        "(d0^-4 is the iteration count T0 alone). Still eta-independent, so the headline rates are unaffected.")
    return make_result("exponent.sm2_preliminary_cost", "prop:preliminary-phase-sample-cost-eta (SM2); par:prelim-phase-pointer",
                       f"d0^{claimed_d0_exponent}", f"d0^{p}", passed, METHOD_EXP, detail)


def check_naive_batch_size(claimed: sp.Expr = sp.Integer(-2)) -> CheckResult:
    """Thm 4.1 'Consequence': Var ~ 1/eps with eps = eta forces ``N = Omega(Var/(mu0 eta)) = Omega(eta^-2)``."""
    var = 1 / eta  # pi rho/(2|K|^3 eps) at eps = eta, constants dropped
    return exact_check("exponent.naive_batch_size", "thm:variance-scaling-naive-estimator (Consequence)",
                       claimed, log_slope(var / (mu0 * eta)), method=METHOD_EXP)


_e = sp.Symbol("epsilon", positive=True)


def check_appB1_quadratic_order(claimed: sp.Expr = sp.Integer(2)) -> CheckResult:
    """App. B.1: 'The quadratic remainder is O(eps) * eps/|K*| * int_{-T}^{T} t^2 log(1+1/t^2) dt = O(eps^2)'."""
    printed_chain = log_slope(_e * _e * (1 / _e), _e)  # O(eps) * eps * O(T) with T ~ 1/eps
    correct_chain = log_slope(_e**2 * _e * (1 / _e), _e)  # (eps t/K)^2 prefactor is O(eps^2)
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
                       log_slope(_e**3 * (1 / _e), _e), method=METHOD_EXP)


def check_sm4_quadratic_order(claimed: sp.Expr = sp.Integer(1)) -> CheckResult:
    """SM4 / App. B.2 (iii): 'O(1/eps) ... multiplied by eps^2 and divided by eps|K|, the contribution is O(eps)'."""
    order = log_slope(_e**2 * (1 / _e) / _e, _e)
    passed = is_identically_zero(order - claimed)
    detail = "" if passed else (
        f"FINDING: eps^2 x O(1/eps) / eps = O(eps^{order}) = O(1), not O(eps): the quadratic Taylor remainder of "
        "E[psi^2] contributes at order one (exactly: see identity.variance_quadratic_term_order).")
    return make_result("exponent.sm4_quadratic_order", "SM4 quadratic remainder; App. B.2 (iii)", f"eps^{claimed}",
                       f"eps^{order}", passed, METHOD_EXP, detail)


ALL_CHECKS: tuple[CheckFn, ...] = (
    check_step6_exponent_sum,
    check_step6_eta_exponent,
    check_step6_optimal_R,
    check_step6_phase_balance,
    check_alg2_n1_exponent,
    check_alg2_n1_log_factor,
    check_eps_over_R,
    check_supnorm_remark,
    check_naive_kde_compute,
    check_step3_complement_threshold,
    check_kde_rate_special_cases,
    check_figure_slope,
    check_plug_and_solve_rates,
    check_parametric_n1_constant,
    check_density_known_budget,
    check_delta_init_bound,
    check_step5_budgets,
    check_regularization_budget_slack,
    check_step4_unroll,
    check_table_rows,
    check_sm2_preliminary_cost,
    check_naive_batch_size,
    check_appB1_quadratic_order,
    check_sm3_quadratic_order,
    check_sm4_quadratic_order,
)


def run_all() -> list[CheckResult]:
    """Run every exponent / budget check, in order."""
    return [check() for check in ALL_CHECKS]
