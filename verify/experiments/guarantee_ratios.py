"""E[J(K_hat) - J*]/eta of Algorithms 1 and 2 on D2 with the section-6 constants (a seeded Monte Carlo).

Algorithm 1 (alg:density-known-pg) with sigma^2 = the sup over a 57-point grid of N_delta of the
exact Var[psi~] (numerics.estimators.sup_paired_variance; the literal sigma_star^2 of
eq. sigma2_bound is recorded beside it with its feasibility), and Algorithm 2
(alg:density-unknown-pg) with section 6's (c_R, c_1, c_h, C_sigma) (numerics.algorithms.SECTION6_ALGORITHM2);
the guarantee of thm:sample-complexity-density-known / thm:total-sample-complexity-pl-basin says
the ratio is <= 1.  Each row carries a 95% BCa bootstrap interval of the mean over runs.
Formerly ``verify.experiments.guarantee_ratios.guarantee_ratios`` (``numerics.guarantee_ratios`` still resolves here).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from numerics.algorithms import (
    SECTION6_ALG2_CONSTANTS,
    Algorithm1Result,
    Algorithm2Constants,
    Algorithm2Tuning,
    algorithm1,
    algorithm1_parameters,
    algorithm2,
)
from numerics.basin import local_constants
from numerics.channel import Density, paper_density
from numerics.estimators import sup_paired_variance
from numerics.optimum import k_star
from numerics.objective import cost
from numerics.streams import DirectStream
from verify.experiments.stats import mean_interval

__all__ = ["VARIANCE_GRID", "GuaranteeRow", "GuaranteeRatios", "guarantee_ratios"]

#: gains of N_delta over which Algorithm 1's sigma^2 = sup Var[psi~] is taken
VARIANCE_GRID = 57


@dataclass(frozen=True)
class GuaranteeRow:
    """One (algorithm, eta) measurement over ``n_seeds`` runs.

    ``ratio_*``: mean over runs of (J(K) - J*)/eta with J from numerics.cost (exact quadrature),
    for K = K^{(n*)} (``final``, the algorithm's output) and the tail average (``tail``, what
    section 6 reports); ``*_ci``: 95% BCa bootstrap interval of the mean (verify.experiments.stats.mean_interval,
    seeded); ``ratio_quad_*``: the same with the paper's (H/2)(K - K*)^2 approximation.
    ``params``: the parameter record; ``samples_per_run``; ``seconds``: wall time of the runs.
    """

    algorithm: str
    eta: float
    n_seeds: int
    seed: int
    ratio_final: float
    ratio_final_ci: tuple[float, float]
    ratio_tail: float
    ratio_tail_ci: tuple[float, float]
    ratio_quad_final: float
    ratio_quad_tail: float
    samples_per_run: int
    sigma_sq: Optional[float]
    sigma_sq_source: Optional[str]
    params: Any
    seconds: float


@dataclass(frozen=True)
class GuaranteeRatios:
    """E[J(K_hat) - J*]/eta for Algorithms 1 and 2 on D2 with the section-6 constants.

    ``alg1_literal``: (eta, N, n*, n* N) with the literal sigma_star^2(N_delta) (eq. sigma2_bound sup)
    -- feasible or not (``alg1_literal_feasible``); ``alg1`` rows use sigma^2 = sup over a grid of
    N_delta of Var[psi~] at the run's eps (estimator_moments; labelled in each row); ``alg2`` rows use
    (c_R, c_1, c_h, C_sigma) of section 6.  ``constants``: numerics.local_constants(D2, delta) used.
    k0 = K* + 0.05 (the paper's warm start of section 6).
    """

    density: str
    delta: float
    k_star: float
    j_star: float
    hessian_kstar: float
    k0: float
    constants: Any
    alg1_literal: tuple[tuple[float, int, int, int], ...]
    alg1_literal_feasible: bool
    alg1: tuple[GuaranteeRow, ...]
    alg2: tuple[GuaranteeRow, ...]
    alg2_constants: tuple[float, float, float, float]


def _row(name: str, rho: Density, eta: float, kf: np.ndarray, kt: np.ndarray, ks: float, js: float, H: float, n_seeds: int,
         seed: int, samples: int, sig: Optional[float], src: Optional[str], params: Any, secs: float) -> GuaranteeRow:
    gf = (np.asarray(cost(rho, kf)) - js) / eta
    gt = (np.asarray(cost(rho, kt)) - js) / eta
    qf = 0.5 * H * (kf - ks) ** 2 / eta
    qt = 0.5 * H * (kt - ks) ** 2 / eta
    mf, *ci_f = mean_interval(gf, seed)
    mt, *ci_t = mean_interval(gt, seed + 1)
    return GuaranteeRow(name, eta, n_seeds, seed, mf, tuple(ci_f), mt, tuple(ci_t),
                        float(qf.mean()), float(qt.mean()), samples, sig, src, params, secs)


def guarantee_ratios(
    etas: Sequence[float] = (5e-2, 1e-2, 2e-3, 5e-4),
    *,
    n_seeds_alg1: int = 400,
    n_seeds_alg2: int = 200,
    seed: int = 2026,
    delta: float = 0.14,
    density: str = "D2",
    alg2_constants: tuple[float, float, float, float] = SECTION6_ALG2_CONSTANTS,
    s: int = 2,
    warm_offset: float = 0.05,
    max_samples: int = 10**8,
) -> GuaranteeRatios:
    """Measure E[J(K_hat) - J*]/eta for Algorithms 1 and 2 (issue requirement; see GuaranteeRatios).

    Constants mu0, L0, tau and C_b_bar come from numerics.local_constants(D2, 0.14) -- computed, not
    the printed values.  Algorithm 1 uses C_b_bar = sup over N_delta (``cb_bar_sup``, as section 5.2
    defines it); Algorithm 2 uses the section-6 values: C_b_bar = pi rho(b_sing(K*))/|K*|
    (``cb_bar_kstar``) and tau = the pole-to-edge margin at K* (``tau_kstar``), the quantities section 6 prints.  Seeds: run family r of eta index i uses SeedSequence([seed, i, r]).
    """
    rho = paper_density(density)
    c = local_constants(rho, delta)
    kst = k_star(rho)
    ks, js, H = kst.k_star, kst.j_star, kst.hessian
    k0 = ks + warm_offset
    literal = []
    feasible = True
    for eta in etas:
        p = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=c.sigma_star_sq, delta=delta)
        literal.append((float(eta), p.N, p.n_star, p.total_samples))
        feasible = feasible and p.total_samples <= max_samples
    alg2_setup = Algorithm2Constants.section6(c, support=rho.support, s=s, k_center=ks,
                                              tuning=Algorithm2Tuning(*alg2_constants))
    rows1, rows2 = [], []
    for i, eta in enumerate(etas):
        eps1 = eta / (3.0 * c.cb_bar_sup)
        sv = sup_paired_variance(rho, ks, delta, eps1, VARIANCE_GRID)
        sig = sv.value
        src = (f"sup over a {VARIANCE_GRID}-point grid of N_delta of Var[psi~] at eps = eta/(3 C_b) (estimator_moments), "
               f"at K = {sv.k_argmax:.4f}")
        t0 = time.perf_counter()
        st = DirectStream(rho, np.random.SeedSequence([seed, i, 1]), n_seeds=n_seeds_alg1)
        r1: Algorithm1Result = algorithm1(rho, eta, st, delta=delta, k0=k0, constants=c, sigma_sq=sig, sigma_sq_source=src,
                                          max_samples=max_samples, record=False)
        rows1.append(_row("algorithm1", rho, eta, r1.k_hat, r1.k_tail_average, ks, js, H, n_seeds_alg1, seed + 10 * i,
                          r1.samples_used, sig, src, r1.params, time.perf_counter() - t0))
        t0 = time.perf_counter()
        st = DirectStream(rho, np.random.SeedSequence([seed, i, 2]), n_seeds=n_seeds_alg2)
        r2 = algorithm2(eta, st, alg2_setup, k0=k0, max_samples=max_samples, record=False)
        rows2.append(_row("algorithm2", rho, eta, r2.k_hat, r2.k_tail_average, ks, js, H, n_seeds_alg2, seed + 10 * i + 5,
                          r2.samples_used, None, None, r2.params, time.perf_counter() - t0))
    return GuaranteeRatios(density, delta, ks, js, H, k0, c, tuple(literal), feasible, tuple(rows1), tuple(rows2),
                           tuple(alg2_constants))
