"""Claims of section 1.2 (risk-sensitive family) and section 5.6 "Why this regularization".

The paper states two checkable facts about beta^theta (its gradient formula, and beta^theta -> J
as theta -> 0) and argues qualitatively about the three regularizations.  The measured comparison
(:mod:`verify.beyond.regularization`) turns the qualitative statements into claims with evidence.
"""

from __future__ import annotations

import math
from typing import Any

import mpmath

from proofs_checks.references import mp as mpr
from verify.claims import _sources as src
from verify.beyond.regularization import cached_comparison as _comparison
from verify.model import AuditContext, Claim, Recomputed
from verify.tolerances import IDENTITY_RTOL

__all__ = ["claims"]

S12 = "section 1.2 (Position in the risk-sensitive family)"
S56 = "section 5.6 par:why-Cauchy-regularization"
#: gains at which the gradient formula is checked (pole inside and outside the support)
GAINS = (-1.2, -0.9, -0.75, 0.4)
THETAS = (1.0, 0.3, 0.01)


def _mp_beta(rho, K, theta):
    """theta^{-1} log ∫ rho |1+bK|^theta db with mpmath, split at the pole and the kinks (caller's precision)."""
    K = mpmath.mpf(K)
    bs = -1 / K
    pts = sorted(set([rho.lo, rho.hi, *rho.kinks] + ([bs] if rho.lo < bs < rho.hi else [])))
    m = mpmath.quad(lambda b: rho.pdf(b) * abs(1 + b * K) ** theta, pts)
    return mpmath.log(m) / theta


def _gradient_formula(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        from numerics.baselines.regularizations import risk_sensitive_grad

        rho = src.density(ctx, name)
        mrho = src.mp_density(ctx, name)
        worst, rows = 0.0, []
        with mpmath.workdps(max(ctx.mp_dps, 20)):
            for K in GAINS:
                for th in THETAS:
                    ref = float(mpmath.diff(lambda k: _mp_beta(mrho, k, th), mpmath.mpf(K)))
                    val = float(risk_sensitive_grad(rho, K, th))
                    err = abs(val - ref) / max(1.0, abs(ref))
                    worst = max(worst, err)
                    rows.append((K, th, val, ref))
        K, th, val, ref = rows[-1]
        return Recomputed(
            value=worst,
            methods={"numerics: E[|v|^theta b/v]/E[|v|^theta] (power-kernel quadrature)": val,
                     "mpmath.diff of beta^theta (tanh-sinh, split at the pole)": ref},
            passed=worst <= 1e-9,
            detail=f"max relative difference {worst:.2e} over K in {GAINS} x theta in {THETAS} (last row K={K}, theta={th}).",
        )

    return recompute


def _limit_theta0(name: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        mrho = src.mp_density(ctx, name)
        ks = src.kstar(ctx, name)
        K = ks.k_star
        with mpmath.workdps(max(ctx.mp_dps, 30)):
            Km = mpmath.mpf(K)
            bs = -1 / Km
            pts = sorted(set([mrho.lo, mrho.hi, *mrho.kinks, bs]))
            logv = lambda b: mpmath.log(abs(1 + b * Km))
            J = mpmath.quad(lambda b: mrho.pdf(b) * logv(b), pts)
            m2 = mpmath.quad(lambda b: mrho.pdf(b) * logv(b) ** 2, pts)
            half_var = (m2 - J**2) / 2
            ths = [mpmath.mpf(10) ** (-k) for k in (6, 7, 8)]
            ratios = [(_mp_beta(mrho, Km, t) - J) / t for t in ths]
            # Richardson in theta (the ratio is half_var + O(theta))
            lim = ratios[-1] + (ratios[-1] - ratios[-2]) / 9
            err = abs(lim - half_var)
        return Recomputed(
            value=float(lim),
            methods={"mpmath: Richardson limit of (beta^theta - J)/theta": float(lim),
                     "mpmath: Var[log|1+BK*|]/2 (cumulant expansion)": float(half_var)},
            passed=bool(err <= 1e-10 * max(1.0, abs(half_var))) and abs(float(ratios[-1] * ths[-1])) < 1e-7,
            detail=f"beta^theta(K*) - J(K*) = theta Var[log|v|]/2 + O(theta^2): (beta-J)/theta -> {float(lim):.12f}, "
                   f"Var/2 = {float(half_var):.12f}; so beta^theta -> J linearly in theta.",
        )

    return recompute


def _rs_estimation(ctx: AuditContext) -> Recomputed:
    d = _comparison(ctx)
    inf_thetas = [t for t, v in zip(d.theta, d.rs_numerator_var) if not math.isfinite(v)]
    fin = [(t, v) for t, v in zip(d.theta, d.rs_numerator_var) if math.isfinite(v)]
    holds = bool(inf_thetas) and all(t <= 0.5 for t in inf_thetas) and all(t > 0.5 for t, _ in fin)
    # independently: near the pole the integrand of E[(|v|^theta B/v)^2] is rho(b_s) b_s^2 |K|^(2theta-2) |b - b_s|^(2theta-2),
    # so it diverges iff 2 theta - 2 <= -1 (exact rationals); where finite, its value by mpmath at mpmath's K*
    from fractions import Fraction

    diverges = {t: 2 * Fraction(t).limit_denominator(10**6) - 2 <= -1 for t in d.theta}
    md, km = src.mp_density(ctx, d.density), src.mp_kstar(ctx, d.density).k_star
    with mpmath.workdps(15):
        pts = [md.lo, -1 / km, md.hi]
        mpvar = {t: float(mpmath.quad(lambda b: md.pdf(b) * b * b * abs(1 + b * km) ** (2 * t - 2), pts)
                          - mpmath.quad(lambda b: md.pdf(b) * b * abs(1 + b * km) ** t / (1 + b * km), pts) ** 2)
                 for t in d.theta if not diverges[t]}
    holds = holds and all(diverges[t] == (not math.isfinite(v)) for t, v in zip(d.theta, d.rs_numerator_var)) and all(
        math.isfinite(v) and v > 0 for v in mpvar.values())
    return Recomputed(
        value="holds" if holds else "fails",
        methods={f"Var single-sample numerator, theta={t:g}": v for t, v in zip(d.theta, d.rs_numerator_var)}
        | {f"exact rationals: 2 theta - 2 <= -1 (divergent), theta={t:g}": str(v) for t, v in diverges.items()}
        | {f"Var single-sample numerator at mpmath's K* (mpmath), theta={t:g}": v for t, v in mpvar.items()}
        | {f"MC Var ratio estimator (batch {d.rs_batch}), theta={t:g}": v for t, v in zip(d.theta, d.rs_ratio_var)},
        passed=holds,
        detail="The single-sample numerator |v|^theta B/v of the beta^theta gradient has infinite variance at K* for every "
               f"theta <= 1/2 (E ∫ |b - b_sing|^(2theta-2) diverges) and the batch-{d.rs_batch} ratio estimator's variance grows "
               f"from {d.rs_ratio_var[0]:.3g} (theta={d.theta[0]:g}) to {d.rs_ratio_var[-1]:.3g} (theta={d.theta[-1]:g}): "
               "sample-level estimation is indeed harder than for the Cauchy form, whose paired estimator stays at "
               f"{max(d.cauchy_var_paired):.3g}.",
    )


def _mp_envelope(ctx: AuditContext, name: str, K: float, eps: float) -> Any:
    """mpmath: J^M_eps(K) = min_y J(y) + (K - y)^2/(2 eps), the prox y solving J'(y) + (y - K)/eps = 0
    (mpmath.findroot on proofs_checks.references.mp.grad, J by mp.cost)."""
    md = src.mp_density(ctx, name)
    dps = ctx.mp_dps
    with mpmath.workdps(dps):
        k, e = mpmath.mpf(K), mpmath.mpf(eps)
        y = mpmath.findroot(lambda v: mpr.grad(md, v, dps=dps) + (v - k) / e, k, tol=mpmath.mpf(10) ** (4 - dps))
        return mpr.cost(md, y, dps=dps) + (k - y) ** 2 / (2 * e)


def _moreau_no_bias(ctx: AuditContext) -> Recomputed:
    """min_K J^M_eps(K) - J*: the envelope minimized over N_delta by numerics (Brent on its gradient),
    re-evaluated at that minimizer in mpmath (its own prox solve) against the mpmath J*; the envelope
    at K* + 0.03 shows that the minimum is not attained everywhere (the check is not an identity)."""
    d = _comparison(ctx)
    name = d.density
    js = src.mp_kstar(ctx, name).j_star
    with mpmath.workdps(ctx.mp_dps):
        mp_bias = [float(_mp_envelope(ctx, name, k, e) - js) for k, e in zip(d.moreau_kmin, d.moreau_eps)]
        off = float(_mp_envelope(ctx, name, d.k_star + 0.03, d.moreau_eps[-1]) - js)
    worst = max(abs(b) for b in list(d.moreau_bias) + mp_bias)
    tol = IDENTITY_RTOL * max(1.0, abs(d.j_star))
    return Recomputed(
        value=worst,
        methods={"numerics: min J^M_eps - J* (Brent on the envelope gradient, prox by Newton)": max(abs(b) for b in d.moreau_bias),
                 "mpmath: J^M_eps at that minimizer - J* (findroot prox, mp.cost)": max(abs(b) for b in mp_bias),
                 "Cauchy J_eps* - J* at the same eps": d.cauchy_bias[-1]},
        passed=bool(worst <= tol and off > 10 * tol),
        detail=f"The Moreau envelope's minimum over N_delta equals J*: bias {worst:.1e} (numerics and mpmath, eps in {d.moreau_eps}; "
               f"tolerance {tol:.0e}), while at K* + 0.03 the envelope exceeds J* by {off:.3g}; the Cauchy "
               f"bias is {d.cauchy_bias[-1]:.3g} at eps={d.eps[-1]:g} (= C_b eps); but its stochastic gradient needs an inner "
               f"prox solve ({d.moreau_inner} samples per gradient here, per-sample variance "
               f"{d.moreau_var[-1] * d.moreau_inner:.3g} using psi~ inside): no single-sample estimator.",
    )


def _cauchy_variance_uniform(ctx: AuditContext) -> Recomputed:
    d = _comparison(ctx)
    growth = d.cauchy_var_naive[-1] / d.cauchy_var_naive[0]
    flat = max(d.cauchy_var_paired) / min(d.cauchy_var_paired)
    from verify.experiments.variance_reference import naive_variances, paired_variances

    # the same two variances by the independent Arb closed forms at the certified K* (numerics: at K_eps*): the
    # criterion must hold for both
    vn, how = naive_variances(ctx, d.density, d.eps)
    vp, _ = paired_variances(ctx, d.density, d.eps)
    holds_ref = vn[-1] / vn[0] > 10 * (d.eps[0] / d.eps[-1]) ** 0.5 and max(vp) / min(vp) < 2.0
    holds = growth > 10 * (d.eps[0] / d.eps[-1]) ** 0.5 and flat < 2.0 and bool(holds_ref)
    return Recomputed(
        value="holds" if holds else "fails",
        methods={f"Var psi, eps={e:g}": v for e, v in zip(d.eps, d.cauchy_var_naive)}
        | {f"Var psi~, eps={e:g}": v for e, v in zip(d.eps, d.cauchy_var_paired)}
        | {f"Var psi, eps={e:g} ({how})": float(v) for e, v in zip(d.eps, vn)}
        | {f"Var psi~, eps={e:g} (Arb, at the certified K*)": float(v) for e, v in zip(d.eps, vp)},
        passed=holds,
        detail=f"Cauchy form: Var[psi] grows {growth:.3g}x from eps={d.eps[0]:g} to {d.eps[-1]:g} while Var[psi~] stays within a "
               f"factor {flat:.3g}: the parity structure the paper credits to this regularization gives an O(1) estimator.",
    )


def claims() -> list[Claim]:
    out = []
    for name in ("D1", "D2", "D3"):
        out.append(Claim(
            id=f"sec1.2.risk_sensitive.gradient_formula.{name}", ref=S12,
            statement="d beta^theta/dK = E[|1+BK|^theta B/(1+BK)] / E[|1+BK|^theta] for every theta > 0.",
            kind="identity", section="sec1", paper_value="holds", recompute=_gradient_formula(name)))
        out.append(Claim(
            id=f"sec1.2.risk_sensitive.limit_theta0.{name}", ref=S12,
            statement="beta^theta(K) -> J(K) as theta -> 0 (checked at K*, 30 digits, with the rate).",
            kind="identity", section="sec1", paper_value="holds", recompute=_limit_theta0(name)))
    out.append(Claim(
        id="sec5.6.why_regularization.risk_sensitive_estimation", ref=S56,
        statement="The risk-sensitive form complicates sample-level gradient estimation (measured: infinite single-sample "
                  "variance for theta <= 1/2, growing ratio-estimator variance as theta -> 0).",
        kind="inequality", section="sec5", paper_value="holds", recompute=_rs_estimation))
    out.append(Claim(
        id="sec5.6.why_regularization.moreau", ref=S56,
        statement="The Moreau envelope is generic (no bias at the optimum) but has no closed-form single-sample estimator.",
        kind="inequality", section="sec5", paper_value="holds", recompute=_moreau_no_bias))
    out.append(Claim(
        id="sec5.6.why_regularization.cauchy_parity", ref=S56,
        statement="The Cauchy form preserves the parity structure: its paired estimator has O(1) variance as eps -> 0 while "
                  "the naive one diverges.",
        kind="inequality", section="sec5", paper_value="holds", recompute=_cauchy_variance_uniform))
    return out
