"""Sample streams: where every algorithm gets its channel gains B_t (sections 1.1, 4.1, 5).

The paper's algorithms consume an i.i.d. stream (B_t) ~ rho.  Operationally
(section 1.1, "What the learner observes"; section 4.1) the stream is recovered
from closed-loop transitions at the learner's current gain; for experiments it
may also be drawn directly from rho.  Both sources implement :class:`GainStream`:

* ``draw(n)`` returns the next ``n`` samples -- shape ``(n,)`` for a single run,
  ``(n_seeds, n)`` for a batch of independent runs;
* ``samples_used`` counts the samples drawn so far *per run* (the paper's sample
  complexity counts transitions of one run);
* ``set_gain(K)`` tells the stream the learner's current gain (a no-op for direct
  sampling; the closed loop simulates its next transitions at that gain).

Seeding: a single run uses ``Generator(PCG64(SeedSequence(seed)))``; a batch of
``n_seeds`` runs uses one Generator per child of ``SeedSequence(seed).spawn(n_seeds)``
(run i of a batch is therefore the single run seeded by child i).  Same seed -> same bits.

:func:`simulate_closed_loop` runs the plant of :mod:`numerics.closed_loop` on a
:class:`DirectStream`'s draws (this module builds on the plant, never the reverse).

Example
-------
>>> import numerics
>>> from numerics.streams import DirectStream
>>> s = DirectStream(numerics.paper_density("D1"), seed=3, n_seeds=2)
>>> s.draw(5).shape, s.samples_used
((2, 5), 5)
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any, Callable, Optional, Protocol, Union, runtime_checkable

import numpy as np

from numerics.closed_loop import (
    ClosedLoopResult,
    Transitions,
    check_growth_factor,
    check_initial_state,
    closed_loop_from_gains,
    observe_gains,
    predicted_growth_rate,
    propagate,
    transition_factors,
)
from numerics.validation import check_gain, check_int_at_least

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = ["GainStream", "DirectStream", "ClosedLoopStream", "make_generators", "simulate_closed_loop"]

Seed = Union[int, np.random.SeedSequence]
GainSchedule = Union[float, np.ndarray, Callable[[np.ndarray], Any]]


@runtime_checkable
class GainStream(Protocol):
    """A source of channel-gain samples (single run: ``(n,)``; batched: ``(n_seeds, n)``)."""

    samples_used: int

    def draw(self, n: int) -> np.ndarray: ...

    def set_gain(self, K: Any) -> None: ...


def _seed_sequence(seed: Seed) -> np.random.SeedSequence:
    if isinstance(seed, np.random.SeedSequence):
        # a fresh copy: spawning mutates a SeedSequence, and the same seed must give the same bits
        return np.random.SeedSequence(seed.entropy, spawn_key=seed.spawn_key, pool_size=seed.pool_size)
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a nonnegative integer or a numpy SeedSequence, got {seed!r}")
    return np.random.SeedSequence(int(seed))


def make_generators(seed: Seed, n_seeds: Optional[int]) -> list[np.random.Generator]:
    """One Generator (``n_seeds=None``) or one per child of ``SeedSequence(seed).spawn(n_seeds)``."""
    ss = _seed_sequence(seed)
    if n_seeds is None:
        return [np.random.Generator(np.random.PCG64(ss))]
    n = check_int_at_least("n_seeds", n_seeds, 1)
    return [np.random.Generator(np.random.PCG64(child)) for child in ss.spawn(n)]


class DirectStream:
    """i.i.d. draws from rho (the stream as section 4.1 idealizes it).

    ``DirectStream(rho, seed)`` for one run, ``DirectStream(rho, seed, n_seeds=m)`` for m runs.
    ``set_gain`` is accepted and ignored (direct samples do not depend on the gain).
    """

    def __init__(self, rho: "Density", seed: Seed, n_seeds: Optional[int] = None) -> None:
        if not hasattr(rho, "sample"):
            raise ValueError(f"rho must be a numerics Density (with .sample), got {type(rho).__name__}")
        self.rho = rho
        self.n_seeds = n_seeds if n_seeds is None else check_int_at_least("n_seeds", n_seeds, 1)
        self._rngs = make_generators(seed, n_seeds)
        self.samples_used = 0

    @property
    def batched(self) -> bool:
        return self.n_seeds is not None

    def set_gain(self, K: Any) -> None:
        check_gain(K)

    def draw(self, n: int) -> np.ndarray:
        """The next ``n`` samples of each run (one vectorized sampler call per run)."""
        n = check_int_at_least("n", n, 0)
        self.samples_used += n
        if not self.batched:
            return self.rho.sample(self._rngs[0], n)
        return np.stack([self.rho.sample(g, n) for g in self._rngs])


class ClosedLoopStream:
    """Gains recovered from simulated closed-loop transitions at the learner's gain (section 1.1).

    Each ``draw(n)`` simulates n transitions X_{t+1} = a(1 + B_t K_t) X_t of eq. (sys), continuing
    from the current state, and returns the learner's recovery (X_{t+1}/(a X_t) - 1)/K_t computed
    from the transitions alone (:func:`numerics.closed_loop.observe_gains`).  The B_t behind the
    transitions come from a :class:`DirectStream` with the same seed, so the returned samples equal
    that stream's draws up to the recovery rounding (``max_recovery_error`` tracks it).

    ``K`` is a fixed gain, a per-run array of shape ``(n_seeds,)``, or a schedule ``K_of_t``: a
    callable mapping the absolute step indices ``t`` (int array, shape ``(n,)``) to gains
    broadcastable to ``(n,)`` or ``(n_seeds, n)``.  ``set_gain`` replaces it by a fixed gain (what
    a policy-gradient learner calls before each mini-batch).
    """

    def __init__(
        self,
        rho: "Density",
        a: Any,
        K: GainSchedule,
        seed: Seed,
        *,
        n_seeds: Optional[int] = None,
        x0: Any = 1.0,
    ) -> None:
        self.a = check_growth_factor(a)
        self._direct = DirectStream(rho, seed, n_seeds=n_seeds)
        self.rho = rho
        self.n_seeds = self._direct.n_seeds
        shape = () if n_seeds is None else (self.n_seeds,)
        xm, xe = np.frexp(np.broadcast_to(check_initial_state(x0), shape))
        self._mant = np.array(xm, dtype=float)
        self._exp = np.array(xe, dtype=np.int64)
        self._schedule: Optional[Callable[[np.ndarray], Any]] = None
        self._gain = np.zeros(shape)
        if callable(K):
            self._schedule = K
        else:
            self.set_gain(K)
        self.steps = 0
        self.max_recovery_error = 0.0
        self.last_transitions: Optional[Transitions] = None  # the transitions behind the last draw

    @property
    def samples_used(self) -> int:
        return self._direct.samples_used

    @property
    def batched(self) -> bool:
        return self.n_seeds is not None

    @property
    def gain(self) -> Optional[np.ndarray]:
        """The fixed gain in force (``None`` while a schedule K_of_t drives the loop)."""
        return None if self._schedule is not None else self._gain.copy()

    def set_gain(self, K: Any) -> None:
        k = check_gain(K)
        shape = () if self.n_seeds is None else (self.n_seeds,)
        k = np.squeeze(k, axis=-1) if (k.ndim == 2 and k.shape[-1] == 1) else k
        try:
            self._gain = np.array(np.broadcast_to(k, shape), dtype=float)
        except ValueError as exc:
            raise ValueError(f"K must be a scalar or have shape {shape or '()'} (one gain per run), got shape {k.shape}") from exc
        self._schedule = None

    def _gains_for(self, n: int) -> np.ndarray:
        out_shape = (n,) if self.n_seeds is None else (self.n_seeds, n)
        if self._schedule is None:
            return np.broadcast_to(self._gain[..., None], out_shape)
        t = np.arange(self.steps, self.steps + n)
        k = check_gain(self._schedule(t), name="K_of_t(t)")
        try:
            return np.broadcast_to(k, out_shape)
        except ValueError as exc:
            raise ValueError(f"K_of_t(t) must broadcast to {out_shape}, got shape {k.shape}") from exc

    def draw(self, n: int) -> np.ndarray:
        """Simulate n transitions per run and return the recovered gains."""
        n = check_int_at_least("n", n, 0)
        if n == 0:
            return self._direct.draw(0)
        k = self._gains_for(n)
        b = self._direct.draw(n)
        tr = propagate(self._mant, self._exp, transition_factors(b, self.a, k))
        recovered = observe_gains(tr, self.a, k)
        self._mant = tr.mantissa[..., -1].copy()
        self._exp = tr.exponent[..., -1].copy()
        self.steps += n
        self.last_transitions = tr
        err = float(np.max(np.abs(recovered - b) / np.abs(b)))
        self.max_recovery_error = max(self.max_recovery_error, err)
        return recovered


def simulate_closed_loop(
    rho: "Density",
    a: Any,
    K: Any,
    n_steps: int,
    seed: Seed,
    *,
    x0: Any = 1.0,
    n_seeds: Optional[int] = None,
) -> ClosedLoopResult:
    """Simulate T = ``n_steps`` steps of eq. (sys) with B_t ~ rho drawn from a seeded stream.

    Gains are drawn by :class:`DirectStream` (same seed -> same bits), the loop is
    :func:`numerics.closed_loop.closed_loop_from_gains`; with ``n_seeds`` the arrays have shape
    ``(n_seeds, T[+1])``, one independent run per spawned child seed.  ``predicted_growth_rate`` is filled in for a constant scalar gain.

    >>> import numerics
    >>> r = simulate_closed_loop(numerics.paper_density("D2"), 2.0, -1.0, 10, seed=0, n_seeds=3)
    >>> r.log_abs_x.shape, r.growth_rate.shape
    ((3, 11), (3,))
    """
    T = check_int_at_least("n_steps", n_steps, 1)
    stream = DirectStream(rho, seed, n_seeds=n_seeds)
    res = closed_loop_from_gains(stream.draw(T), a, K, x0)
    predicted = predicted_growth_rate(rho, a, float(res.K)) if res.K.ndim == 0 else None
    return dataclasses.replace(res, predicted_growth_rate=predicted)
