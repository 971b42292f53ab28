r"""Samplers of the channel families: exact inverse cdfs, and UNU.RAN's PINV for the rest.

Every sampler is a function ``(rng, n) -> n draws`` that consumes the ``numpy.random.Generator``
it is given (one uniform per draw: inversion), so a seed fixes the draws.

* :func:`uniform_sampler` -- the exact inverse cdf ``lo + (hi - lo) U``;
* :func:`triangular_sampler` -- the exact inverse cdf of the triangular law, as
  ``Generator.triangular`` computes it;
* :func:`truncnorm_sampler` -- the exact inverse cdf of N(mu, sigma^2) on [lo, hi],
  ``mu + sigma ndtri(Phi(alpha) + U (Phi(beta) - Phi(alpha)))`` on the side of the mean where
  the Phi values are small (mirrored otherwise); its u-error is ~1e-16/Z for the mass Z, so it
  is used for Z >= 1e-3 and PINV below;
* :func:`pinv_sampler` -- numerical inversion by ``scipy.stats.sampling.NumericalInversePolynomial``
  (UNU.RAN's PINV: Newton interpolation of the inverse cdf on adaptively chosen intervals, with
  the u-error ``|U - F(X)|`` held below ``u_resolution = 1e-12``); used for the Beta, the
  truncated normal and a user's callable pdf.  The PINV table is built on the first draw
  (a few ms), then shared; its setup is guarded by a lock (the audit runs a worker thread).

Cost on 1e7 draws (``python -m benchmarks.bench_samplers``): about 1-6x
``Generator.random`` -- the inverse-cdf ones are a few vectorized operations on ``rng.random``,
PINV is a table lookup and a degree-5 polynomial per draw, in C.

Example
-------
>>> import numpy as np
>>> draw = pinv_sampler(lambda x: x * (1.0 - x), 0.0, 1.0)        # Beta(2, 2), unnormalized
>>> x = draw(np.random.default_rng(0), 100_000)
>>> bool(abs(x.mean() - 0.5) < 0.01), bool(x.min() >= 0.0 and x.max() <= 1.0)
(True, True)
>>> u = np.linspace(0.0, 1.0, 1001); xu = draw.ppf(u)
>>> bool(np.max(np.abs(3 * xu**2 - 2 * xu**3 - u)) <= 1e-12)      # u-error against the exact cdf
True
"""

from __future__ import annotations

import math
import threading
from typing import Callable, Optional

import numpy as np

__all__ = ["U_RESOLUTION", "Sampler", "uniform_sampler", "triangular_sampler", "truncnorm_sampler", "pinv_sampler", "PinvSampler"]

#: the u-error bound every numerical-inversion sampler is built to (issue 14: <= 1e-12)
U_RESOLUTION = 1e-12

Sampler = Callable[[np.random.Generator, int], np.ndarray]

#: draws per block of the inverse-cdf samplers that take several passes (the truncated normal): 2^16 doubles
#: (512 KiB) stay in the cache between the passes; the uniforms are drawn block by block from the same stream,
#: so the draws are those of one ``rng.random(n)``
_BLOCK = 1 << 16


def uniform_sampler(lo: float, hi: float) -> Sampler:
    """Draws of U[lo, hi] by the exact inverse cdf ``lo + (hi - lo) u``."""
    L = hi - lo

    def draw(rng: np.random.Generator, n: int) -> np.ndarray:
        x = rng.random(n)
        x *= L
        x += lo
        return x

    return draw


def triangular_sampler(lo: float, apex: float, hi: float) -> Sampler:
    """Draws of the triangular law on [lo, hi] with mode ``apex`` (exact inverse cdf, numpy's)."""

    def draw(rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.triangular(lo, apex, hi, n)

    return draw


def truncnorm_sampler(mu: float, sigma: float, lo: float, hi: float) -> Sampler:
    """Draws of N(mu, sigma^2) truncated to [lo, hi] by its exact inverse cdf (PINV for a mass < 1e-3)."""
    import scipy.special

    sgn = -1.0 if (lo + hi) > 2.0 * mu else 1.0  # work on the side where Phi(alpha) <= 1/2
    a, b = sorted((sgn * (lo - mu) / sigma, sgn * (hi - mu) / sigma))
    pa = float(scipy.special.ndtr(a))
    z = float(scipy.special.ndtr(b)) - pa
    if not z >= 1e-3:
        return pinv_sampler(lambda x: np.exp(-0.5 * ((x - mu) / sigma) ** 2), lo, hi, center=min(max(mu, lo), hi))
    scale = sgn * sigma
    pb = pa + z
    width = pb - pa  # Generator.uniform(pa, pb)'s pa + (pb - pa) U, the same bits

    def draw(rng: np.random.Generator, n: int) -> np.ndarray:
        x = np.empty(int(n))
        for i in range(0, x.size, _BLOCK):  # block by block in cache: one pass over memory instead of five
            blk = x[i : i + _BLOCK]
            rng.random(out=blk)
            blk *= width
            blk += pa
            scipy.special.ndtri(blk, out=blk)
            blk *= scale
            blk += mu
            np.clip(blk, lo, hi, out=blk)
        return x

    return draw


class _Dist:
    """The pdf as UNU.RAN's scalar callback: ``scalar_pdf`` if given (a float -> float function, fast
    for PINV's setup), else the vectorized ``pdf`` on a one-point array."""

    def __init__(self, pdf: Callable[[np.ndarray], np.ndarray], scalar_pdf: Optional[Callable[[float], float]] = None):
        self._pdf = pdf
        if scalar_pdf is not None:
            self.pdf = scalar_pdf  # type: ignore[method-assign]

    def pdf(self, x: float) -> float:
        return float(np.asarray(self._pdf(np.asarray([x], dtype=float))).reshape(-1)[0])


class PinvSampler:
    """``(rng, n) -> draws`` by ``NumericalInversePolynomial`` on ``[lo, hi]`` (built on first use)."""

    def __init__(self, pdf: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, *,
                 center: Optional[float] = None, u_resolution: float = U_RESOLUTION,
                 scalar_pdf: Optional[Callable[[float], float]] = None) -> None:
        self._pdf, self._scalar_pdf, self.lo, self.hi = pdf, scalar_pdf, float(lo), float(hi)
        c = 0.5 * (lo + hi) if center is None else float(center)
        self.center = min(max(c, lo + 1e-6 * (hi - lo)), hi - 1e-6 * (hi - lo))
        self.u_resolution = float(u_resolution)
        self._gen = None
        self._lock = threading.Lock()

    @property
    def generator(self):
        """The UNU.RAN PINV object (``scipy.stats.sampling.NumericalInversePolynomial``)."""
        if self._gen is None:
            with self._lock:
                if self._gen is None:
                    import warnings

                    from scipy.stats.sampling import NumericalInversePolynomial

                    with warnings.catch_warnings():  # UNU.RAN's notes on its own choices (e.g. moving the center)
                        warnings.simplefilter("ignore", RuntimeWarning)
                        self._gen = NumericalInversePolynomial(
                            _Dist(self._pdf, self._scalar_pdf), domain=(self.lo, self.hi), center=self.center,
                            u_resolution=self.u_resolution, random_state=np.random.default_rng(0))
        return self._gen

    def __call__(self, rng: np.random.Generator, n: int) -> np.ndarray:
        g = self.generator
        with self._lock:  # rvs swaps the generator's uniform source for ``rng`` during the call
            x = g.rvs(int(n), random_state=rng)
        x = np.asarray(x, dtype=float).reshape(-1)
        np.clip(x, self.lo, self.hi, out=x)
        return x

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The (approximate) inverse cdf at ``u``: what a draw returns for the uniform ``u``."""
        return np.clip(np.asarray(self.generator.ppf(u), dtype=float), self.lo, self.hi)


def pinv_sampler(pdf: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, *, center: Optional[float] = None,
                 u_resolution: float = U_RESOLUTION, scalar_pdf: Optional[Callable[[float], float]] = None) -> PinvSampler:
    """A :class:`PinvSampler` for the (possibly unnormalized) vectorized ``pdf`` on ``[lo, hi]``.

    ``center``: a point where the pdf is clearly positive (default the midpoint).  ``u_resolution``
    must lie in [1e-15, 1e-5] (UNU.RAN's range).  ``scalar_pdf``: the same pdf (up to a constant)
    as a float -> float function, to speed up the setup (thousands of scalar calls).
    """
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ValueError(f"need finite lo < hi, got lo = {lo!r}, hi = {hi!r}")
    if not 1e-15 <= u_resolution <= 1e-5:
        raise ValueError(f"u_resolution must lie in [1e-15, 1e-5], got {u_resolution!r}")
    return PinvSampler(pdf, lo, hi, center=center, u_resolution=u_resolution, scalar_pdf=scalar_pdf)
