"""Coverage claims of sections 1-2 and table 1: the closed loop, K_stab, the cusp's consequences.

Each claim quotes the sentence it checks (:mod:`verify.claims.coverage_quote`).  The closed loop
is checked against exact rational arithmetic (:mod:`proofs_checks.closed_loop`); the population
statements against mpmath (:mod:`proofs_checks.references.mp`).
"""

from __future__ import annotations

import math
from typing import Any

import mpmath
import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from numerics.closed_loop import closed_loop_from_gains, observe_gains
from proofs_checks import closed_loop as pcl
from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.claims.coverage_quote import claim
from verify.model import AuditContext, Recomputed
from verify.tolerances import IDENTITY_RTOL

__all__ = ["claims", "A_GROWTH", "EXACT_STEPS"]

#: open-loop factor of the closed-loop checks: |a| > 1 so that the log|a| shift is exercised
A_GROWTH = 1.3
#: steps of the exact-arithmetic trajectory (Fractions of ~T*53 bits: 150 steps take ~0.1 s)
EXACT_STEPS = 150
S11, S12, S22, S23 = "section 1.1", "section 1.2", "section 2.2", "section 2.3"


def _seed(ctx: AuditContext, *tag: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([ctx.seed, 13, *tag]))


def _gains(ctx: AuditContext, name: str, n: int, tag: int) -> np.ndarray:
    return np.asarray(src.density(ctx, name).sample(_seed(ctx, tag, src.DENSITIES.index(name)), n), dtype=float)


def _product_formula(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k = float(src.kstar(ctx, name).k_star)
        b = _gains(ctx, name, EXACT_STEPS, 1)
        res = closed_loop_from_gains(b, a=A_GROWTH, K=k)
        tr = res.transitions
        xs = pcl.exact_states(b, A_GROWTH, k)
        from fractions import Fraction

        rel = float(max(abs(Fraction(float(m)) * Fraction(2) ** int(e) / x - 1) for m, e, x in zip(tr.mantissa, tr.exponent, xs)))
        mp_log = pcl.mp_log_states(b, A_GROWTH, k)
        rel_log = max(abs(float(lx) - float(m)) / max(1.0, abs(float(m))) for lx, m in zip(res.log_abs_x, mp_log))
        return Recomputed(value=rel, methods={"numerics.closed_loop vs exact Fraction product (max rel. error)": rel,
                                               "numerics log|X_t| vs mpmath fsum of log|a(1+BK)| (max rel. error)": rel_log},
                          passed=rel <= IDENTITY_RTOL and rel_log <= IDENTITY_RTOL,
                          detail=f"{EXACT_STEPS} steps at a = {A_GROWTH}, K = K* = {k:.6f}: X_t = a^t X_0 prod(1 + B K) to {rel:.1e}.",
                          settings={"a": A_GROWTH, "T": EXACT_STEPS})

    return recompute


def _recovery(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k = float(src.kstar(ctx, name).k_star)
        b = _gains(ctx, name, EXACT_STEPS, 2)
        res = closed_loop_from_gains(b, a=A_GROWTH, K=k)
        got = np.asarray(observe_gains(res.transitions, a=A_GROWTH, K=k))
        rel = float(np.max(np.abs(got - b) / np.abs(b)))
        exact = pcl.exact_recovery(pcl.exact_states(b, A_GROWTH, k), A_GROWTH, k)
        exact_err = max(abs(float(e) - x) for e, x in zip(exact, b))
        return Recomputed(value=rel, methods={"numerics.observe_gains (float, max rel. error)": rel,
                                               "exact rationals (fractions) recovery (max abs. error)": exact_err},
                          passed=rel <= IDENTITY_RTOL and exact_err == 0.0,
                          detail=f"B_t = (X_{{t+1}}/(a X_t) - 1)/K recovers every drawn gain: exactly in rational arithmetic, to {rel:.1e} in float64.")

    return recompute


def _growth_rate(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        if ctx.quick:  # a 95% interval over a few seeds would decide an exact (SLLN) identity by chance 1 time in 20
            return Recomputed(inconclusive_reason="under-resolved in quick mode; run --full", detail="--full: 200000 steps x 32 seeds.")
        T, seeds = 200_000, 32
        k = float(src.kstar(ctx, name).k_star)
        rho = src.density(ctx, name)
        b = _gains(ctx, name, T * seeds, 3).reshape(seeds, T)
        res = closed_loop_from_gains(b, a=A_GROWTH, K=k)
        rates = np.asarray(res.log_abs_x)[..., -1] / T
        lim = float(pcl.mp_growth_rate(name, A_GROWTH, k, dps=ctx.mp_dps))
        # control variate with the exactly known E[B]: removes the part of each seed's error explained by its sample mean of B
        # (the same draws drive both); unbiased, and the interval is still a t-interval over seeds
        xb = b.mean(axis=1) - float(rho.mean())
        beta = float(np.cov(rates, xb)[0, 1] / np.var(xb, ddof=1))
        d = rates - beta * xb - lim
        d_plain = rates - lim
        ci = scipy.stats.t.interval(0.95, seeds - 2, loc=d.mean(), scale=d.std(ddof=2) / math.sqrt(seeds))
        return Recomputed(value=float(d.mean()), interval=(float(ci[0]), float(ci[1])),
                          methods={"(1/T) log|X_T| - (log|a| + J), control variate E[B] (numerics.closed_loop)": float(d.mean()),
                                   "the same without the control variate": float(d_plain.mean()),
                                   "log|a| + J(K*) (mpmath)": lim, "log|a| + J(K*) (numerics.cost)": math.log(A_GROWTH) + float(numerics.cost(rho, k))},
                          detail=f"T = {T} steps x {seeds} seeds at a = {A_GROWTH}, K = K*; plain mean {d_plain.mean():+.2e} "
                                 f"(standard error {d_plain.std(ddof=1) / math.sqrt(seeds):.1e}).", settings={"T": T, "seeds": seeds})

    return recompute


def _log_increment(ctx: AuditContext) -> Recomputed:
    k = float(src.kstar(ctx, "D2").k_star)
    b = _gains(ctx, "D2", 200, 4)
    tr = closed_loop_from_gains(b, a=A_GROWTH, K=k).transitions
    inc = np.log(np.abs(tr.mantissa[1:] / tr.mantissa[:-1])) + (tr.exponent[1:] - tr.exponent[:-1]) * math.log(2.0)
    with mpmath.workdps(30):
        ref = [float(mpmath.log(A_GROWTH) + mpmath.log(abs(1 + mpmath.mpf(x) * mpmath.mpf(k)))) for x in b]
    err = float(np.max(np.abs(inc - np.asarray(ref))))
    return Recomputed(value=err, methods={"log|X_{t+1}/X_t| from numerics transitions": float(inc[0]), "log|a| + log|1+B_t K| (mpmath)": ref[0]},
                      passed=err <= IDENTITY_RTOL, detail=f"max |difference| over 200 transitions {err:.1e}.")


def _edge_divergence(name: str):
    """J'' -> -inf as K -> -1/b_max from the right (pole just outside the support): inf J'' = -inf on K_stab."""

    def recompute(ctx: AuditContext) -> Recomputed:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        hi = rho.hi
        ds = (1e-2, 1e-3, 1e-4, 1e-5)
        Ks = [-1.0 / (hi + d) for d in ds]  # pole at hi + d: outside, J smooth, J'' classical
        H = [float(numerics.hessian(rho, K)) for K in Ks]
        with mpmath.workdps(ctx.mp_dps):
            Hm = float(-mpmath.quad(lambda x: mrho.pdf(x) * x * x / (1 + x * mpmath.mpf(Ks[-1])) ** 2, [mrho.lo, *mrho.kinks, mrho.hi]))
        stab = all(float(numerics.cost(rho, K)) < 0 for K in Ks)
        mono = all(H[i + 1] < H[i] for i in range(len(H) - 1))
        # asymptote: rho(hi) > 0 -> J'' ~ -rho(hi) hi^2/(K^2 d); rho(hi) = 0 -> J'' ~ -|rho'(hi)| hi^2 log(1/d)/K^2 + O(1):
        # compare d J''/d log(1/d) over the last decade with the asymptote's (-|rho'(hi)| hi^2/K^2), or J'' d with -rho(hi) hi^2/K^2
        r0, r1 = float(rho.pdf(hi)), abs(float(rho.dpdf(hi - 1e-12)))
        if r0 > 0:
            ratio = H[-1] * ds[-1] / (-r0 * hi * hi / Ks[-1] ** 2)
        else:
            ratio = (H[-1] - H[-2]) / math.log(ds[-2] / ds[-1]) / (-r1 * hi * hi / Ks[-1] ** 2)
        ok = stab and mono and abs(ratio - 1) < 0.2 and abs(Hm - H[-1]) <= 1e-6 * abs(Hm)
        return Recomputed(value=ok, methods={f"numerics J''(-1/(b_max+{d:g}))": h for d, h in zip(ds, H)} | {"mpmath J'' at the last gain": Hm},
                          passed=ok, detail=f"J'' falls like the predicted asymptote (ratio {ratio:.3f} at d = 1e-5) with every gain in K_stab: "
                                            "J'' is unbounded below on K_stab, so J is not weakly convex there.")

    return recompute


def _subgradient_near_kstar(ctx: AuditContext) -> Recomputed:
    methods, bounded = {}, True
    for name in src.DENSITIES:
        rho, k = src.density(ctx, name), float(src.kstar(ctx, name).k_star)
        Ks = np.linspace(k - 0.14, k + 0.14, 141)
        g = np.abs(np.asarray(numerics.grad(rho, Ks)))
        lip = float(np.max(np.abs(np.asarray(numerics.hessian(rho, Ks)))))
        gm = max(abs(float(mpr.grad(src.mp_density(ctx, name), K, dps=15))) for K in (k - 0.14, k + 0.14))
        methods[f"{name}: sup_N |J'| (numerics)"] = float(g.max())
        methods[f"{name}: max |J'| at the ends of N (mpmath)"] = gm
        methods[f"{name}: Lipschitz bound max |J''| on N"] = lip
        bounded &= bool(np.isfinite(g).all() and np.isfinite(lip) and abs(gm - g.max()) <= 1e-6 * max(1.0, gm))
    return Recomputed(value=not bounded, methods=methods,
                      detail="On N_delta = [K* - 0.14, K* + 0.14] J' is finite and Lipschitz (|J''| <= the values shown; the paper's own "
                             "lem:uniform-PL-constant gives J'' <= L0 there): the subgradient correspondence {J'(K)} is bounded near K*. "
                             "J' and J'' are unbounded only near the channel-edge gains -1/b_min, -1/b_max.")


def _kstab_open(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        J = lambda K: float(numerics.cost(rho, K))
        k_lo = scipy.optimize.brentq(J, -1.0 / rho.lo - 1.0, -1.0 / rho.lo + 0.5 if J(-1.0 / rho.lo + 0.5) < 0 else -1.0, xtol=1e-14)
        with mpmath.workdps(15):
            k_lo_mp = float(mpmath.findroot(lambda K: mpr.cost(mrho, K, dps=15), (mpmath.mpf(k_lo), mpmath.mpf(k_lo) + mpmath.mpf("1e-6")), solver="secant"))
        inner = np.linspace(k_lo, 0.0, 802)[1:-1]
        outer = np.concatenate([np.linspace(k_lo - 3.0, k_lo, 121)[:-1], np.linspace(1e-6, 5.0, 121)])
        Ji, Jo = np.asarray(numerics.cost(rho, inner)), np.asarray(numerics.cost(rho, outer))
        ok = bool(np.all(Ji < 0) and np.all(Jo >= 0) and abs(k_lo - k_lo_mp) <= 1e-9)
        jumps = float(np.max(np.abs(np.diff(Ji))))
        return Recomputed(value=ok, methods={"k_lo = inf K_stab (numerics brentq)": k_lo, "k_lo (mpmath findroot)": k_lo_mp,
                                             "max |J(K_{i+1}) - J(K_i)| on an 800-step grid": jumps},
                          passed=ok, detail=f"K_stab = ({k_lo:.6f}, 0), an open interval (J >= 0 on the grid outside it); "
                                            f"J continuous (largest grid increment {jumps:.1e}).")

    return recompute


def _global_min(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho, ks = src.density(ctx, name), src.kstar(ctx, name)
        k, js = float(ks.k_star), float(numerics.cost(rho, float(ks.k_star)))
        Kg = np.concatenate([np.linspace(-6.0, -1e-3, 6000), np.linspace(1e-3, 6.0, 600)])
        Kg = Kg[np.abs(Kg - k) > 0.02]
        J = np.asarray(numerics.cost(rho, Kg))
        i = int(np.argmin(J))
        jm = float(mpr.cost(src.mp_density(ctx, name), float(Kg[i]), dps=ctx.mp_dps))
        margin = float(J[i] - js)
        return Recomputed(value=margin > 0, methods={"min J off [K*-0.02, K*+0.02] - J* (numerics grid)": margin,
                                                     "J at that grid point (mpmath)": jm, "J* (numerics)": js},
                          passed=margin > 0 and jm > js, detail=f"the grid minimum away from K* exceeds J* by {margin:.3g} (at K = {Kg[i]:.4f}).")

    return recompute


def _lebesgue_lipschitz(ctx: AuditContext) -> Recomputed:
    mrho, k = src.mp_density(ctx, "D2"), float(src.kstar(ctx, "D2").k_star)
    with mpmath.workdps(ctx.mp_dps):
        K = mpmath.mpf(k)
        bs = -1 / K
        f = lambda x: mrho.pdf(x) * x * x / (1 + x * K) ** 2
        hs = [mpmath.mpf(10) ** -j for j in (2, 3, 4)]
        vals = [mpmath.quad(f, [mrho.lo, bs - h]) + mpmath.quad(f, [bs + h, mrho.hi]) for h in hs]
        lim = 2 * mrho.pdf(bs) * bs * bs / K**2
    r = [float(v * h) for v, h in zip(vals, hs)]
    ok = abs(r[-1] / float(lim) - 1) < 0.05
    return Recomputed(value=ok, methods={f"mpmath: h * int_(|b-b_s|>h) |d phi/dK| db, h=1e-{j}": x for j, x in zip((2, 3, 4), r)}
                      | {"mpmath: 2 rho(b_s) b_s^2/K^2": float(lim)},
                      passed=ok, detail="int |d_K phi_K| db over |b - b_s| > h grows like 2 rho(b_s) b_s^2/(K^2 h): no Lebesgue-integrable derivative, hence no Lebesgue Lipschitz constant.")


def _zero_extension(ctx: AuditContext) -> Recomputed:
    methods, c1 = {}, True
    for name in src.DENSITIES:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        with mpmath.workdps(ctx.mp_dps):
            jumps = [float(mrho.pdf(mrho.lo)), float(mrho.pdf(mrho.hi)), float(mrho.dpdf(mrho.lo)), float(mrho.dpdf(mrho.hi))]
        njump = [float(rho.pdf(rho.lo)), float(rho.pdf(rho.hi))]
        methods[f"{name}: jumps of rho, rho' of the zero extension at b_min, b_max (mpmath)"] = str([round(j, 6) for j in jumps])
        methods[f"{name}: rho(b_min), rho(b_max) (numerics)"] = str([round(j, 6) for j in njump])
        c1 &= all(j == 0 for j in jumps)
    return Recomputed(value=c1, methods=methods,
                      detail="Under Assumption 2 rho(b_min) > 0, so the zero extension jumps at b_min: it is not even continuous on R. "
                             "None of D1-D4 extends to a C^1 function (D1, D3 jump; D2, D4 have rho' jumps). Lemma SM1.1 still applies after "
                             "localizing to a neighbourhood of the pole (its proof only uses rho near b_0).")


def _a3_open(ctx: AuditContext) -> Recomputed:
    rho = src.density(ctx, "D2")
    lo, hi = rho.support
    H0 = float(numerics.hessian(rho, float(src.kstar(ctx, "D2").k_star)))
    ratios = {}
    for t in (1e-2, -1e-2, 1e-3, -1e-3):
        pdf = lambda b, t=t: np.maximum(0.0, np.asarray(rho.pdf(b)) + t * np.sin(2 * np.pi * (np.asarray(b) - lo) / (hi - lo)))
        dpdf = lambda b, t=t: np.asarray(rho.dpdf(b)) + t * 2 * np.pi / (hi - lo) * np.cos(2 * np.pi * (np.asarray(b) - lo) / (hi - lo))
        d = numerics.from_callable(pdf, lo, hi, dpdf=dpdf, smoothness=2.0, name=f"D2+{t:g}cos")
        Ht = float(numerics.hessian(d, float(numerics.k_star(d).k_star)))
        ratios[f"(H(rho_t) - H(rho))/t, t = {t:g}"] = (Ht - H0) / t
    vals = list(ratios.values())
    # the same quotient in mpmath (proofs_checks.perturbed_hessian: PV root and eq. hess_Kstar by subtraction) at t = 1e-2
    from proofs_checks.perturbed_hessian import slopes

    ks = src.mp_kstar(ctx, "D2")  # K*, H(K*) of D2 in mpmath (shared with the other claims)
    mp_sl = {t: float(v) for t, v in slopes(src.mp_density(ctx, "D2"), (1e-2,), dps=12, k0=ks.k_star, h0=ks.hessian).items()}
    agree = all(abs(ratios[f"(H(rho_t) - H(rho))/t, t = {t:g}"] - v) <= 1e-6 * abs(v) for t, v in mp_sl.items())
    ok = max(vals) - min(vals) <= 0.1 * max(1.0, max(abs(v) for v in vals)) and agree
    return Recomputed(value=ok, methods=ratios | {"H(K*) of D2": H0} | {f"mpmath: (H(rho_t) - H(rho))/t, t = {t:g}": v for t, v in mp_sl.items()}, passed=ok,
                      detail="Along the C^2 (indeed C^inf) perturbation rho + t sin(2 pi (b - b_min)/(b_max - b_min)) the Hessian at the "
                             "moving K* changes linearly in t with a bounded slope: continuity in the C^2 topology, so {H > 0} is open along it.")


def _newton_zero_samples(ctx: AuditContext) -> Recomputed:
    import inspect

    rho = src.density(ctx, "D2")
    r = numerics.newton_pv(rho, -0.9)
    params = set(inspect.signature(numerics.newton_pv).parameters)
    takes_samples = bool(params & {"stream", "samples", "sample", "data"})
    k_brent = float(src.kstar(ctx, "D2").k_star)  # Brent on the PV gradient: a different root finder
    k_mp = float(src.mp_kstar(ctx, "D2").k_star)  # the mpmath reference root (subtracted PV, Anderson-Bjorck)
    ok = r.converged and not takes_samples and abs(r.iterates[-1] - k_brent) <= 1e-12 and abs(r.iterates[-1] - k_mp) <= 1e-12
    return Recomputed(value=0.0 if not takes_samples else math.nan, methods={"samples drawn by numerics.newton_pv": 0.0 if not takes_samples else math.nan,
                                                                            "Newton K (numerics)": float(r.iterates[-1]), "K* (numerics.k_star, Brent)": k_brent,
                                                                            "K* (mp_reference.k_star, mpmath)": k_mp},
                      passed=ok, detail=f"Newton on the PV equation reads rho only (no sample stream in its signature) and converges in {len(r.iterates) - 1} steps.")


def claims() -> list:
    out = []
    q_prod = r"Iterating \eqref{eq:sys} gives $X_t = a^t X_0 \prod_{\tau=0}^{t-1}(1 + B_\tau K)$"
    q_rec = r"reveals the realized channel gain exactly, via \(B_t = \bigl(X_{t+1}/(aX_t) - 1\bigr)/K\)"
    q_rate = r"\lim_{t\to\infty} \tfrac{1}{t}\log|X_t| \;=\; \log|a| + \mathbb{E}[\log|1+BK|] \qquad \text{a.s.}"
    q_open = r"Under \cref{asm:compact_noise,asm:regularity}, $\mathcal{K}_{\mathrm{stab}}$ is open and $J: \mathcal{K}_{\mathrm{stab}} \to \mathbb{R}$ is continuous"
    for n in src.DENSITIES:
        out += [
            claim(id=f"sec1.1.closed_loop.product_formula.{n}", ref=f"{S11} 'The cost is the closed-loop contraction rate'", section="sec1",
                  statement=f"{n}: X_t = a^t X_0 prod_(tau<t) (1 + B_tau K) for the closed loop X_(t+1) = a (1 + B_t K) X_t.",
                  kind="identity", quote=q_prod, recompute=_product_formula(n)),
            claim(id=f"sec1.1.closed_loop.recovery.{n}", ref=f"{S11} 'What the learner observes'", section="sec1",
                  statement=f"{n}: each transition (X_t, X_(t+1)) with X_t != 0 reveals B_t exactly via B_t = (X_(t+1)/(a X_t) - 1)/K.",
                  kind="identity", quote=q_rec, recompute=_recovery(n)),
            claim(id=f"sec1.1.closed_loop.growth_rate.{n}", ref=f"{S11} (strong law of large numbers)", section="sec1",
                  statement=f"{n}: (1/t) log|X_t| -> log|a| + E log|1 + BK| a.s. (here: the difference has 0 in its 95% interval over seeds, at K = K*, a = 1.3).",
                  kind="rate", paper_value=0.0, quote=q_rate, quote_note="paper_value 0 is the difference (1/t)log|X_t| - (log|a| + J) the display asserts vanishes",
                  recompute=_growth_rate(n)),
            claim(id=f"sec1.2.not_weakly_convex.{n}", ref=f"{S12} 'State of the art and its limits'", section="sec1",
                  statement=f"{n}: J is not weakly convex on K_stab: J'' is unbounded below there (as the pole leaves the support at b_max).",
                  kind="assumption", paper_value="holds", quote=r"and $J$ is not weakly convex on $\mathcal{K}_{\rm stab}$", recompute=_edge_divergence(n)),
            claim(id=f"sec2.2.kstab_open_J_continuous.{n}", ref=S22, section="sec2",
                  statement=f"{n}: K_stab is open and J is continuous on it (K_stab is an open interval (k_lo, 0)).",
                  kind="assumption", paper_value="holds", quote=q_open, recompute=_kstab_open(n)),
        ]
    for n in ("D1", "D2", "D3"):
        out.append(claim(id=f"sec2.2.global_min.{n}", ref=f"{S22} rem 'local vs. global minimum'", section="sec2",
                         statement=f"{n}: K* is the unique global minimizer of J (numerical evidence on canonical densities).",
                         kind="assumption", paper_value="holds",
                         quote=r"Numerical evidence on canonical test densities (uniform, Beta, truncated Gaussian) supports unique global minimality of $K^*$.",
                         recompute=_global_min(n)))
    out += [
        claim(id="sec1.2.subgradient_unbounded_near_kstar", ref=f"{S12} 'State of the art and its limits'", section="sec1",
              statement="The subgradient correspondence of J is unbounded near K*.", kind="assumption", paper_value="holds",
              quote=r"(its subgradient correspondence is unbounded near $K^*$)", recompute=_subgradient_near_kstar),
        claim(id="sec2.3.log_increment", ref=f"{S23} (after prop:non-lebesgue-gradient)", section="sec2",
              statement="The per-step increment log|X_(t+1)/X_t| equals log|a| + log|1 + B_t K| (D2, K = K*, a = 1.3).", kind="identity",
              quote=r"the per-step increment $\log|X_{t+1}/X_t| = \log|a| + \log|1 + B_t K|$ is additive in $\log|X_t|$", recompute=_log_increment),
        claim(id="sec2.3.no_lebesgue_lipschitz", ref=S23, section="sec2",
              statement="dJ/dK admits no Lebesgue-defined Lipschitz constant on a compact set containing K* (D2).", kind="assumption", paper_value="holds",
              quote=r"admits no Lebesgue-defined Lipschitz constant on any compact \(\mathcal{C} \subset \mathcal{K}_{\rm stab}\)", recompute=_lebesgue_lipschitz),
        claim(id="prop:non-lebesgue-gradient.b.zero_extension_C1", ref="prop:non-lebesgue-gradient, proof of (b)", section="sec2",
              statement="rho in C^1(R) (the hypothesis of Lemma SM1.1) is implied by compact support under Assumptions 1-2, rho extended by zero.",
              kind="assumption", paper_value="holds",
              quote=r"this hypothesis is implied by compactness of $\mathrm{supp}(\rho) \subset [b_{\min}, b_{\max}]$ under \cref{asm:compact_noise,asm:regularity}, since $\rho$ extends by zero outside its compact support",
              recompute=_zero_extension),
        claim(id="rem:A3-generic.open", ref="rem:A3-generic", section="sec2",
              statement="H(K*) of eq. hess_Kstar is a continuous functional of rho in the C^2 topology (so {H > 0} is open), checked along a C^2 perturbation of D2.",
              kind="assumption", paper_value="holds",
              quote=r"The closed-form expression \eqref{eq:hess_Kstar} is a continuous functional of $\rho$ in the $C^2$ topology",
              recompute=_a3_open),
        claim(id="tab:complexity.newton_zero_samples", ref="tab:complexity_bounds_matched footnote", section="tab",
              statement="Density-known Newton uses zero new samples.", kind="algorithm", paper_value=0.0,
              quote=r"Density-known Newton uses zero new samples", recompute=_newton_zero_samples),
    ]
    return out
