r"""The projected stochastic-gradient driver that every learning algorithm of the paper runs.

    K_{n+1} = Pi_{N_delta}[ K_n - alpha_n g_n ],      n = 0, 1, ..., n_iter - 1,

for many independent runs at once (every gain array has shape ``(n_seeds,)``).  The driver
(:func:`run_sgd`) holds the loop, the update rule (the projection :class:`Projected` by default),
the recorded iterates and the tail average; a :class:`GradientOracle` only says how the estimate
g_n at K_n is made -- the shape of mpmath's quadrature classes, where the base holds the
refinement loop and a rule only says how its nodes are made.  The oracles:

* :class:`SampleGradient` -- g_n = (1/N) sum_i est(B_{n,i}; K_n) over a fresh mini-batch of a
  :class:`numerics.streams.GainStream` (Robbins--Monro, Algorithms 1 and 2, naive PG, the
  preliminary phase);
* ``numerics.baselines.zeroth_order.TwoPointGradient`` -- the two-point finite difference of
  observed costs (section 5.1).

Blocks.  An oracle may serve ``block`` iterations per refill: with a DirectStream the samples do
not depend on the gain, so :class:`SampleGradient` draws ``block * batch`` samples at once; a
gain-dependent stream needs ``block = 1`` (``set_gain(K_n)`` before every mini-batch).

Indexing convention: ``iterates[:, n]`` is K_n, n = 0..n_iter; the tail average at n >= 1 is the
mean of K_k over floor(n (1 - q)) < k <= n (q = 1/2: the last half, (2/n) sum_{k=n/2+1}^n K_k).

>>> import numpy as np
>>> class Exact(GradientOracle):             # g = J'(K) for J = (K + 1)^2 / 2
...     def gradient(self, K, j):
...         return K + 1.0
>>> run = run_sgd(Exact(), np.array([-0.5]), np.full(40, 0.5), Projected(-2.0, -0.1), record=True, tail_from=20)
>>> run.iterates.shape, bool(abs(run.k_final[0] + 1.0) < 1e-10)
((1, 41), True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Union

import numpy as np

from numerics.algorithms.checks import validated_block
from numerics.estimators.checks import clip_ufunc
from numerics.estimators.naive import Estimator

__all__ = [
    "GradientOracle",
    "SampleGradient",
    "Projected",
    "SGDRun",
    "run_sgd",
    "check_tail",
    "tail_start",
    "tail_average_path",
]


class GradientOracle:
    """How the estimate g_n at K_n is made; :func:`run_sgd` does the rest.

    ``block``: iterations served per :meth:`refill` (drawn at the gain of the block's first
    iteration); :meth:`gradient` returns g for iteration j of the block, shape ``(n_seeds,)``.
    """

    block: int = 1

    @property
    def samples_used(self) -> int:
        """Samples consumed so far (per run)."""
        return 0

    def refill(self, K: np.ndarray, nb: int) -> None:
        """Prepare the next ``nb`` iterations at the current gains ``K`` (default: nothing to prepare)."""

    def gradient(self, K: np.ndarray, j: int) -> np.ndarray:
        raise NotImplementedError


class SampleGradient(GradientOracle):
    """g = mean over a fresh mini-batch of ``estimator(B, K)`` (B of shape (n_seeds, batch), K (n_seeds, 1)).

    ``support``: the samples are validated against it once per block (None: unchecked).
    """

    def __init__(self, stream: Any, estimator: Estimator, batch: int, block: int, batched: bool,
                 m: int, support: Optional[tuple[float, float]]):
        self.stream, self.estimator = stream, estimator
        self.batch, self.block, self.batched, self.m, self.support = batch, block, batched, m, support
        self._B: Optional[np.ndarray] = None

    @property
    def samples_used(self) -> int:
        return int(self.stream.samples_used)

    def refill(self, K: np.ndarray, nb: int) -> None:
        self.stream.set_gain(K if self.batched else K[0])
        B = validated_block(self.stream.draw(nb * self.batch), self.m, nb, self.batch, self.batched, self.support)
        self._B = B.transpose(1, 0, 2).copy()

    def gradient(self, K: np.ndarray, j: int) -> np.ndarray:
        g = self.estimator(self._B[j], K[:, None])
        return g[:, 0] if self.batch == 1 else g.mean(axis=1)


class Projected:
    """The projected step K - alpha g clipped to N_delta = [lo, hi] (the update of Algorithms 1 and 2)."""

    done = False

    def __init__(self, lo: float, hi: float):
        self.lo, self.hi = lo, hi

    def __call__(self, K: np.ndarray, g: np.ndarray, alpha: float) -> np.ndarray:
        return clip_ufunc(K - alpha * g, self.lo, self.hi)


@dataclass(frozen=True)
class SGDRun:
    """What :func:`run_sgd` did: ``iterates`` (n_seeds, n_run + 1) or None, ``k_final`` = K_{n_run},
    ``tail_sum`` = sum of K_k over tail_from < k <= n_run, ``samples_used`` per run, ``n_run``
    iterations run (< n_iter when the update rule stopped early)."""

    iterates: Optional[np.ndarray]
    k_final: np.ndarray
    tail_sum: np.ndarray
    samples_used: int
    n_run: int


def run_sgd(
    oracle: GradientOracle,
    k0: np.ndarray,
    steps: np.ndarray,
    update: Any,
    *,
    record: bool,
    tail_from: int,
    running_tail: bool = False,
) -> SGDRun:
    """K_{n+1} = update(K_n, g_n, steps[n]), n = 0..len(steps)-1, g_n from ``oracle``.

    ``update`` is a callable (K, g, alpha) -> K_new with a ``done`` attribute (True stops the loop
    before the next block; :class:`Projected` never stops).  The tail sum is accumulated as the
    iterates come (``running_tail``, or when not recording) or summed from the recorded rows.
    Raises ValueError if an iterate is not finite at the end of a block.
    """
    m = k0.size
    n_iter = steps.size
    K = k0.copy()
    its = np.empty((n_iter + 1, m)) if record else None  # row n = K_n (rows are contiguous; transposed at the end)
    if its is not None:
        its[0] = K
    tail_sum = np.zeros(m)
    accumulate = running_tail or its is None
    step_list = steps.tolist()
    used0 = int(oracle.samples_used)
    n = 0
    while n < n_iter and not update.done:
        nb = min(oracle.block, n_iter - n)
        oracle.refill(K, nb)
        for j in range(nb):
            K = update(K, oracle.gradient(K, j), step_list[n])
            n += 1
            if its is not None:
                its[n] = K
            if accumulate and n > tail_from:
                tail_sum += K
        if not np.all(np.isfinite(K)):
            raise ValueError(
                f"the estimator returned a non-finite gradient between iterations {n - nb} and {n} "
                "(valid range: finite values; check eps > 0 and the samples)"
            )
    if its is not None:
        if not accumulate:
            tail_sum = its[tail_from + 1 : n + 1].sum(axis=0)
        its = np.ascontiguousarray(its[: n + 1].T)
    return SGDRun(its, K, tail_sum, int(oracle.samples_used) - used0, n)


def check_tail(tail: Union[str, float]) -> float:
    """The tail fraction q: 'half' = 1/2, or a number in (0, 1]."""
    if isinstance(tail, str):
        if tail != "half":
            raise ValueError(f"tail must be 'half' or a fraction in (0, 1], got {tail!r}")
        return 0.5
    t = float(tail)
    if not (0.0 < t <= 1.0):
        raise ValueError(f"tail must be 'half' or a fraction in (0, 1], got {tail!r}")
    return t


def tail_start(n: np.ndarray, tail: float) -> np.ndarray:
    """First excluded index: the tail is floor(n (1 - tail)) < k <= n ('half': floor(n/2))."""
    if tail == 0.5:
        return n // 2
    return np.floor(n * (1.0 - tail)).astype(np.int64)


def tail_average_path(iterates: Optional[np.ndarray], checkpoints: Any, tail: float, center: float) -> np.ndarray:
    """K_bar_n (the tail average) for every n in ``checkpoints``, by cumulative sums of K_k - center."""
    if iterates is None:
        raise ValueError("tail_average_path needs the iterates: run with record=True")
    n_iter = iterates.shape[1] - 1
    c = np.asarray(checkpoints)
    if c.size == 0 or not np.issubdtype(c.dtype, np.number) or np.any(c != np.round(c)):
        raise ValueError(f"checkpoints must be integers in [1, {n_iter}], got {checkpoints!r}")
    c = c.astype(np.int64)
    if np.any(c < 1) or np.any(c > n_iter):
        raise ValueError(f"checkpoints must be integers in [1, n_iter] = [1, {n_iter}], got {checkpoints!r}")
    # cumulative sums of K_k - center (centering keeps the rounding of the running sum ~ n ulp(delta))
    cs = np.concatenate([np.zeros((iterates.shape[0], 1)), np.cumsum(iterates - center, axis=1)], axis=1)
    start = tail_start(c, tail)  # tail = start < k <= c
    total = cs[:, c + 1] - cs[:, start + 1]
    return center + total / (c - start)
