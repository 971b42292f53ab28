"""Closed forms, identities and inequalities of sections 2-4, Appendix A/B and SM1, SM3, SM4.

Each recompute evaluates the paper's formula against an independent evaluation (mpmath
quadrature at ``ctx.mp_dps`` vs a closed form / sympy, or numerics vs mp_reference).
Limits read at a finite parameter use :data:`LIMIT_RTOL`.
"""

from __future__ import annotations

import math
from typing import Callable

import mpmath
import numpy as np
import sympy

from verify.claims import _sources as src
from verify.claims._build import grid, numerics_kstar
from verify.registry import AuditContext, Claim, Recomputed

__all__ = ["claims", "LIMIT_RTOL"]

#: A limit (eps -> 0, h -> 0, T -> inf) read at a finite parameter carries a truncation error of the
#: next order (O(eps), O(h)); at the parameters used below that is < 1e-4 relative, so 1e-3 decides.
LIMIT_RTOL = 1e-3
EXACT_RTOL = 1e-12  # mpmath quadrature of an analytic integrand at >= 15 digits vs its closed form
DELTA = 0.14  # the D2 basin of section 6
EPS_GRID = (1e-1, 1e-3, 1e-5)


def _exact(fn: Callable[[AuditContext], tuple[float, float, str]], rtol: float = EXACT_RTOL):
    """recompute from fn -> (lhs by method A, rhs by method B, detail); passed if they agree to rtol."""

    def recompute(ctx: AuditContext) -> Recomputed:
        with mpmath.workdps(ctx.mp_dps):
            a, b, det = fn(ctx)
        a, b = float(a), float(b)
        err = abs(a - b) / max(1e-300, abs(b), 1e-12 if b == 0 else abs(b))
        if b == 0:
            err = abs(a)
        return Recomputed(value=a, methods={"lhs": a, "rhs": b}, passed=bool(err <= rtol),
                          detail=f"{det} lhs = {a:.15g}, rhs = {b:.15g}, relative difference {err:.2g} (tolerance {rtol:g}).")

    return recompute


# ------------------------------------------------------------------ SM3, SM4, SM1 integrals
def _frullani(ctx):
    v = mpmath.quad(lambda t: mpmath.log(1 + 1 / t ** 2) / 2, [-mpmath.inf, -1, 0, 1, mpmath.inf])
    return v, mpmath.pi, "mpmath tanh-sinh of (1/2)log(1+1/t^2) on R vs pi."


def _frullani_tail(ctx):
    T = mpmath.mpf(10) ** 5
    tail = 2 * mpmath.quad(lambda t: mpmath.log(1 + 1 / t ** 2) / 2, [T, 10 * T, mpmath.inf])
    return T * tail, 1, "T * int_{|t|>T} (1/2)log(1+1/t^2) dt at T = 1e5 vs 1 (tail = 1/T + O(T^-3))."


def _sm4_kernel(ctx):
    v = mpmath.quad(lambda t: t ** 2 / (1 + t ** 2) ** 2, [-mpmath.inf, 0, mpmath.inf])
    return v, mpmath.pi / 2, "int t^2/(1+t^2)^2 over R vs pi/2."


def _sm4_tail(ctx):
    T = mpmath.mpf(10) ** 5
    tail = 2 * mpmath.quad(lambda t: t ** 2 / (1 + t ** 2) ** 2, [T, 10 * T, mpmath.inf])
    return T * tail, 2, "T * int_{|t|>T} t^2/(1+t^2)^2 dt at T = 1e5 vs 2 (tail = 2/T + O(T^-3))."


def _sm4_antiderivative(ctx):
    t = sympy.Symbol("t", real=True)
    F = (sympy.log(1 + t ** 2) + 1 / (1 + t ** 2)) / 2
    d = sympy.simplify(sympy.diff(F, t) - t ** 3 / (1 + t ** 2) ** 2)
    return float(d == 0), 1.0, "sympy: d/dt (1/2)[log(1+t^2) + 1/(1+t^2)] - t^3/(1+t^2)^2 simplifies to 0:"


def _sm1_I(which: str, deriv: bool = False):
    def fn(ctx):
        d, c = mpmath.mpf("0.3"), mpmath.mpf("0.05")
        if which == "I0":
            closed = lambda cc: (d - cc) * mpmath.log(d - cc) + (d + cc) * mpmath.log(d + cc) - 2 * d * mpmath.log(d)
            integ = lambda cc: mpmath.quad(lambda y: mpmath.log(abs(1 - cc / y)), [-d, 0, cc, d])
            want_d = 0
        else:
            closed = lambda cc: (d * d - cc * cc) / 2 * mpmath.log((d - cc) / (d + cc)) - cc * d
            integ = lambda cc: mpmath.quad(lambda y: y * mpmath.log(abs(1 - cc / y)), [-d, 0, cc, d])
            want_d = -2 * d
        if deriv:
            return mpmath.diff(closed, 0), want_d, f"d/dc of the closed form of {which} at c = 0 (delta = 0.3) vs {'0' if which == 'I0' else '-2 delta'}."
        return integ(c), closed(c), f"{which}(c) at delta = 0.3, c = 0.05: mpmath quadrature (split at 0 and c) vs the closed form."

    return fn


def _arctan_integral(form: str):
    def fn(ctx):
        K, R, e = mpmath.mpf("-0.93"), mpmath.mpf("0.2"), mpmath.mpf("1e-3")
        if form == "linear":  # Appendix A / lem:persistence (b.1)
            integ = mpmath.quad(lambda s: K * s ** 2 / (K ** 2 * s ** 2 + e ** 2), [-R, 0, R])
            closed = (2 * R - 2 * e / abs(K) * mpmath.atan(abs(K) * R / e)) / K
        else:  # prop:uniform-bias-bound
            integ = mpmath.quad(lambda s: s ** 2 / (K ** 2 * s ** 2 + e ** 2), [-R, 0, R])
            closed = 2 * R / K ** 2 - 2 * e / abs(K) ** 3 * mpmath.atan(abs(K) * R / e)
        return integ, closed, "K = -0.93, R = 0.2, eps = 1e-3: mpmath quadrature vs closed form."

    return fn


def _cauchy_parity(ctx):
    K, R, e = mpmath.mpf("-0.93"), mpmath.mpf("0.2"), mpmath.mpf("1e-3")
    v = mpmath.quad(lambda s: K * s / (K ** 2 * s ** 2 + e ** 2), [-R, 0, R])
    return v, 0, "int_{-R}^{R} Ks/(K^2 s^2 + eps^2) ds (K = -0.93, R = 0.2, eps = 1e-3) vs 0."


def _delta_kernel(ctx):
    K, e = mpmath.mpf("-0.93"), mpmath.mpf("1e-3")
    v = mpmath.quad(lambda s: K ** 2 * s ** 2 / (K ** 2 * s ** 2 + e ** 2) ** 2, [-mpmath.inf, -e, 0, e, mpmath.inf])
    return v, mpmath.pi / (2 * e * abs(K)), "int_R K^2 s^2/(K^2 s^2 + eps^2)^2 ds vs pi/(2 eps |K|)."


def _ck_consistency(ctx):
    r, rp, b, mu, k = sympy.symbols("rho rhop b mu K", positive=True)
    C1 = sympy.pi * (rp * b + r) / k ** 2
    CK = 2 * sympy.pi * (rp * b + r) / (mu * k ** 2)
    return float(sympy.simplify(CK - 2 * C1 / mu) == 0), 1.0, "sympy: C_K - 2 C_1/mu0 simplifies to 0:"


# ------------------------------------------------------------------ density-level identities
def _hess_decomp(name: str):
    def fn(ctx):
        k, _ = numerics_kstar(ctx, name)
        rho = src.density(ctx, name)
        parts = src.need("numerics", "hessian_parts")(rho, k, 1e-2)
        mpr = src.need("proofs_checks.references.mp")
        raw = mpr.hessian_eps_raw(src.mp_density(ctx, name), k, mpmath.mpf("0.01"), dps=ctx.mp_dps)
        return float(parts.boundary + parts.integral), src.fnum(raw), f"{name}, K = K*, eps = 1e-2: numerics B_eps + I_eps vs mpmath eq. hess_raw;"

    return fn


def _pv_equals_derivative(name: str):
    def fn(ctx):
        mpr = src.need("proofs_checks.references.mp")
        md = src.mp_density(ctx, name)
        K = mpmath.mpf("-1.05")
        h = mpmath.mpf("1e-7")
        cd = (mpr.cost(md, K + h, dps=ctx.mp_dps) - mpr.cost(md, K - h, dps=ctx.mp_dps)) / (2 * h)
        g = src.need("numerics", "grad")(src.density(ctx, name), -1.05)
        return float(cd), float(g), f"{name}, K = -1.05 (pole interior): mpmath central difference of J (h = 1e-7) vs numerics PV gradient;"

    return fn


def _one_sided(name: str, side: int):
    def fn(ctx):
        mpr = src.need("proofs_checks.references.mp")
        md = src.mp_density(ctx, name)
        K = mpmath.mpf("-1.05")
        h = side * mpmath.mpf("1e-7")
        q = (mpr.cost(md, K + h, dps=ctx.mp_dps) - mpr.cost(md, K, dps=ctx.mp_dps)) / h
        return float(q), src.fnum(mpr.grad(md, K, dps=ctx.mp_dps)), f"{name}: {'right' if side > 0 else 'left'} difference quotient of J at K = -1.05 (h = 1e-7) vs PV gradient (mpmath subtraction);"

    return fn


def _phi_signs(ctx):
    rho = src.density(ctx, "D2")
    K = -1.05
    bs = -1 / K
    phi = lambda b: float(rho.pdf(b)) * b / (1 + b * K)
    left, right = phi(bs - 1e-9), phi(bs + 1e-9)
    ok = (left > 1e6) and (right < -1e6)  # -inf*sign(K) = +inf from the left, +inf*sign(K) = -inf from the right (K < 0)
    return float(ok), 1.0, f"phi_K(b_sing -+ 1e-9) = {left:.3g}, {right:.3g} for K = -1.05 (D2):"


def _log_divergence(name: str):
    def fn(ctx):
        mpr = src.need("proofs_checks.references.mp")
        md = src.mp_density(ctx, name)
        K = mpmath.mpf("-1.05")
        h1, h2 = mpmath.mpf("1e-4"), mpmath.mpf("1e-6")
        a1 = mpr.abs_gradient_truncated(md, K, h1, dps=ctx.mp_dps)
        a2 = mpr.abs_gradient_truncated(md, K, h2, dps=ctx.mp_dps)
        slope = (a2 - a1) / mpmath.log(h1 / h2)
        bs = -1 / K
        C = 2 * md.pdf(bs) * bs / abs(K)
        return slope, C, f"{name}: d/dlog(1/h) of int_(|s|>h) |phi_K| between h = 1e-4 and 1e-6 vs 2 rho(b_s) b_s/|K| (so the integral diverges);"

    return fn


def _variance_leading(name: str):
    def fn(ctx):
        mpr = src.need("proofs_checks.references.mp")
        md = src.mp_density(ctx, name)
        k = src.mp_kstar(ctx, name).k_star
        e = mpmath.mpf("1e-5")
        v = mpr.variance_psi(md, k, e, dps=ctx.mp_dps)
        A = mpmath.pi * md.pdf(-1 / k) / (2 * abs(k) ** 3)
        return v * e, A, f"{name}, K = K*: eps*Var[psi] at eps = 1e-5 by mpmath quadrature vs pi rho(b*)/(2|K*|^3);"

    return fn


def _asymmetry_sign(name: str):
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
        mpr = src.need("proofs_checks.references.mp")
        with mpmath.workdps(ctx.mp_dps):
            e = mpmath.mpf("1e-5")
            kk = src.mp_kstar(ctx, name).k_star
            Rfull = src.fnum(mpr.variance_psi(md, kk, e, dps=ctx.mp_dps) - mpmath.pi * md.pdf(-1 / kk) / (2 * abs(kk) ** 3 * e))
        return Recomputed(value=t, methods={"numerics density": t, "mp_reference density": tm},
                          detail=f"As printed (with the sgn(K) factor) the asymmetry term at K* is {t:+.4g} > 0, which would make the slope SHALLOWER than -1; "
                                 f"without sgn(K) (proofs_checks identity.variance_linear_term_sign finds the factor spurious) it is {-t:+.4g} and steepens it. "
                                 f"The full O(1) remainder Var - pi rho/(2|K|^3 eps) at eps = 1e-5 is {Rfull:+.4g} (mpmath): the log term is only part of it.")

    return recompute


def _j_le_jeps(ctx: AuditContext) -> Recomputed:
    cost = src.need("numerics", "cost")
    worst = math.inf
    for d in src.DENSITIES:
        rho = src.density(ctx, d)
        Ks = np.linspace(-1.0 / rho.lo + 0.02, -1.0 / rho.hi - 0.02, 41)
        J = np.asarray(cost(rho, Ks))
        for e in (1e-3, 1e-1, 1.0):
            worst = min(worst, float(np.min(np.asarray(cost(rho, Ks, eps=e)) - J)))
    return Recomputed(value=worst, methods={"numerics.cost": worst}, detail="min over D1-D4, 41 gains in the stabilizing window and eps in {1e-3, 0.1, 1} of J_eps - J.")


def _pl_inequality(eps: float):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, "D2")
        rho = src.density(ctx, "D2")
        Ks = grid(k, DELTA, 281)
        H = np.asarray(src.need("numerics", "hessian")(rho, Ks, eps=eps))
        mu0 = float(H.min())
        J = np.asarray(src.need("numerics", "cost")(rho, Ks, eps=eps))
        g = np.asarray(src.need("numerics", "grad")(rho, Ks, eps=eps))
        jstar = float(J.min())
        margin = 0.5 * g ** 2 - mu0 * (J - jstar)
        return Recomputed(value=float(margin.min()), methods={"numerics": float(margin.min())},
                          detail=f"D2, N_0.14, eps = {eps:g}, mu0 = {mu0:.4g}: min over 281 gains of (1/2)(dJ/dK)^2 - mu0 (J - J*).")

    return recompute


def _boundary_bound(ctx: AuditContext) -> Recomputed:
    k, _ = numerics_kstar(ctx, "D2")
    rho = src.density(ctx, "D2")
    Ks = grid(k, DELTA, 281)
    tau = min(float(np.min(-1.0 / Ks - rho.lo)), float(np.min(rho.hi + 1.0 / Ks)))
    xs = np.linspace(rho.lo, rho.hi, 2001)
    rmax = float(rho.pdf(xs).max())
    CB = rmax * (rho.hi ** 2 + rho.lo ** 2) / (tau * (abs(k) - DELTA) ** 2)
    worst = 0.0
    hp = src.need("numerics", "hessian_parts")
    for e in (0.0, 1e-3, 1.0):
        worst = max(worst, float(np.max(np.abs(np.asarray(hp(rho, Ks, e).boundary)))))
    return Recomputed(value=worst - CB, methods={"numerics": worst - CB},
                      detail=f"D2, N_0.14: sup|B_eps| = {worst:.4g} vs C_B = {CB:.4g} (tau = {tau:.4g} from lem (a)).")


def _persistence(part: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        mpr = src.need("proofs_checks.references.mp")
        md = src.mp_density(ctx, "D2")
        ks = src.mp_kstar(ctx, "D2")
        e = mpmath.mpf("1e-3")
        ke = mpr.k_eps_star(md, "1e-3", dps=ctx.mp_dps)
        k = ks.k_star
        b = -1 / k
        rho, drho = md.pdf(b), md.dpdf(b)
        rho_n = src.density(ctx, "D2")
        Ks = grid(float(k), DELTA, 281)
        mu0 = float(np.min(np.asarray(src.need("numerics", "hessian")(rho_n, Ks))))
        L0 = float(np.max(np.asarray(src.need("numerics", "hessian")(rho_n, Ks))))
        CK = float(2 * mpmath.pi * abs(drho * b + rho) / (mu0 * k ** 2))
        if part == "b":
            d = float(abs(ke.k_eps_star - k) / e)
            return Recomputed(value=d - CK, methods={"mpmath": d - CK}, detail=f"D2, eps = 1e-3: |K_eps* - K*|/eps = {d:.4g} vs C_K = {CK:.4g} (mu0 = {mu0:.4g}).")
        gap = float(mpr.cost_eps(md, k, "1e-3", dps=ctx.mp_dps) - ke.j_eps_star)
        bound = L0 / 2 * CK ** 2 * float(e) ** 2
        return Recomputed(value=gap - bound, methods={"mpmath": gap - bound},
                          passed=bool(gap >= -1e-18), detail=f"D2, eps = 1e-3: J_eps(K*) - J_eps(K_eps*) = {gap:.3g} vs L0 C_K^2 eps^2/2 = {bound:.3g}.")

    return recompute


def _bias_rate(ctx: AuditContext) -> Recomputed:
    mpr = src.need("proofs_checks.references.mp")
    md = src.mp_density(ctx, "D2")
    ks = src.mp_kstar(ctx, "D2")
    k = ks.k_star
    C = mpmath.pi * md.pdf(-1 / k) / abs(k)
    rem = []
    epss = [mpmath.mpf("1e-2"), mpmath.mpf("1e-3"), mpmath.mpf("1e-4")]
    for e in epss:
        rem.append(abs(mpr.cost_eps(md, k, mpmath.nstr(e, 3), dps=ctx.mp_dps) - ks.j_star - C * e))
    sl = [float(mpmath.log(rem[i + 1] / rem[i]) / mpmath.log(epss[i + 1] / epss[i])) for i in range(2)]
    return Recomputed(value=sl[-1], methods={"slope 1e-2..1e-3": sl[0], "slope 1e-3..1e-4": sl[1]}, interval=(min(sl) - 0.05, max(sl) + 0.05),
                      detail=f"D2: |J_eps(K*) - J* - (pi rho(b*)/|K*|) eps| has local log-log slopes {sl[0]:.3f}, {sl[1]:.3f} (mpmath).",
                      settings={"interval": "range of the two local slopes widened by 0.05 (deterministic curvature of the log-log curve)"})


def _variance_bound(ctx: AuditContext) -> Recomputed:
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
        gj = src.fnum(src.need("proofs_checks.references.mp").grad_eps(md, k, e, dps=15))
    return Recomputed(value=float(var - bound), methods={"mpmath": float(var - bound)},
                      detail=f"D2, K*, eps = 1e-3: Var[psi~] = {float(var):.4g} <= M_S^2 Pr(S) + sup_A|b/(1+bK)|^2 = {float(bound):.4g}; "
                             f"E[psi~] = {float(m1):.6g} vs dJ_eps/dK = {gj:.6g} (unbiasedness).")


def _unbiased(ctx: AuditContext) -> Recomputed:
    r = _variance_bound(ctx)
    import re

    nums = re.findall(r"E\[psi~\] = ([-0-9.e+]+) vs dJ_eps/dK = ([-0-9.e+]+)", r.detail)
    a, b = (float(nums[0][0]), float(nums[0][1])) if nums else (math.nan, math.nan)
    ok = abs(a - b) <= 1e-5 * max(1.0, abs(b))
    return Recomputed(value=a, methods={"E[psi~] (mpmath)": a, "dJ_eps/dK (mp_reference)": b}, passed=bool(ok),
                      detail="D2, K*, eps = 1e-3, compared to the 6 printed digits of the quadrature summary.")


def _parity_delta(ctx: AuditContext) -> Recomputed:
    rho = src.density(ctx, "D2")
    K = -0.93
    bs = -1 / K
    rhohat = lambda b: rho.pdf(b) * (1 + 0.1 * np.sin(7 * b)) + 0.05  # any positive estimate
    w = lambda f, b: f(b) / (f(b) + f(2 * bs - b))
    b = np.linspace(bs - 0.2, bs + 0.2, 401)
    D = w(rhohat, b) - w(rho.pdf, b)
    Dr = w(rhohat, 2 * bs - b) - w(rho.pdf, 2 * bs - b)
    res = float(np.max(np.abs(Dr + D)))
    return Recomputed(value=res, methods={"float64": res}, passed=bool(res <= 1e-14),
                      detail=f"max |Delta(2b_s - b) + Delta(b)| = {res:.2g} over 401 points for a perturbed estimate rho^ (D2, K = -0.93).")


def claims() -> list[Claim]:
    def ex(id, ref, st, sec, fn, rtol=EXACT_RTOL):
        return Claim(id=id, ref=ref, statement=st, kind="identity", section=sec, recompute=_exact(fn, rtol))

    def ineq(id, ref, st, sec, fn, bound=0.0, rel="<="):
        return Claim(id=id, ref=ref, statement=st, kind="inequality", section=sec, paper_value=bound, relation=rel, recompute=fn)

    out = [
        ex("sm3.frullani", "SM3; appB (B.1); prop:properties-J-epsilon(c)", "I_inf = int (1/2)log(1+1/t^2) dt over R equals pi.", "SM3", _frullani),
        ex("sm3.frullani_tail", "SM3", "The tail int_{|t|>T} (1/2)log(1+1/t^2) dt = 1/T + O(T^-3).", "SM3", _frullani_tail, LIMIT_RTOL),
        ex("sm4.delta_kernel_integral", "SM4; thm:variance-scaling-naive-estimator", "int t^2/(1+t^2)^2 dt over R equals pi/2.", "SM4", _sm4_kernel),
        ex("sm4.delta_kernel_tail", "SM4", "The tail int_{|t|>T} t^2/(1+t^2)^2 dt = 2/T + O(T^-3).", "SM4", _sm4_tail, LIMIT_RTOL),
        ex("sm4.linear_antiderivative", "SM4; appB (B.2)", "(1/2)[log(1+t^2) + 1/(1+t^2)] is an antiderivative of t^3/(1+t^2)^2.", "SM4", _sm4_antiderivative),
        ex("lem:pv_directional_derivative.I0", "lem:pv_directional_derivative (SM1)", "I_0(c) = (delta-c)log(delta-c) + (delta+c)log(delta+c) - 2 delta log delta.", "SM1", _sm1_I("I0")),
        ex("lem:pv_directional_derivative.I0_prime", "lem:pv_directional_derivative (SM1)", "I_0'(0) = 0.", "SM1", _sm1_I("I0", True)),
        ex("lem:pv_directional_derivative.I1", "lem:pv_directional_derivative (SM1)", "I_1(c) = (1/2)(delta^2-c^2)log((delta-c)/(delta+c)) - c delta.", "SM1", _sm1_I("I1")),
        ex("lem:pv_directional_derivative.I1_prime", "lem:pv_directional_derivative (SM1)", "I_1'(0) = -2 delta.", "SM1", _sm1_I("I1", True)),
        ex("appA.linear_term", "appendix A Step 1; lem:persistence-regularized-minimizer (b.1)",
           "int_{-R}^{R} K s^2/(K^2 s^2+eps^2) ds = (1/K)[2R - (2 eps/|K|) arctan(|K|R/eps)].", "appA", _arctan_integral("linear")),
        ex("prop:uniform-bias-bound.arctan_integral", "prop:uniform-bias-bound (proof)",
           "int_{-R}^{R} s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - (2 eps/|K|^3) arctan(|K|R/eps).", "sec4", _arctan_integral("bias")),
        ex("lem:uniform-PL-constant.parity_vanishing", "lem:uniform-PL-constant (mechanism); appendix A",
           "The Cauchy-kernel piece int_{-R}^{R} Ks/(K^2 s^2+eps^2) ds vanishes for every eps.", "sec3", _cauchy_parity),
        ex("thm:variance-scaling-naive-estimator.kernel", "thm:variance-scaling-naive-estimator (proof)",
           "int_R K^2 s^2/(K^2 s^2+eps^2)^2 ds = pi/(2 eps |K|).", "sec4", _delta_kernel),
        ex("lem:persistence-regularized-minimizer.CK", "lem:persistence-regularized-minimizer (b)", "C_K = 2 C_1/mu0 with C_1 = pi|rho'(b*)b* + rho(b*)|/K*^2.", "sec3", _ck_consistency),
        ex("prop:non-lebesgue-gradient.c", "prop:non-lebesgue-gradient(c)", "phi_K -> -inf*sign(K) from the left of b_sing and +inf*sign(K) from the right.", "sec2", _phi_signs),
        ineq("prop:properties-J-epsilon.b", "prop:properties-J-epsilon(b)", "J(K) <= J_eps(K) for every K and eps >= 0.", "sec3", _j_le_jeps, 0.0, ">="),
        ineq("thm:uniform-epsilon-pl-inequality.eps0", "thm:uniform-epsilon-pl-inequality; eq:PL_ineq", "(1/2)(dJ/dK)^2 >= mu0 (J - J*) on N_0.14 for D2 (eps = 0).", "sec3", _pl_inequality(0.0), 0.0, ">="),
        ineq("thm:uniform-epsilon-pl-inequality.eps1e-3", "thm:uniform-epsilon-pl-inequality; eq:PL_ineq", "(1/2)(dJ_eps/dK)^2 >= mu0 (J_eps - J_eps*) on N_0.14 for D2 (eps = 1e-3).", "sec3", _pl_inequality(1e-3), 0.0, ">="),
        ineq("appA.boundary_bound", "appendix A Step 1 (C_B)", "|B_eps(K)| <= C_B = rho_max (b_max^2 + b_min^2)/(tau (|K*| - delta)^2) on N_0.14 (D2).", "appA", _boundary_bound),
        ineq("lem:persistence-regularized-minimizer.b", "lem:persistence-regularized-minimizer (b)", "|K_eps* - K*| <= C_K eps (D2, eps = 1e-3).", "sec3", _persistence("b")),
        ineq("lem:persistence-regularized-minimizer.c", "lem:persistence-regularized-minimizer (c)", "0 <= J_eps(K*) - J_eps(K_eps*) <= (L0/2) C_K^2 eps^2 (D2, eps = 1e-3).", "sec3", _persistence("c")),
        Claim(id="prop:properties-J-epsilon.c.remainder_order", ref="prop:properties-J-epsilon(c); eq:Jeps_bias_at_Kstar; SM3",
              statement="J_eps(K*) - J(K*) = (pi rho(b*)/|K*|) eps + O(eps^2): the remainder decays with exponent 2.", kind="rate", section="sec3",
              paper_value=2.0, printed="2", recompute=_bias_rate),
        ineq("prop:unbiased-variance-psi-tilde.d", "prop:unbiased-variance-psi-tilde(c,d); eq:sigma2_bound", "Var[psi~] <= M_S^2 Pr(B in S_K) + sup_A |b/(1+bK)|^2 (D2, K*, eps = 1e-3).", "sec4", _variance_bound),
        Claim(id="prop:unbiased-variance-psi-tilde.a", ref="prop:unbiased-variance-psi-tilde(a); def:symmetric-pairing-estimator",
              statement="E[psi~(B; K, eps)] = dJ_eps/dK(K) (D2, K*, eps = 1e-3).", kind="identity", section="sec4", recompute=_unbiased),
        Claim(id="lem:parity-weight-discrepancy.odd", ref="lem:parity-weight-discrepancy; def:plug-in-symmetric-pairing-estimator",
              statement="Delta = w_rho^ - w_rho is exactly odd under reflection through b_sing(K).", kind="identity", section="sec4", recompute=_parity_delta),
    ]
    for d in src.DENSITIES:
        out.append(ex(f"thm:hessian-decomposition.{d}", "thm:hessian-decomposition; eq:hess_decomp; eq:hess_raw",
                      f"B_eps + I_eps equals the raw second derivative eq. (hess_raw) for {d} (eps = 1e-2).", "sec3", _hess_decomp(d), 1e-9))
        out.append(ex(f"thm:variance-scaling-naive-estimator.leading.{d}", "thm:variance-scaling-naive-estimator; eq:variance_scaling",
                      f"eps*Var[psi] -> pi rho(b_sing)/(2|K|^3) as eps -> 0 for {d} at K*.", "sec4", _variance_leading(d), LIMIT_RTOL))
        out.append(Claim(id=f"sec6.variance.asymmetry_explains_slope.{d}", ref="sec. 6 'Variance reduction'; eq:R-form; appB (B.2)",
                         statement=f"For {d}, the slope excess over -1 is the asymmetry term of eq. R-form as printed: sgn(K) f1(K*)/K*^2 log|s+/s-| < 0 (a negative O(1) term steepens the slope).",
                         kind="inequality", section="sec6", paper_value=0.0, relation="<", recompute=_asymmetry_sign(d)))
    for d in ("D1", "D2"):
        out.append(ex(f"prop:non-lebesgue-gradient.b.{d}", "prop:non-lebesgue-gradient(b); lem:pv_directional_derivative",
                      f"The PV gradient equals the derivative of J ({d}, K = -1.05).", "sec2", _pv_equals_derivative(d), 1e-6))
        out.append(ex(f"prop:non-lebesgue-gradient.b.one_sided.{d}", "prop:non-lebesgue-gradient(b)",
                      f"Both one-sided difference quotients of J converge to the PV gradient ({d}).", "sec2", _one_sided(d, 1), LIMIT_RTOL))
        out.append(ex(f"prop:non-lebesgue-gradient.a.{d}", "prop:non-lebesgue-gradient(a)",
                      f"int |phi_K| = +inf: the truncated integral grows like 2 rho(b_s) b_s/|K| log(1/h) ({d}).", "sec2", _log_divergence(d), LIMIT_RTOL))
    return out
