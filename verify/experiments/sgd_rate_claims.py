"""The recomputes of the fig:sgd-rate and SM6 "tail averaging" claims from one run of
:func:`verify.experiments.sgd_rate.run_sgd` (shared through the AuditContext cache).

Each ``hook_*`` returns a :class:`~verify.model.Recomputed`: the slope or factor, its 95% bootstrap
interval over seeds, a second method (the exact gap J(K) - J*, or the mean instead of the median),
the settings the paper leaves open, and -- given the paper's number -- an inconclusive reason when
such a setting decides the verdict.

Example
-------
>>> from verify.model import AuditContext
>>> rec = hook_gap_slope(AuditContext(parallel=False), "D2", "tail")     # doctest: +SKIP
>>> rec.interval[0] < rec.value < rec.interval[1]                        # doctest: +SKIP
True
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from verify.experiments.sgd_rate import (
    ETA_DECADES,
    SENSITIVITY_VARIANTS,
    sgd_settings,
    N_ETA,
    STEP_OFFSET,
    SGDResult,
    gap_definition_agreement,
    gap_slope,
    median_over_densities,
    median_slope_by_definition,
    sample_complexity_sensitivity,
    sample_complexity_slope,
    tail_vs_raw_factor,
)

from verify.experiments.mp_gaps import RATIO_AGREEMENT, SLOPE_AGREEMENT, disagreement, mp_gap_at
from verify.experiments.stats import loglog_slope
from verify.model import Recomputed
from verify.readings import ReadingFamily, judge_family, outside_regime, reproduced

__all__ = ["hook_gap_slope", "hook_gap_slope_median", "hook_sample_complexity_slope", "hook_sample_complexity_slope_median",
           "hook_tail_vs_raw", "N_OF_ETA_FAMILY", "AVERAGE_RANGE_FAMILY", "PAPER_FIT_RANGE"]


def _label(agg: str, env: bool, dec: float) -> str:
    return f"{agg}/{'envelope' if env else 'first-passage'}/{dec:g} decades"


#: the open setting "N(eta)" (fig:sgd-rate(b), SM6 D4), shared by every sample-complexity claim
N_OF_ETA_FAMILY = ReadingFamily(
    "the definition of N(eta)", tuple(_label(*v) for v in SENSITIVITY_VARIANTS), _label("median", True, ETA_DECADES),
    "natural: the paper's words -- a 'running-envelope estimator' of the median gap plotted in fig:sgd-rate, over "
    "'two and a half decades of tolerance'; the others take the mean, the first passage, or 2 / 3 decades")
#: the open setting "on average over which n" of SM6's tail-averaging factor
AVERAGE_RANGE_FAMILY = ReadingFamily(
    "the range of n of the tail-averaging factor", ("last decade", "n >= 1e3 (1e2 quick)"), "last decade",
    "natural: the last decade of n, where fig:sgd-rate reads its slopes; the other is the whole run after the transient")
#: the paper's fit range of fig:sgd-rate: the last decade of n <= 1.2e5
PAPER_FIT_RANGE = sgd_settings("full").fit_range


def _regime_reason(r: SGDResult) -> Optional[str]:
    """Quick mode fits another range than the paper's last decade: inconclusive in that mode."""
    fr = tuple(float(v) for v in r.settings.fit_range)
    if fr != tuple(float(v) for v in PAPER_FIT_RANGE):
        return outside_regime(f"{r.settings.mode} mode fits n in [{fr[0]:g}, {fr[1]:g}], the paper's last decade is "
                              f"[{PAPER_FIT_RANGE[0]:g}, {PAPER_FIT_RANGE[1]:g}]; run --full")
    return None


def _mp_gaps(ctx, r: SGDResult, density: str) -> dict:
    """The run's gaps recomputed with the mpmath reference (issue 11 point 8): the exact J(K) - J* (mpmath J and
    K*, :func:`verify.experiments.mp_gaps.mp_gap_at`) and the paper's (H/2)(K - K*)^2 with mpmath's K* and H, of
    the tail-averaged and raw iterates at the checkpoints and of the dense tail path (one interpolant per density)."""
    from verify.experiments import mp_gaps as src  # the cached reference accessors

    def build() -> dict:
        i = r.index(density)
        parts = [r.k_tail[i], r.k_raw[i]] + ([r.tail_dense_k[i]] if r.tail_dense_k is not None else [])
        gaps, ref = mp_gap_at(ctx, density, np.concatenate([p.ravel() for p in parts]))
        km = src.reference_kstar(ctx, density)
        ks, H = float(km.k_star), float(km.hessian)
        out, at = {"ref": ref}, 0
        for key, p in zip(("tail", "raw", "dense"), parts):
            out[key] = gaps[at:at + p.size].reshape(p.shape)
            out[key + "_q"] = H / 2 * (p - ks) ** 2
            at += p.size
        return out

    return ctx.cached(("sgd mp gaps", id(r), density), build)


def _point_slope(r: SGDResult, G: np.ndarray) -> float:
    """The last-decade slope of the median over seeds of the gaps G (n_seeds, n_checkpoints)."""
    return loglog_slope(r.checkpoints, np.median(G, axis=0), r.settings.fit_range).slope


def _mp_slope_check(ctx, r: SGDResult, density: str, averaging: str, judged: float, exact: float) -> tuple[dict, Optional[str]]:
    """The two mpmath slopes of one density and the inconclusive reason when either disagrees with numerics'."""
    mp = _mp_gaps(ctx, r, density)
    q, e = _point_slope(r, mp[averaging + "_q"]), _point_slope(r, mp[averaging])
    methods = {"exact gap J(K)-J* (mp_reference: mpmath J and K*)": e, "quadratic gap (mpmath K*, H)": q}
    reason = (disagreement(f"{density} {averaging} slope", "quadratic gap (numerics K*, H)", judged, "(mpmath K*, H)", q, SLOPE_AGREEMENT)
              or disagreement(f"{density} {averaging} slope", "exact gap numerics.cost", exact, "mp_reference J", e, SLOPE_AGREEMENT,
                              holdout=mp["ref"].holdout_error))
    return methods, reason


def _n_slope(r: SGDResult, G: np.ndarray) -> float:
    """The N(eta) slope (natural reading: median, running envelope, ETA_DECADES) from the dense tail gaps G."""
    from verify.experiments.sgd_rate import _envelope_n

    agg = np.median(G, axis=0)
    env = np.maximum.accumulate(agg[::-1])[::-1]
    etas = float(env[int(np.searchsorted(r.dense, r.settings.n_iter // 2))]) * np.logspace(0.0, ETA_DECADES, N_ETA)
    n = _envelope_n(agg, etas, r.dense, True)
    ok = np.isfinite(n)
    return loglog_slope(etas[ok], n[ok]).slope


def _mp_n_check(ctx, r: SGDResult, density: str, judged: float) -> tuple[dict, Optional[str]]:
    """The N(eta) slope from the mpmath gaps of the same tail path, and the reason when it disagrees."""
    mp = _mp_gaps(ctx, r, density)
    q, e = _n_slope(r, mp["dense_q"]), _n_slope(r, mp["dense"])
    return ({"quadratic gap (mpmath K*, H)": q, "exact gap J(K)-J* (mp_reference: mpmath J and K*)": e},
            disagreement(f"{density} N(eta) slope", "quadratic gap (numerics K*, H)", judged, "(mpmath K*, H)", q, SLOPE_AGREEMENT))


def _settings(r: SGDResult, **more) -> dict:
    st = r.settings
    out = {"mode": st.mode, "n_seeds": st.n_seeds, "n_iter": st.n_iter, "eps": st.eps, "K0": f"K* + {st.warm_start}",
           "step": f"2/(mu0 (n + {STEP_OFFSET}))", "N_delta": f"[K* - {st.delta}, K* + {st.delta}]",
           "mu0 (numerics.local_constants(rho, 0.14).mu0)": {d: float(r.mu0[i]) for i, d in enumerate(r.densities)},
           "fit range (n)": list(st.fit_range), "gap": "(H/2)(K - K*)^2 (paper); exact J(K) - J* as second method",
           "aggregate": "median over seeds", "interval": "95% percentile bootstrap over seeds (median: not smooth, no jackknife)", "note": st.note}
    out.update(more)
    return out


def hook_gap_slope(ctx, density: str, averaging: str):
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "sgd")
    est = gap_slope(r, density, averaging)
    ex = gap_slope(r, density, averaging, gap="exact")
    agree = gap_definition_agreement(r, density)
    mp, bad = _mp_slope_check(ctx, r, density, averaging, est.slope, ex.slope)
    return Recomputed(value=est.slope, interval=est.ci, methods={"quadratic gap (H/2)(K-K*)^2": est.slope, "exact gap J(K)-J* (numerics.cost)": ex.slope, **mp},
                      settings=_settings(r, averaging=averaging), inconclusive_reason=bad or _regime_reason(r),
                      detail=f"{averaging} slope on n in [{est.x_range[0]:g}, {est.x_range[1]:g}]: {est.slope:.3f} [{est.ci[0]:.3f}, {est.ci[1]:.3f}] "
                             f"(exact-gap slope {ex.slope:.3f}); median quadratic vs exact gap differ by <= {agree[averaging]:.2%} for n >= 100 "
                             f"({agree[averaging + '_n1']:.1%} at n = 1, |K - K*| = 0.05).")


def hook_gap_slope_median(ctx):
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "sgd")
    est = median_over_densities(r, "gap")
    per = {d: gap_slope(r, d).slope for d in r.densities}
    per_ex = {d: gap_slope(r, d, gap="exact").slope for d in r.densities}
    checks = {d: _mp_slope_check(ctx, r, d, "tail", per[d], per_ex[d]) for d in r.densities}
    bad = next((why for _, why in checks.values() if why), None)
    mp = {f"median of {k} slopes": float(np.median([m[k] for m, _ in checks.values()])) for k in next(iter(checks.values()))[0]}
    return Recomputed(value=est.value, interval=est.ci,
                      methods={"median of quadratic-gap slopes": est.value, "median of exact-gap slopes": float(np.median(list(per_ex.values()))), **mp},
                      settings=_settings(r), detail="Per density: " + ", ".join(f"{d} {v:.3f}" for d, v in per.items()) + ".",
                      inconclusive_reason=bad or _regime_reason(r))


def hook_sample_complexity_slope(ctx, density: str, paper_value: Optional[float] = None):
    """fig:sgd-rate(b) per density: slope of log N(eta) vs log eta, inconclusive when the (undefined)
    N(eta) decides whether ``paper_value`` lies in the 95% interval."""
    from verify.experiments import cached_run

    r = cached_run(ctx, "sgd")
    est = sample_complexity_slope(r, density)
    sens = sample_complexity_sensitivity(r, density, n_resamples=300 if r.settings.mode == "full" else 100)
    pv = paper_value
    ok = {k: pv is not None and reproduced("rate", pv, Recomputed(value=e.slope, interval=e.ci)) for k, e in sens.items()}
    fam = judge_family(N_OF_ETA_FAMILY, ok, {k: f"{e.slope:.3f} [{e.ci[0]:.3f}, {e.ci[1]:.3f}]" for k, e in sens.items()})
    mean_est = sens["mean/envelope/2.5 decades"]
    mp, bad = _mp_n_check(ctx, r, density, est.slope)
    reason = bad or _regime_reason(r) or fam.reason
    e_lo, e_hi = est.x_range
    return Recomputed(value=est.slope, interval=est.ci,
                      methods={"median gap, running envelope": est.slope, "mean gap, running envelope": mean_est.slope,
                               **{f"median gap, running envelope, {k}": v for k, v in mp.items()}},
                      settings=_settings(r, **{"N(eta)": "min{n: median tail-averaged gap G(m) <= eta for all m >= n} on 2000 log-spaced n",
                                               "eta grid": f"{N_ETA} points, geometric over [{e_lo:.3g}, {e_hi:.3g}] ({ETA_DECADES} decades from G's envelope at n_iter/2)",
                                               "sensitivity": {k: f"{e.slope:.3f} [{e.ci[0]:.3f}, {e.ci[1]:.3f}]" for k, e in sens.items()}}),
                      detail=f"N(eta) slope {est.slope:.3f} [{est.ci[0]:.3f}, {est.ci[1]:.3f}].", inconclusive_reason=reason)


def hook_sample_complexity_slope_median(ctx, paper_value: Optional[float] = None):
    """fig:sgd-rate(b): median over D1-D4 of the N(eta) slopes; the definition of N(eta) is the open setting
    :data:`N_OF_ETA_FAMILY` (a reading other than the natural one gets the natural one's interval widths)."""
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "sgd")
    est = median_over_densities(r, "N")
    per = {d: sample_complexity_slope(r, d, n_resamples=10).slope for d in r.densities}
    mean_med = float(np.median([sample_complexity_slope(r, d, aggregate="mean", n_resamples=10).slope for d in r.densities]))
    variants = median_slope_by_definition(r)
    pv = paper_value
    lo_v, hi_v = min(variants.values()), max(variants.values())
    dlo, dhi = est.value - est.ci[0], est.ci[1] - est.value
    bands = {k: (est.ci if k == N_OF_ETA_FAMILY.natural else (v - dlo, v + dhi)) for k, v in variants.items()}
    ok = {k: pv is not None and reproduced("rate", pv, Recomputed(value=variants[k], interval=b)) for k, b in bands.items()}
    fam = judge_family(N_OF_ETA_FAMILY, ok, {k: f"{v:.3f}" for k, v in variants.items()})
    checks = {d: _mp_n_check(ctx, r, d, _n_slope(r, r.tail_dense[r.index(d)])) for d in r.densities}
    bad = next((why for _, why in checks.values() if why), None)
    mp = {f"median gap envelope, {k}": float(np.median([m[k] for m, _ in checks.values()])) for k in next(iter(checks.values()))[0]}
    reason = bad or _regime_reason(r) or fam.reason
    return Recomputed(value=est.value, interval=est.ci, methods={"median gap envelope": est.value, "mean gap envelope": mean_med, **mp},
                      settings=_settings(r, **{"median slope by N(eta) definition": variants}),
                      detail="Per density: " + ", ".join(f"{d} {v:.3f}" for d, v in per.items())
                             + f". Across N(eta) definitions the median slope ranges over [{lo_v:.3f}, {hi_v:.3f}].",
                      inconclusive_reason=reason)


def hook_tail_vs_raw(ctx, density: str, paper_value: Optional[float] = None, printed: Optional[str] = None):
    """SM6: raw / tail-averaged gap ratio; the range of n is the open setting :data:`AVERAGE_RANGE_FAMILY`
    (``printed``: the paper's digits, for the Monte-Carlo rounding allowance; default repr(paper_value))."""
    from verify.experiments import cached_run

    r = cached_run(ctx, "sgd")
    est = tail_vs_raw_factor(r, density)
    wide = tail_vs_raw_factor(r, density, (1e3 if r.settings.mode == "full" else 1e2, float(r.settings.n_iter)))
    pv = paper_value
    printed = printed if printed is not None else (None if pv is None else repr(pv))
    lab = AVERAGE_RANGE_FAMILY.readings
    recs = {lab[0]: est, lab[1]: wide}
    ok = {k: pv is not None and reproduced("value.monte_carlo", pv, Recomputed(value=e.value, interval=e.ci), printed=printed)
          for k, e in recs.items()}
    fam = judge_family(AVERAGE_RANGE_FAMILY, ok, {k: f"{e.value:.3g} [{e.ci[0]:.3g}, {e.ci[1]:.3g}]" for k, e in recs.items()})
    mp = _mp_gaps(ctx, r, density)
    lo, hi = r.settings.fit_range
    m = (r.checkpoints >= lo * (1 - 1e-9)) & (r.checkpoints <= hi * (1 + 1e-9))

    def factor(raw: np.ndarray, tail: np.ndarray) -> float:  # the statistic of tail_vs_raw_factor on other gaps
        return float(np.exp(np.mean(np.log(np.median(raw[:, m], axis=0) / np.median(tail[:, m], axis=0)))))

    fq, fe = factor(mp["raw_q"], mp["tail_q"]), factor(mp["raw"], mp["tail"])
    bad = disagreement(f"{density} raw/tail factor", "quadratic gap (numerics K*, H)", est.value, "(mpmath K*, H)", fq, RATIO_AGREEMENT, relative=True)
    reason = bad or _regime_reason(r) or fam.reason
    return Recomputed(value=est.value, interval=est.ci, methods={"last decade": est.value, "n >= 1e3 (1e2 quick)": wide.value,
                                                                 "last decade, quadratic gap (mpmath K*, H)": fq,
                                                                 "last decade, exact gap J(K)-J* (mp_reference: mpmath J and K*)": fe},
                      settings=_settings(r, ratio="geometric mean over checkpoints of median raw gap / median tail-averaged gap"),
                      detail=f"raw/tail gap ratio {est.value:.3g} [{est.ci[0]:.3g}, {est.ci[1]:.3g}] (last decade).", inconclusive_reason=reason)
