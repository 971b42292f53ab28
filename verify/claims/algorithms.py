"""Algorithms 1-2 (parameter rules and their budget arithmetic) and the proofs_checks suites.

The budget claims check that each parameter rule of alg:density-known-pg / alg:density-unknown-pg
delivers the share of eta the proof assigns to it, on a grid of constants (exact arithmetic where
the rule is a ceiling).  The ``checks.*`` claims wrap every CheckResult of the proofs_checks
modules (one claim per module, and one per paper label the checks cite).
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import mpmath
import numpy as np
import sympy

import numerics
from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.claims._build import grid, numerics_kstar
from verify.model import AuditContext, Claim, Recomputed
from verify.tolerances import IDENTITY_RTOL

__all__ = ["claims"]

CONST_GRID = (1e-3, 0.37, 1.0, 6.9, 31.3, 1e3)  # constants spanning six decades (mu0, L0, sigma^2, C_sigma, Delta)
ETA_GRID = (1e-6, 1e-4, 1e-2, 0.3)


def _alg_params(share: int, eta: float, *, mu0: float = 1.0, L0: float = 2.0, C: float = 1.0, c_R: float = 0.6,
                delta: float = 0.1, Delta: float | None = None) -> object:
    """The parameters numerics' Algorithm 1 (share 3; C = sigma^2, Delta = L0 delta^2/2) or Algorithm 2
    (share 4; C = C_sigma, R = c_R eta^(1/4) uncapped, Delta_bar = Delta) computes (the implemented rules)."""
    alg = numerics.algorithms
    if share == 3:
        return alg.algorithm1_parameters(eta, mu0=mu0, L0=L0, cb_bar=1.0, sigma_sq=C, delta=delta)
    return alg.algorithm2_parameters(eta, s=2, c_R=c_R, c_1=0.5, C_sigma=C, mu0=mu0, L0=L0, cb_bar=1.0, tau=1e6,
                                     delta=delta, Delta_bar=Delta)


def _budget_result(share: int, what: str, paper_label: str, worst: float, worst_impl: float, differ: list, head: str) -> Recomputed:
    """The budget ratio with the paper's rule (the value) and with numerics' implemented rule; passed=False
    when the implementation's ``what`` (N or n*) differs from the paper's anywhere on the grid."""
    name = "algorithm1_parameters" if share == 3 else "algorithm2_parameters"
    where = (f"; the implementation differs from the paper's rule at {len(differ)} point(s), e.g. {differ[0]}" if differ
             else f"; the implemented {what} equals the paper's everywhere")
    return Recomputed(value=worst, methods={paper_label: worst, f"numerics.algorithms.{name} (implemented {what})": worst_impl}, passed=not differ,
                      detail=f"{head}: {worst:.6g} with the paper's {what}, {worst_impl:.6g} with the {what} numerics' {name} uses{where}.")


def _n_budget(share: int, factor: float, with_R: bool):
    """The paper's N = ceil(factor * C/(mu0 [R] eta)) gives C/(2 mu0 [R] N) <= eta/share (exact rationals: the
    rule is a ceiling); the N (and R) numerics' Algorithm 1/2 computes must be that N (passed=False otherwise)."""

    def recompute(ctx: AuditContext) -> Recomputed:
        worst, worst_impl, differ = Fraction(0), Fraction(0), []
        fac = Fraction(factor)
        for C, mu, eta in itertools.product(CONST_GRID, CONST_GRID, ETA_GRID):
            for c_R in ((0.05, 0.21) if with_R else (1.0,)):
                p = _alg_params(share, eta, mu0=mu, C=C, c_R=c_R)
                R = p.R if with_R else 1.0
                if with_R and abs(R - c_R * eta ** 0.25) > 1e-15 * R:
                    differ.append(("R", eta, c_R, R))
                C_, mu_, eta_, R_ = (Fraction(x) for x in (C, mu, eta, R))
                q = fac * C_ / (mu_ * R_ * eta_)
                N = math.ceil(q)
                worst = max(worst, (C_ / (2 * mu_ * R_ * N)) / (eta_ / share))
                worst_impl = max(worst_impl, (C_ / (2 * mu_ * R_ * p.N)) / (eta_ / share))
                at_integer = abs(q - round(q)) <= 1e-9 * q and abs(p.N - N) <= 1  # float rounding at a ceiling's jump
                if p.N != N and not at_integer:
                    differ.append(("N", eta, C, mu, p.N, N))
        n_points = len(CONST_GRID) ** 2 * len(ETA_GRID) * (2 if with_R else 1)
        return _budget_result(share, "N", "exact rationals: the paper's rule", float(worst), float(worst_impl), differ,
                              f"max over {n_points} constant/eta combinations of (variance floor)/(eta/{share})")

    return recompute


def _nstar_budget(share: int):
    """The paper's n* = ceil((L0/mu0) log(share*Delta/eta)) gives (1 - mu0/L0)^n* Delta <= eta/share; numerics'
    Algorithm 1/2 must compute that n* (Algorithm 1 from Delta = L0 delta^2/2, Algorithm 2 from Delta_bar)."""

    def recompute(ctx: AuditContext) -> Recomputed:
        worst, worst_impl, differ = 0.0, 0.0, []
        for mu, L, D, eta in itertools.product(CONST_GRID, CONST_GRID, CONST_GRID, ETA_GRID):
            if mu > L or share * D <= eta:
                continue
            with mpmath.workdps(30):  # the paper's rule in mpmath: n* and gamma^n* Delta/(eta/share)
                m_, L_, D_, e_ = (mpmath.mpf(x) for x in (mu, L, D, eta))
                n = int(mpmath.ceil(L_ / m_ * mpmath.log(share * D_ / e_)))
                g = (lambda m: float((1 - m_ / L_) ** m * D_ / (e_ / share)))
                worst = max(worst, g(n))
                p = _alg_params(share, eta, mu0=mu, L0=L, delta=math.sqrt(2 * D / L), Delta=D)
                worst_impl = max(worst_impl, g(p.n_star))
                x = L_ / m_ * mpmath.log(share * D_ / e_)
            if p.n_star != n and abs(x - mpmath.nint(x)) > 1e-9:
                differ.append((mu, L, D, eta, p.n_star, n))  # a ceiling at an exact integer may round either way
        return _budget_result(share, "n*", "mpmath: the paper's rule", worst, worst_impl, differ,
                              f"max of gamma^n* Delta/(eta/{share}) over the grid (mpmath, 30 digits)")

    return recompute


def _implemented_eps(share: int, eta: float, cb: float) -> float:
    """eps as numerics' Algorithm 1 (share 3) or Algorithm 2 (share 4) computes it from (eta, C_b bar)."""
    alg = numerics.algorithms
    if share == 3:
        return alg.algorithm1_parameters(eta, mu0=1.0, L0=2.0, cb_bar=cb, sigma_sq=1.0, delta=0.1).eps
    return alg.algorithm2_parameters(eta, s=2, c_R=0.6, c_1=0.5, C_sigma=1.0, mu0=1.0, L0=2.0, cb_bar=cb, tau=0.4, delta=0.1).eps


def _eps_budget(share: int):
    """The paper's rule eps = eta/(share C_b) (sympy: its bias C_b eps is exactly eta/share) against the
    eps numerics' Algorithm 1/2 actually uses, on the grid of (eta, C_b bar)."""

    def recompute(ctx: AuditContext) -> Recomputed:
        eta, C = sympy.symbols("eta C", positive=True)
        rule = eta / (share * C)  # the paper's eps rule
        bias_ok = sympy.simplify(C * rule - eta / share) == 0
        worst = 0.0
        for cb, e in itertools.product(CONST_GRID, ETA_GRID):
            got = _implemented_eps(share, e, cb)
            want = float(rule.subs({eta: sympy.Float(e, 30), C: sympy.Float(cb, 30)}))
            worst = max(worst, abs(got - want) / want)
        ok = bool(bias_ok) and worst <= IDENTITY_RTOL
        name = "algorithm1_parameters" if share == 3 else "algorithm2_parameters"
        return Recomputed(value=worst, methods={f"numerics.algorithms.{name}(...).eps (implemented rule)": worst,
                                                f"sympy: the paper's eps = eta/({share} C_b), bias C_b eps - eta/{share}": str(sympy.simplify(C * rule - eta / share))},
                          passed=ok,
                          detail=f"sympy: C_b * eta/({share} C_b) - eta/{share} = {sympy.simplify(C * rule - eta / share)}; numerics' {name} eps vs "
                                 f"eta/({share} C_b) over {len(CONST_GRID) * len(ETA_GRID)} (C_b, eta): max relative difference {worst:.2g} (tolerance {IDENTITY_RTOL:g}).")

    return recompute


def _unrolled(ctx: AuditContext) -> Recomputed:
    g, n, s2, L, mu, N = sympy.symbols("gamma n sigma2 L0 mu0 N", positive=True)
    geo = sympy.summation(g ** sympy.Symbol("k"), (sympy.Symbol("k"), 0, sympy.oo))
    expr = sympy.simplify((s2 / (2 * L * N)) * geo.subs(g, 1 - mu / L).rewrite(sympy.Piecewise))
    val = sympy.simplify(sympy.piecewise_fold(expr).args[0][0] if isinstance(expr, sympy.Piecewise) else expr)
    ok = sympy.simplify(val - s2 / (2 * mu * N)) == 0
    return Recomputed(value=float(ok), methods={"sympy": str(val)}, passed=bool(ok),
                      detail="sum_k gamma^k sigma^2/(2 L0 N) with gamma = 1 - mu0/L0 equals sigma^2/(2 mu0 N).")


def _delta_init(ctx: AuditContext) -> Recomputed:
    """max_{N_0.14} (J - min J) - L0 delta^2/2 on D2: numerics on a 281-point grid, and mpmath (J at the
    ends of the convex basin, where its maximum is, minus J*; L0 from the mpmath Hessian at numerics'
    maximizing grid point)."""
    k, _ = numerics_kstar(ctx, "D2")
    rho = src.density(ctx, "D2")
    delta = 0.14
    Ks = grid(k, delta, 281)
    H = np.asarray(numerics.hessian(rho, Ks))
    L0 = float(H.max())
    J = np.asarray(numerics.cost(rho, Ks))
    gap = float(J.max() - J.min())
    md, km = src.mp_density(ctx, "D2"), src.mp_kstar(ctx, "D2")
    with mpmath.workdps(ctx.mp_dps):
        gap_mp = max(mpr.cost(md, km.k_star + sg * delta, dps=ctx.mp_dps) for sg in (1, -1)) - km.j_star
        L0_mp = mpr.hessian(md, float(Ks[H.argmax()]), dps=ctx.mp_dps)
        margin_mp = float(gap_mp - L0_mp * delta ** 2 / 2)
    return Recomputed(value=gap - L0 * delta ** 2 / 2, methods={"numerics": gap - L0 * delta ** 2 / 2, "mpmath (proofs_checks.references.mp cost and hessian)": margin_mp},
                      detail=f"D2, N_0.14: max Delta_init = {gap:.4g} <= L0 delta^2/2 = {L0 * delta ** 2 / 2:.4g} (mpmath: {float(gap_mp):.4g} <= {float(L0_mp) * delta ** 2 / 2:.4g}).")


LITERAL_RTOL = 1e-9  # the literal form cancels two O(1/eps) terms; at eps = 1e-3 float64 keeps ~1e-12 relative


def _literal_paired(which: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        import mpmath

        est = numerics.estimators
        rho = src.density(ctx, "D2")
        md = src.mp_density(ctx, "D2")
        k, _ = numerics_kstar(ctx, "D2")
        eps = 1e-3
        B = np.linspace(rho.lo, rho.hi, 97)[1:-1]
        if which == "paired":
            got = np.asarray(est.paired_psi(B, k, eps, rho))
        else:
            bs = -1.0 / k
            dk = min(bs - rho.lo, rho.hi - bs)
            got = np.asarray(est.plugin_paired_psi(B, k, eps, rho.pdf, dk, rho))
        worst = 0.0
        with mpmath.workdps(30):
            K = mpmath.mpf(k)
            bs = -1 / K
            dk = min(bs - md.lo, md.hi - bs)
            e = mpmath.mpf(eps)
            psi = lambda b: b * (1 + b * K) / ((1 + b * K) ** 2 + e ** 2)
            for b_, g in zip(B, got):
                b = mpmath.mpf(b_)
                if abs(b - bs) <= dk:
                    bb = 2 * bs - b
                    den = md.pdf(b) + md.pdf(bb)
                    ref = (md.pdf(b) * psi(b) + md.pdf(bb) * psi(bb)) / den if den > 0 else psi(b)
                else:
                    ref = psi(b)
                worst = max(worst, float(abs(g - ref) / max(1, abs(ref))))
        return Recomputed(value=worst, methods={"numerics vs the mpmath literal definition: max relative difference": worst}, passed=bool(worst <= LITERAL_RTOL),
                          detail=f"D2, K*, eps = 1e-3, 95 samples: numerics vs the literal definition in mpmath (30 digits), max difference {worst:.2g}.")

    return recompute


def claims() -> list[Claim]:
    a1, a2 = "alg:density-known-pg", "alg:density-unknown-pg"

    def ineq(id, ref, st, fn, bound, rel, sec="sec5"):
        return Claim(id=id, ref=ref, statement=st, kind="inequality", section=sec, paper_value=bound, relation=rel, recompute=fn)

    out = [
        Claim(id=f"{a1}.eps_rule", ref=f"{a1}; thm:sample-complexity-density-known", statement="eps = eta/(3 C_b) makes the regularization bias C_b eps equal eta/3.",
              kind="algorithm", section="sec5", recompute=_eps_budget(3)),
        ineq(f"{a1}.batch_rule", f"{a1}; thm:sample-complexity-density-known", "N = ceil(3 sigma^2/(2 mu0 eta)) makes the variance floor sigma^2/(2 mu0 N) <= eta/3.", _n_budget(3, 1.5, False), 1.0, "<="),
        ineq(f"{a1}.iteration_rule", f"{a1}; thm:sample-complexity-density-known", "n* = ceil((L0/mu0) log(3 Delta/eta)) makes gamma^n* Delta <= eta/3.", _nstar_budget(3), 1.0, "<="),
        ineq(f"{a1}.delta_init_bound", f"{a1} (comment); thm:total-sample-complexity-pl-basin", "Delta_init <= L0 delta^2/2 on N_delta (D2, delta = 0.14).", _delta_init, 0.0, "<="),
        Claim(id="thm:sample-complexity-density-known.unrolled", ref="thm:sample-complexity-density-known (proof)", statement="Unrolling a_(n+1) <= gamma a_n + sigma^2/(2 L0 N) gives the floor sigma^2/(2 mu0 N).",
              kind="identity", section="sec5", recompute=_unrolled),
        Claim(id=f"{a2}.eps_rule", ref=f"{a2}; thm:total-sample-complexity-pl-basin Step 5", statement="eps = eta/(4 C_b) makes the regularization bias C_b eps equal eta/4.",
              kind="algorithm", section="sec5", recompute=_eps_budget(4)),
        ineq(f"{a2}.batch_rule", f"{a2}; thm:total-sample-complexity-pl-basin Step 5", "N = ceil(2 C_sigma/(mu0 R eta)) makes C_sigma/(2 mu0 R N) <= eta/4.", _n_budget(4, 2.0, True), 1.0, "<="),
        ineq(f"{a2}.iteration_rule", f"{a2}; thm:total-sample-complexity-pl-basin Step 5", "n* = ceil((L0/mu0) log(4 Delta/eta)) makes gamma^n* Delta <= eta/4.", _nstar_budget(4), 1.0, "<="),
    ]
    wrapped = [
        ("lem:uniform-PL-constant.b.joint_continuity", "proof_steps", (), ("lem:uniform-PL-constant",), "sec3", "d2J_eps/dK2 is jointly continuous on N_delta x [0, eps0] (checks citing lem:uniform-PL-constant)."),
        ("def:cauchy-regularized-log-growth-cost.checks", "identities", (), ("prop:properties-J-epsilon (a)", "hess_raw"), "sec3", "J_eps of eq. (reg_cost) is smooth and J_eps -> J (checks citing def:cauchy-regularized-log-growth-cost)."),
        ("def:symmetric-pairing-estimator.checks", "identities", (), ("eq. (tildepsi_s)", "prop:unbiased-variance-psi-tilde (a)"), "sec4", "The paired estimator's closed form eq. (tildepsi_s) (checks citing def:symmetric-pairing-estimator)."),
        ("lem:pointwise-bound-delta.checks", "proof_steps", (), ("lem:pointwise-bound-delta",), "sec4", "|Delta(b_sing + s)| <= C_Delta nu' |s| (checks citing lem:pointwise-bound-delta)."),
        ("prop:uniform-bias-bound.checks", "proof_steps", (), ("prop:uniform-bias-bound",), "sec4", "The plug-in bias is <= C_beta nu' R (checks citing prop:uniform-bias-bound)."),
        ("prop:uniform-variance-bound.checks", "proof_steps", (), ("prop:uniform-variance-bound",), "sec4", "Var of the plug-in estimator <= C_sigma/R (checks citing prop:uniform-variance-bound)."),
    ]
    for cid, mod, names, refs, sec, st in wrapped:
        out.append(Claim(id=cid, ref=f"proofs_checks.suites[{mod}]" + (f"; {', '.join(refs)}" if refs else ""), statement=st, kind="identity", section=sec,
                         recompute=src.wrap_checks(mod, names, refs), prefetch=(mod,)))
    for which in ("paired", "plugin"):
        out.append(Claim(id=f"{'def:symmetric-pairing-estimator' if which == 'paired' else 'def:plug-in-symmetric-pairing-estimator'}.literal",
                         ref="def:symmetric-pairing-estimator" + ("; def:plug-in-symmetric-pairing-estimator (rho^ = rho, R = delta_K)" if which == "plugin" else ""),
                         statement=("numerics' paired estimator equals the literal definition (rho(B)psi(B) + rho(B_bar)psi(B_bar))/(rho(B) + rho(B_bar)) on S_K, psi on A_K."
                                    if which == "paired" else "With rho^ = rho and R = delta_K the plug-in estimator recovers the paired estimator's literal definition."),
                         kind="identity", section="sec4", recompute=_literal_paired(which)))
    return out
