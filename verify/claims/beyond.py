"""Section 5.1 / section 1.4: first-order against zeroth-order policy gradient (verify.beyond.zeroth_order).

The paper says (section 5.1, and "Comparison with multiplicative-noise LQR" in section 1.4) that the
single-transition first-order oracle gives Õ(1/eta) (Algorithm 1; Algorithm 2: Õ(eta^-(2s+1)/(2s)))
while the zeroth-order two-point finite-difference estimation of the LQR literature "leads to"
Õ(1/eta^2), because "the finite-difference bias (proportional to delta^2) and the Monte Carlo
variance of the difference (proportional to 1/delta^2) ... combine to produce the Õ(1/eta^2) rate".

Claims per density D1-D3 (measured by :func:`verify.beyond.zeroth_order.run_comparison`, one run per
audit, cached in the AuditContext):

* ``sec5.1.<method>.slope.<D>`` (rate): the exponent p of N ~ G^p, N the transitions per run and G
  the achieved E[J(K_hat) - J*], with the log factor of n* divided out (the Õ), 95% bootstrap
  interval over seeds; confirmed when the paper's exponent lies in it;
* ``sec5.1.<method>.guarantee.<D>`` (inequality): E[J(K_hat) - J*]/eta <= 1 on the whole eta grid;

and one exact claim, ``sec5.1.zeroth_order.bias_variance_exponent``: the exponent the paper's own two
ingredients give (sympy and Fraction arithmetic).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import sympy

from verify.model import AuditContext, Claim, Recomputed

__all__ = ["claims", "SLOPE_CLAIMS"]

_REF_51 = "sec5.1 (51-single-transition-closed-form-gradient-oracle); sec1.4 'Comparison with multiplicative-noise LQR'"

#: (method, paper exponent of N in eta, reference, statement) -- the paper_value column is what the paper says
SLOPE_CLAIMS: tuple[tuple[str, float, str, str], ...] = (
    ("first_order", -1.0, "thm:sample-complexity-density-known; " + _REF_51,
     "The first-order (oracle paired-estimator) projected PG, Algorithm 1, needs Õ(1/eta) transitions."),
    ("algorithm2", -1.25, "thm:total-sample-complexity-pl-basin (s = 2: -(2s+1)/(2s))",
     "Algorithm 2 (KDE plug-in pairing, s = 2) needs Õ(eta^-(2s+1)/(2s)) = Õ(eta^-5/4) transitions."),
    ("zeroth_order_literature", -2.0, _REF_51,
     "The zeroth-order two-point PG needs Õ(1/eta^2) transitions (radius r ~ eta^1/2, as the literature prescribes)."),
    ("zeroth_order_c3", -2.0, _REF_51,
     "The zeroth-order two-point PG needs Õ(1/eta^2) transitions -- tested with the radius r ~ eta^1/4 that J's "
     "local C^3 smoothness allows."),
)
GUARANTEE_REFS = {
    "first_order": "thm:sample-complexity-density-known",
    "algorithm2": "thm:total-sample-complexity-pl-basin",
    "zeroth_order_literature": "sec5.1 (zeroth-order rule of numerics.baselines.zeroth_order, literature prescription)",
    "zeroth_order_c3": "sec5.1 (zeroth-order rule of numerics.baselines.zeroth_order, C^3 prescription)",
}
DENSITIES = ("D1", "D2", "D3")


def _comparison(ctx: AuditContext) -> Any:
    from verify.beyond.zeroth_order import cached_comparison

    return cached_comparison(ctx)


def _mp_gaps(ctx: AuditContext, run: Any) -> tuple[np.ndarray, float]:
    """J(K_hat) - J* of ``run``'s outputs by the mpmath reference (mpmath J and K*, one interpolant per density over
    every method's outputs: :func:`verify.experiments.mp_gaps.mp_gaps_of`) and the interpolant's held-out error."""
    from verify.experiments.mp_gaps import mp_gaps_of

    r = _comparison(ctx)
    if run.k_hat is None:
        raise ValueError("the comparison run carries no outputs (k_hat): rerun run_comparison")
    g, hold = ctx.cached(("sec5.1 mp gaps", id(r), run.density),
                         lambda: mp_gaps_of(ctx, run.density, {m: r.run(run.density, m).k_hat for m in r.methods if (run.density, m) in r.runs}))
    return g[run.method], hold


def _mp_slope(ctx: AuditContext, run: Any, judged: float) -> tuple[float, Any]:
    """The claim's exponent 1/b (b: OLS slope of log E[gap] on log N~) from the mpmath gaps, and the disagreement reason."""
    from verify.experiments.mp_gaps import SLOPE_AGREEMENT, disagreement

    g, hold = _mp_gaps(ctx, run)
    b = float(np.polyfit(np.log10(run.n_tilde()), np.log10(g.mean(axis=0)), 1)[0])
    p = 1.0 / b if b != 0.0 else float("nan")
    return p, disagreement(f"{run.method} {run.density} exponent", "exact gap numerics.cost", judged, "mp_reference J", p, SLOPE_AGREEMENT,
                           holdout=hold)


def _fmt_ci(ci: tuple[float, float]) -> str:
    return f"[{ci[0]:.3g}, {ci[1]:.3g}]"


def _slope(method: str, density: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        from verify.beyond.zeroth_order import METHOD_LABELS
        from verify.beyond.zeroth_order_accuracy import guarantee, raw_slope, tilde_slope

        r = _comparison(ctx)
        run = r.run(density, method)
        s = tilde_slope(run, ctx.seed)
        raw = raw_slope(run, ctx.seed)
        g = guarantee(run, ctx.seed)
        p = run.params
        capped = [bool(getattr(q, "radius_capped", False)) for q in p]
        settings = {
            "method": METHOD_LABELS[method],
            "eta grid": [float(e) for e in run.etas],
            "N per run": [int(n) for n in run.samples],
            "N~ (n* frozen at the largest eta)": [float(x) for x in run.n_tilde()],
            "mean gap E[J(K_hat) - J*]": [float(x) for x in run.mean_gap],
            "n_seeds": run.n_seeds,
            "mode": r.settings.mode,
            "fit": "p = 1/b, b = OLS slope of log10 G on log10 N~; percentile bootstrap over seeds",
            "delta (N_delta)": r.settings.delta,
            "K0": "K* + 0.05",
            "note": r.settings.note,
        }
        if method.startswith("zeroth_order"):
            settings["smoothing radius r"] = [float(q.radius) for q in p]
            settings["radius capped at delta/2"] = capped
        if method == "first_order":
            settings["sigma^2 (sup over N_delta of Var psi~)"] = [float(x) for x in run.sigma_sq]
        methods = {
            "measured: N~ vs achieved gap (claim value)": s.slope,
            "measured: raw N vs achieved gap (logs kept)": raw.slope,
            "parameter rule: N~ vs target eta": s.prescribed,
            "parameter rule: raw N vs target eta": raw.prescribed,
        }
        mp_p, bad = _mp_slope(ctx, run, s.slope)
        methods["measured: N~ vs achieved gap, exact gap by mp_reference (mpmath J and K*)"] = mp_p
        detail = (f"{density}, {run.n_seeds} seeds, eta in [{run.etas.min():.3g}, {run.etas.max():.3g}]: exponent "
                  f"{s.slope:.3g} {_fmt_ci(s.ci)} (achieved-gap slope b = {s.gap_slope:.3g} {_fmt_ci(s.gap_slope_ci)}); "
                  f"with logs {raw.slope:.3g} {_fmt_ci(raw.ci)}; the parameter rule gives {s.prescribed:.3g} "
                  f"({raw.prescribed:.3g} with logs); max E[gap]/eta = {float(g.ratio.max()):.3g}.")
        if any(capped):
            detail += f" The radius is capped at delta/2 at {sum(capped)} of {len(capped)} eta (constant-radius regime)."
        rcap: list[bool] = []
        if method == "algorithm2":
            cR = r.settings.alg2_constants[0]
            rcap = [bool(q.R < cR * q.eta ** (1.0 / (2 * q.s)) * (1 - 1e-12)) for q in p]
            settings["pairing radius R"] = [float(q.R) for q in p]
            settings["R capped at tau/2"] = rcap
            if any(rcap):
                detail += (f" R = tau/2 (capped) at {sum(rcap)} of {len(rcap)} eta: there N = O(1/(R eta)) grows like "
                           "1/eta (pre-asymptotic regime of the rule).")
        if method.startswith("zeroth_order") and "first_order" in r.methods:
            fo = r.run(density, "first_order")
            common = [e for e in run.etas if np.any(np.isclose(fo.etas, e, rtol=1e-12))]
            if common:
                e = max(common)
                nz = float(run.samples[np.isclose(run.etas, e, rtol=1e-12)][0])
                n1 = float(fo.samples[np.isclose(fo.etas, e, rtol=1e-12)][0])
                settings[f"N zeroth / N first-order at eta = {e:g}"] = nz / n1
                detail += f" At eta = {e:g}: {nz:.3g} transitions against Algorithm 1's {n1:.3g} ({nz / n1:.3g}x)."
        if bad:  # the independent gaps disagree with numerics': nothing else can be concluded
            return Recomputed(value=s.slope, methods=methods, interval=s.ci if s.informative else None, detail=detail, settings=settings,
                              inconclusive_reason=bad)
        regime = []
        if any(capped):
            regime.append(f"the zeroth-order radius is capped at delta/2 at {sum(capped)} of {len(capped)} eta")
        if method == "algorithm2" and any(rcap):
            regime.append(f"Algorithm 2's R is capped at tau/2 at {sum(rcap)} of {len(rcap)} eta")
        if regime:
            from verify.readings import outside_regime

            return Recomputed(value=s.slope, methods=methods, interval=s.ci if s.informative else None, detail=detail, settings=settings,
                              inconclusive_reason=outside_regime("; ".join(regime)))
        if s.informative and ctx.quick:
            # a quick-mode interval decides only when it separates the exponents the paper contrasts
            # (-1 first-order, -5/4 Algorithm 2, -2 zeroth-order): otherwise the full run may overturn it
            rivals = sorted({pv for _, pv, _, _ in SLOPE_CLAIMS})
            inside = [e for e in rivals if s.ci[0] <= e <= s.ci[1]]
            if len(inside) > 1:
                from verify.readings import QUICK_UNDER_RESOLVED

                return Recomputed(value=s.slope, methods=methods, interval=s.ci, detail=detail, settings=settings,
                                  inconclusive_reason=(f"{QUICK_UNDER_RESOLVED} (the 95% interval {_fmt_ci(s.ci)} contains the exponents "
                                                       + ", ".join(f"{e:g}" for e in inside) + " the paper contrasts)"))
        if not s.informative:
            return Recomputed(value=s.slope, methods=methods, interval=None, detail=detail, settings=settings,
                              inconclusive_reason=(f"at {run.n_seeds} seeds the bootstrap interval of the achieved-gap slope "
                                                   f"{_fmt_ci(s.gap_slope_ci)} contains 0, so N cannot be fitted against the "
                                                   "achieved accuracy at this sample size (run verify --full)"))
        return Recomputed(value=s.slope, methods=methods, interval=s.ci, detail=detail, settings=settings)

    return recompute


def _guarantee(method: str, density: str):
    def recompute(ctx: AuditContext) -> Recomputed:
        from verify.beyond.zeroth_order_accuracy import guarantee

        r = _comparison(ctx)
        run = r.run(density, method)
        g = guarantee(run, ctx.seed)
        w = g.worst
        hi_all = float(g.ci[:, 1].max())
        tail = (run.gaps_tail / run.etas[None, :]).mean(axis=0)
        from verify.experiments.mp_gaps import RATIO_AGREEMENT, disagreement

        gm, hold = _mp_gaps(ctx, run)
        mp = float((gm / run.etas[None, :]).mean(axis=0)[w])
        bad = disagreement("E[gap]/eta at the worst eta", "exact gap numerics.cost", float(g.ratio[w]), "mp_reference J", mp, RATIO_AGREEMENT,
                           relative=True, holdout=hold)
        detail = (f"{density}, {g.n_seeds} seeds: E[J(K_hat) - J*]/eta = "
                  + ", ".join(f"{x:.3g} {_fmt_ci(tuple(c))} at eta = {e:.3g}" for x, c, e in zip(g.ratio, g.ci, g.etas))
                  + f"; tail average of the last half: {', '.join(f'{x:.3g}' for x in tail)}.")
        return Recomputed(value=float(g.ratio[w]), methods={"mean over seeds (worst eta)": float(g.ratio[w]),
                                                            "mean over seeds (worst eta), exact gap by mp_reference (mpmath J and K*)": mp},
                          inconclusive_reason=bad,
                          interval=(float(g.ci[:, 0].max()), hi_all), detail=detail,
                          settings={"eta grid": [float(e) for e in g.etas], "n_seeds": g.n_seeds,
                                    "interval": "(max over eta of the lower 95% bounds, max over eta of the upper bounds)",
                                    "K_hat": "K^(n*), the algorithm's output", "mode": r.settings.mode})

    return recompute


def _bias_variance_exponent(ctx: AuditContext) -> Recomputed:
    """The exponent of N in eta implied by 'finite-difference bias ~ delta^2, variance ~ 1/delta^2'.

    The sentence describes the cited LQR analyses (an L-smooth cost, Gaussian/two-point smoothing):
    there the delta^2 is the *function-value* smoothing bias, L delta^2 <= eta gives delta ~ eta^(1/2)
    and m = V/(c eta delta^2) ~ eta^-2 -- the natural reading, and the rate the paper quotes.  The
    other reading, a *gradient* bias ~ delta^2 (a central difference on a C^3 cost, as the log-growth
    cost is), gives delta ~ eta^(1/4) and m ~ eta^-3/2 (PL-SGD floor beta^2/mu + v/(mu m),
    thm:total-sample-complexity-pl-basin Steps 3-5): reported as a note, not held against the paper.
    """
    eta, C, V, c, L = sympy.symbols("eta C V c L", positive=True)
    delta_grad = (c * eta) ** sympy.Rational(1, 4) / sympy.sqrt(C)
    m_grad = V / (c * eta * delta_grad**2)
    p_grad = sympy.limit(sympy.log(m_grad) / sympy.log(eta), eta, 0)
    delta_val = sympy.sqrt(eta / L)
    m_val = V / (c * eta * delta_val**2)
    p_val = sympy.limit(sympy.log(m_val) / sympy.log(eta), eta, 0)
    return Recomputed(
        value=float(p_val), methods={"sympy (function-value bias ~ delta^2: the cited L-smooth analyses)": str(p_val),
                                     "sympy (gradient bias ~ delta^2: a central difference on a C^3 cost)": str(p_grad)},
        detail=(f"Natural reading (the sentence describes the cited LQR analyses): function-value smoothing bias L delta^2 <= eta "
                f"and Var ~ 1/(m delta^2) give m ~ eta^({p_val}). Note: with the gradient bias of a central difference on a C^3 cost "
                f"(the log-growth cost) ~ delta^2, eta^({p_grad}) would suffice (delta ~ eta^(1/4)); see the measured "
                "sec5.1.zeroth_order_c3.slope.* claims."),
        settings={"readings": "function-value bias (natural) | gradient bias (C^3 central difference)",
                  "PL-SGD floor": "beta^2/(2 mu0) + Var/(2 mu0 m) (thm:total-sample-complexity-pl-basin Steps 3-5)"},
    )


def claims() -> list[Claim]:
    out: list[Claim] = []
    for method, pv, ref, st in SLOPE_CLAIMS:
        for d in DENSITIES:
            out.append(Claim(id=f"sec5.1.{method}.slope.{d}", ref=ref, statement=f"{st} ({d}; N against the achieved accuracy)",
                             kind="rate", section="sec5", paper_value=pv, recompute=_slope(method, d)))
    for method, _, _, _ in SLOPE_CLAIMS:
        for d in DENSITIES:
            out.append(Claim(id=f"sec5.1.{method}.guarantee.{d}", ref=GUARANTEE_REFS[method],
                             statement=f"E[J(K_hat) - J*] <= eta at every eta of the grid ({method}, {d}).",
                             kind="inequality", section="sec5", paper_value=1.0, relation="<=", recompute=_guarantee(method, d)))
    out.append(Claim(id="sec5.1.zeroth_order.bias_variance_exponent", ref=_REF_51,
                     statement=("The finite-difference bias (proportional to delta^2) and the Monte-Carlo variance "
                                "(proportional to 1/delta^2) combine to produce the Õ(1/eta^2) rate."),
                     kind="rate", section="sec5", paper_value=-2.0, recompute=_bias_variance_exponent))
    return out
