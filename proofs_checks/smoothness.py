"""Is a density C^2 on its closed support?  Computed from its values, not read from a declaration.

Assumption 2 (asm:regularity) asks rho in C^2([b_min, b_max]).  On the uniform grid x_i = lo + i h
the finite-difference second derivative D2_i = (rho(x_(i+1)) - 2 rho(x_i) + rho(x_(i-1)))/h^2 is
evaluated in mpmath, and J(h) = max_i |D2_(i+1) - 2 D2_i + D2_(i-1)| (its second difference) is
compared at h and h/2:

* rho'' continuous and piecewise C^3: J(h) = O(h) (a jump of rho''' only) or O(h^2) (smooth) shrinks;
* a jump j of rho'' anywhere (a grid never misses it: some stencil straddles it): J(h) ~ j stays;
* a jump of rho' (a kink) or rho'' unbounded at an end: J(h) grows like 1/h.

So rho is reported C^2 iff J(h/2) <= :data:`C2_SHRINK` J(h), or J(h/2) is at the rounding floor
(a polynomial of degree <= 3, whose fourth differences vanish).

Example
-------
>>> from proofs_checks.references.mp import mp_density
>>> c2_closed_interval(mp_density("D2")).c2, c2_closed_interval(mp_density("D4")).c2
(True, False)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mpmath

__all__ = ["C2_SHRINK", "C2Result", "c2_closed_interval"]

#: J(h/2)/J(h) is 1/4 for a smooth density, 1/2 with a jump of rho''' (still C^2), ~1 with a jump
#: of rho'' and ~2 with a jump of rho'; 0.75 is halfway between 1/2 and 1.
C2_SHRINK = 0.75
#: the rounding floor of D2 at 30 digits and h >= 1/1600 is ~1e-30 h^-2 < 1e-23; 1e-18 (relative to
#: max |D2| + 1) marks "no fourth difference at all" (a cubic or lower)
_FLOOR = 1e-18


@dataclass(frozen=True)
class C2Result:
    """``c2``: rho in C^2 on [lo, hi] by the test above; ``jump_h`` = J(h), ``jump_h2`` = J(h/2),
    ``ratio`` = J(h/2)/J(h) (0 when J(h) is at the rounding floor), ``where`` = the abscissa of the largest
    jump at h/2, ``n`` = intervals of the coarse grid."""

    c2: bool
    jump_h: float
    jump_h2: float
    ratio: float
    where: float
    n: int


def _jumps(rho: Any, n: int) -> tuple[mpmath.mpf, mpmath.mpf, mpmath.mpf]:
    lo, hi = rho.lo, rho.hi
    h = (hi - lo) / n
    f = [rho.pdf(lo + i * h) for i in range(n + 1)]
    d2 = [(f[i + 1] - 2 * f[i] + f[i - 1]) / h ** 2 for i in range(1, n)]
    diffs = [abs(d2[i + 1] - 2 * d2[i] + d2[i - 1]) for i in range(1, len(d2) - 1)]
    j = max(range(len(diffs)), key=lambda i: diffs[i])
    return diffs[j], lo + (j + 2) * h, max(abs(v) for v in d2)


def c2_closed_interval(rho: Any, n: int = 400, dps: int = 30) -> C2Result:
    """The C^2 test on ``rho`` (an :class:`~proofs_checks.references.mp.MpDensity`: ``lo``, ``hi``, ``pdf``)
    with grids of ``n`` and ``2 n`` intervals at ``dps`` digits."""
    if not isinstance(n, int) or n < 20:
        raise ValueError(f"n (grid intervals) must be an integer >= 20; got {n!r}")
    with mpmath.workdps(dps):
        j1, _, s1 = _jumps(rho, n)
        j2, where, s2 = _jumps(rho, 2 * n)
        floor = _FLOOR * (1 + max(s1, s2))
        at_floor = j2 <= floor
        ratio = float(j2 / j1) if j1 > floor else 0.0
        c2 = bool(at_floor or j2 <= C2_SHRINK * j1)
        return C2Result(c2, float(j1), float(j2), ratio, float(where), n)
