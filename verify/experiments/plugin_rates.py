r"""fig:plugin: density-unknown rates on D2 (s = 2) on one sample-budget axis (section 6).

Four schemes, each run on ``n_seeds`` independent seeds per target accuracy eta (or sample size):

* ``alg2`` -- Algorithm 2 exactly as section 6 instantiates it (numerics.algorithms.algorithm2):
  R = min(c_R eta^(1/4), tau/2), eps = eta/(4 C_b), n1 = ceil(c_1 eta^(-5/4)), h = c_h sd (log n1/n1)^(1/5),
  N = ceil(2 C_sigma/(mu0 R eta)), n* = ceil((L0/mu0) log(4 Delta_bar/eta)), Delta_bar = L0 delta^2/2,
  (c_R, c_1, c_h, C_sigma) = (0.6, 0.5, 1.0, 1.0) (numerics.algorithms.SECTION6_ALG2_CONSTANTS), output:
  the tail average of the last half of the iterates; budget n1 + n* N.
* ``oracle`` -- the density-known paired psi~ PG (numerics.algorithms.algorithm1: eps = eta/(3 C_b_sup),
  N = ceil(3 sigma^2/(2 mu0 eta)), n* = ceil((L0/mu0) log(3 L0 delta^2/(2 eta))), step 1/L0), with
  sigma^2 = the sup over a 57-point grid of N_delta of the exact Var[psi~] at that eps
  (estimator_moments) -- the literal sigma_star^2 bound (eq. sigma2_bound, ~7e6 on D2) would need
  ~1e9 samples per iteration; budget n* N; output: tail average.
* ``naive`` -- the same PG, same eps, N, n*, with the naive psi (numerics.algorithms.naive_pg).
* ``plug_and_solve`` -- numerics.algorithms.plug_and_solve on n1 samples (the KDE of Algorithm 2's
  bandwidth rule, c_h = 1), for n1 on a geometric grid spanning Algorithm 2's budgets; budget n1.

The paper does not define the oracle's schedule, the seeds, the plug-and-solve sample sizes or how
the offset "one decade below" is measured: the choices are recorded in :class:`PluginSettings`.
Constants: numerics.local_constants(D2, 0.14) (mu0, L0, tau at K*, C_b at K* for Alg. 2 -- the
section-6 values; C_b sup for Alg. 1 as section 5.2 defines it).  Gaps: E[J(K) - J*] (numerics.cost),
mean over seeds, with (H/2)(K - K*)^2 as a second method.

Example
-------
>>> r = run_plugin("quick", seed=0)                     # doctest: +SKIP
>>> r.gap["alg2"].shape == (r.etas.size, r.n_seeds)     # doctest: +SKIP
True
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

import numerics
from numerics.algorithms import SECTION6_ALG2_CONSTANTS, Algorithm2Constants, algorithm1, algorithm2, naive_pg, plug_and_solve
from numerics.estimators import sup_paired_variance
from numerics.streams import DirectStream
from verify.experiments.stats import ScalarEstimate, SlopeEstimate, _bootstrap_ci, jackknife_t_ci, loglog_slope, seed_sequence
from verify.readings import outside_regime

__all__ = ["SCHEMES", "PluginSettings", "PluginResult", "plugin_settings", "run_plugin", "scheme_slope", "gap_ratio",
           "budget_offset", "THEORY_SLOPES"]

EXPERIMENT_KEY = 3
DENSITY = "D2"
S = 2
DELTA = 0.14
WARM = 0.05
SCHEMES = ("naive", "oracle", "alg2", "plug_and_solve")
#: theory slopes of E[gap] vs budget (reference lines): -1 (thm:sample-complexity-density-known),
#: -2s/(2s+1) = -0.8 (thm:total-sample-complexity-pl-basin, prop:plug-and-solve-rate)
THEORY_SLOPES = {"oracle": -1.0, "alg2": -0.8, "plug_and_solve": -0.8}
SIGMA_GRID = 57  # gains of N_delta on which the oracle's sigma^2 = sup Var[psi~] is taken


@dataclass(frozen=True)
class PluginSettings:
    mode: str
    n_seeds: int
    etas: tuple[float, ...]
    pns_n1: tuple[int, ...]
    alg2_constants: tuple[float, float, float, float]
    note: str


def plugin_settings(mode: str) -> PluginSettings:
    """Full: eta = 10 geometric points on [9e-5, 5e-2] (the paper's range), 24 seeds, plug-and-solve n1
    = 9 geometric points on [1e2, 6e5] (Alg. 2's budget at eta = 9e-5 is 2.4e6: the last pns decade is
    left out to keep the run within the time budget).  Quick: eta in {5e-2, 1e-2, 2e-3}, 8 seeds,
    n1 in {1e2, 1e3, 1e4}."""
    if mode == "full":
        return PluginSettings(mode, 24, tuple(float(x) for x in np.geomspace(5e-2, 9e-5, 10)),
                              tuple(int(x) for x in np.round(np.geomspace(1e2, 6e5, 9))), SECTION6_ALG2_CONSTANTS,
                              "full: 24 seeds (the paper does not state the number for fig:plugin)")
    if mode == "quick":
        return PluginSettings(mode, 8, (5e-2, 1e-2, 2e-3), (100, 1000, 10000), SECTION6_ALG2_CONSTANTS,
                              "quick: 8 seeds, 3 eta values, 3 plug-and-solve sizes")
    raise ValueError(f"mode must be 'quick' or 'full', got {mode!r}")


@dataclass(frozen=True)
class PluginResult:
    """budget[scheme] (n_points,), gap[scheme] / gap_quadratic[scheme] / k_hat[scheme] (the gains) (n_points, n_seeds); etas for
    naive/oracle/alg2 (one point per eta), pns_n1 for plug_and_solve; params: per-eta parameter records."""

    settings: PluginSettings
    seed: int
    k_star: float
    j_star: float
    hessian: float
    etas: np.ndarray
    budget: dict[str, np.ndarray]
    gap: dict[str, np.ndarray]
    gap_quadratic: dict[str, np.ndarray]
    params: dict[str, tuple[dict[str, Any], ...]]
    seconds: dict[str, float]
    k_hat: Optional[dict[str, np.ndarray]] = None

    @property
    def n_seeds(self) -> int:
        return int(self.settings.n_seeds)


def run_plugin(mode: str = "quick", seed: int = 0, *, n_seeds: Optional[int] = None, schemes: tuple[str, ...] = SCHEMES,
               vectorized: bool = True) -> PluginResult:
    """Run fig:plugin.  Point j of scheme q uses SeedSequence(seed, spawn_key=(3, q, j)); run i its i-th child.
    ``vectorized=False``: one seed at a time (benchmark only)."""
    st = plugin_settings(mode)
    ns = st.n_seeds if n_seeds is None else int(n_seeds)
    st = PluginSettings(st.mode, ns, st.etas, st.pns_n1, st.alg2_constants, st.note)
    rho = numerics.paper_density(DENSITY)
    c = numerics.local_constants(rho, DELTA)
    kr = numerics.k_star(rho)
    ks, js, H = kr.k_star, kr.j_star, kr.hessian
    k0 = ks + WARM
    etas = np.array(st.etas)
    budget: dict[str, np.ndarray] = {}
    gap: dict[str, np.ndarray] = {}
    gapq: dict[str, np.ndarray] = {}
    khat: dict[str, np.ndarray] = {}
    params: dict[str, tuple[dict[str, Any], ...]] = {}
    secs: dict[str, float] = {}
    cR, c1, ch, Cs = st.alg2_constants
    alg2_setup = Algorithm2Constants(s=S, support=rho.support, delta=DELTA, k_center=ks, c_R=cR, c_1=c1, c_h=ch, C_sigma=Cs,
                                     mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_kstar, tau=c.tau_kstar)

    def runs(q: int, j: int, fn):
        """fn(stream) -> K (n_seeds,); all seeds at once or one at a time."""
        ss = seed_sequence(seed, EXPERIMENT_KEY, q, j)
        if vectorized:
            return fn(DirectStream(rho, ss, n_seeds=ns))
        kids = np.random.SeedSequence(ss.entropy, spawn_key=ss.spawn_key).spawn(ns)
        return np.concatenate([fn(DirectStream(rho, kid, n_seeds=1)) for kid in kids])

    def gaps(K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(numerics.cost(rho, K)) - js, 0.5 * H * (K - ks) ** 2

    for q, name in enumerate(SCHEMES):
        if name not in schemes:
            continue
        t0 = time.perf_counter()
        b_list, g_list, gq_list, p_list, k_list = [], [], [], [], []
        if name in ("naive", "oracle", "alg2"):
            for j, eta in enumerate(etas):
                if name == "alg2":
                    box: dict[str, Any] = {}

                    def fn(stream, eta=eta, box=box):
                        r = algorithm2(float(eta), stream, alg2_setup, k0=k0, record=False)
                        box["p"], box["used"] = r.params, r.samples_used
                        return r.k_tail_average

                    K = runs(q, j, fn)
                    p = box["p"]
                    b_list.append(box["used"])
                    p_list.append({"eta": float(eta), "R": p.R, "eps": p.eps, "n1": p.n1, "N": p.N, "n_star": p.n_star})
                else:
                    eps1 = float(eta) / (3.0 * c.cb_bar_sup)
                    sig = sup_paired_variance(rho, ks, DELTA, eps1, SIGMA_GRID).value
                    box = {}

                    def fn(stream, eta=eta, sig=sig, name=name, box=box):
                        r = algorithm1(rho, float(eta), stream, delta=DELTA, k0=k0, constants=c, sigma_sq=sig,
                                       sigma_sq_source="sup over N_delta of exact Var[psi~]", record=False)
                        box["p"], box["used"] = r.params, r.samples_used
                        if name == "oracle":
                            return r.k_tail_average
                        p = r.params
                        nr = naive_pg(stream, p.eps, k0, p.step, DELTA, ks, p.n_star, p.N, record=False)
                        return nr.k_tail_average

                    K = runs(q, j, fn)
                    p = box["p"]
                    b_list.append(p.total_samples)
                    p_list.append({"eta": float(eta), "eps": p.eps, "N": p.N, "n_star": p.n_star, "sigma_sq": sig})
                g, gq = gaps(K)
                g_list.append(g)
                gq_list.append(gq)
                k_list.append(K)
        else:
            for j, n1 in enumerate(st.pns_n1):
                def fn(stream, n1=n1):
                    x = stream.draw(int(n1))
                    x = x if x.ndim == 2 else x[None, :]
                    return plug_and_solve(x, S, rho.support, k0, search_interval=(ks - DELTA, ks + DELTA), c_h=ch).k_hat

                K = runs(q, j, fn)
                g, gq = gaps(K)
                k_list.append(K)
                b_list.append(int(n1))
                g_list.append(g)
                gq_list.append(gq)
                p_list.append({"n1": int(n1)})
        budget[name] = np.array(b_list, dtype=float)
        gap[name] = np.stack(g_list)
        gapq[name] = np.stack(gq_list)
        khat[name] = np.stack(k_list)
        params[name] = tuple(p_list)
        secs[name] = time.perf_counter() - t0
    return PluginResult(st, int(seed), ks, js, H, etas, budget, gap, gapq, params, secs, khat)


def mp_reference_result(ctx: Any, r: PluginResult) -> tuple[PluginResult, float]:
    """``r`` with its gaps recomputed by the mpmath reference at the same gains (every derived number of
    this module then has an independent twin; :func:`verify.experiments.mp_gaps.mp_gaps_of`), and the
    held-out error of the interpolant."""
    import dataclasses

    from verify.experiments.mp_gaps import mp_gaps_of

    if r.k_hat is None:
        raise ValueError("the plug-in run carries no gains (k_hat): rerun run_plugin")
    g, hold = ctx.cached(("plugin mp gaps", id(r)), lambda: mp_gaps_of(ctx, DENSITY, r.k_hat))
    return dataclasses.replace(r, gap=g), hold


# ------------------------------------------------------------------ derived numbers
def scheme_slope(r: PluginResult, scheme: str, last_decade: bool = False, quadratic: bool = False) -> SlopeEstimate:
    """Slope of log E[gap] (mean over seeds) vs log budget; CI: jackknife t-interval over seeds."""
    if scheme not in r.gap:
        raise ValueError(f"scheme must be one of {tuple(r.gap)}, got {scheme!r}")
    x = r.budget[scheme]
    G = (r.gap_quadratic if quadratic else r.gap)[scheme]
    m = x >= x.max() / 10 * (1 - 1e-9) if last_decade else np.ones(x.size, dtype=bool)
    if m.sum() < 2:
        m = np.zeros(x.size, dtype=bool)
        m[-2:] = True
    xm, Gm = x[m], np.maximum(G[m], 1e-300)
    fit = loglog_slope(xm, Gm.mean(axis=1))
    stat = lambda idx: float(np.polyfit(np.log10(xm), np.log10(Gm[:, idx].mean(axis=1)), 1)[0])  # noqa: E731
    ci = jackknife_t_ci(G.shape[1], stat, fit.slope)  # the slope of a mean: smooth, jackknife t (stats.jackknife_t_ci)
    return SlopeEstimate(fit.slope, ci, fit.x_range, fit.n_points, G.shape[1], "mean")


def gap_ratio(r: PluginResult, which: str, quadratic: bool = False) -> tuple[ScalarEstimate, np.ndarray]:
    """min or max over eta of E[J(K^) - J*]/eta for Alg. 2 (with CI), and the per-eta ratios."""
    if which not in ("min", "max"):
        raise ValueError(f"which must be 'min' or 'max', got {which!r}")
    G = (r.gap_quadratic if quadratic else r.gap)["alg2"] / r.etas[:, None]
    f = np.min if which == "min" else np.max
    value = float(f(G.mean(axis=1)))
    ci = _bootstrap_ci(G.shape[1], lambda idx: float(f(G[:, idx].mean(axis=1))), seed_sequence(r.seed, EXPERIMENT_KEY, 200, which == "max"), 2000)
    return ScalarEstimate(value, ci, G.shape[1]), G.mean(axis=1)


def budget_offset(r: PluginResult, quadratic: bool = False) -> dict[str, float]:
    """How far plug-and-solve sits below Alg. 2: 'budget' = geometric mean over the overlapping gap
    range of budget_alg2(gap)/budget_pns(gap) (log-log interpolation); 'gap' = geometric mean over the
    overlapping budget range of gap_alg2(budget)/gap_pns(budget).  ``quadratic``: with the gap
    (H/2)(K - K*)^2 instead of J(K) - J* (a second method)."""
    G = r.gap_quadratic if quadratic else r.gap
    ba, ga = np.log10(r.budget["alg2"]), np.log10(G["alg2"].mean(axis=1))
    bp, gp = np.log10(r.budget["plug_and_solve"]), np.log10(G["plug_and_solve"].mean(axis=1))
    out = {}
    lo, hi = max(ba.min(), bp.min()), min(ba.max(), bp.max())
    if hi > lo:
        xs = np.linspace(lo, hi, 50)
        out["gap"] = float(10 ** np.mean(np.interp(xs, ba, ga) - np.interp(xs, bp, gp)))
    else:
        out["gap"] = math.nan
    # budget at equal gap: gaps decrease with budget; interpolate budget as a function of gap
    oa, op = np.argsort(ga), np.argsort(gp)
    lo, hi = max(ga.min(), gp.min()), min(ga.max(), gp.max())
    if hi > lo:
        ys = np.linspace(lo, hi, 50)
        out["budget"] = float(10 ** np.mean(np.interp(ys, ga[oa], ba[oa]) - np.interp(ys, gp[op], bp[op])))
    else:
        out["budget"] = math.nan
    return out


# ------------------------------------------------------------------ registry hooks
def regime_reason(r: PluginResult, scheme: Optional[str] = None) -> Optional[str]:
    """Why a fig:plugin claim is measured outside the paper's regime, or None.

    Quick mode runs 3 eta values on [2e-3, 5e-2] instead of the paper's 10 on [9e-5, 5e-2] (another
    range, either for a slope or for a min/max "over the plotted range"); Algorithm 2's last-decade
    slope is asymptotic, so an eta of its fit where R is capped at tau/2 is outside its regime.
    """
    paper = plugin_settings("full").etas
    if len(r.settings.etas) != len(paper) or not np.allclose(r.settings.etas, paper, rtol=1e-12):
        return outside_regime(f"{r.settings.mode} mode runs {len(r.settings.etas)} eta values on [{min(r.settings.etas):.3g}, "
                              f"{max(r.settings.etas):.3g}], the paper {len(paper)} on [{min(paper):.3g}, {max(paper):.3g}]; run --full")
    if scheme == "alg2":
        cR = r.settings.alg2_constants[0]
        x = r.budget["alg2"]
        fit = x >= x.max() / 10 * (1 - 1e-9)
        capped = [bool(p["R"] < cR * p["eta"] ** (1.0 / (2 * S)) * (1 - 1e-12)) for p, f in zip(r.params["alg2"], fit) if f]
        if any(capped):
            return outside_regime(f"R = tau/2 (capped) at {sum(capped)} of {len(capped)} eta of the last-decade fit")
    return None


def _settings(r: PluginResult, **more: Any) -> dict[str, Any]:
    st = r.settings
    out: dict[str, Any] = {"mode": st.mode, "n_seeds": st.n_seeds, "etas": [f"{e:.3g}" for e in st.etas], "plug-and-solve n1": list(st.pns_n1),
                           "(c_R, c_1, c_h, C_sigma)": list(st.alg2_constants), "constants": "numerics.local_constants(D2, 0.14)",
                           "oracle": "Algorithm 1 schedule with sigma^2 = sup_{N_delta} exact Var[psi~] (literal sigma_star^2 infeasible)",
                           "naive": "same eps, N, n*, step as the oracle, with psi", "K reported": "tail average of the last half (PG schemes)",
                           "E[.]": "mean over seeds; slopes: 95% jackknife t-interval over seeds; min/max ratios: percentile bootstrap",
                           "note": st.note}
    out.update(more)
    return out


def hook_plugin_slope(ctx: Any, scheme: str) -> Any:
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "plugin")
    last = scheme == "alg2"
    est = scheme_slope(r, scheme, last_decade=last)
    q = scheme_slope(r, scheme, last_decade=last, quadratic=True)
    whole = scheme_slope(r, scheme, last_decade=False) if last else est
    detail = (f"{scheme}: slope {est.slope:.3f} [{est.ci[0]:.3f}, {est.ci[1]:.3f}] over budgets [{est.x_range[0]:.3g}, {est.x_range[1]:.3g}]"
              + (f"; over the whole range {whole.slope:.3f} [{whole.ci[0]:.3f}, {whole.ci[1]:.3f}]" if last else "")
              + f"; mean gaps {', '.join(f'{g:.2g}' for g in r.gap[scheme].mean(axis=1))}.")
    from verify.experiments.mp_gaps import SLOPE_AGREEMENT, disagreement

    rm, hold = mp_reference_result(ctx, r)
    mp = scheme_slope(rm, scheme, last_decade=last).slope
    reason = (disagreement(f"{scheme} slope", "exact gap numerics.cost", est.slope, "mp_reference J", mp, SLOPE_AGREEMENT, holdout=hold)
              or regime_reason(r, scheme))
    if scheme == "naive":
        detail += (f" The naive schedule (same eps, N, n* as the oracle) is this suite's choice; the gap falls by a factor "
                   f"{r.gap[scheme].mean(axis=1)[0] / r.gap[scheme].mean(axis=1)[-1]:.2g} over the budget range, against "
                   f"{r.gap['oracle'].mean(axis=1)[0] / r.gap['oracle'].mean(axis=1)[-1]:.2g} for the oracle." if "oracle" in r.gap else "")
    return Recomputed(value=est.slope, interval=est.ci, methods={"exact gap J(K)-J*": est.slope, "quadratic gap (H/2)(K-K*)^2": q.slope,
                                                                 "exact gap J(K)-J* (mp_reference: mpmath J and K*)": mp},
                      settings=_settings(r, **{"fit": "last decade of budget" if last else "all points"}), detail=detail,
                      inconclusive_reason=reason)


def hook_gap_ratio(ctx: Any, which: str) -> Any:
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "plugin")
    from verify.experiments.mp_gaps import RATIO_AGREEMENT, disagreement

    est, per = gap_ratio(r, which)
    q, _ = gap_ratio(r, which, quadratic=True)
    rm, hold = mp_reference_result(ctx, r)
    mp = float((np.min if which == "min" else np.max)((rm.gap["alg2"] / rm.etas[:, None]).mean(axis=1)))  # gap_ratio's value, mpmath gaps
    bad = disagreement(f"{which} gap ratio", "exact gap numerics.cost", est.value, "mp_reference J", mp, RATIO_AGREEMENT, relative=True, holdout=hold)
    return Recomputed(value=est.value, interval=est.ci, methods={"exact gap": est.value, "quadratic gap": q.value,
                                                                 "exact gap (mp_reference: mpmath J and K*)": mp}, settings=_settings(r),
                      inconclusive_reason=bad or regime_reason(r), detail="E[J(K^)-J*]/eta per eta: " + ", ".join(f"{e:.2g}: {v:.3f}" for e, v in zip(r.etas, per)) + ".")


def _offset_family():
    from verify.readings import ReadingFamily

    return ReadingFamily("how 'one decade below' is measured", ("gap ratio at equal budget", "budget ratio at equal gap"),
                         "gap ratio at equal budget",
                         "natural: the paper's words 'at any fixed budget' -- the vertical offset of the two traces; the other "
                         "is the horizontal offset (the budget ratio at equal gap)")


#: the open setting of fig:plugin.pns_offset (issue 11, one rule for open settings: :mod:`verify.readings`)
OFFSET_FAMILY = _offset_family()


def hook_budget_offset(ctx: Any, paper_value: Optional[float] = None, printed: Optional[str] = None) -> Any:
    """fig:plugin: plug-and-solve 'one decade below' the PG trace; how the offset is measured is the open
    setting :data:`OFFSET_FAMILY`; each reading has two methods (exact and quadratic gap)."""
    from verify.experiments import cached_run
    from verify.model import Recomputed
    from verify.readings import judge_family, reproduced

    r = cached_run(ctx, "plugin")
    from verify.experiments.mp_gaps import RATIO_AGREEMENT, disagreement

    off, offq = budget_offset(r), budget_offset(r, quadratic=True)
    rm, hold = mp_reference_result(ctx, r)
    offm = budget_offset(rm)
    labels = OFFSET_FAMILY.readings
    per = {labels[0]: (off["gap"], offq["gap"]), labels[1]: (off["budget"], offq["budget"])}
    reason = disagreement("gap ratio at equal budget", "exact gap numerics.cost", off["gap"], "mp_reference J", offm["gap"], RATIO_AGREEMENT,
                          relative=True, holdout=hold) or regime_reason(r)
    if reason is None and paper_value is not None:
        ok = {k: reproduced("value.approx", paper_value, Recomputed(value=v, methods={"exact gap": v, "quadratic gap": vq}),
                            printed=printed or repr(paper_value)) for k, (v, vq) in per.items()}
        reason = judge_family(OFFSET_FAMILY, ok, {k: f"{v:.3g}" for k, (v, _) in per.items()}).reason
    # "sits one decade below the policy-gradient trace at any fixed budget": the vertical offset
    return Recomputed(value=off["gap"], methods={"gap ratio at equal budget (exact gap J - J*)": off["gap"],
                                                 "gap ratio at equal budget (quadratic gap)": offq["gap"],
                                                 "gap ratio at equal budget (exact gap, mp_reference: mpmath J and K*)": offm["gap"]},
                      settings=_settings(r, offset="geometric means over the overlapping range (log-log interpolation)",
                                         **{"offset (natural reading)": OFFSET_FAMILY.natural,
                                            "budget ratio at equal gap (other reading)": off["budget"]}),
                      inconclusive_reason=reason,
                      detail=f"Alg. 2 needs {off['budget']:.3g}x the plug-and-solve budget at equal gap; at equal budget its gap is {off['gap']:.3g}x larger.")
