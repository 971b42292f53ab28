"""Coverage claims of the preliminary phase (section 5.6 'From local basin to compact-subset
initialization', SM2 prop:preliminary-phase-sample-cost-eta, limitation L3).

J_1 = J_eps at eps = 1.  Its Hessian d^2 J_1/dK^2 = int rho b^2 (1 - v^2)/(1 + v^2)^2 db (eq. hess_raw)
is computed by numerics.hessian(rho, K, 1) and by mpmath (:mod:`proofs_checks.preliminary`); argmin J_1
by numerics.algorithms.preliminary.prelim_constants and by an mpmath secant root of dJ_1/dK.
"""

from __future__ import annotations

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from numerics.algorithms.preliminary import prelim_constants, preliminary_phase
from numerics.streams import DirectStream
from proofs_checks import preliminary as ppre
from verify.claims import _sources as src
from verify.claims.coverage_quote import claim
from verify.model import AuditContext, Recomputed

__all__ = ["claims", "K0_START", "D0_VALUES"]

#: the start region of the stochastic runs (inside K_stab, across both channel-edge gains' neighbourhoods)
K0_START = (-1.6, -0.55)
D0_VALUES = (0.2, 0.1, 0.05, 0.02, 0.01)
SM2, S56, L3 = "SM2 prop:preliminary-phase-sample-cost-eta", "section 5.6 par:prelim-phase-pointer", "section 7.2 (L3)"


def _h1(rho, K):
    return np.asarray(numerics.hessian(rho, np.asarray(K, dtype=float), 1.0), dtype=float)


def _k_lo(rho) -> float:
    J = lambda K: float(numerics.cost(rho, K))
    return float(scipy.optimize.brentq(J, -1.0 / rho.lo - 1.0, -1.0 / rho.lo, xtol=1e-13))


def _edges(ctx: AuditContext) -> Recomputed:
    methods, degenerate = {}, []
    for n in src.DENSITIES:
        rho, mrho = src.density(ctx, n), src.mp_density(ctx, n)
        Kg = np.linspace(_k_lo(rho) + 1e-3, -1e-3, 2000)
        hmax = float(_h1(rho, Kg).max())
        for K in (-1.0 / rho.lo, -1.0 / rho.hi):
            h, hm = float(_h1(rho, K)), float(ppre.hessian_j1(mrho, K, dps=ctx.mp_dps))
            methods[f"{n}: H1({K:.4f}) numerics / mpmath / max over K_stab"] = f"{h:.6f} / {hm:.6f} / {hmax:.4f}"
            degenerate.append(abs(h) <= 1e-9 * hmax and abs(hm - h) <= 1e-9)
        z = scipy.optimize.brentq(lambda K: float(_h1(rho, K)), -1.0 / rho.lo - 0.5, -1.0 / rho.lo, xtol=1e-12)
        methods[f"{n}: zero of H1 left of -1/b_min"] = z
    return Recomputed(value=all(degenerate), methods=methods,
                      detail="d^2 J_1/dK^2 is about 0.8-0.9 (near its maximum) at -1/b_max and small but positive (~0.02) at -1/b_min; it "
                             "vanishes at K ~ -2.06..-2.09, left of -1/b_min, and tends to 0 as K -> 0-: it does not degenerate at the channel-edge gains.")


def _convex_away(ctx: AuditContext) -> Recomputed:
    rho, mrho = src.density(ctx, "D1"), src.mp_density(ctx, "D1")
    k_lo = _k_lo(rho)
    K0 = (k_lo + 0.01, -1.0 / rho.lo - 0.1)  # compact, inside K_stab, 0.1 away from -1/b_min (and far from -1/b_max)
    Kg = np.linspace(*K0, 401)
    H = _h1(rho, Kg)
    i = int(np.argmin(H))
    hm = float(ppre.hessian_j1(mrho, float(Kg[i]), dps=ctx.mp_dps))
    return Recomputed(value=float(H[i]), methods={"min H1 on K_0 (numerics)": float(H[i]), "H1 at the argmin (mpmath)": hm, "K_0": str(tuple(round(x, 4) for x in K0))},
                      passed=bool(H[i] > 0 and hm > 0),
                      detail=f"D1, K_0 = [{K0[0]:.4f}, {K0[1]:.4f}] (in K_stab = ({k_lo:.4f}, 0), distance 0.1 from -1/b_min): d^2 J_1/dK^2 < 0 at K = {Kg[i]:.4f}, "
                             "so J_1 is not (strictly) convex on K_0 and no PL constant mu1 > 0 comes from a Hessian bound there.")


def _scaling(which: str):
    """mu1 (min) or L1 (max) of d^2 J_1/dK^2 on K_0(d0) = [-1/b_min + d0, -1/b_max - d0] (SM2's d0): the bounds mu1 >= c d0^2, L1 <= C/d0^2."""

    def recompute(ctx: AuditContext) -> Recomputed:
        methods, ok = {}, True
        for n in src.DENSITIES:
            rho = src.density(ctx, n)
            vals = []
            for d0 in D0_VALUES:
                H = _h1(rho, np.linspace(-1.0 / rho.lo + d0, -1.0 / rho.hi - d0, 801))
                vals.append(float(H.min() if which == "mu1" else H.max()))
            # Omega(d0^2): mu1/d0^2 bounded below as d0 -> 0; O(d0^-2): L1 d0^2 bounded above (here: both ratios monotone the right way)
            r = [v / d0**2 if which == "mu1" else v * d0**2 for v, d0 in zip(vals, D0_VALUES)]
            ok &= all(v > 0 for v in vals) and (all(r[i + 1] >= r[i] for i in range(len(r) - 1)) if which == "mu1" else all(r[i + 1] <= r[i] for i in range(len(r) - 1)))
            methods[f"{n}: {which}(d0) for d0 = {D0_VALUES}"] = str([f"{v:.4f}" for v in vals])
        return Recomputed(value=ok, methods=methods, passed=ok,
                          detail=f"{which} stays bounded {'away from 0' if which == 'mu1' else 'above'} as d0 -> 0, so the bound "
                                 f"{'mu1 = Omega(d0^2)' if which == 'mu1' else 'L1 = O(d0^-2)'} holds (it is not tight: neither constant degenerates).")

    return recompute


def _l3_scaling(ctx: AuditContext) -> Recomputed:
    methods, worst = {}, np.inf
    for n in src.DENSITIES:
        rho = src.density(ctx, n)
        k_lo, d0 = _k_lo(rho), 0.01
        Kg = np.linspace(k_lo + d0, -d0, 2001)
        H = _h1(rho, Kg)
        methods[f"{n}: mu1 = min H1 on [k_lo + 0.01, -0.01]"] = float(H.min())
        # the same Hessian of J_1 at the grid's argmin by the mpmath reference: mu1 <= 0 is concluded only when both say so
        hm = float(ppre.hessian_j1(src.mp_density(ctx, n), float(Kg[int(np.argmin(H))]), dps=15))
        methods[f"{n}: H1 at that argmin (mpmath)"] = hm
        worst = min(worst, max(float(H.min()), hm))
    return Recomputed(value=worst, methods=methods,
                      detail="With L3's d0 = dist(K_0, boundary of K_stab), K_0 = [k_lo + d0, -d0] contains gains where d^2 J_1/dK^2 < 0 "
                             "(left of about -2.06) for every d0 <= 0.01: mu1 <= 0, so mu1 = Omega(d0^2) fails for this d0.")


def _enters(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho = src.density(ctx, name)
        k = float(src.kstar(ctx, name).k_star)
        pc = ctx.cached(("cov.prelim_constants", name), lambda: prelim_constants(rho, K0_START))
        seeds = 4 if ctx.quick else 16
        k0 = np.repeat(np.array(K0_START), seeds // 2)
        r = preliminary_phase(DirectStream(rho, np.random.SeedSequence([ctx.seed, 5601, src.DENSITIES.index(name)]), n_seeds=seeds), k0,
                              target=(k - 0.14, k + 0.14), step=1.0 / pc.L1, batch=32, max_iter=400, record=False)
        # mu1, L1 (the run's step 1/L1) in mpmath: d2J_1/dK2 by mp_reference.hessian at the grid's argmin and argmax
        from proofs_checks.references import mp as mpr

        Kg = np.linspace(K0_START[0], K0_START[1], pc.n_grid)
        H = np.asarray(numerics.hessian(rho, Kg, 1.0))
        md = src.mp_density(ctx, name)
        mu1_mp, L1_mp = (float(mpr.hessian(md, float(Kg[i]), 1, dps=15)) for i in (int(np.argmin(H)), int(np.argmax(H))))
        agree = abs(mu1_mp - pc.mu1) <= 1e-9 * abs(pc.L1) and abs(L1_mp - pc.L1) <= 1e-9 * abs(pc.L1)
        ok = bool(np.all(r.entered)) and agree
        return Recomputed(value=ok, methods={"runs entered / runs": f"{int(r.entered.sum())} / {seeds}", "largest iterations to entry": float(r.iterations.max()),
                                             "mu1, L1 on K_0": f"{pc.mu1:.4f}, {pc.L1:.4f}", "mpmath (mp_reference.hessian, eps = 1): L1 on K_0": L1_mp,
                                             "mpmath (mp_reference.hessian, eps = 1): mu1 on K_0": mu1_mp}, passed=ok,
                          detail=f"{name}: SGD on J_1 (step 1/L1, batch 32) from K0 in {K0_START} enters N_delta = [K* - 0.14, K* + 0.14].")

    return recompute


def _argmin(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho, mrho = src.density(ctx, name), src.mp_density(ctx, name)
        k = float(src.kstar(ctx, name).k_star)
        pc = ctx.cached(("cov.prelim_constants", name), lambda: prelim_constants(rho, K0_START))
        km = float(ppre.argmin_j1(mrho, pc.k1_star, dps=min(ctx.mp_dps, 15)))
        d = abs(pc.k1_star - k)
        return Recomputed(value=d, methods={"|argmin J_1 - K*| (numerics)": d, "|argmin J_1 - K*| (mpmath)": abs(km - k), "argmin J_1 (mpmath)": km},
                          passed=abs(km - pc.k1_star) <= 1e-8, detail=f"{name}: argmin J_1 = {km:.6f}, K* = {k:.6f}.")

    return recompute


def _small_delta(ctx: AuditContext) -> Recomputed:
    rho = src.density(ctx, "D1")
    k = float(src.kstar(ctx, "D1").k_star)
    delta = 0.05
    lc = numerics.local_constants(rho, delta)
    pc = ctx.cached(("cov.prelim_constants", "D1"), lambda: prelim_constants(rho, K0_START))
    K, entered = K0_START[0], False
    for _ in range(150):  # full-batch (N0 -> inf) gradient descent on J_1, step 1/L1: the SGD's mean path
        K -= float(numerics.grad(rho, K, 1.0)) / pc.L1
        entered |= abs(K - k) <= delta
    km = float(ppre.argmin_j1(src.mp_density(ctx, "D1"), K, dps=min(ctx.mp_dps, 15)))
    return Recomputed(value=entered, methods={"final K (numerics GD on J_1)": K, "argmin J_1 (mpmath)": km, "K* - delta": k - delta,
                                              "mu0 of N_0.05 (lem:uniform-PL-constant holds)": float(lc.mu0)},
                      detail=f"D1: N_delta with delta = {delta} is a valid basin (mu0 = {lc.mu0:.3f} > 0), but the descent on J_1 from K0 = {K0_START[0]} "
                             f"converges to argmin J_1 = {km:.4f} < K* - delta = {k - delta:.4f} and never enters N_delta: the phase reaches N_delta "
                             "only when |argmin J_1 - K*| < delta (or from the side that crosses it).")


def _psi1_bounded(ctx: AuditContext) -> Recomputed:
    import sympy

    v = sympy.Symbol("v", real=True)
    crit = sympy.solve(sympy.diff(v / (v**2 + 1), v), v)
    vmax = max(sympy.Abs(v / (v**2 + 1)).subs(v, c) for c in crit)  # sup |v/(v^2+1)| = 1/2
    worst = 0.0
    for n in src.DENSITIES:
        rho = src.density(ctx, n)
        b = np.linspace(rho.lo, rho.hi, 401)[:, None]
        K = np.linspace(_k_lo(rho) + 1e-3, -1e-3, 401)[None, :]
        psi = np.abs(numerics.naive_psi(b, K, 1.0)) / (rho.hi * float(vmax))
        worst = max(worst, float(psi.max()))
    return Recomputed(value=worst, methods={"sympy sup |v/(v^2+1)|": float(vmax), "max |psi(b;K,1)| / (b_max/2) over supp x K_stab (numerics)": worst},
                      passed=bool(vmax == sympy.Rational(1, 2)) and worst <= 1 + 1e-12,
                      detail="|psi(B;K,1)| = |B| |v|/(v^2 + 1) <= b_max/2 for every K: bounded without pairing at eps = 1.")


def claims() -> list:
    q_basin = r"local constants are computed on $\mathcal{N}_\delta = [K^* - 0.14, K^* + 0.14]$"
    out = [
        claim(id="sm2.prelim.hessian_degenerates_at_edges", ref=SM2 + " (proof)", section="SM2", kind="assumption", paper_value="holds",
              statement="The Hessian of J_1 degenerates at the channel-edge gains {-1/b_min, -1/b_max}.",
              quote=r"the Hessian degenerates at the channel-edge gains $\{-1/b_{\min}, -1/b_{\max}\}$", recompute=_edges),
        claim(id="sm2.prelim.convex_away_from_edges.D1", ref=SM2 + " (proof)", section="SM2", kind="inequality", paper_value=0.0, relation=">",
              statement="On any compact K_0 in K_stab bounded away from the channel-edge gains, J_1 is uniformly strictly convex (min d^2 J_1/dK^2 > 0); D1, K_0 = [k_lo + 0.01, -2.1].",
              quote=r"but on any compact subset $\mathcal{K}_0$ bounded away from these gains", quote_note="the sentence goes on: '... yield a uniform PL constant mu1 > 0'",
              recompute=_convex_away),
        claim(id="sm2.prelim.mu1_scaling", ref=SM2 + " (Boundary behavior)", section="SM2", kind="assumption", paper_value="holds",
              statement="mu1 = Omega(d0^2) on K_0 with d0 = dist(K_0, {-1/b_min, -1/b_max}) (D1-D4).",
              quote=r"the Hessian formula \eqref{eq:hess_Kstar} gives $\mu_1 = \Omega(d_0^2)$ and $L_1 = O(d_0^{-2})$ uniformly on $\mathcal{K}_0$",
              recompute=_scaling("mu1")),
        claim(id="sm2.prelim.L1_scaling", ref=S56, section="sec5", kind="assumption", paper_value="holds",
              statement="L1 = O(d0^-2) on K_0 with d0 = dist(K_0, {-1/b_min, -1/b_max}) (D1-D4).",
              quote=r"The local constants $\mu_1, L_1$ depend on $d_0 := \mathrm{dist}(\mathcal{K}_0, \{-1/b_{\min}, -1/b_{\max}\})$ as $\mu_1 = \Omega(d_0^2)$ and $L_1 = O(d_0^{-2})$",
              recompute=_scaling("L1")),
        claim(id="sec7.L3.mu1_scaling", ref=L3, section="sec6", kind="inequality", paper_value=0.0, relation=">",
              statement="With d0 = dist(K_0, boundary of K_stab), mu1 = Omega(d0^2) > 0 (value: min d^2 J_1/dK^2 on K_0 = [k_lo + 0.01, -0.01], D1-D4).",
              quote=r"The dependence of the local constants on $d_0 := \mathrm{dist}(\mathcal{K}_0, \partial\mathcal{K}_{\rm stab})$ is polynomial ($\mu_1 = \Omega(d_0^2)$, $L_1 = O(d_0^{-2})$)",
              recompute=_l3_scaling),
        claim(id="sm2.prelim.enters_small_delta.D1", ref=S56, section="sec5", kind="assumption", paper_value="holds",
              statement="The preliminary phase drives any compact-subset initialization into N_delta (D1, delta = 0.05 from SM6's sweep, K0 = -1.6).",
              quote=r"drives any compact-subset initialization $K^{(0)} \in \mathcal{K}_0 \subset \mathcal{K}_{\rm stab}$ into $\mathcal{N}_\delta$",
              recompute=_small_delta),
    ]
    out.append(claim(id="sm2.prelim.psi1_bounded", ref=SM2 + " (proof)", section="SM2", kind="identity",
                     statement="psi(B; K, 1) is uniformly bounded on K_0 x supp(rho) (|psi| <= b_max/2): no pairing needed at eps = 1.",
                     quote=r"is uniformly bounded on $\mathcal{K}_0 \times \mathrm{supp}(\rho)$ (no parity cancellation needed at $\varepsilon = 1$, since the cusp is absent)",
                     recompute=_psi1_bounded))
    for n in src.DENSITIES:
        out += [
            claim(id=f"sm2.prelim.enters_N_delta.{n}", ref=SM2, section="SM2", kind="assumption", paper_value="holds",
                  statement=f"{n}: mini-batch SGD on J_1 (step 1/L1) enters N_delta (delta = 0.14) from K0 in {K0_START}.",
                  quote=r"Run mini-batch SGD on $J_1$ with mini-batch size $N_0$ and step size $1/L_1$ until the iterate enters $\mathcal{N}_\delta$",
                  recompute=_enters(n)),
            claim(id=f"sm2.prelim.argmin_J1_in_basin.{n}", ref=SM2 + " (proof)", section="SM2", kind="inequality", relation="<",
                  statement=f"{n}: argmin J_1 lies in N_delta: |argmin J_1 - K*| < delta = 0.14 (else SGD on J_1 converges outside N_delta).",
                  quote=q_basin, pick=0, value_from_quote=True, quote_note="delta = 0.14 is section 6's basin; SM2's entry criterion needs argmin J_1 inside it",
                  recompute=_argmin(n)),
        ]
    return out
