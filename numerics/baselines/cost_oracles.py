"""What the zeroth-order learner of section 5.1 observes: per-step costs at a gain it chooses.

    c_t = log|X_{t+1}/X_t| - log|a| = log|1 + B_t K|,          E[c_t] = J(K)  (section 1.1).

A :class:`CostOracle` returns costs and nothing else (never B_t, psi or rho):
:class:`DirectCostOracle` draws B_t ~ rho internally, :class:`ClosedLoopCostOracle` computes c_t from
the simulated transitions of a :class:`numerics.streams.ClosedLoopStream`.  :func:`two_point_gradient`
is the two-point estimate the learner (:mod:`numerics.baselines.zeroth_order`) iterates on:

    g_hat(K) = ( mean_{i<=m} c_i(K + r) - mean_{i<=m} c'_i(K - r) ) / (2 r),

unbiased for J_r'(K) = (J(K + r) - J(K - r))/(2r) (:func:`smoothed_gradient`).

>>> import numerics
>>> o = DirectCostOracle(numerics.paper_density("D1"), seed=0, n_seeds=2)
>>> mean_costs(o, -1.0, 1000).shape, o.samples_used
((2,), 1000)
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Optional, Protocol, Union, runtime_checkable

import numpy as np

from numerics.algorithms.driver import GradientOracle
from numerics.validation import check_gain, check_int_at_least, check_positive

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density
    from numerics.streams import ClosedLoopStream

__all__ = [
    "COST_CHUNK",
    "CostOracle",
    "gain_per_run",
    "fast_sampler",
    "DirectCostOracle",
    "ClosedLoopCostOracle",
    "mean_costs",
    "two_point_gradient",
    "smoothed_gradient",
    "TwoPointGradient",
]

#: costs per run summed per oracle call (memory: 8 bytes x chunk x runs; 2**16 -> 0.5 MB per run)
COST_CHUNK = 1 << 16

Seed = Union[int, np.random.SeedSequence]


@runtime_checkable
class CostOracle(Protocol):
    """Per-step costs c_t = log|X_{t+1}/X_t| - log|a| at a chosen gain -- and nothing else.

    ``costs(K, m)`` runs m transitions per run at gain ``K`` (scalar, or one gain per run) and returns
    their costs, shape ``(m,)`` (single run) or ``(n_seeds, m)``; ``samples_used`` counts transitions
    per run; ``n_seeds`` is ``None`` for a single run.
    """

    n_seeds: Optional[int]
    samples_used: int

    def costs(self, K: Any, m: int) -> np.ndarray: ...


def gain_per_run(K: Any, n_seeds: Optional[int]) -> np.ndarray:
    k = check_gain(K)
    shape = () if n_seeds is None else (n_seeds,)
    try:
        return np.array(np.broadcast_to(k, shape), dtype=float)
    except ValueError as exc:
        raise ValueError(f"K must be a scalar or have shape {shape or '()'} (one gain per run), got shape {k.shape}") from exc


def fast_sampler(rho: "Density"):
    """An exact sampler ``fill(g, out)`` of rho into a preallocated row (same law as ``rho.sample``, other bits).

    uniform: lo + (hi - lo) U;  Beta(2, 2) on [lo, hi]: the exact inverse cdf
    x = 1/2 + sin(arcsin(2U - 1)/3) of F(x) = 3x^2 - 2x^3 (F(1/2 + sin p) = (1 + sin 3p)/2);
    other beta: numpy's Beta sampler; truncnorm(mu, sigma): rejection from N(mu, sigma^2) (exact;
    acceptance = the mass of [lo, hi], 0.90 for D3).  Other families fall back to ``rho.sample``.
    scipy's truncated-normal sampler costs ~2 us per draw, numpy's Beta ~60 ns, these ~5-35 ns.
    ``tests/test_zeroth_order.py`` KS-tests each against ``rho.cdf``.
    """
    lo, hi = float(rho.lo), float(rho.hi)
    w = hi - lo
    fam = getattr(rho, "family", "")
    if fam == "uniform":
        def fill_uniform(g: np.random.Generator, out: np.ndarray) -> None:
            g.random(out=out)
            out *= w
            out += lo

        return fill_uniform
    if fam == "beta":
        a, b = (float(v) for v in rho.params)
        if a == 2.0 and b == 2.0:
            def fill_beta22(g: np.random.Generator, out: np.ndarray) -> None:
                g.random(out=out)
                out *= 2.0
                out -= 1.0
                np.arcsin(out, out=out)
                out /= 3.0
                np.sin(out, out=out)
                out += 0.5
                out *= w
                out += lo
                np.clip(out, lo, hi, out=out)  # rounding at u -> 0 or 1

            return fill_beta22

        def fill_beta(g: np.random.Generator, out: np.ndarray) -> None:
            out[:] = lo + w * g.beta(a, b, out.size)

        return fill_beta
    if fam == "truncnorm":
        import scipy.special

        mu, sig = (float(v) for v in rho.params)
        p = float(scipy.special.ndtr((hi - mu) / sig) - scipy.special.ndtr((lo - mu) / sig))

        def fill_truncnorm(g: np.random.Generator, out: np.ndarray) -> None:
            n, filled = out.size, 0
            while filled < n:
                need = n - filled
                x = mu + sig * g.standard_normal(int(need / p * 1.02) + 32)
                x = x[(x >= lo) & (x <= hi)][:need]
                out[filled : filled + x.size] = x
                filled += x.size

        return fill_truncnorm

    def fill_generic(g: np.random.Generator, out: np.ndarray) -> None:
        out[:] = rho.sample(g, out.size)

    return fill_generic


class DirectCostOracle:
    """Costs log|1 + B_t K| with B_t ~ rho i.i.d. drawn inside the oracle (the learner sees only costs).

    ``sampler="fast"`` (default) uses an exact family sampler (:func:`fast_sampler`: scipy's
    truncated-normal sampler costs ~2 us per draw); ``sampler="density"`` uses ``rho.sample`` and then
    the B_t are the draws of ``numerics.streams.DirectStream(rho, seed, n_seeds)``.  Seeding as in
    numerics.streams: run i of a batch uses child i of ``SeedSequence(seed).spawn(n_seeds)``.
    """

    def __init__(self, rho: "Density", seed: Seed, n_seeds: Optional[int] = None, *, sampler: str = "fast") -> None:
        from numerics.streams import make_generators

        if not hasattr(rho, "sample"):
            raise ValueError(f"rho must be a numerics Density (with .sample), got {type(rho).__name__}")
        if sampler not in ("fast", "density"):
            raise ValueError(f"sampler must be 'fast' or 'density', got {sampler!r}")
        self.n_seeds = n_seeds if n_seeds is None else check_int_at_least("n_seeds", n_seeds, 1)
        self._rngs = make_generators(seed, n_seeds)
        if sampler == "fast":
            self._fill = fast_sampler(rho)
        else:
            def fill(g: np.random.Generator, out: np.ndarray) -> None:
                out[:] = rho.sample(g, out.size)

            self._fill = fill
        self.samples_used = 0

    def costs(self, K: Any, m: int) -> np.ndarray:
        k = gain_per_run(K, self.n_seeds)
        m = check_int_at_least("m", m, 1)
        c = np.empty((len(self._rngs), m))
        for i, g in enumerate(self._rngs):
            self._fill(g, c[i])  # B_t (private to the oracle)
        c *= np.atleast_1d(k)[:, None]
        c += 1.0
        np.abs(c, out=c)
        np.log(c, out=c)
        self.samples_used += m
        return c if self.n_seeds is not None else c[0]


class ClosedLoopCostOracle:
    """Costs from the transitions of a :class:`numerics.streams.ClosedLoopStream` (section 1.1).

    ``costs(K, m)``: ``stream.set_gain(K)``, ``stream.draw(m)`` (its return value -- the recovered
    gains -- is discarded), then c_t = log|X_{t+1}/X_t| - log|a| from ``stream.last_transitions``
    (exact ratios of the mantissa/exponent state representation).
    """

    def __init__(self, stream: "ClosedLoopStream") -> None:
        for attr in ("set_gain", "draw", "a"):
            if not hasattr(stream, attr):
                raise ValueError(f"stream must be a numerics.streams.ClosedLoopStream (missing .{attr}), got {type(stream).__name__}")
        self.stream = stream
        self.n_seeds = getattr(stream, "n_seeds", None)
        self._log_a = math.log(abs(float(stream.a)))

    @property
    def samples_used(self) -> int:
        return int(self.stream.samples_used)

    def costs(self, K: Any, m: int) -> np.ndarray:
        m = check_int_at_least("m", m, 1)
        self.stream.set_gain(gain_per_run(K, self.n_seeds))
        self.stream.draw(m)  # the recovered gains are NOT used
        tr = self.stream.last_transitions
        if tr is None or tr.n_steps != m:
            raise ValueError(f"the stream did not expose the {m} transitions it simulated (last_transitions)")
        return np.log(np.abs(tr.ratio())) - self._log_a


def mean_costs(oracle: CostOracle, K: Any, m: int, chunk: int = COST_CHUNK) -> np.ndarray:
    """(1/m) sum_{t<=m} c_t at gain K per run (shape ``(n_seeds,)``; ``()`` for a single run), in chunks."""
    m = check_int_at_least("m", m, 1)
    chunk = check_int_at_least("chunk", chunk, 1)
    total = None
    done = 0
    while done < m:
        n = min(chunk, m - done)
        c = np.asarray(oracle.costs(K, n), dtype=float)
        if c.shape[-1] != n:
            raise ValueError(f"oracle.costs(K, {n}) returned shape {c.shape}, expected (..., {n})")
        if not np.all(np.isfinite(c)):
            raise ValueError("oracle returned non-finite costs (valid range: finite reals; a state hit 0?)")
        s = c.sum(axis=-1)
        total = s if total is None else total + s
        done += n
    return total / m


def two_point_gradient(oracle: CostOracle, K: Any, radius: float, m: int, chunk: int = COST_CHUNK) -> np.ndarray:
    """g_hat = (mean of m costs at K + r - mean of m costs at K - r) / (2 r)  (independent transitions).

    Unbiased for J_r'(K) = (J(K + r) - J(K - r))/(2r) (:func:`smoothed_gradient`); 2m transitions per run.
    """
    r = check_positive("radius (smoothing radius r)", radius)
    n_seeds = getattr(oracle, "n_seeds", None)
    k = gain_per_run(K, n_seeds)
    for side, kk in (("K + r", k + r), ("K - r", k - r)):
        if np.any(kk == 0.0):
            raise ValueError(f"{side} = 0 for some run (valid range: perturbed gains must be nonzero); K = {k!r}, r = {r!r}")
    plus = mean_costs(oracle, k + r, m, chunk)
    minus = mean_costs(oracle, k - r, m, chunk)
    return (plus - minus) / (2.0 * r)


def smoothed_gradient(rho: "Density", K: Any, radius: float) -> Union[float, np.ndarray]:
    """J_r'(K) = (J(K + r) - J(K - r))/(2r), the mean of :func:`two_point_gradient` (numerics.cost)."""
    from numerics.objective import cost

    r = check_positive("radius (smoothing radius r)", radius)
    k = check_gain(K)
    out = (np.asarray(cost(rho, k + r)) - np.asarray(cost(rho, k - r))) / (2.0 * r)
    return float(out) if k.ndim == 0 else out


class TwoPointGradient(GradientOracle):
    """The driver's oracle for the zeroth-order learner: g = :func:`two_point_gradient` at K (2m costs per run)."""

    def __init__(self, oracle: CostOracle, radius: float, m: int, chunk: int):
        self.oracle, self.radius, self.m, self.chunk = oracle, radius, m, chunk
        self.batched = getattr(oracle, "n_seeds", None) is not None

    @property
    def samples_used(self) -> int:
        return int(self.oracle.samples_used)

    def gradient(self, K: np.ndarray, j: int) -> np.ndarray:
        k = K if self.batched else float(K[0])
        return np.atleast_1d(two_point_gradient(self.oracle, k, self.radius, self.m, self.chunk))
