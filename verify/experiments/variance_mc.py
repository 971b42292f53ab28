"""The Monte-Carlo kernel of figure 1 (fig:variance): sample variances of psi and psi~ over an eps grid.

:func:`mc_moments` evaluates, for every run (row) of draws, the naive psi and the paired psi~ at
every eps of the grid (one set of draws per seed serves the whole grid; the eps-free numerators
and rho are evaluated once per draw).  Every run and every eps is evaluated at once, on blocks of
samples sized by :data:`BLOCK` (so that a block fits in L2), and the blocks' means and centred sums of squares are
combined exactly (Chan, Golub and LeVeque's pairwise update), so no (eps x samples) array is ever
formed (memory ~1 MiB instead of blocks of 2^24 elements; measured side by side at the paper's
12 x 4e5 on the 2-core machine, the four densities: 5.8 s with the earlier seed-chunked ``np.var``,
4.4 s blocked).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from numerics.estimators.checks import density_fn
from numerics.estimators.pairing import odd_weight

__all__ = ["BLOCK", "mc_moments"]

#: samples per block, whatever the number of runs (so a run's numbers do not depend on how many runs
#: share the call): 12 runs x 13 eps x 1024 float64 = 1.3 MiB, inside a core's L2; measured at the
#: paper's 12 x 4e5: 512-4096 within 5 % of each other, 256 pays 15 % of Python overhead
BLOCK = 1024


def _moments(a: np.ndarray, c: np.ndarray, e2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row r and eps index j: (mean, sum of squared deviations) over the samples of a[r] / (c[r] + e2[j]).

    Every row and eps at once, over blocks of BLOCK samples: each block's mean and centred sum of squares, merged into the running
    pair by M2 = M2_a + M2_b + d^2 n_a n_b / (n_a + n_b), d = mean_b - mean_a (Chan, Golub & LeVeque)."""
    rows, m = a.shape
    ne = e2.shape[0]
    width = BLOCK
    buf = np.empty((rows, ne, min(width, m)))
    mean = np.zeros((rows, ne))
    m2 = np.zeros((rows, ne))
    n = 0
    for s0 in range(0, m, width):  # blocks of samples (not one sample at a time)
        ab = a[:, None, s0:s0 + width]
        nb = ab.shape[2]
        t = buf[:, :, :nb]
        np.add(c[:, None, s0:s0 + width], e2, out=t)
        np.divide(ab, t, out=t)
        mb = t.sum(axis=2) / nb
        np.subtract(t, mb[:, :, None], out=t)
        m2b = np.einsum("rij,rij->ri", t, t)
        d = mb - mean
        tot = n + nb
        mean += d * (nb / tot)
        m2 += m2b + d * d * (n * nb / tot)
        n = tot
    return mean, m2


def mc_moments(B: np.ndarray, k: float, eps: np.ndarray, eps_p: np.ndarray, rho: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per run (rows of ``B``): the sample variances (ddof = 1) of psi(B; k, eps) for every ``eps`` and
    of psi~(B; k, eps) for every ``eps_p``, and the sample means of psi~ -- shapes (rows, n_eps).

    The values of ``naive_psi`` and ``paired_psi`` eps by eps, to rounding (the blocked sums differ
    from ``np.var``'s pairwise sum by ~1e-14 relative): psi = B u/(u^2 + eps^2), u = 1 + Bk;
    psi~ = (k s^2 - s D)/((ks)^2 + eps^2) on the pairing zone |s| <= delta_K (s = B - b_s, D the odd
    weight of rho), (b_s + s) ks/((ks)^2 + eps^2) off it.

    >>> import numpy as np, numerics
    >>> from numerics.estimators import naive_psi, paired_psi
    >>> d2 = numerics.paper_density("D2"); B = d2.sample(np.random.default_rng(0), (2, 20000)); e = np.array([1e-1, 1e-4])
    >>> vn, vp, mp = mc_moments(B, -0.93, e, e, d2)
    >>> bool(np.allclose(vn[:, 1], np.var(naive_psi(B, -0.93, 1e-4), axis=1, ddof=1), rtol=1e-12, atol=0.0))
    True
    >>> bool(np.allclose(mp[:, 0], np.mean(paired_psi(B, -0.93, 1e-1, d2), axis=1), rtol=1e-12, atol=0.0))
    True
    """
    e2 = (np.asarray(eps, dtype=float) ** 2)[:, None]
    e2p = (np.asarray(eps_p, dtype=float) ** 2)[:, None]
    B = np.atleast_2d(np.asarray(B, dtype=float))
    rows, m = B.shape
    u = 1.0 + B * k
    a_n = B * u
    c_n = u * u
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
    _, m2_n = _moments(a_n, c_n, e2)
    mean_p, m2_p = _moments(num, v * v, e2p)
    return m2_n / (m - 1), m2_p / (m - 1), mean_p
