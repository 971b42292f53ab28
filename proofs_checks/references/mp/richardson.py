r"""Richardson extrapolation in mpmath (limits of cutoff / eps sequences).

For a(x_k) = L + sum_j c_j x_k^{p_j} with x_k = x_0 / r^k, each column of the table
eliminates one power:

.. math:: T_{j}[i] = \frac{r^{p_j} T_{j-1}[i+1] - T_{j-1}[i]}{r^{p_j} - 1},

and the error estimate is |T_n - T_{n-1}| on the last diagonal.

>>> import mpmath
>>> xs = [mpmath.mpf(1) / 10 / 2**k for k in range(8)]
>>> lim, err, _ = richardson([mpmath.mpf(1) / 3 + x / (1 - x) for x in xs], 2, dps=20)
>>> bool(abs(lim - mpmath.mpf(1) / 3) < 1e-12), bool(err < 1e-10)
(True, True)
"""

from __future__ import annotations

from typing import Optional

import mpmath
from mpmath import mpf

from proofs_checks.references.mp.precision import DEFAULT_DPS, GUARD_DPS, Exact, round_to, to_mpf

__all__ = ["richardson"]


def richardson(values: list, ratio: Exact = 2, powers: Optional[list[int]] = None, dps: int = DEFAULT_DPS) -> tuple[mpf, mpf, list]:
    """Richardson extrapolation of a(x_k) = L + sum_j c_j x_k^{p_j}, x_k = x_0 / ratio^k.

    ``values`` are a(x_0), a(x_1), ...; ``powers`` default 1, 2, 3, ....
    Returns (limit, error estimate = |last diagonal - previous diagonal|, the table's diagonal).
    """
    with mpmath.workdps(dps + GUARD_DPS):
        r = to_mpf(ratio)
        n = len(values)
        ps = powers or list(range(1, n))
        table = [[mpf(v) for v in values]]
        for j in range(1, n):
            f = r ** ps[j - 1]
            prev = table[-1]
            table.append([(f * prev[i + 1] - prev[i]) / (f - 1) for i in range(len(prev) - 1)])
        diag = [row[-1] for row in table]
        err = abs(diag[-1] - diag[-2]) if n > 1 else mpmath.inf
        return round_to(diag[-1], dps), round_to(err, dps), [round_to(d, dps) for d in diag]
