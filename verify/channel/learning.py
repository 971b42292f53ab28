"""Learning runs on a channel: Algorithm 1, Algorithm 2 and plug-and-solve (prop:plug-and-solve-rate,
section 5.5) on samples from it, and the guarantee ratio E[J(K_hat) - J*]/eta with its 95% interval
(BCa bootstrap over the independent runs, :func:`verify.experiments.stats.mean_interval`).

Example
-------
>>> from verify.channel.analysis import analyze
>>> from verify.channel.source import build_channel
>>> L = learn(analyze(build_channel("D2"), 5e-2), seeds=3, max_samples=50_000)
>>> sorted(L["algorithm1"]), L["plug_and_solve"]["verdict"].startswith("not judged")
(['final', 'samples_per_run', 'seconds', 'success', 'tail', 'verdict'], True)
"""

from __future__ import annotations

from verify.channel.defaults import DEFAULT_MAX_SAMPLES

import math
import time
from typing import Any, Optional

import numpy as np

from verify.channel.analysis import ChannelReport
from verify.channel.source import KDE_S
from verify.channel.spec import SpecError
from verify.experiments.stats import mean_interval

__all__ = ["DEFAULT_MAX_SAMPLES", "START_RULE", "start_gains", "learn"]



def _gap_row(rho: Any, eta: float, K: np.ndarray, j_star: float, seed: int) -> dict:
    import numerics

    gap = (np.asarray(numerics.cost(rho, np.asarray(K, dtype=float))) - j_star) / eta
    m, lo, hi = mean_interval(gap, seed)
    ci = None if math.isnan(lo) else [lo, hi]
    return {"ratio": m, "ratio_ci95": ci, "k_mean": float(np.mean(K)), "k_sd": float(np.std(K)), "ratio_max": float(np.max(gap))}


def _verdict(row: dict, judged: bool) -> str:
    """'holds' if the 95% interval of E[J(K_hat) - J*]/eta lies at or below 1, 'fails' if above, else
    'inconclusive'; plug-and-solve's rate has no explicit constant, so it is reported, not judged."""
    if not judged:
        return "not judged: prop:plug-and-solve-rate gives a rate without explicit constants"
    ci = row["ratio_ci95"]
    if ci is None:
        return "inconclusive (one run: no interval)"
    if ci[1] <= 1.0:
        return "guarantee E[J(K_hat)-J*] <= eta holds (95% CI <= 1)"
    if ci[0] > 1.0:
        return "GUARANTEE FAILS (95% CI > 1)"
    return "inconclusive (95% CI contains 1)"


#: the learner's documented start (never K*): see :func:`start_gains`
START_RULE = ("K0 = the centre of the stationary interval (-1/b_min, -1/b_max) (it uses the support only); if it lies "
              "outside N_delta, the SM2 preliminary phase (SGD on J_1, step 1/L1, batch 8) from it until each run enters N_delta")
#: batch N0 and iteration cap of the preliminary phase
PRELIM_BATCH, PRELIM_MAX_ITER = 8, 5000


def start_gains(rho: Any, interval: tuple[float, float], seeds: int, seed: int) -> tuple[np.ndarray, dict]:
    """Per-run start gains by :data:`START_RULE` (no K*: only the support, N_delta and samples) and a description."""
    import numerics
    from numerics.algorithms import preliminary_phase
    from numerics.algorithms.preliminary import prelim_constants
    from numerics.streams import DirectStream

    lo_s, hi_s = numerics.stationary_interval(rho)
    kc = 0.5 * (lo_s + hi_s)
    info: dict = {"rule": START_RULE, "k_centre": kc}
    if interval[0] <= kc <= interval[1]:
        info.update(method="centre of the stationary interval (inside N_delta)", k0_mean=kc, prelim_samples=0)
        return np.full(seeds, kc), info
    a, b = min(kc, interval[0]), max(kc, interval[1])
    try:
        pc = prelim_constants(rho, (a, b))
        on_path = min(kc, pc.k1_star) <= interval[1] and max(kc, pc.k1_star) >= interval[0]
        if not on_path:
            raise ValueError(f"the minimizer {pc.k1_star:.4g} of J_1 lies beyond N_delta seen from the centre: SGD on J_1 never enters it")
        st = DirectStream(rho, np.random.SeedSequence([seed, 0]), n_seeds=seeds)
        r = preliminary_phase(st, kc, target=interval, step=1.0 / pc.L1, batch=PRELIM_BATCH, max_iter=PRELIM_MAX_ITER,
                              record=False)
    except ValueError as exc:
        k = float(np.clip(kc, *interval))
        info.update(method=f"centre {kc:.4g} moved to the nearest end of N_delta (preliminary phase unavailable: {' '.join(str(exc).split())})",
                    k0_mean=k, prelim_samples=0)
        return np.full(seeds, k), info
    k0 = np.clip(r.k_entry, *interval)
    info.update(method=f"preliminary phase from the centre {kc:.4g}: {int(np.sum(r.entered))} of {seeds} runs entered N_delta "
                       f"in {float(np.mean(r.iterations)):.3g} iterations on average ({float(np.mean(r.samples_used)):.3g} samples/run)"
                       + ("" if r.entered.all() else "; the others start at their last iterate clipped to N_delta"),
                k0_mean=float(np.mean(k0)), prelim_samples=float(np.mean(r.samples_used)), prelim_step=1.0 / pc.L1)
    return k0, info


def _success(rho: Any, eta: float, K: np.ndarray, j_star: float, found: Optional[np.ndarray] = None) -> dict:
    """Runs with J(K_hat) - J* <= eta; the failures by cause (no root found / gap above eta)."""
    import numerics

    gap = np.asarray(numerics.cost(rho, np.asarray(K, dtype=float))) - j_star
    good = gap <= eta
    fails: dict = {}
    if found is not None:
        fails["no PV root in N_delta (K_hat = the grid gain of smallest |F|)"] = int(np.sum(~found))
        good = good & found
        fails["J(K_hat) - J* > eta"] = int(np.sum(found & (gap > eta)))
    else:
        fails["J(K_hat) - J* > eta"] = int(np.sum(gap > eta))
    return {"succeeded": int(np.sum(good)), "share": float(np.mean(good)), "failures": fails}


def _gap_curves(rho: Any, iterates: Optional[np.ndarray], j_star: float) -> Optional[np.ndarray]:
    import numerics

    if iterates is None:
        return None
    return np.asarray(numerics.cost(rho, np.asarray(iterates, dtype=float))) - j_star


def learn(rep: ChannelReport, *, seed: int = 0, seeds: int = 20, k0: Optional[float] = None,
          max_samples: int = DEFAULT_MAX_SAMPLES, progress: bool = False, curves: bool = False) -> dict:
    """Run Algorithm 1, Algorithm 2 and plug-and-solve on the channel; E[J(K_hat) - J*]/eta with 95% CI.

    Runs are independent: family j in {1, 2, 3} (Alg 1, Alg 2, plug-and-solve) uses
    SeedSequence([seed, j]) spawned into ``seeds`` runs (numerics.streams.DirectStream).  A KDE
    channel's sampler resamples the observed gains (bootstrap).  Start: :data:`START_RULE` (never K*;
    the preliminary phase uses SeedSequence([seed, 0])) unless ``k0`` is given.  ``progress``: a tqdm
    bar over the runs (verify.progress.bar); the runs are executed one by one, each on its own child
    stream, with the numbers of the batched run.  Gaps J(K) - J* by numerics.cost under the channel's density; "final" is the
    algorithm's output K^(n*), "tail" the mean of the last half of the iterates (what section 6 reports).
    """
    from numerics.algorithms import Algorithm2Constants, algorithm1, algorithm2, nbhd, plug_and_solve
    from numerics.streams import DirectStream

    from verify.progress import bar

    rho, ks, c, d, eta = rep.channel.density, rep.k_star, rep.constants, rep.delta.delta, rep.eta
    interval = nbhd(ks.k_star, d)  # N_delta: the algorithms' projection set, an input of Algorithms 1 and 2
    pbar = bar(total=1 + 3 * seeds, desc="verify channel --learn", unit="run", enabled=progress)
    pbar.set_postfix_str("start", refresh=True)
    if k0 is None:
        K0, start = start_gains(rho, interval, seeds, seed)
    else:
        if not interval[0] <= float(k0) <= interval[1]:
            raise SpecError(f"expected --k0 inside N_delta = [{interval[0]:.6g}, {interval[1]:.6g}], got {k0}")
        K0, start = np.full(seeds, float(k0)), {"rule": f"K0 = {float(k0):.6g} given by --k0", "k0_mean": float(k0), "prelim_samples": 0}
    pbar.update(1)
    out: dict = {"seed": seed, "seeds": seeds, "k0": float(np.mean(K0)), "start": start, "samples": "bootstrap resampling of the observed gains"
                 if rep.channel.gains is not None else "i.i.d. draws from the channel density (DirectStream)"}
    js = float(ks.j_star)
    cur: dict = {}

    def runs(family: int, label: str, one: Any) -> list:
        """one(stream, k0) for each run r: stream r of SeedSequence([seed, family]).spawn(seeds) (what a batched
        DirectStream(..., n_seeds=seeds) gives run r), so the numbers do not depend on running them one by one."""
        res = []
        for r, (child, k) in enumerate(zip(np.random.SeedSequence([seed, family]).spawn(seeds), K0)):
            pbar.set_postfix_str(f"{label} {r + 1}/{seeds}", refresh=False)
            res.append(one(DirectStream(rho, child), float(k)))
            pbar.update(1)
        return res

    def cat(res: list, name: str) -> np.ndarray:
        return np.concatenate([np.atleast_1d(getattr(r, name)) for r in res])

    def curves_of(res: list) -> Optional[np.ndarray]:
        return _gap_curves(rho, np.vstack([r.iterates for r in res]), js) if curves else None

    t = time.perf_counter()
    if rep.alg1.get("available"):
        try:
            r1 = runs(1, "Algorithm 1", lambda st, k: algorithm1(rho, eta, st, delta=d, k0=k, constants=c, sigma_sq=rep.alg1["sigma_sq"],
                                                                 sigma_sq_source=rep.alg1["sigma_sq_source"], max_samples=max_samples,
                                                                 record=curves))
            cur["algorithm1"] = curves_of(r1)
            kh = cat(r1, "k_hat")
            out["algorithm1"] = {"final": _gap_row(rho, eta, kh, js, seed + 11), "tail": _gap_row(rho, eta, cat(r1, "k_tail_average"), js, seed + 12),
                                 "samples_per_run": int(r1[0].samples_used), "seconds": time.perf_counter() - t,
                                 "success": _success(rho, eta, kh, js)}
            out["algorithm1"]["verdict"] = _verdict(out["algorithm1"]["final"], True)
        except ValueError as exc:
            out["algorithm1"] = {"skipped": " ".join(str(exc).split())}
    else:
        out["algorithm1"] = {"skipped": rep.alg1.get("reason", "parameters unavailable")}
    pbar.n = 1 + seeds
    if rep.alg2.get("available"):
        a2 = rep.alg2
        t = time.perf_counter()
        try:
            alg2_setup = Algorithm2Constants(s=KDE_S, support=rho.support, delta=d, k_center=ks.k_star, c_R=a2["c_R"], c_1=a2["c_1"],
                                             c_h=a2["c_h"], C_sigma=a2["C_sigma"], mu0=c.mu0, L0=c.L0, cb_bar=a2["cb_bar"], tau=a2["tau"])
            r2 = runs(2, "Algorithm 2", lambda st, k: algorithm2(eta, st, alg2_setup, k0=k, max_samples=max_samples, record=curves))
            cur["algorithm2"] = curves_of(r2)
            kh = cat(r2, "k_hat")
            out["algorithm2"] = {"final": _gap_row(rho, eta, kh, js, seed + 21), "tail": _gap_row(rho, eta, cat(r2, "k_tail_average"), js, seed + 22),
                                 "samples_per_run": int(r2[0].samples_used), "h_mean": float(np.mean(cat(r2, "h"))),
                                 "seconds": time.perf_counter() - t, "success": _success(rho, eta, kh, js)}
            out["algorithm2"]["verdict"] = _verdict(out["algorithm2"]["final"], True)
        except ValueError as exc:
            out["algorithm2"] = {"skipped": " ".join(str(exc).split())}
        pbar.n = 1 + 2 * seeds
        t = time.perf_counter()
        try:
            n1 = int(a2["n1"])
            r3 = runs(3, "plug-and-solve", lambda st, k: plug_and_solve(st.draw(n1), KDE_S, rho.support, k, search_interval=interval,
                                                                        c_h=a2["c_h"]))
            kh, found = cat(r3, "k_hat"), cat(r3, "found")
            out["plug_and_solve"] = {"final": _gap_row(rho, eta, kh, js, seed + 31), "n1": int(r3[0].n1),
                                     "roots_found": int(np.sum(found)), "seconds": time.perf_counter() - t,
                                     "success": _success(rho, eta, kh, js, found)}
            out["plug_and_solve"]["verdict"] = _verdict(out["plug_and_solve"]["final"], False)
        except ValueError as exc:
            out["plug_and_solve"] = {"skipped": " ".join(str(exc).split())}
    else:
        why = rep.alg2.get("reason", "parameters unavailable")
        out["algorithm2"] = {"skipped": why}
        out["plug_and_solve"] = {"skipped": why}
    pbar.n = 1 + 3 * seeds
    pbar.close()
    out["_curves"] = cur
    return out
