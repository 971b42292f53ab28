"""The budget lines of the two sample-complexity theorems, exactly (sympy).

thm:sample-complexity-density-known: N = 3 sigma^2/(2 mu0 eta) and n* = (L0/mu0) log(3 Delta/eta) give
eta/3 each; thm:total-sample-complexity-pl-basin Step 3 (the cross term of E[g^2] cancels), Step 4
(unrolling with 1/(1-gamma) = L0/mu0), Step 5 (contraction, variance and bias floors eta/4 each; the
regularization share has no slack: a finding); Delta_init <= L0 delta^2/2 of Algorithms 1-2 (a finding).

Example
-------
>>> check_step5_budgets().passed
True
"""

from __future__ import annotations

import sympy as sp

from proofs_checks.exponent_algebra import METHOD_EXP, C_beta, C_sigma, Cb, Delta, L0, eta, mu0, sigma2
from proofs_checks.result import CheckResult
from proofs_checks.symbolic import exact_check, is_identically_zero, make_result

__all__ = [
    "check_density_known_budget",
    "check_delta_init_bound",
    "check_step5_budgets",
    "check_regularization_budget_slack",
    "check_step4_unroll",
    "check_sgd_cross_term_cancellation",
]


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
