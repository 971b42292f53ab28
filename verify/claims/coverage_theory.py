"""Coverage claims of sections 3-4: the eps^-1 remark, J_eps -> J, the variance remainder R(K), the
case-2 variance bound, the implemented kernels (order s, C^1) and the reflection point of section 4.3.

Symbolic checks by sympy (:mod:`proofs_checks.kernels` for the kernels), integrals by mpmath.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import sympy

import numerics
from numerics.estimators import estimator_moments
from numerics.kde import order_s_kernel
from proofs_checks import kernels as pk
from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.claims.coverage_quote import claim
from verify.experiments.coverage_stats import kde_sup_slopes
from verify.model import AuditContext, Recomputed
from verify.tolerances import IDENTITY_RTOL

__all__ = ["claims", "KERNEL_ORDERS", "CASE2_GAINS"]

KERNEL_ORDERS = (2, 4, 6)
#: gains whose pole -1/K lies outside [0.5, 1.5] (case 2 of def:symmetric-pairing-estimator), inside K_stab
CASE2_GAINS = (-0.6, -0.55)
EPS_LIST = (1.0, 1e-1, 1e-3, 1e-6)


def _eps_inverse(ctx: AuditContext) -> Recomputed:
    K, R, e, s = sympy.symbols("K R epsilon s", positive=True)
    half = sympy.log(1 + K**2 * R**2 / e**2) / (2 * K)  # int_0^R Ks/(K^2 s^2 + eps^2) ds: one side, no odd cancellation
    assert sympy.cancel(sympy.diff(half, R) - K * R / (K**2 * R**2 + e**2)) == 0 and half.subs(R, 0) == 0  # antiderivative checked back
    u = sympy.Symbol("u", positive=True)  # u = -log(eps) -> +inf
    lam = (sympy.diff(half, e) * e / half).subs(e, sympy.exp(-u))
    expo = sympy.limit(lam.subs({K: 1, R: 1}), u, sympy.oo)  # d log(piece)/d log(eps) as eps -> 0 (K R = 1: the limit is free of K R)
    k, r = float(src.kstar(ctx, "D2").k_star), 0.2
    with mpmath.workdps(ctx.mp_dps):
        f = lambda x: mpmath.quad(lambda t: abs(k) * t / (k * k * t * t + x * x), [0, x / abs(k), r])
        e1, e2 = mpmath.mpf("1e-6"), mpmath.mpf("1e-8")
        slope = float((mpmath.log(f(e2)) - mpmath.log(f(e1))) / (mpmath.log(e2) - mpmath.log(e1)))
    return Recomputed(value=float(expo), methods={"sympy: lim d log(int_0^R Ks/(K^2s^2+eps^2) ds)/d log eps": float(expo),
                                                    "mpmath: local slope between eps = 1e-6 and 1e-8 (D2, R = 0.2)": slope},
                      passed=True, detail=f"Without the odd cancellation the one-sided piece is log(1 + K^2 R^2/eps^2)/(2K) = Theta(log(1/eps)): exponent 0, "
                                          "not -1 (even |Ks|/(K^2 s^2 + eps^2) integrates to O(log 1/eps); only the kernel's peak value is ~1/eps).")


def _pointwise(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        k = float(src.kstar(ctx, name).k_star)
        worst, methods = 0.0, {}
        for K in (k, -0.6, -1.5):
            d = [float(numerics.cost(rho, K, e)) - float(numerics.cost(rho, K)) for e in (1e-2, 1e-4, 1e-6)]
            methods[f"J_eps - J at K={K:.4f}, eps=1e-2,1e-4,1e-6 (numerics)"] = str([f"{x:.3e}" for x in d])
            ok = d[0] > d[1] > d[2] >= 0
            if K == -0.6:  # one mpmath cross-check (pole outside: smooth integrand, fast)
                dm = float(mpr.cost_eps(mrho, K, 1e-2, dps=ctx.mp_dps) - mpr.cost(mrho, K, dps=ctx.mp_dps))
                methods[f"J_eps - J at K={K:.4f}, eps=1e-2 (mpmath)"] = dm
                ok = ok and abs(d[0] - dm) <= 1e-9
            worst = max(worst, d[2]) if ok else math.inf
        return Recomputed(value=worst, methods=methods, passed=math.isfinite(worst) and worst < 1e-5,
                          detail=f"J_eps(K) - J(K) decreases to 0 (<= {worst:.1e} at eps = 1e-6) at K = K*, -0.6, -1.5.")

    return recompute


def _r_symmetric(ctx: AuditContext) -> Recomputed:
    lo, hi, b = sympy.Rational(1, 2), sympy.Rational(3, 2), sympy.Symbol("b")
    bs = (lo + hi) / 2
    lead = sympy.log(sympy.Abs((hi - bs) / (lo - bs)))
    rho = src.density(ctx, "D1")
    K = -2.0 / (rho.lo + rho.hi)
    f1 = float(rho.dpdf(-1 / K)) / K**2 + 2 * (-1 / K) * float(rho.pdf(-1 / K))
    num = np.sign(K) * f1 / K**2 * math.log(abs((rho.hi + 1 / K) / (rho.lo + 1 / K)))
    return Recomputed(value=float(sympy.simplify(lead)), methods={"sympy log|s+/s-| at the midpoint": float(lead), "numerics sgn(K) f1/K^2 log|s+/s-| (D1)": num},
                      passed=sympy.simplify(lead) == 0 and abs(num) <= IDENTITY_RTOL, detail="s+ = -s- at b_sing = (b_min + b_max)/2, so log|s+/s-| = 0 exactly.")


def _r_term(rho, K):
    bs = -1.0 / K
    f1 = float(rho.dpdf(bs)) * bs * bs + 2 * bs * float(rho.pdf(bs))
    return np.sign(K) * f1 / K**2 * math.log(abs((rho.hi - bs) / (rho.lo - bs)))


def _r_bounded(ctx: AuditContext) -> Recomputed:
    rho, mrho = src.density(ctx, "D2"), src.mp_density(ctx, "D2")
    k = float(src.kstar(ctx, "D2").k_star)
    Ks = np.linspace(k - 0.14, k + 0.14, 281)
    vals = np.array([_r_term(rho, K) for K in Ks])
    i = int(np.argmax(np.abs(vals)))
    with mpmath.workdps(ctx.mp_dps):
        K = mpmath.mpf(Ks[i])
        bs = -1 / K
        vm = float(mpmath.sign(K) * (mrho.dpdf(bs) * bs**2 + 2 * bs * mrho.pdf(bs)) / K**2 * mpmath.log(abs((mrho.hi - bs) / (mrho.lo - bs))))
    sup = float(np.max(np.abs(vals)))
    return Recomputed(value=sup, methods={"sup_N |R(K)| leading term (numerics grid)": sup, "at the argmax (mpmath)": abs(vm)},
                      passed=abs(abs(vm) - sup) <= 1e-9 * max(1.0, sup), detail=f"sup over N_delta = [K* - 0.14, K* + 0.14] (D2) of the leading R-term = {sup:.4g} < inf.")


def _r_log_divergence(ctx: AuditContext) -> Recomputed:
    rho = src.density(ctx, "D1")
    ds = (1e-3, 1e-5, 1e-7)
    Ks = [-1.0 / (rho.hi - d) for d in ds]
    vals = [_r_term(rho, K) for K in Ks]
    # |R| / log(1/d) -> |f1(b_max)|/K^2 with f1 = 2 b rho(b) (rho' = 0 for the uniform)
    lim = 2 * rho.hi * float(rho.pdf(rho.hi)) * rho.hi**2
    ratios = [abs(v) / math.log(1 / d) for v, d in zip(vals, ds)]
    mrho = src.mp_density(ctx, "D1")
    with mpmath.workdps(ctx.mp_dps):  # the same leading term from the mpmath density, the pole at b_max - d exactly
        mp_ratios, mp_lim = [], abs(2 * mrho.hi * mrho.pdf(mrho.hi) * mrho.hi ** 2)
        for d in ds:
            bs = mrho.hi - mpmath.mpf(d)
            K = -1 / bs
            f1 = mrho.dpdf(bs) * bs * bs + 2 * bs * mrho.pdf(bs)
            mp_ratios.append(float(abs(f1 / K ** 2 * mpmath.log(abs((mrho.hi - bs) / (mrho.lo - bs)))) / mpmath.log(1 / mpmath.mpf(d))))
    agree = all(abs(a - b) <= 1e-6 * abs(b) for a, b in zip(ratios, mp_ratios)) and abs(float(mp_lim) - lim) <= 1e-12 * lim
    ok = bool(abs(ratios[-1] / lim - 1) < 0.1 and abs(vals[-1]) > abs(vals[0]) and agree and abs(mp_ratios[-1] / float(mp_lim) - 1) < 0.1)
    return Recomputed(value=ok, methods={f"|R|/log(1/d), d = {d:g}": r for d, r in zip(ds, ratios)} | {"predicted |f1(b_max)|/K^2": lim}
                      | {f"mpmath: |R|/log(1/d), d = {d:g}": r for d, r in zip(ds, mp_ratios)},
                      passed=ok, detail="As b_sing -> b_max (D1) the leading R-term grows like log(1/dist): |R| -> inf logarithmically "
                      f"(float64 and mpmath agree to 1e-6: {agree}).")


def _case2(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        worst, methods = -math.inf, {}
        for K in CASE2_GAINS:
            bound = max(abs(b / (1 + b * K)) ** 2 for b in (rho.lo, rho.hi))
            for e in EPS_LIST:
                v = float(estimator_moments("naive", rho, K, e).variance)
                worst = max(worst, v - bound)
            vm = float(mpr.variance_psi(mrho, K, EPS_LIST[-1], dps=15))
            methods[f"K={K}: Var[psi] eps=1e-6 (numerics)"] = v
            methods[f"K={K}: Var[psi] eps=1e-6 (mpmath, 15 digits)"] = vm
            methods[f"K={K}: sup|b/(1+bK)|^2"] = bound
        return Recomputed(value=worst, methods=methods, detail=f"max over K in {CASE2_GAINS}, eps in {EPS_LIST} of Var[psi] - sup|b/(1+bK)|^2 = {worst:.3g}.")

    return recompute


def _kernel_order(s: int):
    def recompute(ctx: AuditContext) -> Recomputed:
        k = order_s_kernel(s)
        m = pk.kernel_moments(k.poly, s)
        order = pk.order_of(k.poly)
        t, w = np.polynomial.legendre.leggauss(40)
        num = [float(np.sum(w * t**j * np.asarray(k(t)))) for j in range(s + 1)]
        err = max(abs(num[0] - 1), *(abs(x) for x in num[1:s]))
        ok = m[0] == 1 and all(x == 0 for x in m[1:s]) and m[s] != 0 and err <= 1e-12
        return Recomputed(value=float(order), methods={"sympy: order (first nonzero moment j >= 1)": float(order),
                                                       f"Gauss-Legendre moments 0..{s} of the implemented kernel": str([f"{x:.2e}" for x in num])},
                          passed=ok, detail=f"exact moments 0..{s}: {m}.")

    return recompute


def _kernel_c1(s: int):
    def recompute(ctx: AuditContext) -> Recomputed:
        k = order_s_kernel(s)
        defects = pk.c1_defects(k.poly)
        outside = [float(k(x)) for x in (-1.5, -1.0 - 1e-9, 1.0 + 1e-9, 1.5)]
        nd = [float(k.derivative(x)) for x in (-1.0, 1.0)]
        ok = all(d == 0 for d in defects) and all(v == 0 for v in outside) and all(abs(v) <= 1e-12 for v in nd)
        return Recomputed(value=ok, methods={"sympy [kappa(-1), kappa(1), kappa'(-1), kappa'(1)]": str(defects),
                                             "numerics kappa outside [-1, 1]": str(outside), "numerics kappa'(+-1)": str(nd)},
                          passed=ok, detail="kappa and kappa' vanish at +-1 and kappa = 0 outside: the zero extension is C^1 on R with support [-1, 1].")

    return recompute


def _reflection(ctx: AuditContext) -> Recomputed:
    from fractions import Fraction as F

    rho, k, delta = src.density(ctx, "D2"), float(src.kstar(ctx, "D2").k_star), 0.14
    Ks = np.linspace(k - delta, k + delta, 401)
    bsg = -1.0 / Ks
    tau = float(min(np.min(bsg - rho.lo), np.min(rho.hi - bsg)))  # the margin of N_delta (lem:uniform-PL-constant(a))
    R = tau / 2
    I = (rho.lo + tau / 2, rho.hi - tau / 2)
    B = bsg[:, None] + np.linspace(-R, R, 201)[None, :]
    refl = 2 * bsg[:, None] - B
    slack = float(min(np.min(refl - I[0]), np.min(I[1] - refl)))
    # exact corner check: reflection of b_sing +- R lands on b_sing -+ R; the extreme poles are at the ends of N_delta
    corners = [F(float(-1 / x)) for x in (Ks[0], Ks[-1])]
    ft, fR = F(tau), F(R)
    ex = all(F(rho.lo) + ft / 2 <= c - fR and c + fR <= F(rho.hi) - ft / 2 for c in corners)
    # the same margin in exact rationals at the two extreme poles (the binding ones): min over them of the corners' distance to I
    exact_slack = min(min(c - fR - (F(rho.lo) + ft / 2), F(rho.hi) - ft / 2 - (c + fR)) for c in corners)
    ex = ex and abs(float(exact_slack) - slack) <= 1e-12
    return Recomputed(value=slack, methods={"min distance of 2 b_sing - B to the ends of I (grid)": slack, "exact corners inside I": float(ex),
                                            "exact rationals: min distance of the reflected corners b_sing -+ R to the ends of I": float(exact_slack)},
                      passed=slack >= -1e-15 and ex, detail=f"D2, N_delta = [K* - 0.14, K* + 0.14], tau = {tau:.4f}, R = tau/2: every reflection lies in I.")


def claims() -> list:
    q_pt = r"(b) \(J_\varepsilon \to J\) pointwise on \(\mathcal{K}_{\mathrm{stab}}\) as \(\varepsilon \downarrow 0\)"
    q_c2 = r"\(\tilde\psi \equiv \psi\) is unbiased with variance bounded by \(\sup_{b \in [b_{\min}, b_{\max}]}|b/(1+bK)|^2\), uniformly in \(\varepsilon \in (0, 1]\)"
    out = [
        claim(id="sec3.3.without_vanishing_eps_inverse", ref="section 3.3 (after lem:uniform-PL-constant)", section="sec3",
              statement="Without the odd-parity vanishing, the leading Cauchy-kernel piece would scale as eps^-1 (exponent -1 in eps).",
              kind="rate", quote=r"Without this vanishing, the piece would scale as \(\varepsilon^{-1}\)", value_from_quote=True, recompute=_eps_inverse),
        claim(id="thm:variance-scaling-naive-estimator.R_symmetric", ref="thm:variance-scaling-naive-estimator", section="sec4",
              statement="The leading remainder sgn(K) f1/K^2 log|s+/s-| vanishes when b_sing(K) = (b_min + b_max)/2.", kind="identity", paper_value=0.0,
              quote=r"this leading remainder vanishes in the symmetric case $b_{\mathrm{sing}}(K) = (b_{\min} + b_{\max})/2$", recompute=_r_symmetric),
        claim(id="thm:variance-scaling-naive-estimator.R_bounded", ref="thm:variance-scaling-naive-estimator", section="sec4",
              statement="sup_{K in N_delta} |R(K)| < inf (D2, delta = 0.14).", kind="inequality", paper_value=math.inf, relation="<",
              quote=r"$\sup_{K\in\mathcal{N}_\delta}|R(K)| < \infty$", recompute=_r_bounded),
        claim(id="thm:variance-scaling-naive-estimator.R_log_divergence", ref="thm:variance-scaling-naive-estimator", section="sec4",
              statement="|R(K)| -> inf logarithmically as b_sing(K) approaches a support endpoint (D1, b_max).", kind="assumption", paper_value="holds",
              quote=r"and $|R(K)| \to \infty$ logarithmically as $b_{\mathrm{sing}}(K)$ approaches a support endpoint", recompute=_r_log_divergence),
        claim(id="sec4.3.reflection_in_I", ref="section 4.3 (after lem:uniform-kde-rates)", section="sec4",
              statement="For K in N_delta and |B - b_sing(K)| <= R <= tau/2, the reflection 2 b_sing(K) - B lies in I = [b_min + tau/2, b_max - tau/2] (D2).",
              kind="identity", quote=r"also lies in \(I\) once \(R \leq \tau/2\)", recompute=_reflection),
    ]
    q_kde = r"For the minimal smoothness $s = 2$, the rates are $\nu_{n_1} = O((\log n_1/n_1)^{2/5})$ and $\nu_{n_1}' = O((\log n_1/n_1)^{1/5})$"
    for which, pick in (("nu", 4), ("nu_prime", 8)):
        out.append(claim(id=f"lem:uniform-kde-rates.empirical.{which}.s2.D2", ref="lem:uniform-kde-rates", section="sec4", kind="rate",
                         statement=f"Measured: the sup-norm KDE error {which} on I (D2, s = 2, h = (log n1/n1)^(1/5)) decays with exponent "
                                   f"{'2/5' if which == 'nu' else '1/5'} in log n1/n1 (slope of the median over seeds).",
                         quote=q_kde, pick=pick, value_from_quote=True, recompute=lambda ctx, w=which: kde_sup_slopes(ctx, w)))
    for n in src.DENSITIES:
        out += [
            claim(id=f"prop:properties-J-epsilon.b.pointwise.{n}", ref="prop:properties-J-epsilon(b)", section="sec3",
                  statement=f"{n}: J_eps(K) -> J(K) as eps -> 0 at K = K*, -0.6, -1.5 (pole inside and outside the support).",
                  kind="identity", quote=q_pt, recompute=_pointwise(n)),
            claim(id=f"prop:unbiased-variance-psi-tilde.case2_variance.{n}", ref="prop:unbiased-variance-psi-tilde (Case 2)", section="sec4",
                  statement=f"{n}: with the pole outside the support, Var[psi] <= sup|b/(1+bK)|^2 for eps in (0, 1] (value: Var - bound <= 0).",
                  kind="inequality", paper_value=0.0, relation="<=", quote=q_c2, quote_note="paper_value 0: the claim is Var - sup|b/(1+bK)|^2 <= 0",
                  recompute=_case2(n)),
        ]
    for s in KERNEL_ORDERS:
        out += [
            claim(id=f"sec4.3.kernel.order.s{s}", ref="section 4.3 (order-s kernel); numerics.kde.order_s_kernel", section="sec4",
                  statement=f"The implemented kernel for s = {s} has int kappa = 1 and int t^j kappa = 0 for j = 1..{s - 1} (order {s}).",
                  kind="identity", paper_value=float(s), quote=r"\(\int t^j \kappa(t)\,dt = 0\) for \(j = 1, \ldots, s-1\) (an \emph{order-\(s\)} kernel",
                  quote_note="paper_value is s, the order the section requires", recompute=_kernel_order(s)),
            claim(id=f"sec4.3.kernel.C1.s{s}", ref="section 4.3 (kernel properties)", section="sec4",
                  statement=f"The implemented kernel for s = {s} is C^1 on R with support in [-1, 1].", kind="identity",
                  quote=r"properties: \(\kappa \in C^1(\mathbb{R})\), \(\mathrm{supp}(\kappa) \subset [-1,1]\), \(\int \kappa = 1\)", recompute=_kernel_c1(s)),
        ]
    return out
