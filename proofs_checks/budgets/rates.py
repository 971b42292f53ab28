"""Rates of the sample-complexity results (thm:total-sample-complexity-pl-basin Steps 3 and 6, alg:density-unknown-pg,
lem:uniform-kde-rates, tab:complexity_bounds_matched, fig:plugin, cor:parametric-special-case, SM2), exactly.

Step 6 balances the KDE phase n1 ~ (R/sqrt eta)^((2s+1)/(s-1)) against the SGD phase N ~ 1/(R eta):
R* ~ eta^(1/(2s)) and both phases ~ eta^(-(2s+1)/(2s)).  Every link is re-derived with the exponent
algebra of :mod:`proofs_checks.exponent_algebra`; a statement that does not hold as printed gives
``passed=False`` with the corrected expression in ``detail`` (a finding).

Example
-------
>>> r = check_step6_optimal_R()
>>> r.passed, r.value
(True, '1/(2*(k + 2))')
"""

from __future__ import annotations

import sympy as sp

from proofs_checks.exponent_algebra import (METHOD_EXP, C, C_beta, C_sigma, Cb, Delta, L0, c_1, c_R, eta, k, log_slope,
                                            mu0, s, sigma2, slope_at_zero, x)
from proofs_checks.result import CheckResult
from proofs_checks.symbolic import exact_check, is_identically_zero, make_result

__all__ = [
    "check_step6_exponent_sum",
    "check_step6_eta_exponent",
    "check_step6_optimal_R",
    "check_step6_phase_balance",
    "check_alg2_n1_exponent",
    "check_alg2_n1_log_factor",
    "check_eps_over_R",
    "check_naive_kde_compute",
    "check_step3_complement_threshold",
    "check_kde_rate_special_cases",
    "check_figure_slope",
    "check_parametric_n1_constant",
    "check_table_rows",
    "check_sm2_preliminary_cost",
]


def _a() -> sp.Expr:
    """The KDE-phase exponent (2s+1)/(s-1) of Step 5."""
    return (2 * s + 1) / (s - 1)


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
    if printed_relation not in (">", ">="):
        raise ValueError(f"printed_relation must be '>' or '>='; got {printed_relation!r}")
    cc = sp.Symbol("c", positive=True)
    contrib = (eta / (4 * Cb)) ** (-2) * (c_1 * eta ** (-(2 * s + 1) / (2 * s))) ** (-cc)
    p = log_slope(contrib)
    thr = sp.solve(sp.Eq(p, 1), cc)
    thr_ok = len(thr) == 1 and is_identically_zero(thr[0] - claimed_threshold)
    at_equality = sp.simplify(p.subs(cc, claimed_threshold))
    # The printed condition {c : c <printed_relation> threshold} must lie inside {c : p(c) > 1} (o(eta)).
    # p is affine in c with slope dp/dc > 0, so that holds iff p > 1 at every admitted point: at the
    # boundary c = threshold when the printed relation admits it, just above it otherwise.
    printed_set = {">": sp.Gt, ">=": sp.Ge}[printed_relation](cc, claimed_threshold)
    increasing = bool(sp.simplify(sp.diff(p, cc)).subs(k, 0) > 0) and is_identically_zero(sp.diff(p, cc, 2))
    boundary_admitted = bool(printed_set.subs(cc, claimed_threshold))
    margin_at_boundary = sp.simplify(at_equality - 1)
    passed = thr_ok and increasing and (bool(margin_at_boundary.subs(k, 0) > 0) if boundary_admitted else bool(margin_at_boundary.subs(k, 0) >= 0))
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


def check_table_rows() -> CheckResult:
    """tab:complexity_bounds_matched: every row's rate from its theorem's parameter choices."""
    rows: dict[str, tuple[sp.Expr, sp.Expr]] = {}
    # PG oracle: n* N = (L0/mu0) log(3 L0 delta^2/(2 eta)) * 3 sigma^2/(2 mu0 eta)
    dlt = sp.Symbol("delta", positive=True)
    pg = L0 / mu0 * sp.log(3 * L0 * dlt**2 / (2 * eta)) * 3 * sigma2 / (2 * mu0 * eta)
    rows["PG oracle O~(1/eta)"] = (sp.Integer(-1), slope_at_zero(pg))
    # Newton: C e_{k+1} = (C e_k)^2 => C e_k = (C e_0)^(2^k); accuracy eta in J needs e_k <= sqrt(eta)
    q0 = sp.Rational(1, 2)  # C e_0 < 1
    kk = sp.log(sp.log(1 / sp.sqrt(eta)) / sp.log(1 / q0), 2)  # iterations to reach C e_k = sqrt(eta)
    newton_ratio = sp.limit(kk / sp.log(sp.log(1 / eta)), eta, 0, "+")
    rows["Newton O(loglog 1/eta) (ratio k/loglog)"] = (1 / sp.log(2), newton_ratio)
    # KDE PG and plug-and-solve
    R = c_R * eta ** (1 / (2 * s))
    kde = c_1 * eta ** (-(2 * s + 1) / (2 * s)) + C_sigma / (mu0 * R * eta) * L0 / mu0 * sp.log(4 * Delta / eta)
    kde_p = sp.simplify(slope_at_zero(kde.subs(k, 0)))  # s = 2 instance (limit with symbolic s is slow)
    rows["KDE PG O~(eta^-(2s+1)/(2s)) at s=2"] = (sp.Rational(-5, 4), kde_p)
    n1_ps = sp.solve(sp.Eq(sp.Symbol("n_1", positive=True) ** (-2 * s / (2 * s + 1)), eta), sp.Symbol("n_1", positive=True))[0]
    rows["plug-and-solve n1 exponent"] = (-(2 * s + 1) / (2 * s), log_slope(n1_ps))
    # MLE PG: n1 = c1/eta, N = c_N/(R eta) with R constant, n* ~ log(1/eta)
    mle = c_1 / eta + C / (c_R * eta) * sp.log(1 / eta)
    rows["MLE PG O~(1/eta)"] = (sp.Integer(-1), slope_at_zero(mle))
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
