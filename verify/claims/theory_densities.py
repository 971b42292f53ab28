"""The identities and inequalities of J, J_eps, their derivatives and the estimators for the test
densities D1-D4, behind the claims of :mod:`verify.claims.theory`: numerics (the code under test)
against proofs_checks.references.mp (mpmath) or a second numerics method.

Example
-------
>>> from verify.model import AuditContext
>>> rec = unbiased(AuditContext(parallel=False))            # doctest: +SKIP
>>> rec.passed                                               # doctest: +SKIP
True
"""

from __future__ import annotations

import math

import mpmath
import numpy as np

import numerics
from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.claims._build import grid, numerics_kstar
from verify.model import AuditContext, Recomputed
from verify.tolerances import ONE_SIDED_RTOL

__all__ = ["hess_decomp", "pv_equals_derivative", "one_sided", "phi_signs", "log_divergence", "variance_leading", "asymmetry_sign",
           "j_le_jeps", "pl_inequality", "boundary_bound", "persistence", "bias_rate", "variance_bound", "unbiased", "parity_delta"]

DELTA = 0.14  # the D2 basin of section 6


# ------------------------------------------------------------------ density-level identities
def hess_decomp(name: str):
    def fn(ctx):
        k, _ = numerics_kstar(ctx, name)
        rho = src.density(ctx, name)
        parts = numerics.hessian_parts(rho, k, 1e-2)
        raw = mpr.hessian_eps_raw(src.mp_density(ctx, name), k, mpmath.mpf("0.01"), dps=ctx.mp_dps)
        return (float(parts.boundary + parts.integral), src.fnum(raw), f"{name}, K = K*, eps = 1e-2: numerics B_eps + I_eps vs mpmath eq. hess_raw;",
                ("numerics.hessian_parts: B_eps + I_eps", "mpmath: eq. hess_raw (proofs_checks.references.mp)"))

    return fn


def pv_equals_derivative(name: str):
    def fn(ctx):
        md = src.mp_density(ctx, name)
        K = mpmath.mpf("-1.05")
        h = mpmath.mpf("1e-7")
        cd = (mpr.cost(md, K + h, dps=ctx.mp_dps) - mpr.cost(md, K - h, dps=ctx.mp_dps)) / (2 * h)
        g = numerics.grad(src.density(ctx, name), -1.05)
        return (float(cd), float(g), f"{name}, K = -1.05 (pole interior): mpmath central difference of J (h = 1e-7) vs numerics PV gradient;",
                ("mpmath: central difference of J (h = 1e-7)", "numerics.grad (PV gradient)"))

    return fn


def one_sided(name: str):
    """prop:non-lebesgue-gradient(b): BOTH one-sided difference quotients of J at K = -1.05 tend to the
    PV gradient.  Each side is Richardson-extrapolated, 2 q(h/2) - q(h) with q(h) = (J(K + h) - J(K))/h at
    h = +-1e-7 (mpmath J, split at the pole), so its O(h J'') term cancels; both must agree with the PV
    gradient (mpmath subtraction) to :data:`verify.tolerances.ONE_SIDED_RTOL`."""

    def recompute(ctx: AuditContext) -> Recomputed:
        md = src.mp_density(ctx, name)
        with mpmath.workdps(ctx.mp_dps):
            K = mpmath.mpf("-1.05")
            h = mpmath.mpf("1e-7")
            g = mpr.grad(md, K, dps=ctx.mp_dps)
            J0 = mpr.cost(md, K, dps=ctx.mp_dps)
            q = lambda hh: (mpr.cost(md, K + hh, dps=ctx.mp_dps) - J0) / hh  # noqa: E731
            sides = {side: 2 * q(side * h / 2) - q(side * h) for side in (1, -1)}
            errs = {side: float(abs(v - g) / abs(g)) for side, v in sides.items()}
        worst = max(errs.values())
        return Recomputed(value=worst, methods={"mpmath right quotient (Richardson, h = 1e-7)": float(sides[1]),
                                                "mpmath left quotient (Richardson, h = -1e-7)": float(sides[-1]),
                                                "mpmath PV gradient (subtraction)": float(g)},
                          passed=bool(worst <= ONE_SIDED_RTOL),
                          detail=f"{name}, K = -1.05: right and left difference quotients of J (Richardson-extrapolated from h = +-1e-7, +-5e-8) "
                                 f"vs the PV gradient {float(g):.15g}: relative differences {errs[1]:.2g} (right), {errs[-1]:.2g} (left); "
                                 f"tolerance {ONE_SIDED_RTOL:g}.")

    return recompute


def phi_signs(ctx):
    """phi_K(b) = rho(b) b/(1 + bK) on either side of b_sing, with the numerics pdf (value) and the mpmath pdf (reference)."""
    rho, md = src.density(ctx, "D2"), src.mp_density(ctx, "D2")
    K = -1.05
    bs = -1 / K

    def signs_ok(pdf) -> tuple[bool, float, float]:
        phi = lambda b: pdf(b) * b / (1 + b * K)  # noqa: E731
        left, right = float(phi(bs - 1e-9)), float(phi(bs + 1e-9))
        return (left > 1e6) and (right < -1e6), left, right  # -inf*sign(K) = +inf from the left, +inf*sign(K) = -inf from the right (K < 0)

    ok, left, right = signs_ok(lambda b: float(rho.pdf(b)))
    ok_mp, _, _ = signs_ok(lambda b: md.pdf(mpmath.mpf(b)))
    return (float(ok), float(ok_mp), f"phi_K(b_sing -+ 1e-9) = {left:.3g}, {right:.3g} for K = -1.05 (D2), both signs as stated (1 = yes):",
            ("numerics pdf: signs as stated", "mpmath pdf (proofs_checks.references.mp): signs as stated"))


def log_divergence(name: str):
    def fn(ctx):
        md = src.mp_density(ctx, name)
        K = mpmath.mpf("-1.05")
        h1, h2 = mpmath.mpf("1e-4"), mpmath.mpf("1e-6")
        a1 = mpr.abs_gradient_truncated(md, K, h1, dps=ctx.mp_dps)
        a2 = mpr.abs_gradient_truncated(md, K, h2, dps=ctx.mp_dps)
        slope = (a2 - a1) / mpmath.log(h1 / h2)
        bs = -1 / K
        C = 2 * md.pdf(bs) * bs / abs(K)
        return (slope, C, f"{name}: d/dlog(1/h) of int_(|s|>h) |phi_K| between h = 1e-4 and 1e-6 vs 2 rho(b_s) b_s/|K| (so the integral diverges);",
                ("mpmath: d/dlog(1/h) of the truncated integral", "mpmath: 2 rho(b_s) b_s/|K|"))

    return fn


def variance_leading(name: str):
    def fn(ctx):
        md = src.mp_density(ctx, name)
        k = src.mp_kstar(ctx, name).k_star
        e = mpmath.mpf("1e-5")
        v = mpr.variance_psi(md, k, e, dps=ctx.mp_dps)
        A = mpmath.pi * md.pdf(-1 / k) / (2 * abs(k) ** 3)
        return (v * e, A, f"{name}, K = K*: eps*Var[psi] at eps = 1e-5 by mpmath quadrature vs pi rho(b*)/(2|K*|^3);",
                ("mpmath: eps Var[psi] at eps = 1e-5", "mpmath: pi rho(b*)/(2|K*|^3)"))

    return fn


def asymmetry_sign(name: str):
    """sec. 6 attributes the slope excess over -1 to the log|s+/s-| term: that needs the term < 0."""

    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, name)
        rho = src.density(ctx, name)

        def term(K: float, pdf, dpdf) -> float:
            b = -1.0 / K
            f1 = dpdf(b) * b * b + 2 * b * pdf(b)
            return math.copysign(1.0, K) * f1 / K ** 2 * math.log(abs((rho.hi - b) / (rho.lo - b)))

        t = term(k, lambda b: float(rho.pdf(b)), lambda b: float(rho.dpdf(b)))
        md = src.mp_density(ctx, name)
        km = src.fnum(src.mp_kstar(ctx, name).k_star)
        tm = term(km, lambda b: float(md.pdf(mpmath.mpf(b))), lambda b: float(md.dpdf(mpmath.mpf(b))))
        with mpmath.workdps(ctx.mp_dps):
            e = mpmath.mpf("1e-5")
            kk = src.mp_kstar(ctx, name).k_star
            Rfull = src.fnum(mpr.variance_psi(md, kk, e, dps=ctx.mp_dps) - mpmath.pi * md.pdf(-1 / kk) / (2 * abs(kk) ** 3 * e))
        return Recomputed(value=t, methods={"numerics density": t, "mp_reference density": tm},
                          detail=f"As printed (with the sgn(K) factor) the asymmetry term at K* is {t:+.4g} > 0, which would make the slope SHALLOWER than -1; "
                                 f"without sgn(K) (proofs_checks identity.variance_linear_term_sign finds the factor spurious) it is {-t:+.4g} and steepens it. "
                                 f"The full O(1) remainder Var - pi rho/(2|K|^3 eps) at eps = 1e-5 is {Rfull:+.4g} (mpmath): the log term is only part of it.")

    return recompute


def j_le_jeps(ctx: AuditContext) -> Recomputed:
    cost = numerics.cost
    worst = math.inf
    for d in src.DENSITIES:
        rho = src.density(ctx, d)
        Ks = np.linspace(-1.0 / rho.lo + 0.02, -1.0 / rho.hi - 0.02, 41)
        J = np.asarray(cost(rho, Ks))
        for e in (1e-3, 1e-1, 1.0):
            worst = min(worst, float(np.min(np.asarray(cost(rho, Ks, eps=e)) - J)))
    worst_mp = math.inf
    with mpmath.workdps(ctx.mp_dps):  # mpmath at K* of each density (where J_eps - J is smallest: rho(b_sing) largest nearby)
        for d in src.DENSITIES:
            md, km = src.mp_density(ctx, d), src.mp_kstar(ctx, d)
            for e in ("1e-3", "0.1", "1"):
                worst_mp = min(worst_mp, float(mpr.cost(md, km.k_star, mpmath.mpf(e), dps=ctx.mp_dps) - km.j_star))
    return Recomputed(value=worst, methods={"numerics.cost": worst, "mpmath: J_eps(K*) - J* (proofs_checks.references.mp)": worst_mp},
                      detail=f"min over D1-D4, 41 gains in the stabilizing window and eps in {{1e-3, 0.1, 1}} of J_eps - J (mpmath at K*: {worst_mp:.3g}).")


def pl_inequality(eps: float):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, "D2")
        rho = src.density(ctx, "D2")
        Ks = grid(k, DELTA, 281)
        H = np.asarray(numerics.hessian(rho, Ks, eps=eps))
        mu0 = float(H.min())
        J = np.asarray(numerics.cost(rho, Ks, eps=eps))
        g = np.asarray(numerics.grad(rho, Ks, eps=eps))
        jstar = float(J.min())
        margin = 0.5 * g ** 2 - mu0 * (J - jstar)
        md = src.mp_density(ctx, "D2")
        with mpmath.workdps(ctx.mp_dps):  # mpmath at 3 gains of the grid (ends, middle), J* of J_eps at numerics grid minimizer
            e = mpmath.mpf(eps)
            j0 = mpr.cost(md, float(Ks[J.argmin()]), e, dps=ctx.mp_dps)
            mp_margin = min(float(mpr.grad(md, float(Kq), e, dps=ctx.mp_dps) ** 2 / 2 - mu0 * (mpr.cost(md, float(Kq), e, dps=ctx.mp_dps) - j0))
                            for Kq in Ks[::140])
        return Recomputed(value=float(margin.min()), methods={"numerics": float(margin.min()), "mpmath at 3 gains (proofs_checks.references.mp)": mp_margin},
                          detail=f"D2, N_0.14, eps = {eps:g}, mu0 = {mu0:.4g}: min over 281 gains of (1/2)(dJ/dK)^2 - mu0 (J - J*) (mpmath at 3 of them: {mp_margin:.4g}).")

    return recompute


def boundary_bound(ctx: AuditContext) -> Recomputed:
    k, _ = numerics_kstar(ctx, "D2")
    rho = src.density(ctx, "D2")
    Ks = grid(k, DELTA, 281)
    tau = min(float(np.min(-1.0 / Ks - rho.lo)), float(np.min(rho.hi + 1.0 / Ks)))
    xs = np.linspace(rho.lo, rho.hi, 2001)
    rmax = float(rho.pdf(xs).max())
    CB = rmax * (rho.hi ** 2 + rho.lo ** 2) / (tau * (abs(k) - DELTA) ** 2)
    worst, at = 0.0, (float(Ks[0]), 0.0)
    hp = numerics.hessian_parts
    for e in (0.0, 1e-3, 1.0):
        B = np.abs(np.asarray(hp(rho, Ks, e).boundary))
        if float(np.max(B)) > worst:
            worst, at = float(np.max(B)), (float(Ks[int(np.argmax(B))]), e)
    # mpmath: B_eps at the worst (K, eps) by mp_reference.boundary_term, C_B with rho_max = max rho (golden-refined) and the exact tau
    from proofs_checks.mp_steps.core import sup_abs

    md = src.mp_density(ctx, "D2")
    with mpmath.workdps(30):
        bm = abs(mpr.boundary_term(md, at[0], at[1], dps=20))
        tau_mp = min(min(-1 / mpmath.mpf(x) - md.lo, md.hi + 1 / mpmath.mpf(x)) for x in (float(Ks[0]), float(Ks[-1])))
        cb_mp = sup_abs(md.pdf, md.lo, md.hi, n=200) * (md.hi ** 2 + md.lo ** 2) / (tau_mp * (abs(mpmath.mpf(k)) - mpmath.mpf(DELTA)) ** 2)
        mp_val = float(bm - cb_mp)
    agree = abs(mp_val - (worst - CB)) <= 1e-9 * max(1.0, abs(CB))
    return Recomputed(value=worst - CB, methods={"numerics": worst - CB, "mpmath (mp_reference.boundary_term at the worst (K, eps)) - C_B": mp_val},
                      passed=bool(agree and worst - CB <= 0 and mp_val <= 0),
                      detail=f"D2, N_0.14: sup|B_eps| = {worst:.4g} vs C_B = {CB:.4g} (tau = {tau:.4g} from lem (a)); mpmath at K = {at[0]:.6g}, "
                             f"eps = {at[1]:g}: {mp_val:.6g} (agrees to 1e-9: {agree}).")


def persistence(part: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        md = src.mp_density(ctx, "D2")
        ks = src.mp_kstar(ctx, "D2")
        e = mpmath.mpf("1e-3")
        ke = mpr.k_eps_star(md, "1e-3", dps=ctx.mp_dps)
        k = ks.k_star
        b = -1 / k
        rho, drho = md.pdf(b), md.dpdf(b)
        rho_n = src.density(ctx, "D2")
        Ks = grid(float(k), DELTA, 281)
        mu0 = float(np.min(np.asarray(numerics.hessian(rho_n, Ks))))
        L0 = float(np.max(np.asarray(numerics.hessian(rho_n, Ks))))
        CK = float(2 * mpmath.pi * abs(drho * b + rho) / (mu0 * k ** 2))
        if part == "b":
            d = float(abs(ke.k_eps_star - k) / e)
            return Recomputed(value=d - CK, methods={"mpmath": d - CK}, detail=f"D2, eps = 1e-3: |K_eps* - K*|/eps = {d:.4g} vs C_K = {CK:.4g} (mu0 = {mu0:.4g}).")
        gap = float(mpr.cost_eps(md, k, "1e-3", dps=ctx.mp_dps) - ke.j_eps_star)
        bound = L0 / 2 * CK ** 2 * float(e) ** 2
        return Recomputed(value=gap - bound, methods={"mpmath": gap - bound},
                          passed=bool(gap >= -1e-18), detail=f"D2, eps = 1e-3: J_eps(K*) - J_eps(K_eps*) = {gap:.3g} vs L0 C_K^2 eps^2/2 = {bound:.3g}.")

    return recompute


def bias_rate(ctx: AuditContext) -> Recomputed:
    md = src.mp_density(ctx, "D2")
    ks = src.mp_kstar(ctx, "D2")
    k = ks.k_star
    C = mpmath.pi * md.pdf(-1 / k) / abs(k)
    rem = []
    epss = [mpmath.mpf("1e-2"), mpmath.mpf("1e-3"), mpmath.mpf("1e-4")]
    for e in epss:
        rem.append(abs(mpr.cost_eps(md, k, mpmath.nstr(e, 3), dps=ctx.mp_dps) - ks.j_star - C * e))
    sl = [float(mpmath.log(rem[i + 1] / rem[i]) / mpmath.log(epss[i + 1] / epss[i])) for i in range(2)]
    return Recomputed(value=sl[-1], methods={"mpmath (mp_reference.cost_eps): slope 1e-2..1e-3": sl[0], "mpmath (mp_reference.cost_eps): slope 1e-3..1e-4": sl[1]},
                      interval=(min(sl) - 0.05, max(sl) + 0.05),
                      detail=f"D2: |J_eps(K*) - J* - (pi rho(b*)/|K*|) eps| has local log-log slopes {sl[0]:.3f}, {sl[1]:.3f} (mpmath).",
                      settings={"interval": "range of the two local slopes widened by 0.05 (deterministic curvature of the log-log curve)"})


def variance_bound(ctx: AuditContext) -> Recomputed:
    """prop:unbiased-variance-psi-tilde(c,d) for D2 at K*, by mpmath quadrature of the paired estimator."""
    md = src.mp_density(ctx, "D2")
    with mpmath.workdps(max(15, ctx.mp_dps // 2)):
        k = src.mp_kstar(ctx, "D2").k_star
        bs = -1 / k
        dk = min(bs - md.lo, md.hi - bs)
        e = mpmath.mpf("1e-3")
        psi = lambda b: b * (1 + b * k) / ((1 + b * k) ** 2 + e ** 2)
        tpsi = lambda b: (md.pdf(b) * psi(b) + md.pdf(2 * bs - b) * psi(2 * bs - b)) / (md.pdf(b) + md.pdf(2 * bs - b))
        S = [bs - dk, bs - 10 * e, bs, bs + 10 * e, bs + dk]
        A = [md.lo, bs - dk] if bs - dk > md.lo else [bs + dk, md.hi]
        m1 = mpmath.quad(lambda b: tpsi(b) * md.pdf(b), S) + mpmath.quad(lambda b: psi(b) * md.pdf(b), A)
        m2 = mpmath.quad(lambda b: tpsi(b) ** 2 * md.pdf(b), S) + mpmath.quad(lambda b: psi(b) ** 2 * md.pdf(b), A)
        var = m2 - m1 ** 2
        hp = max(abs(md.pdf(x) + x * md.dpdf(x)) for x in mpmath.linspace(md.lo, md.hi, 401))
        rmin = min((md.pdf(bs + s) + md.pdf(bs - s)) / 2 for s in mpmath.linspace(0, dk, 201))
        M = hp / (abs(k) * rmin)
        PS = mpmath.quad(md.pdf, S)
        supA = max(abs(b / (1 + b * k)) for b in mpmath.linspace(A[0], A[1], 201))
        bound = M ** 2 * PS + supA ** 2
        gj = src.fnum(mpr.grad_eps(md, k, e, dps=15))
    return Recomputed(value=float(var - bound), methods={"mpmath": float(var - bound)},
                      detail=f"D2, K*, eps = 1e-3: Var[psi~] = {float(var):.4g} <= M_S^2 Pr(S) + sup_A|b/(1+bK)|^2 = {float(bound):.4g}; "
                             f"E[psi~] = {float(m1):.6g} vs dJ_eps/dK = {gj:.6g} (unbiasedness).")


def unbiased(ctx: AuditContext) -> Recomputed:
    r = variance_bound(ctx)
    import re

    nums = re.findall(r"E\[psi~\] = ([-0-9.e+]+) vs dJ_eps/dK = ([-0-9.e+]+)", r.detail)
    a, b = (float(nums[0][0]), float(nums[0][1])) if nums else (math.nan, math.nan)
    ok = abs(a - b) <= 1e-5 * max(1.0, abs(b))
    return Recomputed(value=a, methods={"E[psi~] (mpmath)": a, "dJ_eps/dK (mp_reference)": b}, passed=bool(ok),
                      detail="D2, K*, eps = 1e-3, compared to the 6 printed digits of the quadrature summary.")


def parity_delta(ctx: AuditContext) -> Recomputed:
    rho = src.density(ctx, "D2")
    K = -0.93
    bs = -1 / K
    rhohat = lambda b: rho.pdf(b) * (1 + 0.1 * np.sin(7 * b)) + 0.05  # any positive estimate
    w = lambda f, b: f(b) / (f(b) + f(2 * bs - b))
    b = np.linspace(bs - 0.2, bs + 0.2, 401)
    D = w(rhohat, b) - w(rho.pdf, b)
    Dr = w(rhohat, 2 * bs - b) - w(rho.pdf, 2 * bs - b)
    res = float(np.max(np.abs(Dr + D)))
    md = src.mp_density(ctx, "D2")
    with mpmath.workdps(30):  # the same algebra with the mpmath pdf at 21 points
        bsm = -1 / mpmath.mpf(K)
        rh = lambda x: md.pdf(x) * (1 + mpmath.mpf("0.1") * mpmath.sin(7 * x)) + mpmath.mpf("0.05")  # noqa: E731
        wm = lambda f, x: f(x) / (f(x) + f(2 * bsm - x))  # noqa: E731
        res_mp = max(float(abs((wm(rh, 2 * bsm - x) - wm(md.pdf, 2 * bsm - x)) + (wm(rh, x) - wm(md.pdf, x))))
                     for x in (bsm - mpmath.mpf("0.2") + mpmath.mpf("0.02") * i for i in range(21)))
    return Recomputed(value=res, methods={"float64": res, "mpmath (30 digits, proofs_checks.references.mp pdf)": res_mp}, passed=bool(res <= 1e-14),
                      detail=f"max |Delta(2b_s - b) + Delta(b)| = {res:.2g} over 401 points for a perturbed estimate rho^ (D2, K = -0.93).")
