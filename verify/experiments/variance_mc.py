"""The Monte-Carlo kernel of figure 1 (fig:variance): sample variances of psi and psi~ over an eps grid.

:func:`mc_moments` evaluates, for every run (row) of draws, the naive psi and the paired psi~ at
every eps of the grid at once (eps is the middle axis): one set of draws per seed serves the whole
grid, and the eps-free numerators and rho are evaluated once per draw.  :mod:`verify.experiments.variance`
runs it in blocks of :data:`CHUNK_ELEMENTS`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from numerics.estimators.checks import density_fn
from numerics.estimators.pairing import odd_weight

__all__ = ["CHUNK_ELEMENTS", "mc_moments"]

#: elements (seeds x eps x samples) of one block of :func:`mc_moments`: bounds each temporary to 128 MiB
CHUNK_ELEMENTS = 2**24


def mc_moments(B: np.ndarray, k: float, eps: np.ndarray, eps_p: np.ndarray, rho: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per run (rows of ``B``): the sample variances (ddof = 1) of psi(B; k, eps) for every ``eps`` and
    of psi~(B; k, eps) for every ``eps_p``, and the sample means of psi~ -- shapes (rows, n_eps).

    The same operations, in the same order, as ``naive_psi`` and ``paired_psi`` eps by eps (so the
    same values): psi = B u/(u^2 + eps^2), u = 1 + Bk; psi~ = (k s^2 - s D)/((ks)^2 + eps^2) on the
    pairing zone |s| <= delta_K (s = B - b_s, D the odd weight of rho), (b_s + s) ks/((ks)^2 + eps^2)
    off it.  The eps-free numerators and rho are evaluated once; eps is the middle axis.

    >>> import numpy as np, numerics
    >>> from numerics.estimators import naive_psi, paired_psi
    >>> d2 = numerics.paper_density("D2"); B = d2.sample(np.random.default_rng(0), (2, 1000)); e = np.array([1e-1, 1e-4])
    >>> vn, vp, mp = mc_moments(B, -0.93, e, e, d2)
    >>> bool(np.array_equal(vn[:, 1], np.var(naive_psi(B, -0.93, 1e-4), axis=1, ddof=1)))
    True
    >>> bool(np.array_equal(mp[:, 0], np.mean(paired_psi(B, -0.93, 1e-1, d2), axis=1)))
    True
    """
    e2 = (np.asarray(eps, dtype=float) ** 2)[None, :, None]
    e2p = (np.asarray(eps_p, dtype=float) ** 2)[None, :, None]
    u = 1.0 + B * k
    var_n = np.var((B * u)[:, None, :] / ((u * u)[:, None, :] + e2), axis=2, ddof=1)
    lo, hi = rho.lo, rho.hi
    bs = -1.0 / k
    delta = min(bs - lo, hi - bs) if lo < bs < hi else 0.0
    s = B - bs
    v = k * s
    num = (bs + s) * v
    pair = (delta > 0.0) & (np.abs(s) <= delta)
    if np.any(pair):
        dens = density_fn(rho, "rho")
        sp = s[pair]
        D = odd_weight(dens(np.clip(bs + sp, lo, hi)), dens(np.clip(bs - sp, lo, hi)))
        num[pair] = k * sp * sp - sp * D
    psi_p = num[:, None, :] / ((v * v)[:, None, :] + e2p)
    return var_n, np.var(psi_p, axis=2, ddof=1), np.mean(psi_p, axis=2)
