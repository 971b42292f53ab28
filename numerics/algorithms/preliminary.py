r"""The preliminary phase of SM2 (prop:preliminary-phase-sample-cost-eta): SGD on J_1 until N_delta is entered.

    K^{(t+1)} = K^{(t)} - step * (1/N0) sum_i psi(B_{t,i}; K^{(t)}, 1),     t = 0, 1, ...,

the naive estimator at eps = 1 (bounded, no pairing), no projection, each run frozen at its first
iterate inside the target interval; run by :func:`numerics.algorithms.driver.run_sgd` with the
update rule :class:`_FreezeOnEntry` in place of the projection.  :func:`prelim_constants` gives
mu1, L1 (the curvature range of J_1 on the start region K_0) that set the step 1/L1.

Example
-------
>>> import numerics
>>> from numerics.streams import DirectStream
>>> d2 = numerics.paper_density("D2"); ks = numerics.k_star(d2).k_star
>>> pc = prelim_constants(d2, (-1.3, -0.8))
>>> r = preliminary_phase(DirectStream(d2, 3, n_seeds=4), -1.25, target=(ks - 0.14, ks + 0.14),
...                       step=1.0 / pc.L1, batch=8, max_iter=500)
>>> bool(r.entered.all()), r.iterates.shape[1] == int(r.iterations.max()) + 1
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from numerics.algorithms.checks import check_k0, n_runs, sample_support, stream_density
from numerics.algorithms.driver import SampleGradient, run_sgd
from numerics.channel import Density
from numerics.estimators.naive import naive_estimator
from numerics.objective import cost, hessian
from numerics.streams import GainStream
from numerics.validation import check_int_at_least, check_interval, check_positive

__all__ = ["PrelimConstants", "prelim_constants", "PreliminaryResult", "preliminary_phase"]


class _FreezeOnEntry:
    """The preliminary update: K - step g for the runs not yet in [t_lo, t_hi]; ``done`` once all are in."""

    def __init__(self, k: np.ndarray, t_lo: float, t_hi: float, max_iter: int):
        self.t_lo, self.t_hi = t_lo, t_hi
        self.inside = (k >= t_lo) & (k <= t_hi)
        self.iterations = np.where(self.inside, 0, max_iter)
        self.t = 0

    @property
    def done(self) -> bool:
        return bool(np.all(self.inside))

    def __call__(self, K: np.ndarray, g: np.ndarray, alpha: float) -> np.ndarray:
        K = np.where(self.inside, K, K - alpha * g)
        self.t += 1
        if not np.all(np.isfinite(K)):
            raise ValueError(f"the preliminary iterate left the finite reals at t = {self.t} (reduce step; valid range: step <= 1/L1)")
        new = ~self.inside & (K >= self.t_lo) & (K <= self.t_hi)
        self.iterations = np.where(new, self.t, self.iterations)
        self.inside = self.inside | new
        return K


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
    a, b = check_interval(K0_interval, "K0_interval")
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
    m, batched = n_runs(stream)
    step = check_positive("step", step)
    batch = check_int_at_least("batch (N0)", batch, 1)
    max_iter = check_int_at_least("max_iter", max_iter, 1)
    t_lo, t_hi = check_interval(target, "target")
    rho = stream_density(stream)
    sup = sample_support(rho_support, rho)
    k = check_k0(k0, m, None, rho)  # no projection: any start in K_stab
    entry = _FreezeOnEntry(k, t_lo, t_hi, max_iter)
    oracle = SampleGradient(stream, naive_estimator(1.0), batch, 1, batched, m, sup)
    run = run_sgd(oracle, k, np.full(max_iter, step), entry, record=record, tail_from=max_iter)
    K, iters, inside = run.k_final, entry.iterations, entry.inside
    return PreliminaryResult(
        entered=inside.copy(), iterations=iters.astype(np.int64), k_entry=K.copy(),
        samples_used=iters.astype(np.int64) * batch, samples_drawn=run.samples_used,
        iterates=run.iterates, target=(t_lo, t_hi), step=step, batch=batch,
        max_iter=max_iter, k0=k,
    )
