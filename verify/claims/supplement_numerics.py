"""Supplement SM5 (quadrature-stability ablation) and SM6 (auxiliary validations): every number.

SM6's kink values g(1-), g(1+), H_4, the central-difference agreement and the basin sweep are
recomputed here; the SM5 ablation, the kink-unaware integrator and the SGD numbers call the
experiments of :mod:`verify.experiments`.
"""

from __future__ import annotations

from functools import partial

import sympy

import numerics
from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.claims._build import grid_hessians, hessian_value, kstar_value, numerics_kstar
from verify.experiments import sgd_rate_claims, sm5_quadrature, sm5_residuals, sm6_auxiliary, variance
from verify.model import FROM_QUOTE, AuditContext, Claim, Recomputed

__all__ = ["claims"]

CD_STEP = 2e-4  # SM6: "central-second-difference of J at K* with step h = 2e-4"
BASIN_GRID = 801  # K-grid on N_delta for the basin sweep (0.0005 spacing at delta = 0.2)
SWEEP = (0.05, 0.25)  # SM6: "We swept delta in [0.05, 0.25]"


def _g_at_kink(side: str):
    """g(b) = 2 b rho(b) + b^2 rho'(b) for D4 at b = 1 from the left/right: numerics vs exact sympy."""

    def recompute(ctx: AuditContext) -> Recomputed:
        rho = src.density(ctx, "D4")
        h = 1e-9
        b = 1.0 - h if side == "left" else 1.0 + h
        num = float(2 * b * rho.pdf(b) + b * b * rho.dpdf(b))
        x = sympy.Symbol("b", positive=True)
        # triangular on [1/2, 3/2], apex 1, height 2 (exact, from the paper's description)
        piece = 4 * (x - sympy.Rational(1, 2)) if side == "left" else 4 * (sympy.Rational(3, 2) - x)
        gs = sympy.limit(2 * x * piece + x ** 2 * sympy.diff(piece, x), x, 1, "-" if side == "left" else "+")
        # mpmath density of proofs_checks as a third, independently coded density
        md = src.mp_density(ctx, "D4")
        bm = 1 - 1e-12 if side == "left" else 1 + 1e-12
        mpv = float(2 * bm * md.pdf(bm) + bm * bm * md.dpdf(bm))
        return Recomputed(value=float(gs), methods={"numerics.channel pdf/dpdf": num, "sympy exact": float(gs), "mp_reference density": mpv},
                          detail=f"rho(1) = 2 and rho'(1{'-' if side == 'left' else '+'}) = {'+4' if side == 'left' else '-4'}, so "
                                 f"g(1{'-' if side == 'left' else '+'}) = 2*1*2 {'+' if side == 'left' else '-'} 4 = {gs}.")

    return recompute


def _central_difference_agreement(ctx: AuditContext) -> Recomputed:
    k, _ = numerics_kstar(ctx, "D4")
    rho = src.density(ctx, "D4")
    cost = numerics.cost
    cd = float((cost(rho, k + CD_STEP) - 2 * cost(rho, k) + cost(rho, k - CD_STEP)) / CD_STEP ** 2)
    md = src.mp_density(ctx, "D4")
    km = src.mp_kstar(ctx, "D4")
    cdm = src.fnum((mpr.cost(md, km.k_star + CD_STEP, dps=ctx.mp_dps) - 2 * km.j_star + mpr.cost(md, km.k_star - CD_STEP, dps=ctx.mp_dps)) / CD_STEP ** 2)
    h = float(numerics.hessian(rho, k))
    hm = src.fnum(km.hessian)
    rel = abs(cd - h) / h
    relm = abs(cdm - hm) / hm
    return Recomputed(value=rel, methods={"numerics.cost central difference vs numerics.hessian": rel,
                                          "mp_reference.cost central difference vs mp_reference.hessian": relm},
                      detail=f"The central second difference of J at K* (h = 2e-4) is {cd:.5g} (mpmath {cdm:.5g}) and agrees with the "
                             f"kink-aware eq. hess_Kstar value {h:.5g} -- which is not the printed H_4 (see sm6.kink.H4).",
                      settings={"step": CD_STEP})


def _basin(delta: float, what: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, Ks, H, Hc = grid_hessians(ctx, "D2", delta, BASIN_GRID)
        md = src.mp_density(ctx, "D2")
        mp_h = lambda K: src.fnum(mpr.hessian(md, float(K), dps=ctx.mp_dps))  # noqa: E731  (mpmath, at numerics' extremal grid points)
        if what == "ratio":
            r, rc = float(H.max() / H.min()), float(Hc.max() / Hc.min())
            rm = mp_h(Ks[H.argmax()]) / mp_h(Ks[H.argmin()])
            return Recomputed(value=r, methods={"numerics.hessian grid": r, "central difference of numerics.grad": rc,
                                                "mp_reference.hessian at the extremal grid points": rm},
                              detail=f"mu0({delta}) = {H.min():.4g}, L0({delta}) = {H.max():.4g}.", settings={"grid": BASIN_GRID, "eps": 0.0})
        m, mc = float(H.min()), float(Hc.min())
        return Recomputed(value=m, methods={"numerics.hessian grid": m, "central difference of numerics.grad": mc,
                                            "mp_reference.hessian at the minimizing grid point": mp_h(Ks[H.argmin()])},
                          detail=f"min d2J/dK2 on |K - K*| <= {delta} is {m:.4g} at K - K* = {float(Ks[H.argmin()] - k):+.3g} "
                                 f"(pole at {-1.0 / float(Ks[H.argmin()]):.4f}).", settings={"grid": BASIN_GRID})

    return recompute


def _ratio_kink(ctx: AuditContext) -> Recomputed:
    """SM6: the kink-unaware value over-estimates the kink-aware H_4 'by a factor close to two'."""
    un = sm6_auxiliary.hook_kink_unaware_hessian(ctx)
    k, _ = numerics_kstar(ctx, "D4")
    h = float(numerics.hessian(src.density(ctx, "D4"), k))
    ha = float(src.arb(ctx, "D4").hessian_mid)
    return Recomputed(value=float(un.value) / h, methods={"numerics H_4": float(un.value) / h, "arb H_4": float(un.value) / ha},
                      detail=f"kink-unaware {float(un.value):.5g} / kink-aware {h:.5g}.")


def claims() -> list[Claim]:
    sm6 = "SM6 'Kink handling for D4'"
    basin = "SM6 'Basin geometry'"
    out = [
        Claim(id="sm6.kink.g_left", ref=f"{sm6}; thm:hessian-decomposition (g = 2b rho + b^2 rho')", statement="For D4, g(1-) = {printed}.",
              kind="value", section="SM6", printed=FROM_QUOTE, recompute=_g_at_kink("left")),
        Claim(id="sm6.kink.g_right", ref=sm6, statement="For D4, g(1+) = {printed}.", kind="value", section="SM6", printed=FROM_QUOTE,
              recompute=_g_at_kink("right")),
        Claim(id="sm6.kink.H4", ref=sm6, statement="With the kink passed as a break-point, H_4 = {printed}.", kind="value", section="SM6",
              printed=FROM_QUOTE, recompute=hessian_value("D4")),
        Claim(id="sm6.kink.kink_unaware", ref=sm6,
              statement="A kink-unaware integrator returns H_4 ~ {printed}.",
              kind="value", section="SM6", printed=FROM_QUOTE,
              recompute=partial(sm6_auxiliary.hook_kink_unaware_hessian, paper_value=None, printed=None)),
        Claim(id="sm6.kink.factor_two", ref=sm6, statement="25.9 over-estimates 12.96 by a factor close to two.", kind="value",
              section="SM6", paper_value=2.0, printed="2", recompute=_ratio_kink),
        Claim(id="sm6.kink.central_difference", ref=sm6, statement="A central second difference of J at K* (h = 2e-4) agrees with the parity-shell (kink-aware) H_4 to 1e-3 relative.",
              kind="inequality", section="SM6", paper_value=FROM_QUOTE, relation="<=", recompute=_central_difference_agreement),
        Claim(id="sm6.basin.kstar.D2", ref=basin, statement="For D2, K* = {printed}.", kind="value", section="SM6",
              printed=FROM_QUOTE, recompute=kstar_value("D2")),
        Claim(id="sm6.basin.tau.D2", ref=basin, statement="For D2, tau(K*) = {printed}.", kind="value", section="SM6",
              printed=FROM_QUOTE, recompute=_tau_kstar),
        Claim(id="sm6.basin.ratio.delta0.05", ref=basin, statement="For D2 the condition number L0/mu0 is {printed} at delta = 0.05.", kind="value",
              section="SM6", printed=FROM_QUOTE, recompute=_basin(0.05, "ratio")),
        Claim(id="sm6.basin.ratio.delta0.20", ref=basin, statement="For D2 the condition number L0/mu0 is {printed} at delta = 0.20.", kind="value",
              section="SM6", printed=FROM_QUOTE, recompute=_basin(0.20, "ratio")),
        Claim(id="sm6.basin.mu0_positive", ref=f"{basin}; lem:uniform-PL-constant", statement="mu0(delta) stays bounded away from zero for every delta in [0.05, 0.25].",
              kind="inequality", section="SM6", paper_value=0.0, relation=">", recompute=_basin(SWEEP[1], "min")),
        Claim(id="sm6.d4.variance_slope", ref="SM6 'Necessity of Assumption 2'",
              statement="For D4 the naive variance slope is {printed}.",
              kind="rate", section="SM6", printed=FROM_QUOTE,
              recompute=partial(variance.hook_naive_slope, density="D4", paper_value=None)),
        Claim(id="sm6.d4.sample_complexity_slope", ref="SM6 'Necessity of Assumption 2'",
              statement="For D4 the density-known N(eta) slope is {printed}.",
              kind="rate", section="SM6", printed=FROM_QUOTE,
              recompute=partial(sgd_rate_claims.hook_sample_complexity_slope, density="D4", paper_value=None)),
        Claim(id="sm6.tail.raw_slope.D2", ref="SM6 'Tail averaging vs. raw iterate'",
              statement="On D2 the raw-iterate gap slope is {printed}.",
              kind="rate", section="SM6", printed=FROM_QUOTE,
              recompute=partial(sgd_rate_claims.hook_gap_slope, density="D2", averaging="raw")),
        Claim(id="sm6.tail.tail_slope.D2", ref="SM6 'Tail averaging vs. raw iterate'",
              statement="On D2 the tail-averaged gap slope is {printed}.",
              kind="rate", section="SM6", printed=FROM_QUOTE,
              recompute=partial(sgd_rate_claims.hook_gap_slope, density="D2", averaging="tail")),
        Claim(id="sm6.tail.factor.D2", ref="SM6 'Tail averaging vs. raw iterate'",
              statement="Tail averaging reduces the gap at fixed n by roughly a factor {printed}.",
              kind="value", section="SM6", printed=FROM_QUOTE, rule="value.monte_carlo",
              recompute=partial(sgd_rate_claims.hook_tail_vs_raw, density="D2", paper_value=None, printed=None)),
        # SM5
        Claim(id="sm5.sweep.quadpack", ref="fig:SM-quadrature(a); SM5 'Pole-sweep error'",
              statement="Black-box QUADPACK: max error over the D2 pole sweep {printed}.",
              kind="value", section="SM5", printed=FROM_QUOTE,
              recompute=partial(sm5_quadrature.hook_quadpack_family, printed=None)),
        Claim(id="sm5.sweep.cutoff", ref="fig:SM-quadrature(a); SM5",
              statement="Symmetric cutoff h = 1e-3: max error over the sweep {printed}.",
              kind="value", section="SM5", printed=FROM_QUOTE,
              recompute=partial(sm5_quadrature.hook_sweep_max_error, scheme="cutoff", paper_value=None)),
        Claim(id="sm5.sweep.parity_shell", ref="fig:SM-quadrature(a); SM5",
              statement="Parity-shell quadrature: max error over the sweep {printed} (machine precision).",
              kind="value", section="SM5", printed=FROM_QUOTE, rule="value.approx",
              recompute=partial(sm5_quadrature.hook_sweep_max_error, scheme="parity_shell", paper_value=None)),
        # "reaching residual 2.6e-14 by iteration 6 and machine-precision floor thereafter": a residual
        # reached, i.e. an upper bound at iteration 6 (a lower residual confirms it)
        Claim(id="sm5.newton.parity_residual", ref="fig:SM-quadrature(b); SM5 'Newton-on-PV'",
              statement="Parity-shell Newton reaches residual {printed} by iteration 6.",
              kind="inequality", section="SM5", printed=FROM_QUOTE, relation="<=",
              recompute=partial(sm5_residuals.hook_newton_residual, scheme="parity_shell")),
        Claim(id="sm5.newton.naive_residual", ref="fig:SM-quadrature(b); SM5",
              statement="Naive black-box Newton: residual fluctuates near {printed} for twelve iterations.",
              kind="value", section="SM5", printed=FROM_QUOTE, rule="value.approx",
              recompute=partial(sm5_residuals.hook_newton_residual, scheme="naive")),
    ]
    return out


def _tau_kstar(ctx: AuditContext) -> Recomputed:
    k, _ = numerics_kstar(ctx, "D2")
    km = src.fnum(src.mp_kstar(ctx, "D2").k_star)
    ka = float(src.arb(ctx, "D2").k_star_mid)
    rho = src.density(ctx, "D2")

    def m(K: float) -> float:
        return min(-1.0 / K - rho.lo, rho.hi + 1.0 / K)

    return Recomputed(value=m(k), methods={"numerics": m(k), "mpmath": m(km), "arb": m(ka)})
