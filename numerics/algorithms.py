r"""Projected stochastic policy gradient on N_delta: Robbins--Monro, Algorithm 1, naive PG, preliminary phase.

Every algorithm here runs the projected update on the basin N_delta = [k_center - delta, k_center + delta]

    K_{n+1} = Pi_{N_delta}[ K_n - alpha_n g_n ],      g_n = (1/N) sum_{i=1}^N est(B_{n,i}; K_n),

with fresh samples B_{n,i} from a :class:`numerics.streams.GainStream`, for many independent runs
at once (a batched stream with ``n_seeds`` runs: every gain array has shape ``(n_seeds,)``; an
unbatched stream is run as ``n_seeds = 1``).  The step rules are

* :func:`robbins_monro` -- section 6 "Density-known sample complexity" and section 5.6 "Adaptive
  parameter selection": alpha_n = 2/(mu0 (n + 50)), mini-batch 1, Polyak--Ruppert tail average
  K_bar_n = (2/n) sum_{k=n/2+1}^{n} K_k;
* :func:`projected_pg` -- the constant-step mini-batch update of alg:density-known-pg /
  alg:density-unknown-pg (step 1/L0 there), with the tail average of the last half (section 6
  reports it for Algorithm 2);
* :func:`algorithm1` -- alg:density-known-pg with every parameter set by the paper's formulas;
* :func:`naive_pg` -- the same projected PG with the naive psi (the section-6 comparison);
* :func:`preliminary_phase` -- SM2 (prop:preliminary-phase-sample-cost-eta): SGD on J_1 (eps = 1)
  until the iterate enters a target interval.

Indexing convention (all algorithms): ``iterates[:, n]`` is K_n, n = 0..n_iter; K_0 = k0 and the
n-th update (n = 0, 1, ..., n_iter - 1) uses step alpha_n and the n-th fresh mini-batch.  The
tail average at n >= 1 is the mean of K_k over floor(n/2) < k <= n, i.e. (2/n) sum_{k=n/2+1}^n K_k
for even n (the section-6 formula) and the same mean over the ceil(n/2) last iterates for odd n.

Estimators are callables ``est(B, K) -> values`` with ``B`` of shape ``(n_seeds, batch)`` and
``K`` of shape ``(n_seeds, 1)`` (e.g. ``lambda B, K: paired_psi(B, K, eps, rho)``).  The library
estimators validate their inputs on every call (~0.4 ms for 60 seeds), which is too slow for
10^5 Robbins--Monro steps; :func:`paired_estimator`, :func:`naive_estimator` and
:func:`plugin_estimator` return the *same* values (bit-identical, tested) with the validation done
once, and the samples are validated once per block by the drivers.

Blocks.  With a :class:`~numerics.streams.DirectStream` the samples do not depend on the gain,
so the drivers draw ``block`` iterations' worth at once (``stream.draw(block * batch)``, default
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
>>> from numerics.algorithms import robbins_monro, paired_estimator
>>> d2 = numerics.paper_density("D2"); ks = numerics.k_star(d2).k_star
>>> mu0 = numerics.local_constants(d2, 0.14).mu0
>>> res = robbins_monro(DirectStream(d2, seed=1, n_seeds=4), paired_estimator(d2, 1e-5),
...                     ks + 0.05, mu0, 0.14, ks, 2000)
>>> res.iterates.shape, bool(np.all(np.abs(res.k_tail_average - ks) < 0.05))
((4, 2001), True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
from numpy._core import umath as _umath  # the clip/minimum ufuncs without np.clip's Python wrapper

from numerics.channel import Density
from numerics.estimators import SUPPORT_SLACK
from numerics.optimum import NewtonResult, newton_pv
from numerics.objective import cost, hessian
from numerics.streams import DirectStream, GainStream
from numerics.validation import check_eps, check_eta, check_gain, check_int_at_least, check_positive

__all__ = [
    "Estimator",
    "paired_estimator",
    "naive_estimator",
    "plugin_estimator",
    "nbhd",
    "RobbinsMonroResult",
    "robbins_monro",
    "ProjectedPGResult",
    "projected_pg",
    "Algorithm1Result",
    "algorithm1_parameters",
    "Algorithm1Parameters",
    "algorithm1",
    "naive_pg",
    "PrelimConstants",
    "prelim_constants",
    "PreliminaryResult",
    "preliminary_phase",
    "newton_density_known",
    "DEFAULT_MAX_SAMPLES",
    "DEFAULT_BLOCK_SAMPLES",
]

Estimator = Callable[[np.ndarray, np.ndarray], np.ndarray]

#: samples drawn per stream call for direct streams (the block is this many samples, in iterations
#: rounded down; 4096 iterations at mini-batch 1 -- 2 MB per block for 60 seeds)
DEFAULT_BLOCK_SAMPLES = 4096


# =============================================================================
# fast estimators (same values as numerics.estimators, validation done once)
# =============================================================================
def _support_pair(support: Any) -> tuple[float, float]:
    if hasattr(support, "support"):
        return float(support.lo), float(support.hi)
    try:
        lo, hi = (float(v) for v in support)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"support must be a Density or a pair (b_min, b_max), got {support!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ValueError(f"support must satisfy 0 < b_min < b_max (Assumption 1), got ({lo!r}, {hi!r})")
    return lo, hi


class _PairedKernel:
    """psi~ at (B, K) with pairing radius ``radius(K)``; replicates numerics.estimators._paired_s.

    The operations (and their order) are those of ``_paired_s`` with masks replaced by ``np.where``,
    so the values are bit-identical to :func:`numerics.estimators.paired_psi` /
    :func:`~numerics.estimators.plugin_paired_psi` (tests/test_algorithms.py checks this).
    """

    def __init__(self, eps: float, dens: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, R: Optional[float]):
        self.eps = eps
        self.eps2 = eps * eps
        self.dens = dens
        self.lo, self.hi = lo, hi
        self.R = R

    def __call__(self, B: np.ndarray, K: np.ndarray) -> np.ndarray:
        lo, hi = self.lo, self.hi
        bs = -1.0 / K
        # delta_K where the pole is inside (min(b_s - lo, hi - b_s) > 0), else no pairing
        radius = _umath.minimum(bs - lo, hi - bs)
        if self.R is not None:
            radius = _umath.minimum(self.R, radius)
        s = B - bs
        u = K * s
        den = u * u + self.eps2
        b = bs + s
        pair = (_umath.absolute(s) <= radius) & (radius > 0.0)
        rp = self.dens(_umath.clip(b, lo, hi))
        rm = self.dens(_umath.clip(bs - s, lo, hi))
        tot = rp + rm
        D = _umath.true_divide(rp - rm, tot, out=np.ones_like(tot), where=tot > 0.0)  # D = 1 where rho(B) + rho(B_bar) = 0
        return np.where(pair, (K * s * s - s * D) / den, b * u / den)


def _checked_density(f: Callable[[np.ndarray], Any], name: str) -> Callable[[np.ndarray], np.ndarray]:
    def ev(x: np.ndarray) -> np.ndarray:
        y = np.asarray(f(x), dtype=float)
        if y.shape != x.shape:
            y = np.broadcast_to(y, x.shape)
        if not np.all(np.isfinite(y)) or np.any(y < 0.0):
            raise ValueError(f"{name} must be finite and nonnegative where the pairing evaluates it (valid range: [0, inf))")
        return y

    return ev


def paired_estimator(rho: Density, eps: float) -> Estimator:
    """est(B, K) = psi~(B; K, eps) of def:symmetric-pairing-estimator (bit-identical to paired_psi).

    >>> import numpy as np, numerics
    >>> from numerics.estimators import paired_psi
    >>> d2 = numerics.paper_density("D2"); B = np.array([[0.9, 1.2]]); K = np.array([[-0.93]])
    >>> bool(np.array_equal(paired_estimator(d2, 1e-5)(B, K), paired_psi(B, K, 1e-5, d2)))
    True
    """
    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    e = check_eps(eps, allow_zero=False)
    return _PairedKernel(e, rho.pdf_inside, rho.lo, rho.hi, None)


def plugin_estimator(rho_hat: Callable[[np.ndarray], Any], R: float, support: Any, eps: float, tau: Optional[float] = None) -> Estimator:
    """est(B, K) = psi~_{rho_hat, R}(B; K, eps) of def:plug-in-symmetric-pairing-estimator.

    Same values as :func:`numerics.estimators.plugin_paired_psi` (pairing on S_K(min(R, delta_K))).
    ``rho_hat`` is a callable b -> rho_hat(b) (checked finite and >= 0 at every call); ``R`` is
    validated against (0, tau/2] when ``tau`` is given.
    """
    r = check_positive("R (pairing radius)", R)
    if tau is not None:
        t = check_positive("tau", tau)
        if r > 0.5 * t:
            raise ValueError(f"R must lie in (0, tau/2] = (0, {0.5 * t!r}], got R = {r!r}")
    if not callable(rho_hat):
        raise ValueError(f"rho_hat must be a callable b -> rho_hat(b), got {type(rho_hat).__name__}")
    lo, hi = _support_pair(support)
    e = check_eps(eps, allow_zero=False)
    f = rho_hat.pdf if hasattr(rho_hat, "pdf") else rho_hat
    return _PairedKernel(e, _checked_density(f, "rho_hat"), lo, hi, r)


class _NaiveKernel:
    def __init__(self, eps: float):
        self.eps = eps

    def __call__(self, B: np.ndarray, K: np.ndarray) -> np.ndarray:
        u = 1.0 + B * K
        return B * u / (u * u + self.eps * self.eps)


def naive_estimator(eps: float) -> Estimator:
    """est(B, K) = psi(B; K, eps) = B(1+BK)/((1+BK)^2 + eps^2) (section 4.1; same values as naive_psi)."""
    return _NaiveKernel(check_eps(eps, allow_zero=False))


# =============================================================================
# validation helpers
# =============================================================================
def nbhd(k_center: float, delta: float) -> tuple[float, float]:
    """N_delta = [k_center - delta, k_center + delta] (lem:uniform-PL-constant), validated."""
    kc = float(check_gain(k_center, "k_center"))
    d = check_positive("delta", delta)
    lo, hi = kc - d, kc + d
    if lo <= 0.0 <= hi:
        raise ValueError(f"N_delta = [{lo!r}, {hi!r}] must not contain K = 0 (valid range: delta < |k_center| = {abs(kc)!r})")
    return lo, hi


def _stream_density(stream: Any) -> Optional[Density]:
    rho = getattr(stream, "rho", None)
    if rho is None:  # ClosedLoopStream keeps its DirectStream privately
        rho = getattr(getattr(stream, "_direct", None), "rho", None)
    return rho if isinstance(rho, Density) else None


def _n_runs(stream: Any) -> tuple[int, bool]:
    if not (hasattr(stream, "draw") and hasattr(stream, "set_gain") and hasattr(stream, "samples_used")):
        raise ValueError(f"stream must be a GainStream (draw, set_gain, samples_used), got {type(stream).__name__}")
    n = getattr(stream, "n_seeds", None)
    return (1, False) if n is None else (int(n), True)


def _check_k0(k0: Any, m: int, interval: tuple[float, float], rho: Optional[Density], name: str = "k0") -> np.ndarray:
    k = check_gain(k0, name)
    try:
        k = np.array(np.broadcast_to(k, (m,)), dtype=float)
    except ValueError as exc:
        raise ValueError(f"{name} must be a scalar or have shape ({m},) (one gain per run), got shape {k.shape}") from exc
    lo, hi = interval
    bad = (k < lo) | (k > hi)
    if np.any(bad):
        raise ValueError(f"{name} must lie in N_delta = [{lo!r}, {hi!r}], got {float(k[bad][0])!r}")
    if rho is not None:
        J = np.atleast_1d(cost(rho, np.unique(k)))
        if np.any(J >= 0.0):
            kb = float(np.unique(k)[J >= 0.0][0])
            raise ValueError(
                f"{name} = {kb!r} is outside the stabilizing region K_stab = {{K: J(K) < 0}} (def:stab_reg): "
                f"J({kb!r}) = {float(J[J >= 0.0][0])!r} >= 0"
            )
    return k


def _block_iterations(stream: Any, block: Optional[int], batch: int) -> int:
    direct = isinstance(stream, DirectStream)
    if block is None:
        return max(1, DEFAULT_BLOCK_SAMPLES // batch) if direct else 1
    b = check_int_at_least("block", block, 1)
    if b > 1 and not direct:
        raise ValueError(
            f"block must be 1 for a gain-dependent stream ({type(stream).__name__}: its samples are simulated at the "
            f"current gain, which changes every iteration); got block = {b} (valid range: 1)"
        )
    return b


def _validated_block(B: Any, m: int, nb: int, batch: int, batched: bool, support: Optional[tuple[float, float]]) -> np.ndarray:
    arr = np.asarray(B, dtype=float)
    want = (m, nb * batch) if batched else (nb * batch,)
    if arr.shape != want:
        raise ValueError(f"stream.draw({nb * batch}) returned shape {arr.shape}, expected {want}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("B (samples) must be finite (valid range: the support [b_min, b_max]); the stream returned NaN/inf")
    if support is not None:
        lo, hi = support
        slack = SUPPORT_SLACK * (hi - lo)
        bad = (arr < lo - slack) | (arr > hi + slack)
        if np.any(bad):
            raise ValueError(f"B (samples) must lie in the support [b_min, b_max] = [{lo!r}, {hi!r}], got {float(arr[bad][0])!r}")
    return arr.reshape(m, nb, batch)


def _tail_start(n: np.ndarray, tail: float) -> np.ndarray:
    """First excluded index: the tail is floor(n (1 - tail)) < k <= n ('half': floor(n/2))."""
    if tail == 0.5:
        return n // 2
    return np.floor(n * (1.0 - tail)).astype(np.int64)


def _check_tail(tail: Union[str, float]) -> float:
    if isinstance(tail, str):
        if tail != "half":
            raise ValueError(f"tail must be 'half' or a fraction in (0, 1], got {tail!r}")
        return 0.5
    t = float(tail)
    if not (0.0 < t <= 1.0):
        raise ValueError(f"tail must be 'half' or a fraction in (0, 1], got {tail!r}")
    return t


# =============================================================================
# the projected-iteration engine
# =============================================================================
@dataclass(frozen=True)
class _Run:
    iterates: Optional[np.ndarray]
    k_final: np.ndarray
    tail_sum: np.ndarray
    samples_used: int
    block: int


def _run(
    stream: Any,
    estimator: Estimator,
    k0: np.ndarray,
    steps: np.ndarray,
    interval: tuple[float, float],
    batch: int,
    block: int,
    record: bool,
    tail_from: int,
    support: Optional[tuple[float, float]],
    batched: bool,
) -> _Run:
    """K_{n+1} = clip(K_n - steps[n] * mean(est(B_n, K_n)), N_delta), n = 0..len(steps)-1."""
    m = k0.size
    n_iter = steps.size
    lo, hi = interval
    K = k0.copy()
    its = np.empty((n_iter + 1, m)) if record else None  # row n = K_n (rows are contiguous; transposed at the end)
    if its is not None:
        its[0] = K
    tail_sum = np.zeros(m)
    step_list = steps.tolist()
    used0 = int(stream.samples_used)
    n = 0
    while n < n_iter:
        nb = min(block, n_iter - n)
        stream.set_gain(K if batched else K[0])
        Bb = _validated_block(stream.draw(nb * batch), m, nb, batch, batched, support).transpose(1, 0, 2).copy()
        for j in range(nb):
            g = estimator(Bb[j], K[:, None])
            gm = g[:, 0] if batch == 1 else g.mean(axis=1)
            K = _umath.clip(K - step_list[n] * gm, lo, hi)
            n += 1
            if its is not None:
                its[n] = K
            elif n > tail_from:
                tail_sum += K
        if not np.all(np.isfinite(K)):
            raise ValueError(
                f"the estimator returned a non-finite gradient between iterations {n - nb} and {n} "
                "(valid range: finite values; check eps > 0 and the samples)"
            )
    if its is not None:
        tail_sum = its[tail_from + 1 : n_iter + 1].sum(axis=0)
        its = np.ascontiguousarray(its.T)
    return _Run(its, K, tail_sum, int(stream.samples_used) - used0, block)


def _tail_path(iterates: Optional[np.ndarray], checkpoints: Any, tail: float, center: float) -> np.ndarray:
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
    start = _tail_start(c, tail)  # tail = start < k <= c
    total = cs[:, c + 1] - cs[:, start + 1]
    return center + total / (c - start)


# =============================================================================
# 1. Robbins--Monro (section 6)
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
        return _tail_path(self.iterates, checkpoints, self.tail, self.k_center)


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
    m, batched = _n_runs(stream)
    n_iter = check_int_at_least("n_iter", n_iter, 1)
    batch = check_int_at_least("batch (mini-batch size)", batch, 1)
    mu0 = check_positive("mu0", mu0)
    off = check_positive("step_offset", step_offset)
    interval = nbhd(k_center, delta)
    rho = _stream_density(stream)
    sup = _support_pair(support) if support is not None else (rho.support if rho is not None else None)
    k = _check_k0(k0, m, interval, rho)
    q = _check_tail(tail)
    blk = _block_iterations(stream, block, batch)
    steps = 2.0 / (mu0 * (np.arange(n_iter, dtype=float) + off))
    tail_from = int(_tail_start(np.array([n_iter]), q)[0])
    run = _run(stream, estimator, k, steps, interval, batch, blk, record, tail_from, sup, batched)
    kbar = run.tail_sum / (n_iter - tail_from)
    return RobbinsMonroResult(
        k_final=run.k_final, k_tail_average=kbar, iterates=run.iterates, samples_used=run.samples_used,
        n_iter=n_iter, batch=batch, mu0=mu0, step_offset=off, delta=float(delta), k_center=float(k_center),
        interval=interval, k0=k, tail=q, block=blk,
    )


# =============================================================================
# 2. constant-step mini-batch projected PG (Algorithms 1/2)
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
        return _tail_path(self.iterates, checkpoints, 0.5, self.k_center)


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
    m, batched = _n_runs(stream)
    n_iter = check_int_at_least("n_iter", n_iter, 1)
    batch = check_int_at_least("batch (mini-batch size N)", batch, 1)
    step = check_positive("step", step)
    interval = nbhd(k_center, delta)
    rho = _stream_density(stream)
    sup = _support_pair(support) if support is not None else (rho.support if rho is not None else None)
    k = _check_k0(k0, m, interval, rho)
    blk = _block_iterations(stream, block, batch)
    tail_from = n_iter // 2
    run = _run(stream, estimator, k, np.full(n_iter, step), interval, batch, blk, record, tail_from, sup, batched)
    return ProjectedPGResult(
        k_final=run.k_final, k_tail_average=run.tail_sum / (n_iter - tail_from), iterates=run.iterates,
        samples_used=run.samples_used, n_iter=n_iter, batch=batch, step=step, delta=float(delta),
        k_center=float(k_center), interval=interval, k0=k, block=blk,
    )


# =============================================================================
# 3. Algorithm 1 (alg:density-known-pg)
# =============================================================================
@dataclass(frozen=True)
class Algorithm1Parameters:
    """The parameter rules of alg:density-known-pg / thm:sample-complexity-density-known.

    eps = eta/(3 C_b_bar);  N = ceil(3 sigma^2/(2 mu0 eta));  n* = max(0, ceil((L0/mu0) log(3 L0 delta^2/(2 eta))))
    (n* = 0 when 3 L0 delta^2/2 <= eta: the initial gap bound already meets eta/3);  step = 1/L0;
    ``delta_bar`` = L0 delta^2/2 (the computable bound on Delta_init the algorithm uses);
    ``total_samples`` = n* N (per run).  ``sigma_sq_source`` says which sigma^2 was used.
    """

    eta: float
    eps: float
    N: int
    n_star: int
    step: float
    mu0: float
    L0: float
    cb_bar: float
    sigma_sq: float
    sigma_sq_source: str
    delta: float
    delta_bar: float
    total_samples: int


def algorithm1_parameters(
    eta: float, *, mu0: float, L0: float, cb_bar: float, sigma_sq: float, delta: float, sigma_sq_source: str = "given",
) -> Algorithm1Parameters:
    """eps, N, n*, step of alg:density-known-pg from the constants (no sampling).

    >>> p = algorithm1_parameters(0.01, mu0=5.0, L0=30.0, cb_bar=5.0, sigma_sq=1.5, delta=0.14)
    >>> p.N, round(p.eps, 6)      # ceil(3 * 1.5 / (2 * 5 * 0.01)), 0.01 / (3 * 5)
    (45, 0.000667)
    """
    eta = _check_eta(eta)
    mu0 = check_positive("mu0", mu0)
    L0 = _check_L0(L0)
    cb = check_positive("cb_bar (C_b bar)", cb_bar)
    sig = check_positive("sigma_sq", sigma_sq)
    delta = check_positive("delta", delta)
    eps = eta / (3.0 * cb)
    N = int(math.ceil(3.0 * sig / (2.0 * mu0 * eta)))
    arg = 3.0 * L0 * delta * delta / (2.0 * eta)
    n_star = max(0, int(math.ceil((L0 / mu0) * math.log(arg))))
    return Algorithm1Parameters(eta, eps, N, n_star, 1.0 / L0, mu0, L0, cb, sig, sigma_sq_source, delta,
                                L0 * delta * delta / 2.0, N * n_star)


_check_eta = check_eta  # one rule for every algorithm (numerics.validation)


def _check_L0(L0: Any) -> float:
    try:
        x = float(L0)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"L0 must be a real number, got {L0!r}") from exc
    if math.isinf(x):
        raise ValueError(
            "L0 = inf: the finite-part Hessian is unbounded on N_delta (a pole of N_delta sits on a kink of rho, "
            "e.g. D4 at K = -1), so the step 1/L0 and n* of Algorithms 1/2 are undefined "
            "(valid range: finite L0 > 0; shrink delta so N_delta avoids the kink)"
        )
    return check_positive("L0", x)


@dataclass(frozen=True, eq=False)
class Algorithm1Result:
    """alg:density-known-pg: ``k_hat`` = K^{(n*)} (shape ``(n_seeds,)``), the run, and its parameters.

    ``k_tail_average`` (mean of the last half of the iterates) is reported beside the paper's output.
    ``iterates[:, n]`` = K^{(n)}; ``samples_used`` = n* N per run; ``k_center`` = K* (the centre of N_delta).
    """

    k_hat: np.ndarray
    k_tail_average: np.ndarray
    iterates: Optional[np.ndarray]
    samples_used: int
    params: Algorithm1Parameters
    k_center: float
    interval: tuple[float, float]
    k0: np.ndarray


#: default guard on n* N (samples per run) for Algorithms 1/2: beyond this the run is refused with the numbers
DEFAULT_MAX_SAMPLES = 10**8


def algorithm1(
    rho: Density,
    eta: float,
    stream: GainStream,
    *,
    delta: float,
    k0: Any,
    constants: Any = None,
    sigma_sq: Optional[float] = None,
    sigma_sq_source: Optional[str] = None,
    max_samples: int = DEFAULT_MAX_SAMPLES,
    record: bool = True,
    block: Optional[int] = None,
) -> Algorithm1Result:
    r"""Algorithm 1 (alg:density-known-pg): density-known projected PG with oracle pairing.

    eps = eta/(3 C_b_bar) with C_b_bar = ``constants.cb_bar_sup`` = sup_{N_delta} pi rho(b_sing(K))/|K|
    (section 5.2); N = ceil(3 sigma_star^2(N_delta)/(2 mu0 eta)) with sigma_star^2 =
    ``constants.sigma_star_sq`` (the sup over N_delta of eq. sigma2_bound) unless ``sigma_sq`` is
    given (recorded in ``params.sigma_sq_source``); n* = ceil((L0/mu0) log(3 L0 delta^2/(2 eta)));
    K^{(n+1)} = Pi_{N_delta}[K^{(n)} - (1/L0) mean psi~(B_{n,i}; K^{(n)}, eps)], N_delta = [K* - delta, K* + delta],
    returns K_hat = K^{(n*)}.  ``constants`` defaults to ``numerics.local_constants(rho, delta)``.
    Raises ValueError when L0 = inf (D4) and when n* N exceeds ``max_samples`` (with the numbers:
    the literal sigma_star^2 makes N astronomically large -- nothing is capped silently).
    """
    from numerics.basin import local_constants

    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    eta = _check_eta(eta)
    delta = check_positive("delta", delta)
    c = local_constants(rho, delta) if constants is None else constants
    if abs(float(c.delta) - delta) > 1e-12 * delta:
        raise ValueError(f"constants were computed for delta = {c.delta!r}, but delta = {delta!r}")
    if sigma_sq is None:
        sig, src = float(c.sigma_star_sq), "sigma_star_sq (sup over N_delta of eq. sigma2_bound)"
    else:
        sig, src = check_positive("sigma_sq", sigma_sq), sigma_sq_source or "user-supplied sigma_sq"
    p = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=sig, delta=delta, sigma_sq_source=src)
    cap = check_int_at_least("max_samples", max_samples, 1)
    if p.total_samples > cap:
        raise ValueError(
            f"Algorithm 1 at eta = {eta!r} needs n* N = {p.n_star} x {p.N} = {p.total_samples:.3e} samples per run "
            f"(sigma^2 = {sig:.6g} from {src}), above max_samples = {cap:.3e}; raise max_samples to run it"
        )
    interval = nbhd(c.k_star, delta)
    m, batched = _n_runs(stream)
    k = _check_k0(k0, m, interval, rho)
    if p.n_star == 0:
        return Algorithm1Result(k.copy(), k.copy(), k[:, None].copy() if record else None, 0, p, float(c.k_star), interval, k)
    est = paired_estimator(rho, p.eps)
    run = projected_pg(stream, est, k, p.step, delta, c.k_star, p.n_star, p.N, record=record, block=block, support=rho)
    return Algorithm1Result(run.k_final, run.k_tail_average, run.iterates, run.samples_used, p, float(c.k_star), interval, k)


# =============================================================================
# 8. naive-estimator PG (section 6 comparison)
# =============================================================================
def naive_pg(
    stream: GainStream,
    eps: float,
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
    """The projected PG of :func:`projected_pg` with the naive estimator psi(B; K, eps) (section 4.1).

    The section-6 comparison (fig:plugin "Naive psi"): Var[psi] = Theta(1/eps)
    (thm:variance-scaling-naive-estimator) swamps the step budget.
    """
    return projected_pg(stream, naive_estimator(eps), k0, step, delta, k_center, n_iter, batch,
                        record=record, block=block, support=support)


# =============================================================================
# 5. preliminary phase (SM2, prop:preliminary-phase-sample-cost-eta)
# =============================================================================
@dataclass(frozen=True)
class PrelimConstants:
    """mu1 = min, L1 = max of d^2 J_1/dK^2 over the grid of K_0 (eps = 1); k1_star = argmin_{K_0} J_1.

    ``k1_star`` is where SGD on J_1 converges: the phase can only end in N_delta if N_delta is
    entered on the way to (or contains) k1_star.
    """

    interval: tuple[float, float]
    mu1: float
    L1: float
    k1_star: float
    n_grid: int


def prelim_constants(rho: Density, K0_interval: tuple[float, float], n_grid: int = 257) -> PrelimConstants:
    """mu1, L1 of prop:preliminary-phase-sample-cost-eta on K_0 via numerics.hessian(rho, K, eps=1) on a grid.

    >>> import numerics
    >>> pc = prelim_constants(numerics.paper_density("D2"), (-1.3, -0.8))
    >>> pc.mu1 > 0 and pc.L1 > pc.mu1
    True
    """
    import scipy.optimize

    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    a, b = (float(v) for v in K0_interval)
    if not (math.isfinite(a) and math.isfinite(b) and a < b):
        raise ValueError(f"K0_interval must be a pair lo < hi of finite gains, got {K0_interval!r}")
    if a <= 0.0 <= b:
        raise ValueError(f"K0_interval must not contain K = 0, got {K0_interval!r}")
    n = check_int_at_least("n_grid", n_grid, 3)
    Kg = np.linspace(a, b, n)
    J = np.asarray(cost(rho, Kg))
    if np.any(J >= 0.0):
        kb = float(Kg[J >= 0.0][0])
        raise ValueError(f"K0_interval must lie in K_stab = {{K: J(K) < 0}} (def:stab_reg): J({kb!r}) >= 0")
    H = np.asarray(hessian(rho, Kg, 1.0))
    J1 = np.asarray(cost(rho, Kg, 1.0))
    i = int(np.argmin(J1))
    lo_, hi_ = Kg[max(i - 1, 0)], Kg[min(i + 1, n - 1)]
    res = scipy.optimize.minimize_scalar(lambda k: float(cost(rho, k, 1.0)), bounds=(lo_, hi_), method="bounded",
                                         options={"xatol": 1e-12})
    k1 = float(res.x) if res.fun <= J1[i] else float(Kg[i])
    return PrelimConstants((a, b), float(np.min(H)), float(np.max(H)), k1, n)


@dataclass(frozen=True, eq=False)
class PreliminaryResult:
    """SM2 preliminary phase: SGD on J_1 until K enters the target interval.

    ``entered[r]``: run r entered within max_iter; ``iterations[r]``: the first t with K^{(t)} in the
    target (max_iter if never); ``k_entry[r]``: K at entry (the last iterate if never);
    ``samples_used[r]`` = iterations[r] * batch (what run r needed; the stream drew
    ``samples_drawn`` per run because the batch continues until every run has entered);
    ``iterates`` (n_seeds, T+1) up to the last iteration run.
    """

    entered: np.ndarray
    iterations: np.ndarray
    k_entry: np.ndarray
    samples_used: np.ndarray
    samples_drawn: int
    iterates: Optional[np.ndarray]
    target: tuple[float, float]
    step: float
    batch: int
    max_iter: int
    k0: np.ndarray


def preliminary_phase(
    stream: GainStream,
    k0: Any,
    *,
    target: tuple[float, float],
    step: float,
    batch: int,
    max_iter: int,
    rho_support: Any = None,
    record: bool = True,
) -> PreliminaryResult:
    r"""SM2 (prop:preliminary-phase-sample-cost-eta): K^{(t+1)} = K^{(t)} - step * mean psi(B_{t,i}; K^{(t)}, 1) until K in target.

    Mini-batch SGD on J_1(K) = E[1/2 log((1+BK)^2 + 1)] with the naive estimator at eps = 1 (bounded:
    no pairing needed), step = 1/L1 in the proposition, batch N0, no projection, run from any k0 in
    a compact subset of K_stab (checked: J(k0) < 0 when the stream exposes its density).  The learner
    does not know K* exactly, so the target N_delta is an input; each run stops (its gain is frozen)
    at its first iterate inside it.  ``rho_support``: validate the samples against it.
    """
    m, batched = _n_runs(stream)
    step = check_positive("step", step)
    batch = check_int_at_least("batch (N0)", batch, 1)
    max_iter = check_int_at_least("max_iter", max_iter, 1)
    try:
        t_lo, t_hi = (float(v) for v in target)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"target must be an interval (lo, hi), got {target!r}") from exc
    if not (math.isfinite(t_lo) and math.isfinite(t_hi) and t_lo < t_hi):
        raise ValueError(f"target must satisfy finite lo < hi, got {target!r}")
    rho = _stream_density(stream)
    sup = _support_pair(rho_support) if rho_support is not None else (rho.support if rho is not None else None)
    k = check_gain(k0, "k0")
    try:
        k = np.array(np.broadcast_to(k, (m,)), dtype=float)
    except ValueError as exc:
        raise ValueError(f"k0 must be a scalar or have shape ({m},), got shape {k.shape}") from exc
    if rho is not None:
        J = np.atleast_1d(cost(rho, k))
        if np.any(J >= 0.0):
            raise ValueError(f"k0 = {float(k[J >= 0.0][0])!r} is outside K_stab = {{K: J(K) < 0}} (def:stab_reg)")
    est = naive_estimator(1.0)
    K = k.copy()
    inside = (K >= t_lo) & (K <= t_hi)
    iters = np.where(inside, 0, max_iter)
    its = [K.copy()] if record else None
    used0 = int(stream.samples_used)
    t = 0
    while t < max_iter and not np.all(inside):
        stream.set_gain(K if batched else K[0])
        B = _validated_block(stream.draw(batch), m, 1, batch, batched, sup)[:, 0, :]
        g = est(B, K[:, None]).mean(axis=1)
        K = np.where(inside, K, K - step * g)
        t += 1
        if not np.all(np.isfinite(K)):
            raise ValueError(f"the preliminary iterate left the finite reals at t = {t} (reduce step; valid range: step <= 1/L1)")
        new = ~inside & (K >= t_lo) & (K <= t_hi)
        iters = np.where(new, t, iters)
        inside = inside | new
        if its is not None:
            its.append(K.copy())
    return PreliminaryResult(
        entered=inside.copy(), iterations=iters.astype(np.int64), k_entry=K.copy(),
        samples_used=iters.astype(np.int64) * batch, samples_drawn=int(stream.samples_used) - used0,
        iterates=None if its is None else np.stack(its, axis=1), target=(t_lo, t_hi), step=step, batch=batch,
        max_iter=max_iter, k0=k,
    )


# =============================================================================
# 6a. Newton on the density-known PV equation (section 5.6)
# =============================================================================
def newton_density_known(rho: Density, k_warm: float, *, tol: float = 1e-13, max_iter: int = 50) -> NewtonResult:
    """Newton on PV int b rho(b)/(1 + bK) db = 0 with the closed-form finite-part Hessian (section 5.6
    "Rate parity vs. Newton"): quadratic convergence, O(log log(1/eta)) iterations, zero samples.

    A thin wrapper of :func:`numerics.newton_pv` (the step is halved if it would take the pole out of
    the support).  Default ``tol`` = 1e-13: the PV gradient's own rounding floor is ~1.5e-15 on D2, so
    newton_pv's default 1e-15 is never met and it runs to max_iter.

    >>> import numerics
    >>> d2 = numerics.paper_density("D2"); ks = numerics.k_star(d2).k_star
    >>> abs(newton_density_known(d2, ks + 0.05).k - ks) < 1e-12
    True
    """
    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    return newton_pv(rho, float(check_gain(k_warm, "k_warm")), tol=tol, max_iter=max_iter)
