r"""Section 5.1: first-order against zeroth-order policy gradient -- N(eta) on one axis (D1-D3).

Section 5.1 (and section 1.4, "Comparison with multiplicative-noise LQR") attributes the
Õ(1/eta) rate of Algorithm 1 to the single-transition first-order oracle, and says the zeroth-order
(two-point finite-difference) estimation of the multiplicative-noise LQR literature "leads to"
Õ(1/eta^2).  This module measures, for each density and method, on a grid of target accuracies
eta: the transitions used per run N(eta), the achieved E[J(K_hat) - J*] (mean over seeds, 95%
interval), and log-log slopes of N against the achieved accuracy.

Methods (all start at K_0 = K* + 0.05, the warm start of section 6, on N_delta with delta = 0.14, and
report K_hat = K^{(n*)}, the algorithms' output):

* ``first_order`` -- Algorithm 1 (numerics.algorithms.algorithm1): constants mu0, L0, C_b_bar of
  numerics.local_constants(rho, 0.14); sigma^2 = sup over a 57-point grid of N_delta of Var[psi~]
  at eps = eta/(3 C_b_bar) (numerics.estimators.estimator_moments) -- the literal sigma_star^2 bound
  makes N astronomically large on D2 (7e6 / eta), the same choice as verify.experiments.guarantee_ratios.guarantee_ratios;
* ``algorithm2`` -- Algorithm 2 (numerics.algorithms.algorithm2) with the section-6 constants
  (c_R, c_1, c_h, C_sigma) = numerics.algorithms.SECTION6_ALG2_CONSTANTS, s = 2, C_b_bar and tau at K*;
* ``zeroth_order_literature`` / ``zeroth_order_c3`` -- numerics.baselines.zeroth_order.zeroth_order_pg with the
  radius rule r ~ eta^{1/2} (L-smoothness only, as the literature prescribes) or r ~ eta^{1/4}
  (J's local C^3 smoothness), fed by a cost-only oracle (numerics.baselines.zeroth_order.DirectCostOracle).

Slopes.  N is set by each method's parameter rule, so N against the *target* eta is deterministic
(``prescribed`` slope, reported).  The measured slope is that of log10 N against log10 of the
*achieved* accuracy G(eta) = mean over seeds of J(K_hat) - J*, with a 95% percentile-bootstrap
interval resampling seeds (scipy.stats.bootstrap, vectorized).  The Õ of the paper hides the
log(1/eta) factor of n*: the ``tilde`` slope divides it out by freezing the iteration count at its
value at the largest eta of the grid (N~ = setup + (N - setup) n*(eta_max)/n*(eta); setup = the KDE
sample n1 of Algorithm 2, 0 otherwise); the ``raw`` slope keeps it.  Claims use the tilde slope.

Budget: quick mode (the default ``verify``) runs every claim of this module in a few seconds: few
seeds, 3 eta values per method, and the zeroth-order grid shifted to larger eta (its cost grows like
eta^-2); full mode widens both.  :data:`SETTINGS_NOTE` records the choices.

The slopes, the guarantee E[J(K_hat) - J*] <= eta and the figure are in
:mod:`verify.beyond.zeroth_order_accuracy`.

Example
-------
>>> r = run_comparison("quick", seed=0, densities=("D3",))          # doctest: +SKIP
>>> r.run("D3", "zeroth_order_literature").samples.shape == r.run("D3", "zeroth_order_literature").etas.shape  # doctest: +SKIP
True
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

import numerics
from numerics.algorithms import (SECTION6_ALG2_CONSTANTS, Algorithm2Constants, algorithm1, algorithm1_parameters, algorithm2,
                                 algorithm2_parameters)
from numerics.estimators import sup_paired_variance
from numerics.streams import DirectStream
from numerics.baselines.zeroth_order import (
    DirectCostOracle,
    ZerothOrderConstants,
    zeroth_order_constants,
    zeroth_order_parameters,
    zeroth_order_pg,
)
from verify.experiments.stats import seed_sequence

__all__ = [
    "DENSITIES",
    "METHODS",
    "METHOD_LABELS",
    "DELTA",
    "WARM_START",
    "SeedBudget",
    "ComparisonSettings",
    "comparison_settings",
    "MethodRun",
    "ComparisonResult",
    "run_comparison",
    "cached_comparison",
]

DENSITIES = ("D1", "D2", "D3")
METHODS = ("first_order", "algorithm2", "zeroth_order_literature", "zeroth_order_c3")
METHOD_LABELS = {
    "first_order": "first-order: Algorithm 1 (oracle pairing)",
    "algorithm2": "Algorithm 2 (KDE plug-in, s = 2)",
    "zeroth_order_literature": "zeroth-order two-point, r ~ eta^1/2",
    "zeroth_order_c3": "zeroth-order two-point, r ~ eta^1/4 (C^3)",
}
EXPERIMENT_KEY = 51  # SeedSequence spawn key of this experiment (the section-6 experiments use small keys)
DELTA = 0.14  # N_delta of section 6
WARM_START = 0.05  # K_0 = K* + 0.05 (section 6)
S_SMOOTHNESS = 2  # Algorithm 2's s for D1-D3 (rho in C^2; section 6 uses s = 2)
VARIANCE_GRID = 57  # gains over N_delta for Algorithm 1's sigma^2 (as verify.experiments.guarantee_ratios.guarantee_ratios)
FIRST_ORDER_MAX_SAMPLES = 10**8
#: relative time per transition of DirectCostOracle's exact samplers (measured: uniform ~6 ns, Beta(2,2)
#: inverse cdf ~30 ns, truncated-normal rejection ~35 ns per draw on the CI machine)
SAMPLER_WEIGHT = (("D1", 1.0), ("D2", 4.0), ("D3", 4.0))

SETTINGS_NOTE = (
    "eta grids (factor-2 ladders) per method and density: first-order and Algorithm 2 on {5e-2, 2.5e-2, 1.25e-2} "
    "(quick) / 6 geometric eta in [2e-3, 5e-2] (full); the zeroth-order rules cost ~eta^-2 (literature) and "
    "~eta^-3/2 (C^3) transitions, so their grids sit at larger eta: literature rule on D1 {2e-1, 1e-1, 5e-2} / "
    "[1.25e-2, 2e-1], on D2-D3 {5e-2, 2.5e-2, 1.25e-2} / [6.25e-3, 5e-2] (below 5e-2: r = sqrt(2 eta/L0) < "
    "delta/2, uncapped); C^3 rule on D1 {4e-1, 2e-1, 1e-1} / [2.5e-2, 4e-1], on D2-D3 {5e-2, 2.5e-2, 1.25e-2} / "
    "[3.125e-3, 5e-2] (there the C^3 radius exceeds delta/2 for eta > ~5e-3: the capped regime r = delta/2). "
    "Seeds per (method, density): n = clip(floor(B / cost), n_min, n_max), cost = sum over the grid of the "
    "per-run transitions (Algorithm 2: iterations) from the parameter rule (SeedBudget)"
)


@dataclass(frozen=True)
class SeedBudget:
    """Runs per (method, density): n = clip(floor(budget / (weight * cost)), lo, hi), where cost is the sum
    over the eta grid of the per-run ``unit`` ("transitions", or "iterations" for Algorithm 2, whose per-run
    KDE evaluation per iteration dominates its time), computed from the parameter rule before running;
    ``weight`` is the density's relative cost per unit (:data:`SAMPLER_WEIGHT` for the cost oracle)."""

    unit: str
    budget: float
    lo: int
    hi: int
    weights: tuple[tuple[str, float], ...] = ()

    def seeds(self, cost: float, density: str = "") -> int:
        w = dict(self.weights).get(density, 1.0)
        return int(min(self.hi, max(self.lo, math.floor(self.budget / max(1.0, w * float(cost))))))


@dataclass(frozen=True)
class ComparisonSettings:
    """eta grid per (method, density) and a :class:`SeedBudget` per method (see :data:`SETTINGS_NOTE`)."""

    mode: str
    etas: dict[tuple[str, str], tuple[float, ...]]
    budgets: dict[str, SeedBudget]
    delta: float
    warm_start: float
    alg2_constants: tuple[float, float, float, float]
    s: int
    note: str


def _ladder(top: float, n: int) -> tuple[float, ...]:
    return tuple(top * 0.5**k for k in range(n))


def comparison_settings(mode: str) -> ComparisonSettings:
    """The eta grids and seed budgets of ``mode`` ("quick" or "full"); see :data:`SETTINGS_NOTE`."""
    if mode == "quick":
        fo = (5e-2, 2.5e-2, 1.25e-2)
        lit = {"D1": _ladder(0.2, 3), "D2": _ladder(0.05, 3), "D3": _ladder(0.05, 3)}
        c3 = {"D1": _ladder(0.4, 3), "D2": _ladder(0.05, 3), "D3": _ladder(0.05, 3)}
        budgets = {"first_order": SeedBudget("transitions", 3e6, 16, 256),
                   "algorithm2": SeedBudget("iterations", 3e2, 3, 32),
                   "zeroth_order_literature": SeedBudget("transitions", 2.5e7, 4, 24, SAMPLER_WEIGHT),
                   "zeroth_order_c3": SeedBudget("transitions", 2.5e7, 4, 24, SAMPLER_WEIGHT)}
    elif mode == "full":
        fo = tuple(float(x) for x in np.geomspace(5e-2, 2e-3, 6))
        lit = {"D1": _ladder(0.2, 5), "D2": _ladder(0.05, 4), "D3": _ladder(0.05, 4)}
        c3 = {"D1": _ladder(0.4, 5), "D2": _ladder(0.05, 5), "D3": _ladder(0.05, 5)}
        budgets = {"first_order": SeedBudget("transitions", 4e7, 16, 512),
                   "algorithm2": SeedBudget("iterations", 4e3, 8, 64),
                   "zeroth_order_literature": SeedBudget("transitions", 3e8, 8, 64, SAMPLER_WEIGHT),
                   "zeroth_order_c3": SeedBudget("transitions", 3e8, 8, 64, SAMPLER_WEIGHT)}
    else:
        raise ValueError(f"mode must be 'quick' or 'full', got {mode!r}")
    etas: dict[tuple[str, str], tuple[float, ...]] = {}
    for d in DENSITIES:
        etas[("first_order", d)] = fo
        etas[("algorithm2", d)] = fo
        etas[("zeroth_order_literature", d)] = lit[d]
        etas[("zeroth_order_c3", d)] = c3[d]
    return ComparisonSettings(mode, etas, budgets, DELTA, WARM_START, tuple(SECTION6_ALG2_CONSTANTS), S_SMOOTHNESS,
                              SETTINGS_NOTE)


@dataclass(frozen=True, eq=False)
class MethodRun:
    """One method on one density over its eta grid.

    ``samples[i]``: transitions per run at ``etas[i]``; ``setup[i]``: the part not multiplied by n*
    (Algorithm 2's KDE sample n1; 0 otherwise); ``n_star[i]``: iterations; ``gaps[s, i]`` =
    J(K_hat) - J* of run s (numerics.cost, exact quadrature); ``gaps_tail``: the same for the tail
    average of the last half; ``seconds[i]``: wall time; ``params[i]``: the parameter record;
    ``sigma_sq[i]``: Algorithm 1's sigma^2 (nan for the other methods).
    """

    method: str
    density: str
    etas: np.ndarray
    samples: np.ndarray
    setup: np.ndarray
    n_star: np.ndarray
    gaps: np.ndarray
    gaps_tail: np.ndarray
    seconds: np.ndarray
    params: tuple[Any, ...]
    sigma_sq: np.ndarray
    k_hat: Optional[np.ndarray] = None  # (n_seeds, n_eta): the outputs K_hat whose gaps ``gaps`` are

    @property
    def n_seeds(self) -> int:
        return int(self.gaps.shape[0])

    @property
    def mean_gap(self) -> np.ndarray:
        return self.gaps.mean(axis=0)

    def n_tilde(self) -> np.ndarray:
        """N with the log factor of n* divided out: setup + (N - setup) n*(eta_max)/n*(eta)."""
        ref = float(self.n_star[int(np.argmax(self.etas))])
        return self.setup + (self.samples - self.setup) * ref / self.n_star


@dataclass(frozen=True, eq=False)
class ComparisonResult:
    settings: ComparisonSettings
    seed: int
    densities: tuple[str, ...]
    methods: tuple[str, ...]
    runs: dict[tuple[str, str], MethodRun]
    constants: dict[str, Any]
    zo_constants: dict[str, ZerothOrderConstants]
    seconds: float

    def run(self, density: str, method: str) -> MethodRun:
        if (density, method) not in self.runs:
            raise ValueError(f"(density, method) must be one of {sorted(self.runs)}, got {(density, method)!r}")
        return self.runs[(density, method)]


def _gap(rho: Any, K: np.ndarray, j_star: float) -> np.ndarray:
    return np.asarray(numerics.cost(rho, np.asarray(K, dtype=float)), dtype=float) - j_star


def _plan(method: str, rho: Any, etas: tuple[float, ...], st: ComparisonSettings, c: Any,
          zc: ZerothOrderConstants) -> tuple[list[Any], list[float], float]:
    """Parameter records (and Algorithm 1's sigma^2) for every eta, and the run cost in the budget's unit."""
    params, sig = [], []
    for eta in etas:
        if method == "first_order":
            eps1 = eta / (3.0 * c.cb_bar_sup)
            v = sup_paired_variance(rho, zc.k_star, st.delta, eps1, VARIANCE_GRID).value
            sig.append(v)
            params.append(algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=v, delta=st.delta))
        elif method == "algorithm2":
            cR, c1, _, Cs = st.alg2_constants
            sig.append(math.nan)
            params.append(algorithm2_parameters(eta, s=st.s, c_R=cR, c_1=c1, C_sigma=Cs, mu0=c.mu0, L0=c.L0,
                                                cb_bar=c.cb_bar_kstar, tau=c.tau_kstar, delta=st.delta, k_center=zc.k_star))
        else:
            pres = "literature" if method == "zeroth_order_literature" else "c3"
            sig.append(math.nan)
            params.append(zeroth_order_parameters(eta, zc, pres))
    unit = st.budgets[method].unit
    cost = float(sum(p.n_star if unit == "iterations" else p.total_samples for p in params))
    return params, sig, cost


def _run_method(method: str, name: str, di: int, mi: int, st: ComparisonSettings, seed: int, c: Any,
                zc: ZerothOrderConstants) -> MethodRun:
    rho = numerics.paper_density(name)
    etas = st.etas[(method, name)]
    plan, sig, cost = _plan(method, rho, etas, st, c, zc)
    ns = st.budgets[method].seeds(cost, name)
    k0 = zc.k_star + st.warm_start
    n_eta = len(etas)
    gaps, gaps_t, k_hat = np.empty((ns, n_eta)), np.empty((ns, n_eta)), np.empty((ns, n_eta))
    samples, setup, nstar, secs = (np.zeros(n_eta) for _ in range(4))
    params = []
    for i, eta in enumerate(etas):
        ss = seed_sequence(seed, EXPERIMENT_KEY, di, mi, i)
        t0 = time.perf_counter()
        if method == "first_order":
            r = algorithm1(rho, eta, DirectStream(rho, ss, n_seeds=ns), delta=st.delta, k0=k0, constants=c, sigma_sq=sig[i],
                           sigma_sq_source=f"sup over a {VARIANCE_GRID}-point grid of N_delta of Var[psi~] at eps = eta/(3 C_b)",
                           max_samples=FIRST_ORDER_MAX_SAMPLES, record=False)
            nstar[i] = r.params.n_star
        elif method == "algorithm2":
            cR, c1, ch, Cs = st.alg2_constants
            alg2_setup = Algorithm2Constants(s=st.s, support=rho.support, delta=st.delta, k_center=zc.k_star, c_R=cR, c_1=c1,
                                             c_h=ch, C_sigma=Cs, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_kstar, tau=c.tau_kstar)
            r = algorithm2(eta, DirectStream(rho, ss, n_seeds=ns), alg2_setup, k0=k0, record=False)
            nstar[i], setup[i] = r.params.n_star, r.params.n1
        else:
            pres = "literature" if method == "zeroth_order_literature" else "c3"
            r = zeroth_order_pg(eta, DirectCostOracle(rho, ss, n_seeds=ns), zc, k0=k0, prescription=pres, record=False)
            nstar[i] = r.params.n_star
        if r.params.total_samples != plan[i].total_samples:
            raise RuntimeError(f"{method} on {name} at eta = {eta}: the run's parameters differ from the plan")
        samples[i] = r.samples_used
        secs[i] = time.perf_counter() - t0
        gaps[:, i] = _gap(rho, r.k_hat, zc.j_star)
        k_hat[:, i] = r.k_hat
        gaps_t[:, i] = _gap(rho, r.k_tail_average, zc.j_star)
        params.append(r.params)
    return MethodRun(method, name, np.asarray(etas, dtype=float), samples, setup, nstar, gaps, gaps_t, secs, tuple(params),
                     np.asarray(sig, dtype=float), k_hat)


def run_comparison(mode: str = "quick", seed: int = 0, *, densities: tuple[str, ...] = DENSITIES,
                   methods: tuple[str, ...] = METHODS) -> ComparisonResult:
    """Run every method on every density (seeds: SeedSequence(seed, spawn_key=(51, density, method, eta)))."""
    st = comparison_settings(mode)
    for d in densities:
        if d not in DENSITIES:
            raise ValueError(f"densities must be drawn from {DENSITIES}, got {d!r}")
    for m in methods:
        if m not in METHODS:
            raise ValueError(f"methods must be drawn from {METHODS}, got {m!r}")
    t0 = time.perf_counter()
    runs: dict[tuple[str, str], MethodRun] = {}
    consts, zcs = {}, {}
    for d in densities:
        di = DENSITIES.index(d)
        rho = numerics.paper_density(d)
        c = numerics.local_constants(rho, st.delta)
        zc = zeroth_order_constants(rho, st.delta, constants=c)
        consts[d], zcs[d] = c, zc
        for m in methods:
            runs[(d, m)] = _run_method(m, d, di, METHODS.index(m), st, seed, c, zc)
    return ComparisonResult(st, int(seed), tuple(densities), tuple(methods), runs, consts, zcs, time.perf_counter() - t0)


def prefetch(ctx: Any) -> None:
    """Start :func:`run_comparison` for ``ctx.mode`` / ``ctx.seed`` in the context's background workers."""
    ctx.background(("beyond.zeroth_order", ctx.mode, ctx.seed), run_comparison, ctx.mode, ctx.seed)


def cached_comparison(ctx: Any) -> ComparisonResult:
    """One :func:`run_comparison` per (mode, seed) shared by every claim of an audit (AuditContext cache)."""
    return ctx.cached(("beyond.zeroth_order", ctx.mode, ctx.seed), lambda: run_comparison(ctx.mode, ctx.seed))
