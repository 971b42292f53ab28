"""Section 6 (Numerical validation) and rem:A3-generic: every printed number.

Deterministic numbers (K*, H, the D2 local constants, the assumptions the paper says its test
densities satisfy) are recomputed here from numerics and the independent references;
Monte-Carlo / SGD figures call the experiments of :mod:`verify.experiments` (given the paper's
number where an unstated setting may decide the verdict).
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.smoothness import C2_SHRINK, c2_closed_interval
from verify.claims import _sources as src
from verify.claims._build import grid, grid_hessians, hessian_value, kstar_value, numerics_kstar
from verify.experiments import plugin_rates, sgd_rate_claims, variance
from verify.model import FROM_QUOTE, AuditContext, Claim, Recomputed
from verify.tolerances import printed_half_unit

__all__ = ["claims"]

# Printed numbers are read from each claim's quote in the paper (printed=FROM_QUOTE; verify/data/anchors.toml):
# "{printed}" in a statement is that number.
DELTA_D2 = 0.14  # N_delta = [K* - 0.14, K* + 0.14] (section 6, Setup)
GRID_POINTS = 561  # 0.0005 spacing on N_0.14: the extremes of H sit at the endpoints or are flat maxima
GAP_PRINTED_PERCENT = "0.2"  # "verified against direct quadrature to within 0.2%" (paper's number, in percent)
GAP_TOLERANCE_PAPER = float(GAP_PRINTED_PERCENT) / 100
WARM_START_OFFSET = 0.05  # K0 = K* + 0.05 (fig:sgd-rate caption): the largest |K - K*| a gap is read at
SETUP = "sec. 6 Setup"


# ------------------------------------------------------------------ assumptions
def _assumption(name: str, which: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        rho = src.density(ctx, name)
        rep = rho.assumptions()
        if which == "A1":
            return Recomputed(value=bool(rep.a1), detail=f"Density reports: {rep.detail}.")
        if which == "A2.c2":  # computed from the mpmath pdf (proofs_checks.smoothness), not read from the declared smoothness
            c2 = c2_closed_interval(src.mp_density(ctx, name), dps=max(30, ctx.mp_dps))
            agree = "agrees" if bool(rep.c2) == c2.c2 else "DISAGREES"
            return Recomputed(value=c2.c2, methods={"mpmath: J(h/2)/J(h), finite-difference rho'' jumps (proofs_checks.smoothness)": c2.ratio,
                                                    "numerics.Density declared smoothness": float(rep.smoothness)},
                              detail=f"mpmath pdf on grids of {c2.n} and {2 * c2.n} intervals: the largest jump of the finite-difference rho'' is "
                                     f"{c2.jump_h:.3g} at h and {c2.jump_h2:.3g} at h/2 (near b = {c2.where:.4g}; ratio {c2.ratio:.3g}; C^2 iff it shrinks, "
                                     f"ratio <= {C2_SHRINK}, or vanishes): rho is {'C^2' if c2.c2 else 'NOT C^2'}; the density's declared smoothness "
                                     f"C^{rep.smoothness:g} {agree}.")
        if which == "A2.positive":
            return Recomputed(value=bool(rep.positive_on_closed_interval),
                              detail=f"min rho on [b_min, b_max] = {rep.min_pdf:.3g} at b = {rep.argmin_pdf:.6g} ({rep.detail}).")
        if which == "A3":
            k, how = numerics_kstar(ctx, name)
            h = float(numerics.hessian(rho, k))
            ball = src.arb(ctx, name)
            arb_pos = bool(ball.hessian > 0)
            return Recomputed(value=bool(h > 0 and arb_pos), methods={"numerics.hessian": h, "arb certified H > 0": str(arb_pos)},
                              detail=f"H(K*) = {h:.6g} (numerics), Arb ball certifies H > 0: {arb_pos}.")
        raise ValueError(which)

    return recompute


def _assumption_claims() -> list[Claim]:
    out = []
    stmt = {"A1": "{d} satisfies Assumption 1 (compact support [b_min, b_max] with 0 < b_min < b_max).",
            "A2.c2": "{d} satisfies the C^2 part of Assumption 2 (rho in C^2 on the closed interval).",
            "A2.positive": "{d} satisfies the positivity part of Assumption 2 (rho > 0 on the closed interval [b_min, b_max]).",
            "A3": "{d} satisfies Assumption 3 (Hadamard finite-part Hessian at K* strictly positive)."}
    asm_ref = {"A1": "asm:compact_noise", "A2.c2": "asm:regularity", "A2.positive": "asm:regularity", "A3": "asm:optimum"}
    for d in ("D1", "D2", "D3"):
        for a in ("A1", "A2.c2", "A2.positive", "A3"):
            out.append(Claim(id=f"sec6.setup.assumptions.{d}.{a}", ref=f"{SETUP}: 'D1-D3 satisfy Assumptions 1-3 with rho in C^2'; {asm_ref[a]}",
                             statement=stmt[a].format(d=d), kind="assumption", section="sec6", paper_value="holds",
                             recompute=_assumption(d, a)))
    out.append(Claim(id="sec6.setup.assumptions.D4.A1", ref=f"{SETUP}; asm:compact_noise", statement=stmt["A1"].format(d="D4"),
                     kind="assumption", section="sec6", paper_value="holds", recompute=_assumption("D4", "A1")))
    out.append(Claim(id="sec6.setup.assumptions.D4.A2.c2", ref=f"{SETUP}: 'D4 is C^0 but not C^2'; SM6 'D4 violates Assumption 2'",
                     statement="D4 (triangular, apex 1) is not C^2, so it violates Assumption 2.", kind="assumption", section="sec6",
                     paper_value="fails", recompute=_assumption("D4", "A2.c2")))
    out.append(Claim(id="sec6.setup.assumptions.D4.A3", ref="rem:A3-generic ('all four test densities yield d2J/dK2 > 0'); asm:optimum",
                     statement=stmt["A3"].format(d="D4"), kind="assumption", section="sec6", paper_value="holds",
                     recompute=_assumption("D4", "A3")))
    return out


# ------------------------------------------------------------------ K*, H
def _unique_root(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        mp = src.mp_kstar(ctx, name)
        n_mp = len(mp.roots)
        methods = {"mp_reference roots (24-point sign scan + Anderson-Bjorck)": float(n_mp)}
        n_num = float(len(src.kstar(ctx, name).roots))
        methods["numerics.k_star roots"] = n_num
        return Recomputed(value=float(n_num), methods=methods, passed=bool(n_num == n_mp == 1),
                          detail=f"{int(n_num)} root(s) of dJ/dK in (-1/b_min, -1/b_max) (numerics), {n_mp} (mpmath).")

    return recompute


def _stab(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, name)
        j = float(numerics.cost(src.density(ctx, name), k))
        jm = src.fnum(src.mp_kstar(ctx, name).j_star)
        ja = float(src.arb(ctx, name).j_star_mid)
        return Recomputed(value=j, methods={"numerics.cost": j, "mp_reference": jm, "arb": ja},
                          detail=f"J* = {j:.6g} (mpmath {jm:.6g}, Arb {ja:.6g}).")

    return recompute


def _pole_inside(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, name)
        rho = src.density(ctx, name)
        b = -1.0 / k
        margin = min(b - rho.lo, rho.hi - b)
        mb = -1.0 / src.fnum(src.mp_kstar(ctx, name).k_star)
        return Recomputed(value=margin, methods={"numerics": margin, "mp_reference": min(mb - rho.lo, rho.hi - mb)},
                          detail=f"b_sing(K*) = {b:.6g} in ({rho.lo:g}, {rho.hi:g}).")

    return recompute


def _kstar_claims() -> list[Claim]:
    out: list[Claim] = []
    for d in ("D1", "D2", "D3", "D4"):
        out.append(Claim(id=f"sec6.setup.kstar.{d}", ref=f"{SETUP}; eq:pv_foc", statement=f"The critical point of {d} is K* = {{printed}}.",
                         kind="value", section="sec6", printed=FROM_QUOTE, recompute=kstar_value(d)))
        out.append(Claim(id=f"sec6.setup.kstar_unique.{d}", ref=SETUP, statement=f"K* of {d} is the unique root of dJ/dK in (-1/b_min, -1/b_max).",
                         kind="identity", section="sec6", paper_value=1.0, recompute=_unique_root(d)))
        out.append(Claim(id=f"sec6.setup.hessian.{d}", ref=f"{SETUP}; eq:hess_Kstar", statement=f"The Hadamard finite-part Hessian of {d} at K* is H = {{printed}}.",
                         kind="value", section="sec6", printed=FROM_QUOTE, recompute=hessian_value(d)))
        out.append(Claim(id=f"rem:A3-generic.hessian.{d}", ref="rem:A3-generic", statement=f"Remark A3-generic: d2J/dK2 at K* for {d} is {{printed}}.",
                         kind="value", section="sec2", printed=FROM_QUOTE, recompute=hessian_value(d)))
        out.append(Claim(id=f"def:stab_reg.kstar_stabilizing.{d}", ref="def:stab_reg; sec. 2.2", statement=f"K* of {d} lies in K_stab, i.e. J(K*) < 0.",
                         kind="inequality", section="sec2", paper_value=0.0, relation="<", recompute=_stab(d)))
        out.append(Claim(id=f"lem:strict-cusp-optimum.{d}", ref="lem:strict-cusp-optimum", statement=f"For {d}, b_sing(K*) lies in the open interval (b_min, b_max).",
                         kind="inequality", section="sec2", paper_value=0.0, relation=">", recompute=_pole_inside(d)))
    return out


# ------------------------------------------------------------------ D2 local constants
def _d2_extremes(ctx: AuditContext, delta: float) -> dict[str, float]:
    def compute() -> dict[str, float]:
        _, Ks, H, Hc = grid_hessians(ctx, "D2", delta, GRID_POINTS)
        out = {"mu0": float(H.min()), "L0": float(H.max()), "mu0_cd": float(Hc.min()), "L0_cd": float(Hc.max()),
               "k_mu": float(Ks[H.argmin()]), "k_L": float(Ks[H.argmax()])}
        lc = src.local_constants(ctx, "D2", delta)
        out["mu0_lc"], out["L0_lc"] = float(lc.mu0), float(lc.L0)
        return out

    return ctx.cached(("d2_extremes", delta), compute)


def _d2_const(which: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        e = _d2_extremes(ctx, DELTA_D2)
        key = {"mu0": "mu0", "L0": "L0"}[which]
        at = e["k_mu"] if which == "mu0" else e["k_L"]
        methods = {f"min/max of numerics.hessian on a {GRID_POINTS}-point grid": e[key],
                   "central difference of numerics.grad on the same grid": e[key + "_cd"]}
        if key + "_lc" in e:
            methods["numerics.local_constants"] = e[key + "_lc"]
        # the independent method (issue 11 point 8), in quick mode too: one mpmath Hessian at the extremal point
        methods["mp_reference.hessian at the extremal grid point"] = src.fnum(mpr.hessian(src.mp_density(ctx, "D2"), at, dps=ctx.mp_dps))
        return Recomputed(value=e[key], methods=methods, settings={"eps range": "eps = 0 (SM6 defines mu0(delta), L0(delta) from eq. hess_Kstar)", "grid": GRID_POINTS},
                          detail=f"Attained at K - K* = {at - numerics_kstar(ctx, 'D2')[0]:+.3g}.")

    return recompute


def _tau(kind: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, "D2")
        rho = src.density(ctx, "D2")
        km = src.fnum(src.mp_kstar(ctx, "D2").k_star)

        def margin(K: float) -> float:
            b = -1.0 / K
            return min(b - rho.lo, rho.hi - b)

        if kind == "kstar":
            return Recomputed(value=margin(k), methods={"numerics K*": margin(k), "mpmath K*": margin(km)},
                              detail="tau(K*) = min(b* - b_min, b_max - b*) (SM6 definition).")
        vals = [margin(K) for K in (k - DELTA_D2, k + DELTA_D2)]
        valm = [margin(K) for K in (km - DELTA_D2, km + DELTA_D2)]
        Ks = grid(k, DELTA_D2, GRID_POINTS)
        gm = float(np.min(np.minimum(-1.0 / Ks - rho.lo, rho.hi + 1.0 / Ks)))
        return Recomputed(value=min(vals), methods={"endpoints of N_0.14 (numerics K*)": min(vals), "endpoints (mpmath K*)": min(valm), "grid min": gm},
                          detail=f"lem:uniform-PL-constant(a) needs {{b_sing(K): K in N_0.14}} in [b_min+tau, b_max-tau]; at K = K*+0.14 the pole is at "
                                 f"{-1.0 / (k + DELTA_D2):.4f}, so the largest admissible tau is {min(vals):.4f}, not tau(K*) = {margin(k):.4f}.")

    return recompute


def _cbar(kind: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        k, _ = numerics_kstar(ctx, "D2")
        rho = src.density(ctx, "D2")
        mrho = src.mp_density(ctx, "D2")
        km = src.mp_kstar(ctx, "D2").k_star
        if kind == "kstar":
            v = math.pi * float(rho.pdf(-1.0 / k)) / abs(k)
            vm = float(math.pi * src.fnum(mrho.pdf(-1 / km)) / abs(src.fnum(km)))
            return Recomputed(value=v, methods={"numerics pdf at numerics K*": v, "mp_reference pdf at mpmath K*": vm})
        Ks = grid(k, DELTA_D2, 5601)
        c = math.pi * rho.pdf(-1.0 / Ks) / np.abs(Ks)
        from scipy.optimize import minimize_scalar

        r = minimize_scalar(lambda K: -math.pi * float(rho.pdf(-1.0 / K)) / abs(K), bounds=(k - DELTA_D2, k + DELTA_D2), method="bounded",
                            options={"xatol": 1e-12})
        return Recomputed(value=float(c.max()), methods={"grid max (5601 points)": float(c.max()), "bounded Brent maximization": float(-r.fun)},
                          detail=f"The sup over N_0.14 is attained at K = {float(Ks[c.argmax()]):.4f} (K* = {k:.4f}); the printed 4.96 is the value at K*, "
                                 "i.e. the notation-table / section-6 definition, not the sup that Alg. 1 and Thm 5.1 use.")

    return recompute


#: The paper does not say over which |K - K*| its 0.2% check of J - J* = (H/2)(K - K*)^2 was made.
#: The family of readings: the largest |K - K*| of the gaps it reports, (a) every reported gap, from
#: the warm start K* + 0.05 of fig:sgd-rate (the natural reading: "gaps are reported via" the formula),
#: (b) gaps <= 1e-4 (the last decade of fig:sgd-rate), (c) gaps <= 1e-5 (the smallest reported),
#: with |K - K*| = sqrt(2 g/H) for a gap g.  Chosen without looking at the recomputed errors.
GAP_HALF_UNIT = printed_half_unit(GAP_PRINTED_PERCENT) / 100  # half a unit of the last printed digit of "0.2%"
GAP_READINGS = (("every reported gap (from the warm start K* + 0.05)", None), ("gaps <= 1e-4", 1e-4), ("gaps <= 1e-5", 1e-5))


def _gap_approx(ctx: AuditContext) -> Recomputed:
    """The largest relative error of (H/2)(K - K*)^2 against J(K) - J* over |K - K*| <= r, both sides,
    numerics.cost on 60 offsets and mpmath (mp.cost) at r, for each reading r of :data:`GAP_READINGS`:
    confirmed if the natural reading meets 0.2%, inconclusive if only another does, discrepancy if none."""
    k, _ = numerics_kstar(ctx, "D2")
    rho = src.density(ctx, "D2")
    cost = numerics.cost
    H = float(numerics.hessian(rho, k))
    J = float(cost(rho, k))
    md = src.mp_density(ctx, "D2")
    km = src.mp_kstar(ctx, "D2")
    Hm, Jm = src.fnum(km.hessian), km.j_star

    def worst(r: float) -> tuple[float, float]:
        e = 0.0
        for o in np.geomspace(1e-4, r, 60):
            for sg in (1.0, -1.0):
                g = float(cost(rho, k + sg * o)) - J
                e = max(e, abs(H / 2 * o * o - g) / g)
        em = 0.0
        for sg in (1.0, -1.0):
            gm = src.fnum(mpr.cost(md, km.k_star + sg * r, dps=ctx.mp_dps) - Jm)
            em = max(em, abs(Hm / 2 * r * r - gm) / gm)
        return e, em

    rows = []
    for label, gap in GAP_READINGS:
        r = WARM_START_OFFSET if gap is None else math.sqrt(2 * gap / H)
        rows.append((label, r) + worst(r))
    natural = rows[0]
    # "within 0.2%" read at its printed digit (like every printed number): an error that rounds to 0.2% or less
    meets = [lab for lab, _, e, em in rows if max(e, em) < GAP_TOLERANCE_PAPER + GAP_HALF_UNIT]
    text = "; ".join(f"{lab}: |K - K*| <= {r:.3g}, error {e:.3%} (mpmath {em:.3%})" for lab, r, e, em in rows)
    reason = None
    if natural[0] not in meets and meets:
        reason = (f"the paper does not say over which |K - K*| the 0.2% agreement was checked; the natural reading (every reported gap) "
                  f"gives {natural[2]:.2%}, only the reading(s) {', '.join(meets)} meet 0.2% ({text})")
    return Recomputed(value=max(natural[2], natural[3]), methods={"numerics.cost": natural[2], "mp_reference.cost (mpmath) at |K - K*| = r": natural[3]},
                      settings={"readings": text, "density": "D2", "natural reading": natural[0]},
                      detail=f"Relative error of (H/2)(K-K*)^2 against direct quadrature over |K - K*| <= r, both sides ({text}).",
                      inconclusive_reason=reason)


SGD_EPS = 1e-5  # fig:sgd-rate: eps = 1e-5


def _bias_floor(ctx: AuditContext) -> Recomputed:
    num, mp = [], []
    for d in src.DENSITIES:
        k, _ = numerics_kstar(ctx, d)
        num.append(math.pi * float(src.density(ctx, d).pdf(-1.0 / k)) / abs(k) * SGD_EPS)
        km = src.mp_kstar(ctx, d).k_star
        mp.append(float(math.pi * src.fnum(src.mp_density(ctx, d).pdf(-1 / km)) / abs(src.fnum(km)) * SGD_EPS))
    return Recomputed(value=max(num), methods={"numerics": max(num), "mp_reference": max(mp)},
                      detail="C_b*eps per density: " + ", ".join(f"{d} {v:.2g}" for d, v in zip(src.DENSITIES, num)) + ".")


def _d2_claims() -> list[Claim]:
    ref = f"{SETUP} (D2 on N_delta = [K*-0.14, K*+0.14])"
    return [
        Claim(id="sec6.setup.mu0.D2", ref=f"{ref}; lem:uniform-PL-constant(c)", statement="For D2 on N_0.14, mu0 = min d2J/dK2 = {printed}.",
              kind="value", section="sec6", printed=FROM_QUOTE, recompute=_d2_const("mu0")),
        Claim(id="sec6.setup.L0.D2", ref=f"{ref}; lem:uniform-PL-constant(c)", statement="For D2 on N_0.14, L0 = max d2J/dK2 = {printed}.",
              kind="value", section="sec6", printed=FROM_QUOTE, recompute=_d2_const("L0")),
        Claim(id="sec6.setup.tau.D2", ref=f"{ref}; SM6 tau(K*)", statement="For D2 the pole-to-edge margin tau(K*) = {printed}.",
              kind="value", section="sec6", printed=FROM_QUOTE, recompute=_tau("kstar")),
        Claim(id="sec6.setup.tau_basin.D2", ref=f"{ref}; lem:uniform-PL-constant(a)",
              statement="tau = {printed} is a pole-to-edge margin valid on N_0.14 in the sense of lem:uniform-PL-constant(a).",
              kind="value", section="sec6", printed=FROM_QUOTE, recompute=_tau("basin")),
        Claim(id="sec6.setup.cbar.D2", ref=f"{ref}; prop:properties-J-epsilon(c)", statement="For D2, C_b = pi rho(b_sing(K*))/|K*| = {printed}.",
              kind="value", section="sec6", printed=FROM_QUOTE, recompute=_cbar("kstar")),
        Claim(id="sec6.setup.cbar_sup.D2", ref="sec. 5.2 (C_b := sup over N_delta) vs sec. 6 Setup (C_b at K*); tab:notation",
              statement="With the section-5.2 definition C_b = sup_{N_0.14} pi rho(b_sing(K))/|K|, D2 has C_b = {printed} as printed.",
              kind="value", section="sec6", printed=FROM_QUOTE, recompute=_cbar("sup")),
        Claim(id="sec6.setup.gap_quadratic", ref=SETUP, statement="J(K) - J* = (H/2)(K-K*)^2 agrees with direct quadrature to within 0.2%.",
              kind="inequality", section="sec6", paper_value=GAP_TOLERANCE_PAPER, relation="<=", recompute=_gap_approx),
    ]


# ------------------------------------------------------------------ Monte-Carlo / SGD figures (verify.experiments)
def _figure_claims() -> list[Claim]:
    out: list[Claim] = []
    for d in ("D1", "D2", "D3", "D4"):
        out.append(Claim(id=f"fig:variance.naive_slope.{d}", ref="fig:variance(a); sec. 6 'Variance reduction'; thm:variance-scaling-naive-estimator",
                         statement=f"The empirical slope of log Var[psi] vs log eps for {d} is {{printed}}.",
                         kind="rate", section="sec6", printed=FROM_QUOTE,
                         recompute=partial(variance.hook_naive_slope, density=d, paper_value=None)))
        out.append(Claim(id=f"fig:variance.leading_constant.{d}", ref="sec. 6 'Variance reduction'; eq:variance_scaling",
                         statement=f"For {d}, eps*Var[psi] at eps = 1e-5 agrees with pi rho(b_sing(K*))/(2|K*|^3) to within 0.1%.",
                         kind="inequality", section="sec6", paper_value=FROM_QUOTE, relation="<=",
                         recompute=partial(variance.hook_leading_constant, density=d)))
        out.append(Claim(id=f"fig:variance.paired_plateau.{d}", ref="fig:variance(b); prop:unbiased-variance-psi-tilde(d,e)",
                         statement=f"The paired estimator's variance for {d} saturates to {{printed}} at eps = 1e-5.",
                         kind="value", section="sec6", printed=FROM_QUOTE, rule="value.monte_carlo",
                         recompute=partial(variance.hook_plateau, density=d)))
        out.append(Claim(id=f"fig:sgd-rate.gap_slope.{d}", ref="fig:sgd-rate(a); thm:sample-complexity-density-known",
                         statement=f"The tail-averaged median gap of density-known SGD on {d} decays with last-decade slope {{printed}}.",
                         kind="rate", section="sec6", printed=FROM_QUOTE,
                         recompute=partial(sgd_rate_claims.hook_gap_slope, density=d, averaging="tail")))
    out.append(Claim(id="fig:variance.reduction.D1", ref="fig:variance caption",
                     statement="The variance reduction at eps = 1e-5 is {printed} for D1 (the smallest).",
                     kind="value", section="sec6", printed=FROM_QUOTE, rule="value.monte_carlo",
                     recompute=partial(variance.hook_reduction, density="D1")))
    out.append(Claim(id="fig:variance.reduction.D3", ref="fig:variance caption",
                     statement="The variance reduction at eps = 1e-5 is {printed} for D3 (the largest).",
                     kind="value", section="sec6", printed=FROM_QUOTE, rule="value.monte_carlo",
                     recompute=partial(variance.hook_reduction, density="D3")))
    out.append(Claim(id="fig:sgd-rate.gap_slope.median", ref="fig:sgd-rate(a) caption",
                     statement="The median last-decade gap slope over D1-D4 is {printed}.",
                     kind="rate", section="sec6", printed=FROM_QUOTE,
                     recompute=sgd_rate_claims.hook_gap_slope_median))
    out.append(Claim(id="fig:sgd-rate.sample_complexity.median", ref="fig:sgd-rate(b)",
                     statement="N(eta) = Theta(1/eta) with median slope {printed} over D1-D4.",
                     kind="rate", section="sec6", printed=FROM_QUOTE,
                     recompute=partial(sgd_rate_claims.hook_sample_complexity_slope_median, paper_value=None)))
    out.append(Claim(id="fig:sgd-rate.regularization_bias", ref="sec. 6 'Density-known sample complexity'; prop:properties-J-epsilon(c)",
                     statement="With eps = 1e-5 the regularization bias C_b*eps is ~{printed} (largest over D1-D4).", kind="value", section="sec6",
                     printed=FROM_QUOTE, rule="value.approx", recompute=_bias_floor))
    # fig:plugin
    out.append(Claim(id="fig:plugin.naive_no_improvement", ref="fig:plugin; sec. 6 'Density-unknown rates'",
                     statement="The naive-psi trace does not improve with samples (fitted slope of the gap vs budget >= 0).",
                     kind="inequality", section="sec6", paper_value=0.0, relation=">=",
                     recompute=partial(plugin_rates.hook_plugin_slope, scheme="naive")))
    out.append(Claim(id="fig:plugin.oracle_slope", ref="fig:plugin caption",
                     statement="The oracle paired estimator achieves slope {printed}.",
                     kind="rate", section="sec6", printed=FROM_QUOTE,
                     recompute=partial(plugin_rates.hook_plugin_slope, scheme="oracle")))
    out.append(Claim(id="fig:plugin.alg2_slope", ref="fig:plugin caption; alg:density-unknown-pg",
                     statement="Alg. 2 with the exact scalings achieves last-decade slope {printed}.",
                     kind="rate", section="sec6", printed=FROM_QUOTE,
                     recompute=partial(plugin_rates.hook_plugin_slope, scheme="alg2")))
    out.append(Claim(id="fig:plugin.pns_slope", ref="fig:plugin caption; prop:plug-and-solve-rate",
                     statement="Plug-and-solve achieves slope {printed}.",
                     kind="rate", section="sec6", printed=FROM_QUOTE,
                     recompute=partial(plugin_rates.hook_plugin_slope, scheme="plug_and_solve")))
    out.append(Claim(id="fig:plugin.gap_ratio.min", ref="fig:plugin caption",
                     statement="min over the plotted range of E[J(K^)-J*]/eta is {printed}.",
                     kind="value", section="sec6", printed=FROM_QUOTE, rule="value.monte_carlo",
                     recompute=partial(plugin_rates.hook_gap_ratio, which="min")))
    out.append(Claim(id="fig:plugin.gap_ratio.max", ref="fig:plugin caption",
                     statement="max over the plotted range of E[J(K^)-J*]/eta is {printed} (so E[J-J*] <= eta on eta in [9e-5, 5e-2]).",
                     kind="value", section="sec6", printed=FROM_QUOTE, rule="value.monte_carlo",
                     recompute=partial(plugin_rates.hook_gap_ratio, which="max")))
    out.append(Claim(id="fig:plugin.pns_offset", ref="sec. 6 'Density-unknown rates'",
                     statement="Plug-and-solve sits one decade below the PG trace at any fixed budget.",
                     kind="value", section="sec6", paper_value=10.0, printed="10", rule="value.approx",
                     recompute=partial(plugin_rates.hook_budget_offset, paper_value=10.0, printed="10")))
    return out


def claims() -> list[Claim]:
    return _assumption_claims() + _kstar_claims() + _d2_claims() + _figure_claims()
