"""A channel density from a user's own vectorized pdf, validated (section 2.1).

:func:`from_callable` checks that the pdf is finite, nonnegative and normalized on the
support, and supplies what the user leaves out: rho' by a Richardson-extrapolated central
difference, the cdf from a fine Gauss--Legendre table, and a sampler by numerical inversion
(UNU.RAN's PINV, :func:`numerics.channel.sampling.pinv_sampler`, u-error <= 1e-12; should PINV
fail to set up on an unusual pdf, the first draw falls back to interpolating the cdf table).

Example
-------
>>> import numpy as np
>>> from numerics.channel.from_callable import from_callable
>>> from_callable(lambda b: np.full_like(b, 2.0), 0.5, 1.5)   # not normalized
Traceback (most recent call last):
...
ValueError: pdf must integrate to 1 on [0.5, 1.5] within 1e-10; its integral is 2.0
>>> rho = from_callable(lambda b: 2.0 * (b - 0.5), 0.5, 1.5, name="ramp")
>>> rho.assumptions().c2 is None            # smoothness undeclared: C^2 not verified
True
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

from numerics.channel.density import ArrayFn, Density, check_support
from numerics.channel.sampling import pinv_sampler

__all__ = ["from_callable"]


def _richardson_derivative(f: ArrayFn, lo: float, hi: float) -> ArrayFn:
    """rho' by a 4th-order central difference with Richardson extrapolation (one-sided at the ends)."""
    h0 = 1e-3 * (hi - lo)

    def d(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        h = np.minimum(h0, np.maximum(np.minimum(x - lo, hi - x), 0.0))
        central = h > 1e-6 * (hi - lo)
        out = np.empty_like(x)

        def cd(xx: np.ndarray, hh: np.ndarray) -> np.ndarray:
            return (f(xx + hh) - f(xx - hh)) / (2 * hh)

        if np.any(central):
            xc, hc = x[central], h[central]
            d1, d2 = cd(xc, hc), cd(xc, hc / 2)
            out[central] = (4 * d2 - d1) / 3
        if np.any(~central):
            xe = x[~central]
            sgn = np.where(xe - lo < hi - xe, 1.0, -1.0)
            hh = h0 * sgn
            # second-order one-sided difference
            out[~central] = (-3 * f(xe) + 4 * f(xe + hh) - f(xe + 2 * hh)) / (2 * hh)
        return out

    return d


def _as_float_array_fn(fn: Callable[[np.ndarray], np.ndarray]) -> ArrayFn:
    """fn with float input and a float output of the input's shape (a constant broadcasts)."""

    def f(x: np.ndarray) -> np.ndarray:
        y = np.asarray(fn(np.asarray(x, dtype=float)), dtype=float)
        return np.broadcast_to(y, np.shape(x)).astype(float)

    return f


def _check_kinks(kinks: tuple[float, ...], lo: float, hi: float) -> tuple[float, ...]:
    """The kinks sorted, each strictly inside (lo, hi)."""
    ks = tuple(sorted(float(k) for k in kinks))
    for k in ks:
        if not lo < k < hi:
            raise ValueError(f"kinks must lie strictly inside ({lo}, {hi}), got {k!r}")
    return ks


def _check_values(f: ArrayFn, lo: float, hi: float, ks: tuple[float, ...]) -> None:
    """f evaluates on an array over [lo, hi] to finite, nonnegative values (2001 points and the kinks)."""
    grid = np.unique(np.concatenate([np.linspace(lo, hi, 2001), np.asarray(ks)]))
    try:
        vals = f(grid)
    except Exception as exc:  # a user's callable may fail in any way
        raise ValueError(f"pdf could not be evaluated on an array over [{lo}, {hi}]: {exc}") from exc
    if not np.all(np.isfinite(vals)):
        bad = grid[~np.isfinite(vals)][0]
        raise ValueError(f"pdf must be finite on [{lo}, {hi}], got {f(np.array([bad]))[0]!r} at b = {bad!r}")
    if np.any(vals < 0):
        bad = grid[vals < 0][0]
        raise ValueError(f"pdf must be nonnegative on [{lo}, {hi}] (valid range: [0, inf)), got {f(np.array([bad]))[0]!r} at b = {bad!r}")


def _check_normalized(f: ArrayFn, lo: float, hi: float, ks: tuple[float, ...], norm_tol: float) -> None:
    """|int_lo^hi f - 1| <= norm_tol, by scipy.integrate.quad on each piece between the kinks."""
    pts = (lo, *ks, hi)
    total = 0.0
    for a, b in zip(pts[:-1], pts[1:]):
        val, _ = scipy.integrate.quad(lambda x: float(f(np.array([x]))[0]), a, b, epsabs=1e-14, epsrel=1e-13, limit=200)
        total += val
    if abs(total - 1.0) > norm_tol:
        raise ValueError(f"pdf must integrate to 1 on [{lo}, {hi}] within {norm_tol:g}; its integral is {total!r}")


def _cdf_table(f: ArrayFn, lo: float, hi: float, ks: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(grid, cumulative) on 2^14 + 1 points and the kinks: 8-node Gauss--Legendre per cell, normalized."""
    cgrid = np.unique(np.concatenate([np.linspace(lo, hi, 2**14 + 1), np.asarray(ks)]))
    x0, w0 = np.polynomial.legendre.leggauss(8)
    mids = 0.5 * (cgrid[1:] + cgrid[:-1])
    half = 0.5 * (cgrid[1:] - cgrid[:-1])
    cell = np.sum(f(mids[:, None] + half[:, None] * x0) * w0, axis=1) * half
    cum = np.concatenate([[0.0], np.cumsum(cell)])
    cum /= cum[-1]
    return cgrid, cum


def from_callable(
    pdf: Callable[[np.ndarray], np.ndarray],
    lo: float,
    hi: float,
    *,
    dpdf: Optional[Callable[[np.ndarray], np.ndarray]] = None,
    kinks: tuple[float, ...] = (),
    smoothness: Optional[float] = None,
    sampler: Optional[Callable[[np.random.Generator, int], np.ndarray]] = None,
    name: str = "callable",
    norm_tol: float = 1e-10,
) -> Density:
    """A density from a user's vectorized ``pdf`` (validated).

    The pdf must be finite and nonnegative on ``[lo, hi]`` and integrate to 1
    within ``norm_tol`` (adaptive quadrature split at the kinks).  Without
    ``dpdf`` the derivative is a Richardson-extrapolated central difference
    (about 1e-10 relative).  Without ``sampler``, draws are by numerical inversion
    (PINV, u-error <= 1e-12; inverse-cdf interpolation on a 2^14-point grid if PINV
    cannot be set up).  Without ``smoothness`` the C^2 part of
    Assumption 2 is reported as unverified (``None``).
    """
    lo, hi = check_support(lo, hi)
    if not callable(pdf):
        raise ValueError(f"pdf must be callable, got {type(pdf).__name__}")
    ks = _check_kinks(kinks, lo, hi)
    f = _as_float_array_fn(pdf)
    _check_values(f, lo, hi, ks)
    _check_normalized(f, lo, hi, ks, norm_tol)
    dd = _as_float_array_fn(dpdf if dpdf is not None else _richardson_derivative(f, lo, hi))
    cgrid, cum = _cdf_table(f, lo, hi, ks)

    def cdf(x: np.ndarray) -> np.ndarray:
        return np.interp(x, cgrid, cum)

    pinv = pinv_sampler(f, lo, hi, center=float(cgrid[np.argmax(np.diff(cum))]))
    use_table = []

    def default_sampler(rng: np.random.Generator, n: int) -> np.ndarray:
        if not use_table:
            try:
                return pinv(rng, n)
            except Exception:  # UNU.RAN could not set up PINV on this pdf: interpolate the cdf table
                use_table.append(True)
        return np.interp(rng.random(n), cum, cgrid)

    return Density(
        name=name,
        lo=lo,
        hi=hi,
        _pdf=f,
        _dpdf=dd,
        _sampler=sampler or default_sampler,
        _cdf=cdf,
        kinks=ks,
        smoothness=math.nan if smoothness is None else float(smoothness),
        endpoint_singular=(smoothness is None, smoothness is None),
        family="callable",
        params=(),
        scale=(hi - lo) / 16.0,
    )
