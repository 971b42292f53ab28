"""The closed loop X_{t+1} = a (1 + B_t K) X_t and the learner's view of it (section 1.1, eq. (sys)).

The plant (eq. (plant)) under static feedback U_t = K X_t is the random
product

    X_t = X_0 * prod_{tau < t} a (1 + B_tau K),        B_tau ~ rho i.i.d.,

whose almost-sure growth rate is ``(1/t) log|X_t| -> log|a| + J(K)``
(section 1.1, "The cost is the closed-loop contraction rate").  The learner
knows ``a`` and its own gain ``K`` and sees the transitions (X_t, X_{t+1});
it recovers the channel gain as (section 1.1, "What the learner observes")

    B_t = (X_{t+1} / (a X_t) - 1) / K.                                  (recovery)

Float representation (why recovery is exact to ~1e-15)
------------------------------------------------------
After 10^6 steps ``|log X_t|`` reaches 10^5..10^6, so a state stored as
``log|X_t|`` (a cumulative sum of ``log|a(1+B K)|``) carries an absolute
error of ``ulp(10^6) ~ 1e-10`` and ``exp(log|X_{t+1}| - log|X_t|)`` recovers
B_t only to ~1e-10 relative.  Instead the state is stored exactly as a float
would hold it if it could not overflow: a signed mantissa and an integer
exponent,

    X_t = m_t * 2**e_t,     0.5 <= |m_t| < 1,   e_t an int64,

computed as the *sequential* floating-point product of the normalized
factors (``np.frexp`` of a(1 + B_t K)).  The product is vectorized: the
mantissas are multiplied with ``np.cumprod`` in blocks of ``_BLOCK`` = 512
(a product of 512 mantissas is >= 2**-512, far from underflow), the exponents
are summed exactly in integers (the sign rides in the signed mantissas: their cumulative
product is the cumulative product of the factors' signs), and the block totals are chained by the same
routine recursively (depth 3 for 10^6 steps).  Because every state is the
float product of the previous state and one factor (up to O(depth) roundings),
the ratio

    X_{t+1} / X_t = (m_{t+1} / m_t) * 2**(e_{t+1} - e_t)            (one division, np.ldexp exact)

equals the simulator's factor a(1+B_t K) to a few ulps *whatever t is*.  The
remaining error of (recovery) is then

    |B_hat - B| / |B|  <~  u * (c1 + c2 |1 + B K| / |B K|),     u = 2**-53,

(c1, c2 small integers): the cancellation in ``ratio/a - 1`` is inherent in the
learner's formula, not in the representation -- ``fl(1 + B K)`` already drops
the low bits of B when ``|B K| << 1``.  For ``|B K| >= 0.01`` this is below
1e-13; near the pole (``|1 + BK|`` tiny) it is *smaller*, not larger.

This module is the deterministic plant: given the gains it returns the trajectory.  Drawing the
gains from rho with the project's seeding is :func:`numerics.streams.simulate_closed_loop`.

Example
-------
>>> import numpy as np
>>> import numerics
>>> from numerics.closed_loop import closed_loop_from_gains, observe_gains
>>> gains = numerics.paper_density("D1").sample(np.random.default_rng(1), 1000)
>>> res = closed_loop_from_gains(gains, a=1.0, K=-1.0)
>>> b = observe_gains(res.transitions, a=1.0, K=-1.0)
>>> bool(abs(b - res.gains_drawn).max() < 1e-14)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np

from numerics.objective import cost
from numerics.validation import check_finite_array, check_gain

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = [
    "Transitions",
    "ClosedLoopResult",
    "check_growth_factor",
    "check_initial_state",
    "transition_factors",
    "propagate",
    "closed_loop_from_gains",
    "observe_gains",
    "predicted_growth_rate",
]

#: mantissas multiplied per np.cumprod block: |product| >= 2**-512, so never subnormal (needs <= 1021).
_BLOCK = 512
_LN2 = math.log(2.0)


def check_growth_factor(a: Any) -> float:
    """The open-loop growth factor: a real, finite number with ``|a| >= 1`` (section 1.1)."""
    try:
        val = float(a)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"a must be a real number with |a| >= 1, got {a!r}") from exc
    if not math.isfinite(val) or abs(val) < 1.0:
        raise ValueError(f"a must be a finite real number with |a| >= 1 (valid range: (-inf, -1] U [1, inf)), got {val!r}")
    return val


@dataclass(frozen=True, eq=False)
class Transitions:
    """A state trajectory X_0..X_T as the learner holds it: ``X_t = mantissa[..., t] * 2**exponent[..., t]``.

    ``mantissa`` is signed with ``0.5 <= |mantissa| < 1``; ``exponent`` is int64.
    Shapes ``(..., T+1)``; the transitions are the consecutive pairs.
    """

    mantissa: np.ndarray
    exponent: np.ndarray

    @property
    def n_steps(self) -> int:
        return int(self.mantissa.shape[-1]) - 1

    @property
    def log_abs_x(self) -> np.ndarray:
        """log|X_t| (for display and growth rates; do not difference it -- use :func:`observe_gains`)."""
        return np.log(np.abs(self.mantissa)) + self.exponent * _LN2

    @property
    def sign(self) -> np.ndarray:
        """sign(X_t) in {-1, +1} (int8)."""
        return np.sign(self.mantissa).astype(np.int8)

    def ratio(self) -> np.ndarray:
        """X_{t+1}/X_t, shape (..., T): one float division and an exact power-of-two scaling."""
        m, e = self.mantissa, self.exponent
        return np.ldexp(m[..., 1:] / m[..., :-1], (e[..., 1:] - e[..., :-1]))

    def to_float(self) -> np.ndarray:
        """X_t as plain floats (overflows to inf / underflows to 0 after long horizons)."""
        with np.errstate(over="ignore", under="ignore"):
            return np.ldexp(self.mantissa, np.clip(self.exponent, -2000, 2000))


@dataclass(frozen=True, eq=False)
class ClosedLoopResult:
    """A simulated closed loop (eq. (sys)).

    Attributes
    ----------
    a, K: growth factor and gain(s) used (K broadcast against ``gains_drawn``).
    gains_drawn: the B_t the simulator drew, shape ``(..., T)``.
    transitions: the state trajectory (exact mantissa/exponent form), shape ``(..., T+1)``.
    log_abs_x, sign: log|X_t| and sign(X_t), shape ``(..., T+1)``.
    growth_rate: the empirical growth rate (log|X_T| - log|X_0|)/T, shape ``(...)``;
        converges a.s. to log|a| + J(K) for a constant gain.
    growth_rate_se: its CLT standard error, sd(log|a(1+B_t K)|)/sqrt(T) (sample sd).
    predicted_growth_rate: log|a| + J(K) from ``numerics.cost`` for a constant scalar
        gain (filled in by :func:`numerics.streams.simulate_closed_loop`), or ``None``
        (varying gain, or gains given without their density).
    """

    a: float
    K: np.ndarray
    gains_drawn: np.ndarray
    transitions: Transitions
    log_abs_x: np.ndarray
    sign: np.ndarray
    growth_rate: np.ndarray
    growth_rate_se: np.ndarray
    predicted_growth_rate: Optional[float]

    @property
    def n_steps(self) -> int:
        return self.transitions.n_steps

    def running_growth_rate(self) -> np.ndarray:
        """(1/t)(log|X_t| - log|X_0|) for t = 1..T, shape ``(..., T)``."""
        t = np.arange(1, self.n_steps + 1)
        return (self.log_abs_x[..., 1:] - self.log_abs_x[..., :1]) / t


# ------------------------------------------------------------------ product
def _cumprod_mantissas(m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inclusive cumulative product of mantissas (|m| in [0.5, 1)) along the last axis.

    Returns (M, E) with prod_{i<=t} m_i = M_t * 2**E_t, |M_t| in [0.5, 1).
    Blocked np.cumprod (no underflow) with the block totals chained recursively.
    """
    n = m.shape[-1]
    if n <= _BLOCK:
        mant, ex = np.frexp(np.cumprod(m, axis=-1))
        return mant, ex.astype(np.int64)
    lead = m.shape[:-1]
    nb = -(-n // _BLOCK)
    pad = nb * _BLOCK - n
    if pad:
        m = np.concatenate([m, np.full(lead + (pad,), 0.5)], axis=-1)
    blocks = np.cumprod(m.reshape(lead + (nb, _BLOCK)), axis=-1)
    pm, pe = np.frexp(blocks)
    pe = pe.astype(np.int64)
    # carry into block j = product of the totals of blocks < j (exclusive scan)
    cm, ce = _cumprod_mantissas(pm[..., -1])
    ce = ce + np.cumsum(pe[..., -1], axis=-1)
    one = np.full(lead + (1,), 0.5)
    carry_m = np.concatenate([one, cm[..., :-1]], axis=-1)[..., None]
    carry_e = np.concatenate([np.ones(lead + (1,), dtype=np.int64), ce[..., :-1]], axis=-1)[..., None]
    mant, ex = np.frexp(carry_m * pm)
    ex = ex.astype(np.int64) + carry_e + pe
    mant = mant.reshape(lead + (nb * _BLOCK,))[..., :n]
    ex = ex.reshape(lead + (nb * _BLOCK,))[..., :n]
    return mant, ex


def propagate(x0_mantissa: np.ndarray, x0_exponent: np.ndarray, factors: np.ndarray) -> Transitions:
    """States X_0..X_T from X_0 = x0_mantissa * 2**x0_exponent and the factors f_t = a(1 + B_t K).

    ``factors`` has shape ``(..., T)``; ``x0_*`` broadcast against ``factors[..., 0]``.
    Raises ValueError if a factor is 0 (the state would hit 0: ``B_t = -1/K`` exactly, after
    which no transition reveals anything) or not finite.
    """
    f = np.asarray(factors, dtype=float)
    if not np.all(np.isfinite(f)):
        raise ValueError("factors a(1+B_t K) must be finite (|a K| too large for float64?)")
    if np.any(f == 0.0):
        t = int(np.flatnonzero((f == 0.0).reshape(-1, f.shape[-1]).any(axis=0))[0])
        raise ValueError(f"the state hit 0 at step t = {t} (1 + B_t K == 0 in float64); transitions after it reveal nothing")
    lead = f.shape[:-1]
    m0 = np.broadcast_to(np.asarray(x0_mantissa, dtype=float), lead)[..., None]
    e0 = np.broadcast_to(np.asarray(x0_exponent, dtype=np.int64), lead)[..., None]
    fm, fe = np.frexp(f)
    m0n, e0n = np.frexp(m0)  # tolerate unnormalized input mantissas
    mant, ex = _cumprod_mantissas(np.concatenate([m0n, fm], axis=-1))
    ex = ex + np.cumsum(np.concatenate([e0n.astype(np.int64) + e0, fe.astype(np.int64)], axis=-1), axis=-1)
    return Transitions(mant, ex)


def transition_factors(gains: np.ndarray, a: float, K: np.ndarray) -> np.ndarray:
    """The one-step factors f_t = X_{t+1}/X_t = a (1 + B_t K_t) of eq. (sys)."""
    return a * (1.0 + gains * K)


def check_initial_state(x0: Any) -> np.ndarray:
    """A finite, nonzero initial state X_0 (scalar or array): X_t = 0 would reveal no gain."""
    x = check_finite_array("x0", x0)
    if np.any(x == 0.0):
        raise ValueError("x0 must be nonzero (valid range: finite reals except 0): X_t = 0 reveals no gain")
    return x


def _result(a: float, K: np.ndarray, gains: np.ndarray, tr: Transitions, predicted: Optional[float]) -> ClosedLoopResult:
    T = tr.n_steps
    log_abs = tr.log_abs_x
    m, e = tr.mantissa, tr.exponent
    growth = (np.log(np.abs(m[..., -1] / m[..., 0])) + (e[..., -1] - e[..., 0]) * _LN2) / T
    inc = np.log(np.abs(transition_factors(gains, a, K)))
    se = np.std(inc, axis=-1, ddof=1) / math.sqrt(T) if T > 1 else np.full(growth.shape, math.nan)
    return ClosedLoopResult(a, K, gains, tr, log_abs, tr.sign, np.asarray(growth), np.asarray(se), predicted)


def closed_loop_from_gains(gains: Any, a: Any, K: Any, x0: Any = 1.0) -> ClosedLoopResult:
    """The closed loop driven by given channel gains ``gains`` (shape ``(..., T)``).

    ``K`` is a gain or an array broadcastable against ``gains`` (e.g. ``(n_seeds, 1)`` or a
    per-step schedule); ``x0`` a nonzero finite initial state (scalar or ``(...)``).
    """
    a_ = check_growth_factor(a)
    b = check_finite_array("gains", gains)
    if b.ndim == 0 or b.shape[-1] < 1:
        raise ValueError(f"gains must have at least one step along the last axis, got shape {b.shape}")
    k = check_gain(K)
    try:
        np.broadcast_shapes(k.shape, b.shape)
    except ValueError as exc:
        raise ValueError(f"K of shape {k.shape} does not broadcast against gains of shape {b.shape}") from exc
    xm, xe = np.frexp(check_initial_state(x0))
    tr = propagate(xm, xe.astype(np.int64), transition_factors(b, a_, k))
    return _result(a_, k, b, tr, None)


def predicted_growth_rate(rho: "Density", a: Any, K: Any) -> float:
    """log|a| + J(K), the almost-sure growth rate of section 1.1, with J from ``numerics.cost``."""
    return math.log(abs(check_growth_factor(a))) + float(cost(rho, float(check_gain(K)), 0.0))


def observe_gains(transitions: Union[Transitions, tuple[Any, Any]], a: Any, K: Any) -> np.ndarray:
    """The learner's recovery B_t = (X_{t+1}/(a X_t) - 1)/K from transition data only (section 1.1).

    ``transitions`` is a :class:`Transitions` (the exact representation; ratios as in the module
    docstring) or a pair ``(x_t, x_next)`` of plain float arrays (short horizons).  ``K`` is the
    gain in force at each transition (broadcast against shape ``(..., T)``).
    """
    a_ = check_growth_factor(a)
    k = check_gain(K)
    if isinstance(transitions, Transitions):
        ratio = transitions.ratio()
    else:
        try:
            x_t, x_next = transitions
        except (TypeError, ValueError) as exc:
            raise ValueError("transitions must be a Transitions or a pair (x_t, x_next) of arrays") from exc
        x_t = check_finite_array("x_t", x_t)
        x_next = check_finite_array("x_next", x_next)
        if np.any(x_t == 0.0):
            raise ValueError("x_t must be nonzero: a transition from X_t = 0 reveals no gain")
        ratio = x_next / x_t
    return (ratio / a_ - 1.0) / k
