r"""The step rules of the projected policy gradient: Robbins--Monro and the constant-step mini-batch PG.

Both run the projected update of :mod:`numerics.algorithms.driver` on the basin
N_delta = [k_center - delta, k_center + delta]

    K_{n+1} = Pi_{N_delta}[ K_n - alpha_n g_n ],      g_n = (1/N) sum_{i=1}^N est(B_{n,i}; K_n),

with fresh samples B_{n,i} from a :class:`numerics.streams.GainStream` (batched: ``n_seeds`` runs at
once; an unbatched stream is run as ``n_seeds = 1``).  The step rules are

* :func:`robbins_monro` -- section 6 "Density-known sample complexity" and section 5.6 "Adaptive
  parameter selection": alpha_n = 2/(mu0 (n + 50)), mini-batch 1, Polyak--Ruppert tail average
  K_bar_n = (2/n) sum_{k=n/2+1}^{n} K_k;
* :func:`projected_pg` -- the constant-step mini-batch update of alg:density-known-pg /
  alg:density-unknown-pg (step 1/L0 there), with the tail average of the last half (section 6
  reports it for Algorithm 2).

Algorithm 1 (:mod:`numerics.algorithms.density_known`) and Algorithm 2
(:mod:`numerics.algorithms.density_unknown`) are :func:`projected_pg` with their parameter rules.

Estimators are callables ``est(B, K) -> values`` with ``B`` of shape ``(n_seeds, batch)`` and
``K`` of shape ``(n_seeds, 1)`` (e.g. ``lambda B, K: paired_psi(B, K, eps, rho)``).  The library
estimators validate their inputs on every call (~0.4 ms for 60 seeds), which is too slow for
10^5 Robbins--Monro steps; :func:`numerics.estimators.paired_estimator`,
:func:`~numerics.estimators.naive_estimator` and :func:`~numerics.estimators.plugin_estimator`
return the *same* values (bit-identical, tested) with the validation done once, and the samples
are validated once per block by the driver.

Blocks.  With a :class:`~numerics.streams.DirectStream` the samples do not depend on the gain,
so ``block`` iterations' worth are drawn at once (``stream.draw(block * batch)``, default
4096 iterations for mini-batch 1).  A gain-dependent stream (a
:class:`~numerics.streams.ClosedLoopStream`: its transitions are simulated at the current gain)
must be driven with ``block=1`` -- ``stream.set_gain(K_n)`` is called before every mini-batch --
and the drivers raise if asked otherwise.  Results are a deterministic function of (seed, block):
the sampler consumes its Generator in the same order whatever the block, but a sampler is free to
draw differently for different request sizes, so compare runs with the same ``block``.

Example
-------
>>> import numpy as np, numerics
>>> from numerics.streams import DirectStream
>>> from numerics.estimators import paired_estimator
>>> d2 = numerics.paper_density("D2"); ks = numerics.k_star(d2).k_star
>>> mu0 = numerics.local_constants(d2, 0.14).mu0
>>> res = robbins_monro(DirectStream(d2, seed=1, n_seeds=4), paired_estimator(d2, 1e-5),
...                     ks + 0.05, mu0, 0.14, ks, 2000)
>>> res.iterates.shape, bool(np.all(np.abs(res.k_tail_average - ks) < 0.05))
((4, 2001), True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Sequence, Union

import numpy as np

from numerics.algorithms.checks import block_iterations, check_k0, n_runs, nbhd, sample_support, stream_density
from numerics.algorithms.driver import (
    Projected,
    SampleGradient,
    SGDRun,
    check_tail,
    run_sgd,
    tail_average_path,
    tail_start,
)
from numerics.estimators.naive import Estimator
from numerics.streams import GainStream
from numerics.validation import check_int_at_least, check_positive

__all__ = ["RobbinsMonroResult", "robbins_monro", "ProjectedPGResult", "projected_pg"]


def _run(stream: Any, estimator: Estimator, k: np.ndarray, steps: np.ndarray, interval: tuple[float, float], batch: int,
         block: int, record: bool, tail_from: int, support: Optional[tuple[float, float]], batched: bool) -> SGDRun:
    """The driver with the mini-batch sample oracle and the projection on N_delta."""
    oracle = SampleGradient(stream, estimator, batch, block, batched, k.size, support)
    return run_sgd(oracle, k, steps, Projected(*interval), record=record, tail_from=tail_from)


# =============================================================================
# Robbins--Monro (section 6)
# =============================================================================
@dataclass(frozen=True, eq=False)
class RobbinsMonroResult:
    """Projected Robbins--Monro SGD on N_delta with Polyak--Ruppert tail averaging (section 6).

    ``k_final`` = K_{n_iter}, ``k_tail_average`` = K_bar_{n_iter} (shape ``(n_seeds,)``),
    ``iterates[:, n]`` = K_n (shape ``(n_seeds, n_iter + 1)``, None unless ``record``),
    ``samples_used`` = samples per run (n_iter * batch).  Parameters as used are recorded.
    """

    k_final: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    n_iter: int
    batch: int
    mu0: float
    step_offset: float
    delta: float
    k_center: float
    interval: tuple[float, float]
    k0: np.ndarray
    tail: float
    block: int

    @property
    def n_seeds(self) -> int:
        return int(self.k_final.size)

    def step(self, n: Any) -> np.ndarray:
        """alpha_n = 2 / (mu0 (n + step_offset))."""
        return 2.0 / (self.mu0 * (np.asarray(n, dtype=float) + self.step_offset))

    def tail_average_path(self, checkpoints: Sequence[int] | np.ndarray) -> np.ndarray:
        """K_bar_n for every n in ``checkpoints`` (shape ``(n_seeds, len(checkpoints))``), by cumulative sums.

        K_bar_n = mean of K_k over floor(n/2) < k <= n (for tail='half').
        """
        return tail_average_path(self.iterates, checkpoints, self.tail, self.k_center)


def robbins_monro(
    stream: GainStream,
    estimator: Estimator,
    k0: Any,
    mu0: float,
    delta: float,
    k_center: float,
    n_iter: int,
    *,
    step_offset: float = 50,
    tail: Union[str, float] = "half",
    record: bool = True,
    batch: int = 1,
    block: Optional[int] = None,
    support: Any = None,
) -> RobbinsMonroResult:
    r"""Projected Robbins--Monro SGD: K_{n+1} = Pi_{N_delta}[K_n - alpha_n g_n], alpha_n = 2/(mu0 (n + 50)).

    Section 6 "Density-known sample complexity" (and section 5.6 "Adaptive parameter selection"):
    n = 0, 1, ..., n_iter - 1; g_n = mean of ``estimator(B_n, K_n)`` over ``batch`` fresh samples
    (batch 1 in section 6); N_delta = [k_center - delta, k_center + delta]; Polyak--Ruppert tail
    average K_bar_n = (2/n) sum_{k=n/2+1}^{n} K_k (floor(n/2) for odd n; ``tail`` may also be a
    fraction q: the mean over floor(n(1-q)) < k <= n).

    ``k0``: scalar or ``(n_seeds,)``, must lie in N_delta and in K_stab (checked with numerics.cost
    when the stream exposes its density).  ``block``: iterations per ``stream.draw`` (default 4096
    for a DirectStream at batch 1, and 1 -- the only valid value -- for a gain-dependent stream).
    ``support``: validate the samples against it (default: the stream's density support).
    """
    m, batched = n_runs(stream)
    n_iter = check_int_at_least("n_iter", n_iter, 1)
    batch = check_int_at_least("batch (mini-batch size)", batch, 1)
    mu0 = check_positive("mu0", mu0)
    off = check_positive("step_offset", step_offset)
    interval = nbhd(k_center, delta)
    rho = stream_density(stream)
    sup = sample_support(support, rho)
    k = check_k0(k0, m, interval, rho)
    q = check_tail(tail)
    blk = block_iterations(stream, block, batch)
    steps = 2.0 / (mu0 * (np.arange(n_iter, dtype=float) + off))
    tail_from = int(tail_start(np.array([n_iter]), q)[0])
    run = _run(stream, estimator, k, steps, interval, batch, blk, record, tail_from, sup, batched)
    kbar = run.tail_sum / (n_iter - tail_from)
    return RobbinsMonroResult(
        k_final=run.k_final, k_tail_average=kbar, iterates=run.iterates, samples_used=run.samples_used,
        n_iter=n_iter, batch=batch, mu0=mu0, step_offset=off, delta=float(delta), k_center=float(k_center),
        interval=interval, k0=k, tail=q, block=blk,
    )


# =============================================================================
# constant-step mini-batch projected PG (Algorithms 1/2)
# =============================================================================
@dataclass(frozen=True, eq=False)
class ProjectedPGResult:
    """Constant-step mini-batch projected PG (the update of alg:density-known-pg / alg:density-unknown-pg).

    ``k_final`` = K^{(n_iter)} (what Algorithms 1/2 return), ``k_tail_average`` = mean of the last
    half of the iterates (floor(n/2) < k <= n; section 6 reports it for Algorithm 2),
    ``iterates[:, n]`` = K^{(n)}, ``samples_used`` = n_iter * batch per run.
    """

    k_final: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    n_iter: int
    batch: int
    step: float
    delta: float
    k_center: float
    interval: tuple[float, float]
    k0: np.ndarray
    block: int

    @property
    def n_seeds(self) -> int:
        return int(self.k_final.size)

    def tail_average_path(self, checkpoints: Sequence[int] | np.ndarray) -> np.ndarray:
        """Mean of K^{(k)} over floor(n/2) < k <= n for every n in ``checkpoints``."""
        return tail_average_path(self.iterates, checkpoints, 0.5, self.k_center)


def projected_pg(
    stream: GainStream,
    estimator: Estimator,
    k0: Any,
    step: float,
    delta: float,
    k_center: float,
    n_iter: int,
    batch: int,
    *,
    record: bool = True,
    block: Optional[int] = None,
    support: Any = None,
) -> ProjectedPGResult:
    r"""K^{(n+1)} = Pi_{N_delta}[K^{(n)} - step * g^{(n)}], g^{(n)} = (1/N) sum_i est(B_{n,i}; K^{(n)}).

    The update of alg:density-known-pg and alg:density-unknown-pg (eq. alg2_K; step 1/L0 there) on
    N_delta = [k_center - delta, k_center + delta], a fresh mini-batch of ``batch`` = N samples per
    iteration, n = 0..n_iter-1.  ``block`` (iterations per draw) defaults to
    max(1, 4096 // N) for a DirectStream and must be 1 otherwise.
    """
    m, batched = n_runs(stream)
    n_iter = check_int_at_least("n_iter", n_iter, 1)
    batch = check_int_at_least("batch (mini-batch size N)", batch, 1)
    step = check_positive("step", step)
    interval = nbhd(k_center, delta)
    rho = stream_density(stream)
    sup = sample_support(support, rho)
    k = check_k0(k0, m, interval, rho)
    blk = block_iterations(stream, block, batch)
    tail_from = n_iter // 2
    run = _run(stream, estimator, k, np.full(n_iter, step), interval, batch, blk, record, tail_from, sup, batched)
    return ProjectedPGResult(
        k_final=run.k_final, k_tail_average=run.tail_sum / (n_iter - tail_from), iterates=run.iterates,
        samples_used=run.samples_used, n_iter=n_iter, batch=batch, step=step, delta=float(delta),
        k_center=float(k_center), interval=interval, k0=k, block=blk,
    )
