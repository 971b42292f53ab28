r"""Exact references for the closed loop of section 1.1 (eq. sys), independent of :mod:`numerics`.

* :func:`exact_states` -- X_t = a^t X_0 prod_{tau<t} (1 + B_tau K) in exact rational arithmetic
  (``fractions.Fraction`` of the float inputs' exact binary values): the product formula.
* :func:`exact_recovery` -- B_t = (X_{t+1}/(a X_t) - 1)/K evaluated exactly on exact states:
  the learner's recovery of the channel gain ("What the learner observes").
* :func:`mp_log_states` -- log|X_t| by an mpmath ``fsum`` of log|a (1 + B K)| (a second method).
* :func:`mp_growth_rate` -- the a.s. limit log|a| + J(K) with J by mpmath tanh-sinh quadrature.

Example
-------
>>> from fractions import Fraction
>>> xs = exact_states([0.5, 1.5], a=2.0, K=-1.0)
>>> xs == [Fraction(1), Fraction(1), Fraction(-1)]
True
>>> exact_recovery(xs, a=2.0, K=-1.0) == [Fraction(1, 2), Fraction(3, 2)]
True
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any, Sequence

import mpmath

from proofs_checks.references import mp as mpr

__all__ = ["exact_states", "exact_recovery", "mp_log_states", "mp_growth_rate"]


def _check(a: Any, K: Any) -> tuple[Fraction, Fraction]:
    fa, fk = Fraction(float(a)), Fraction(float(K))
    if abs(fa) < 1:
        raise ValueError(f"a must satisfy |a| >= 1 (section 1.1); got {a!r}")
    if fk == 0:
        raise ValueError(f"K must be nonzero for the recovery formula; got {K!r}")
    return fa, fk


def exact_states(gains: Sequence[float], a: Any, K: Any, x0: Any = 1.0) -> list[Fraction]:
    """X_0..X_T with X_{t+1} = a (1 + B_t K) X_t, exactly (eq. sys; the product formula)."""
    fa, fk = _check(a, K)
    xs = [Fraction(float(x0))]
    for b in gains:
        xs.append(fa * (1 + Fraction(float(b)) * fk) * xs[-1])
    return xs


def exact_recovery(states: Sequence[Fraction], a: Any, K: Any) -> list[Fraction]:
    """B_t = (X_{t+1}/(a X_t) - 1)/K for every transition with X_t != 0, exactly."""
    fa, fk = _check(a, K)
    return [(states[t + 1] / (fa * states[t]) - 1) / fk for t in range(len(states) - 1) if states[t] != 0]


def mp_log_states(gains: Sequence[float], a: Any, K: Any, dps: int = 30) -> list[Any]:
    """log|X_t| - log|X_0| = sum_{tau<t} log|a (1 + B_tau K)| by mpmath (cumulative, ``dps`` digits)."""
    with mpmath.workdps(dps):
        ma, mk = mpmath.mpf(float(a)), mpmath.mpf(float(K))
        out, acc = [mpmath.mpf(0)], mpmath.mpf(0)
        for b in gains:
            acc += mpmath.log(abs(ma * (1 + mpmath.mpf(float(b)) * mk)))
            out.append(+acc)
        return out


def mp_growth_rate(name: str, a: Any, K: Any, dps: int = 20) -> Any:
    """log|a| + J(K) (section 1.1, the strong-law limit of (1/t) log|X_t|) with mpmath's J."""
    with mpmath.workdps(dps):
        return mpmath.log(abs(mpmath.mpf(float(a)))) + mpr.cost(mpr.mp_density(name), float(K), dps=dps)
