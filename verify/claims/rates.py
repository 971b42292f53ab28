"""Rates and exponents: tab:complexity_bounds_matched (one claim per row), sections 4-5, SM2.

Every exponent is derived twice, and neither derivation reads the paper's printed number:

* ``sympy``: the exponent of the paper's parameter rules (eps, N, n*, R, n1, h as the paper states
  them, as functions of eta), by :func:`proofs_checks.exponent_algebra.slope_at_zero` (log factors
  contribute nothing: the O~ convention), or the paper's exponent arithmetic done by sympy;
* the rule the implementation uses, where numerics has one: numerics' Algorithm 1 / Algorithm 2 /
  MLE plug-in parameter functions, its KDE bandwidth rule or its estimator-variance quadrature,
  evaluated at two far-apart arguments and turned into an exponent by the exact log-ratio
  (:func:`measured_exponent`); otherwise ``mpmath``: the paper's expression evaluated in floating
  point (its numerical log-slope, or the formula at the stated s).

The claim passes when the two agree to :data:`verify.tolerances.EXPONENT_FIT_ATOL` (rule "rate": the
sympy exponent must then equal the printed one exactly), so changing an implemented rule -- a
different power of eta in R, n1 or N -- turns the claim into a discrepancy.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable, Optional

import mpmath
import sympy

import numerics
from proofs_checks.exponent_algebra import slope_at_zero
from verify.model import AuditContext, Claim, Recomputed
from verify.tolerances import EXPONENT_FIT_ATOL

__all__ = ["claims", "measured_exponent"]

eta, d0, n1s = sympy.symbols("eta d0 n1", positive=True)
sigma2, mu0, L0, Delta, Cb, c_R, c_1, C_sigma, c_N, c_it = sympy.symbols("sigma2 mu0 L0 Delta Cb c_R c_1 C_sigma c_N c_iter", positive=True)

#: two far-apart small accuracies: a ceiling changes nothing at float precision there, and a
#: log(1/eta) factor shifts the log-ratio by ln(120/100)/ln(1e20) = 0.004 (see EXPONENT_FIT_ATOL)
ETA_PAIR = (1e-100, 1e-120)
#: the same for a sample size n1 (the KDE bandwidth rule h(n1))
N1_PAIR = (10 ** 100, 10 ** 120)
#: section-6-like constants for the implemented parameter functions (exponents do not depend on them)
_C = dict(mu0=6.96, L0=31.3, cb_bar=5.0, delta=0.14)


def measured_exponent(f: Callable[[Any], float], pair: tuple[Any, Any] = ETA_PAIR, x: Optional[Callable[[Any], float]] = None) -> float:
    """The exponent p of f ~ x^p measured by the exact log-ratio log(f(b)/f(a)) / log(x(b)/x(a)).

    >>> round(measured_exponent(lambda e: 3.0 * e ** -1.25), 12)
    -1.25
    """
    a, b = pair
    xa, xb = (float(a), float(b)) if x is None else (x(a), x(b))
    return math.log(float(f(b)) / float(f(a))) / math.log(xb / xa)


def _alg1(e: float) -> Any:
    return numerics.algorithms.algorithm1_parameters(e, sigma_sq=1.5, **_C)


def _alg2(e: float, s: int = 2) -> Any:
    # tau large: R = c_R eta^(1/(2s)) uncapped, the asymptotic rule the exponent is about
    return numerics.algorithms.algorithm2_parameters(e, s=s, c_R=0.6, c_1=0.5, C_sigma=1.0, tau=1e6, **_C)


def _mle(e: float) -> tuple[int, int, int]:
    return numerics.algorithms.plugin.mle_plugin_schedule(e, c_1=1.0, c_N=1.0, c_iter=2.0, R=0.1)


def _log_over_n(n: int) -> float:
    return math.log(n) / n


def _h(n: int, s: int) -> float:
    """numerics' KDE bandwidth rule h(n1) of lem:uniform-kde-rates (the implemented rule)."""
    from numerics.kde.bandwidth import lemma_bandwidth

    return lemma_bandwidth(n, s)


def _n1_solving(power: Callable[[int], float]) -> float:
    """1/slope: the eta-exponent of the n1 that solves power(n1) = eta, for power(n1) ~ n1^slope."""
    return 1.0 / measured_exponent(power, N1_PAIR)


def _naive_variance(e: float) -> float:
    rho = numerics.paper_density("D2")
    k = numerics.k_star(rho).k_star
    return float(numerics.estimators.moments.estimator_moments("naive", rho, k, e).variance)


def _unpaired_variance(R: float) -> float:
    rho = numerics.paper_density("D2")
    k = numerics.k_star(rho).k_star
    return float(numerics.estimators.moments.estimator_moments("plugin", rho, k, 1e-10, rho_hat=rho, R=R).variance)


def _mp_slope(expr: sympy.Expr, var: sympy.Symbol = eta) -> float:
    """mpmath: the numerical log-slope of ``expr`` between var = 1e-100 and 1e-120 (constants set to 1)."""
    consts = {c: 1 for c in expr.free_symbols if c != var}
    f = sympy.lambdify(var, expr.subs(consts), "mpmath")
    with mpmath.workdps(30):
        a, b = mpmath.mpf("1e-100"), mpmath.mpf("1e-120")
        return float(mpmath.log(f(b) / f(a)) / mpmath.log(b / a))


def _mp_value(expr: sympy.Expr) -> float:
    """mpmath: the formula evaluated in floating point."""
    with mpmath.workdps(30):
        return float(sympy.lambdify((), expr, "mpmath")())


def _rate(paper: Callable[[], sympy.Expr], second: Callable[[], float], label: str, detail: str = "") -> Callable[[AuditContext], Recomputed]:
    """A recompute: ``paper()`` (sympy, exact) against ``second()`` (the implementation or mpmath), which
    must agree to EXPONENT_FIT_ATOL."""

    def recompute(ctx: AuditContext) -> Recomputed:
        e = sympy.nsimplify(sympy.simplify(paper()))
        m = float(second())
        ok = abs(float(e) - m) <= EXPONENT_FIT_ATOL
        return Recomputed(value=float(e), methods={"sympy: exponent of the paper's rules": str(e), label: m}, passed=bool(ok),
                          detail=(detail + " " if detail else "") + f"sympy {e}; {label}: {m:.6g}"
                          + ("." if ok else f" -- they differ by {abs(float(e) - m):.3g} (> {EXPONENT_FIT_ATOL:g}): the implementation does not follow the paper's rule."))

    return recompute


def _neg_slope(expr: sympy.Expr) -> Callable[[], sympy.Expr]:
    return lambda: -slope_at_zero(expr)


def _slope(expr: sympy.Expr, var: sympy.Symbol = eta) -> Callable[[], sympy.Expr]:
    return lambda: slope_at_zero(expr, var)


# ------------------------------------------------------------------ the paper's rules, as functions of eta
def _alg1_total() -> sympy.Expr:
    return (L0 / mu0) * sympy.log(3 * Delta / eta) * 3 * sigma2 / (2 * mu0 * eta)  # n* N


def _alg2_rules(sv: int) -> dict[str, sympy.Expr]:
    R = c_R * eta ** sympy.Rational(1, 2 * sv)
    N = 2 * C_sigma / (mu0 * R * eta)
    return {"R": R, "eps": eta / (4 * Cb), "n1": c_1 * eta ** (-sympy.Rational(2 * sv + 1, 2 * sv)), "N": N,
            "n_star": (L0 / mu0) * sympy.log(4 * Delta / eta)}


def _alg2_total(sv: int) -> sympy.Expr:
    r = _alg2_rules(sv)
    return r["n1"] + r["n_star"] * r["N"]


def _mle_total() -> sympy.Expr:
    R = sympy.Symbol("R", positive=True)
    return c_1 / eta + c_it * sympy.log(1 / eta) * c_N / (R * eta)


def _inverse_exponent(gap_of_n1: sympy.Expr) -> sympy.Expr:
    """The eta-exponent of n1 solving gap(n1) = eta (sympy.solve)."""
    sol = sympy.solve(sympy.Eq(gap_of_n1, eta), n1s)
    return slope_at_zero(sol[0])


def _r_star() -> sympy.Expr:
    """Step 6: R = eta^a balancing n1 ~ (R/sqrt(eta))^((2s+1)/(s-1)) against N ~ 1/(R eta) at s = 2."""
    a = sympy.Symbol("a")
    sv = 2
    R = eta ** a
    kde = slope_at_zero((R / sympy.sqrt(eta)) ** sympy.Rational(2 * sv + 1, sv - 1))
    sgd = slope_at_zero(1 / (R * eta))
    return sympy.solve(sympy.Eq(kde, sgd), a)[0]


def _complement_c(second: bool = False) -> Any:
    """Step 3: the c with eps^-2 n1^-c = Theta(eta), from the rules' exponents (paper: sympy; implementation: measured)."""
    if second:
        e_eps = measured_exponent(lambda e: _alg2(e).eps)
        e_n1 = measured_exponent(lambda e: _alg2(e).n1)
        return (1 + 2 * e_eps) / (-e_n1)
    r = _alg2_rules(2)
    c = sympy.Symbol("c", positive=True)
    return sympy.solve(sympy.Eq(slope_at_zero(r["eps"] ** -2 * r["n1"] ** (-c)), 1), c)[0]


def claims() -> list[Claim]:
    def rate(id, ref, st, sec, printed, paper, second, label, detail=""):
        return Claim(id=id, ref=ref, statement=st, kind="rate", section=sec, paper_value=float(Fraction(printed)), printed=None,
                     recompute=_rate(paper, second, label, detail))

    A1 = "numerics.algorithms.algorithm1_parameters (implemented rule, measured exponent)"
    A2 = "numerics.algorithms.algorithm2_parameters (implemented rule, measured exponent)"
    MLE = "numerics.algorithms.plugin.mle_plugin_schedule (implemented rule, measured exponent)"
    H = "numerics.kde.lemma_bandwidth (implemented bandwidth rule, measured exponent)"
    MPS = "mpmath: numerical log-slope of the paper's expression"
    MPV = "mpmath: the paper's formula in floating point"
    s = sympy.Symbol("s", positive=True)
    tab = "tab:complexity_bounds_matched"
    out = [
        rate("tab:complexity.row1", f"{tab} row 1; thm:sample-complexity-density-known", "Density-known PG with oracle pairing: N_total = Õ(1/eta) (exponent 1).", "tab", "1",
             _neg_slope(_alg1_total()), lambda: -measured_exponent(lambda e: _alg1(e).total_samples), A1, "N = 3 sigma^2/(2 mu0 eta), n* = O(log 1/eta): n* N."),
        Claim(id="tab:complexity.row2", ref=f"{tab} row 2; sec. 5.6 'Rate parity'", statement="Density-known Newton on the PV equation converges quadratically: O(log log 1/eta) iterations.",
              kind="algorithm", section="tab", recompute=_newton_iterations),
        rate("tab:complexity.row3", f"{tab} row 3; thm:total-sample-complexity-pl-basin; eq:alg2_N", "Density-unknown PG with KDE plug-in (s = 2): Õ(eta^-(2s+1)/(2s)) = Õ(eta^-5/4).", "tab", "5/4",
             _neg_slope(_alg2_total(2)), lambda: -measured_exponent(lambda e: _alg2(e).total_samples), A2, "n1 + n* N with n1 = c_1 eta^-(2s+1)/(2s), N = 2 C_sigma/(mu0 R eta), R = c_R eta^(1/(2s))."),
        rate("tab:complexity.row3.s4", f"{tab} row 3 (s = 4)", "Density-unknown PG with KDE plug-in at s = 4: exponent 9/8.", "tab", "9/8",
             _neg_slope(_alg2_total(4)), lambda: -measured_exponent(lambda e: _alg2(e, 4).total_samples), A2),
        rate("tab:complexity.row4", f"{tab} row 4; prop:plug-and-solve-rate", "Plug-and-solve: E[J-J*] = Õ(n1^-2s/(2s+1)) gives n1 = Õ(eta^-(2s+1)/(2s)) (s = 2: 5/4).", "tab", "5/4",
             lambda: -_inverse_exponent(n1s ** (-(2 * s / (2 * s + 1)).subs(s, 2))), lambda: -_n1_solving(lambda n: _h(n, 2) ** 4), H,
             "sympy solves n1^(-2s/(2s+1)) = eta; the implementation's gap ~ nu^2 = h(n1)^(2s) with numerics' bandwidth h(n1)."),
        rate("tab:complexity.row5", f"{tab} row 5; cor:parametric-special-case", "Parametric MLE plug-in: n1 = O(1/eta), N = O(1/eta): Õ(1/eta).", "tab", "1",
             _neg_slope(_mle_total()), lambda: -measured_exponent(lambda e: (lambda t: t[0] + t[2] * t[1])(_mle(e))), MLE, "n1 + n* N with n1 = c_1/eta, N = c_N/(R eta), n* = c_iter log(1/eta)."),
        rate("thm:total-sample-complexity-pl-basin.R_star", "thm:total-sample-complexity-pl-basin Step 6", "Equating the KDE and iteration budgets gives R* ~ eta^(1/(2s)).", "sec5", "1/4",
             _r_star, lambda: measured_exponent(lambda e: _alg2(e).R), A2, "sympy balances n1 ~ (R/sqrt eta)^((2s+1)/(s-1)) against N ~ 1/(R eta) at s = 2; Algorithm 2's R."),
        rate("thm:total-sample-complexity-pl-basin.step6_rhs", "thm:total-sample-complexity-pl-basin Step 6", "(2s+1)/(2(s-1)) - 1 = 3/(2(s-1)) (s = 2: 3/2).", "sec5", "3/2",
             lambda: ((2 * s + 1) / (2 * (s - 1)) - 1).subs(s, 2), lambda: _mp_value(((2 * s + 1) / (2 * (s - 1)) - 1).subs(s, sympy.Float(2))), MPV),
        rate("thm:total-sample-complexity-pl-basin.step6_lhs", "thm:total-sample-complexity-pl-basin Step 6", "(2s+1)/(s-1) + 1 = 3s/(s-1) (s = 2: 6).", "sec5", "6",
             lambda: ((2 * s + 1) / (s - 1) + 1).subs(s, 2), lambda: _mp_value(((2 * s + 1) / (s - 1) + 1).subs(s, sympy.Float(2))), MPV),
        rate("thm:total-sample-complexity-pl-basin.n1_at_Rstar", "thm:total-sample-complexity-pl-basin Step 6", "At R*, n1 = (R/sqrt(eta))^((2s+1)/(s-1)) = eta^-(2s+1)/(2s) (s = 3: 7/6).", "sec5", "7/6",
             _neg_slope((eta ** sympy.Rational(1, 6) / sympy.sqrt(eta)) ** sympy.Rational(7, 2)), lambda: -measured_exponent(lambda e: _alg2(e, 3).n1), A2),
        rate("thm:total-sample-complexity-pl-basin.eps_over_R", "sec. 5.3; thm:total-sample-complexity-pl-basin", "eps/R = Theta(eta^(1 - 1/(2s))) (s = 2: 3/4) -> 0.", "sec5", "3/4",
             _slope(_alg2_rules(2)["eps"] / _alg2_rules(2)["R"]), lambda: measured_exponent(lambda e: _alg2(e).eps / _alg2(e).R), A2),
        rate("thm:total-sample-complexity-pl-basin.complement_c", "thm:total-sample-complexity-pl-basin Step 3", "eps^-2 n1^-c = O(eta) exactly at c = 6s/(2s+1) (s = 2: 12/5); o(eta) needs c > 12/5.", "sec5", "12/5",
             _complement_c, lambda: _complement_c(second=True), A2,
             "At the paper's boundary value c = 6s/(2s+1) the term is Theta(eta), not o(eta): the condition should be strict."),
        rate("lem:uniform-kde-rates.s2.nu", "lem:uniform-kde-rates", "At s = 2, nu_n1 = O((log n1/n1)^(2/5)).", "sec4", "2/5",
             lambda: (s / (2 * s + 1)).subs(s, 2), lambda: measured_exponent(lambda n: _h(n, 2) ** 2, N1_PAIR, _log_over_n), H, "nu = h^s with h the bandwidth rule."),
        rate("lem:uniform-kde-rates.s2.nu_prime", "lem:uniform-kde-rates", "At s = 2, nu'_n1 = O((log n1/n1)^(1/5)).", "sec4", "1/5",
             lambda: ((s - 1) / (2 * s + 1)).subs(s, 2), lambda: measured_exponent(lambda n: _h(n, 2) ** 1, N1_PAIR, _log_over_n), H, "nu' = h^(s-1)."),
        rate("lem:uniform-kde-rates.s4.nu", "lem:uniform-kde-rates", "At s = 4, nu_n1 = O((log n1/n1)^(4/9)).", "sec4", "4/9",
             lambda: (s / (2 * s + 1)).subs(s, 4), lambda: measured_exponent(lambda n: _h(n, 4) ** 4, N1_PAIR, _log_over_n), H),
        rate("lem:uniform-kde-rates.s4.nu_prime", "lem:uniform-kde-rates", "At s = 4, nu'_n1 = O((log n1/n1)^(3/9)).", "sec4", "3/9",
             lambda: ((s - 1) / (2 * s + 1)).subs(s, 4), lambda: measured_exponent(lambda n: _h(n, 4) ** 3, N1_PAIR, _log_over_n), H),
        rate("lem:pointwise-bound-delta.ratio", "lem:pointwise-bound-delta; lem:uniform-kde-rates", "nu/nu' = O((log n1/n1)^(1/(2s+1))) (s = 2: 1/5) -> 0.", "sec4", "1/5",
             lambda: (s / (2 * s + 1) - (s - 1) / (2 * s + 1)).subs(s, 2), lambda: measured_exponent(lambda n: _h(n, 2) ** 2 / _h(n, 2) ** 1, N1_PAIR, _log_over_n), H),
        rate("thm:variance-scaling-naive-estimator.batch", "thm:variance-scaling-naive-estimator (Consequence)", "With Var[psi] = Theta(1/eps) and eps = eta, the naive batch is N = Omega(1/eta^2).", "sec4", "2",
             _neg_slope((1 / eta) / eta), lambda: -measured_exponent(lambda e: _naive_variance(e) / e, (1e-7, 1e-8)),
             "numerics.estimators.moments naive Var[psi] at eps = eta (D2, K*; measured exponent of Var/eta)"),
        rate("prop:uniform-variance-bound.R_exponent", "prop:uniform-variance-bound", "Var[psi~_(rho^,R)] <= C_sigma/R: the unpaired region contributes O(1/R) (exponent -1 in R).", "sec4", "-1",
             lambda: slope_at_zero(2 * sympy.integrate(1 / sympy.Symbol("u", positive=True) ** 2, (sympy.Symbol("u", positive=True), eta, Delta))),
             lambda: measured_exponent(_unpaired_variance, (1e-4, 1e-5)),
             "numerics.estimators.moments plug-in Var[psi~_(rho,R)] (D2, K*, eps = 1e-10; measured exponent in R)",
             "sympy integrates 2 int_R^delta_K ds/s^2 (eta stands for R, Delta for delta_K)."),
        rate("rem:supnorm-suboptimal.rate", "rem:supnorm-suboptimal", "The sup-norm IFT route gives Õ(eta^-(2s+1)/(2(s-1))) (s = 2: 5/2).", "sec5", "5/2",
             lambda: -_inverse_exponent((n1s ** (-((s - 1) / (2 * s + 1)).subs(s, 2))) ** 2), lambda: -_n1_solving(lambda n: _h(n, 2) ** 2), H,
             "|K^-K*| ~ nu' = n1^-(s-1)/(2s+1), gap ~ nu'^2 = eta."),
        rate("cor:parametric-special-case.n1", "cor:parametric-special-case", "n1 >= R^2/(mu0 eta) = O(1/eta) for constant R.", "sec5", "1",
             _neg_slope(sympy.Symbol("R", positive=True) ** 2 / (mu0 * eta)), lambda: -measured_exponent(lambda e: _mle(e)[0]), MLE),
        rate("par:compute-complexity.naive_kde", "par:compute-complexity (sec. 5.6)", "With O(n1)-per-query KDE the flop count is Õ(eta^-(2s+1)/s) (s = 2: 5/2).", "sec5", "5/2",
             _neg_slope(_alg2_rules(2)["n1"] * _alg2_rules(2)["n_star"] * _alg2_rules(2)["N"]),
             lambda: -measured_exponent(lambda e: (lambda p: p.n1 * p.n_star * p.N)(_alg2(e))), A2, "n1 per query, n* N queries."),
        rate("fig:plugin.theory_slope", "fig:plugin caption", "The theoretical density-unknown slope is -2s/(2s+1) = -0.80 at s = 2.", "sec6", "-4/5",
             lambda: (-2 * s / (2 * s + 1)).subs(s, 2), lambda: measured_exponent(lambda n: _h(n, 2) ** 4, N1_PAIR), H, "gap ~ nu^2 = h(n1)^(2s) against n1."),
        rate("prop:preliminary-phase-sample-cost-eta.T0", "prop:preliminary-phase-sample-cost-eta; SM2 'Boundary behavior'",
             "With mu1 = Omega(d0^2), L1 = O(d0^-2), the iteration count T0 = O((L1/mu1) log) is O(d0^-4).", "SM2", "-4",
             _slope(d0 ** -2 / d0 ** 2, d0), lambda: _mp_slope(d0 ** -2 / d0 ** 2, d0), MPS),
        rate("prop:preliminary-phase-sample-cost-eta.cost", "prop:preliminary-phase-sample-cost-eta; SM2 'Boundary behavior'; par:prelim-phase-pointer",
             "The preliminary-phase cost T0*N0 is O(d0^-4 log(|K0|/delta)).", "SM2", "-4",
             _slope((d0 ** -2 / d0 ** 2) * (1 / (d0 ** 2) ** 2), d0), lambda: _mp_slope((d0 ** -2 / d0 ** 2) * (1 / (d0 ** 2) ** 2), d0), MPS,
             "T0 = O(L1/mu1) = O(d0^-4) and N0 = ceil(sigma1^2/(mu1^2 delta^4)) = O(d0^-4) (sigma1 bounded), so T0*N0 = O(d0^-8)."),
    ]
    return out


def _newton_iterations(ctx: AuditContext) -> Recomputed:
    """Quadratic convergence => O(log log 1/eta) iterations: Newton on the PV condition (numerics)."""
    from verify.claims import _sources as src
    from verify.claims._build import numerics_kstar

    rho = src.density(ctx, "D2")
    grad = numerics.grad
    hess = numerics.hessian
    kstar, _ = numerics_kstar(ctx, "D2")
    k = kstar + 0.05
    errs = []
    for _ in range(6):
        k = k - float(grad(rho, k)) / float(hess(rho, k))
        errs.append(abs(k - kstar))
    ratios = [errs[i + 1] / errs[i] ** 2 for i in range(3) if errs[i] > 1e-7]
    # the same iteration in mpmath (mp_reference.grad / hessian at 16 digits) against the mpmath K*: quadratic there too
    import mpmath

    from proofs_checks.references import mp as mpr

    md, kmp = src.mp_density(ctx, "D2"), src.mp_kstar(ctx, "D2").k_star
    with mpmath.workdps(20):
        km, mp_errs = mpmath.mpf(kstar + 0.05), []
        for _ in range(3):  # errors ~6e-3, 1e-4, 3e-8: two quotients e_(k+1)/e_k^2
            km = km - mpr.grad(md, km, 0, dps=16) / mpr.hessian(md, km, 0, dps=16)
            mp_errs.append(abs(km - kmp))
        mp_ratios = [float(mp_errs[i + 1] / mp_errs[i] ** 2) for i in range(2)]
    agree = all(abs(a - float(b)) <= 1e-6 * float(b) for a, b in zip(errs[:2], mp_errs[:2]))
    ok = all(r < 100 for r in ratios) and errs[3] < 1e-12 and all(r < 100 for r in mp_ratios) and agree
    return Recomputed(value=2.0 if ok else 1.0, methods={"errors": ", ".join(f"{e:.1e}" for e in errs[:4]),
                                                         "mpmath Newton (mp_reference.grad/hessian): max e_(k+1)/e_k^2": max(mp_ratios)}, passed=bool(ok),
                      detail=f"Newton with the PV gradient and the Hadamard Hessian from K*+0.05 on D2: errors {', '.join(f'{e:.1e}' for e in errs[:4])}; "
                             f"e_(k+1)/e_k^2 = {', '.join(f'{r:.2g}' for r in ratios)} (quadratic => O(log log 1/eta) iterations).")
