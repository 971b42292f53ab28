"""Kernel density estimate with order-s polynomial kernels (section 4.3, Algorithm 2).

The estimate of section 4.3 (``43-kernel-density-estimate``) is

    rho_hat(b) = 1/(n1 h) * sum_i kappa((b - B_i)/h),
    rho_hat'(b) = 1/(n1 h^2) * sum_i kappa'((b - B_i)/h),

with an order-s kernel kappa: C^1(R), supp kappa in [-1, 1], int kappa = 1,
int t^j kappa = 0 for j = 1..s-1.  Here kappa is the polynomial kernel

    kappa_s(t) = P_s(t) (1 - t^2)^2  on [-1, 1],   0 outside,

with P_s even of degree s - 2, solved *exactly* (rational arithmetic) from the
moment conditions.  The factor (1 - t^2)^2 makes kappa and kappa' vanish at
+-1, so kappa is C^1 on R (kappa'' jumps at +-1 by 8 P_s(1)).  s = 2 gives the
biweight 15/16 (1 - t^2)^2, s = 4 gives 105/64 (1 - 3t^2)(1 - t^2)^2.  Only even s
exist in this (symmetric) family: a symmetric kernel of order s is also of
order s + 1, so an odd smoothness s is served by the kernel of order s + 1.

Two evaluations are offered:

* ``pdf_exact`` / ``dpdf_exact``: the double sum itself, restricted (sorted
  sample + ``searchsorted``) to the samples within h of each query: at most
  O(n1) work per query, chunked so memory stays bounded.
* ``pdf`` / ``dpdf``: the binned-FFT scheme of section 5.6 ("Computational
  complexity vs. sample complexity"): linear binning of the sample on a grid
  of spacing Delta = h/M (M an integer, the *points per bandwidth*), one FFT
  convolution per Taylor coefficient, then O(1) evaluation per query.  Because
  h = M Delta, the binned estimate restricted to a grid cell
  [g_k, g_k + Delta) is *exactly* a polynomial of degree s + 2 in the cell
  offset u, with coefficients

      a_m[k] = 1/(n1 h) * sum_l c[k - l] * kappa^(m)(l/M) / (m! M^m),  l = -M..M-1,

  (c = linearly binned counts).  The table a_m[k] is built with
  ``numpy.fft`` (zero-padded), and a query costs one Horner evaluation.  The
  only approximation left is the linear binning.  Binning replaces each
  sample's contribution B -> kappa((b - B)/h) by its piecewise-linear
  interpolant on the grid; on the two cells that contain the kernel's
  breakpoints b -+ h that interpolant has an O(Delta) error for the
  derivative (kappa' has a kink there), so those (O(1) expected) samples are
  corrected exactly at query time, found in O(1) from a cell index.  The rest
  satisfy the interpolation bound, which gives the a-posteriori guarantee

      |rho_tilde - rho_hat| <= Delta^2/8 * sup|kappa''|  * N / (n1 h^3),
      |rho_tilde' - rho_hat'| <= Delta^2/8 * sup|kappa'''| * N / (n1 h^4),

  where N = the largest number of samples in a window of length 2(h + Delta).
  ``kde`` chooses M (hence Delta and the grid size) so that both bounds are
  <= rtol * max rho_hat and <= rtol * max |rho_hat'| (default rtol = 1e-6), checks
  this after the build, and stores the bounds on the result.

Bandwidths: ``algorithm2_bandwidth`` (Algorithm 2: c_h * stdev * (log n1/n1)^{1/(2s+1)},
stdev with ddof = 1) and ``lemma_bandwidth`` (lem:uniform-kde-rates:
c_h * (log n1/n1)^{1/(2s+1)}).  ``sup_errors`` and ``measure_kde_rates`` measure
the sup-norm errors nu_{n1}, nu'_{n1} of lem:uniform-kde-rates on an interior
interval I and fit their log-log slopes against log n1/n1 (they are reported,
not asserted: the predicted exponents are s/(2s+1) and (s-1)/(2s+1)).

Example
-------
>>> import numpy as np
>>> from numerics import paper_density
>>> from numerics.kde import kde, algorithm2_bandwidth
>>> x = paper_density("D2").sample(np.random.default_rng(0), 1000)
>>> est = kde(x, algorithm2_bandwidth(x, 2), s=2)
>>> bool(abs(est.pdf(1.0) - est.pdf_exact(1.0)) <= 1e-6 * est.max_pdf_nodes)
True
>>> float(est.pdf(3.0))            # beyond the sample range +- h
0.0
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Iterator, Optional, Protocol, Sequence

import numpy as np

from numerics.validation import check_finite_array, check_int_at_least, check_positive

__all__ = [
    "Kernel",
    "KDE",
    "SupErrors",
    "KDERates",
    "MAX_KERNEL_ORDER",
    "DEFAULT_RTOL",
    "order_s_kernel",
    "kde",
    "algorithm2_bandwidth",
    "lemma_bandwidth",
    "sup_errors",
    "measure_kde_rates",
]

#: largest supported kernel order: beyond it the monomial coefficients of kappa_s
#: exceed ~1e4 and float64 evaluation loses more than ~4 digits to cancellation.
MAX_KERNEL_ORDER = 12

#: default accuracy target of the binned evaluation relative to max rho_hat (and max|rho_hat'|).
DEFAULT_RTOL = 1e-6

#: smallest points-per-bandwidth M (the pilot grid and the floor of the final grid).
_M_MIN = 16

#: cap on the binned table (cells x Taylor coefficients, float64): 2^23 entries = 64 MiB.
_MAX_TABLE_ENTRIES = 2**23

#: the binned build is retried with a larger M at most this many times when the a-posteriori check fails.
_MAX_REFINEMENTS = 4

#: query chunk of the binned evaluation and element budget of one exact-evaluation block (memory bound).
_QUERY_CHUNK = 2**16
_EXACT_BLOCK = 2**22


# =============================================================================
# kernels
# =============================================================================
def _bump_moment(m: int) -> Fraction:
    """int_{-1}^{1} t^{2m} (1 - t^2)^2 dt, exactly."""
    return 2 * (Fraction(1, 2 * m + 1) - Fraction(2, 2 * m + 3) + Fraction(1, 2 * m + 5))


def _solve_exact(a: list[list[Fraction]], rhs: list[Fraction]) -> list[Fraction]:
    """Gauss-Jordan elimination over the rationals (the systems here are tiny)."""
    n = len(rhs)
    a = [row[:] for row in a]
    rhs = rhs[:]
    for i in range(n):
        p = next(r for r in range(i, n) if a[r][i] != 0)
        a[i], a[p] = a[p], a[i]
        rhs[i], rhs[p] = rhs[p], rhs[i]
        for r in range(n):
            if r != i and a[r][i] != 0:
                f = a[r][i] / a[i][i]
                a[r] = [x - f * y for x, y in zip(a[r], a[i])]
                rhs[r] -= f * rhs[i]
    return [rhs[i] / a[i][i] for i in range(n)]


def _check_order(s: Any) -> int:
    if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 2 or s % 2 or s > MAX_KERNEL_ORDER:
        raise ValueError(
            f"s (kernel order) must be an even integer in [2, {MAX_KERNEL_ORDER}] (symmetric order-s kernels "
            f"have even order; use s + 1 for an odd smoothness exponent), got {s!r}"
        )
    return int(s)


def _check_smoothness(s: Any) -> int:
    if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 2:
        raise ValueError(f"s (smoothness exponent) must be an integer >= 2 (valid range: [2, inf)), got {s!r}")
    return int(s)


def _poly_sup_bound(c: np.ndarray) -> float:
    """A rigorous (up to float rounding) upper bound of sup_{[-1,1]} |p| for monomial coefficients c.

    max over a uniform grid of spacing d plus (d/2) * sup|p'|, with sup|p'| <= sum |coef of p'|.
    """
    if c.size == 0:
        return 0.0
    t = np.linspace(-1.0, 1.0, 20001)
    d = t[1] - t[0]
    vmax = float(np.max(np.abs(np.polynomial.polynomial.polyval(t, c))))
    lip = float(np.sum(np.abs(np.polynomial.polynomial.polyder(c)))) if c.size > 1 else 0.0
    return (vmax + 0.5 * d * lip) * (1.0 + 1e-12)


@dataclass(frozen=True)
class Kernel:
    """An order-s polynomial kernel kappa_s(t) = P_s(t) (1 - t^2)^2 on [-1, 1] (section 4.3).

    Attributes
    ----------
    s: the order (even, 2 <= s <= MAX_KERNEL_ORDER): moments 1..s-1 vanish, moment s does not.
    coeffs: P_s(t) = sum_k coeffs[k] t^(2k), exact rationals (k = 0..s/2 - 1).
    poly: monomial coefficients of kappa_s on [-1, 1], exact rationals, degree s + 2.

    Example
    -------
    >>> k = order_s_kernel(2)
    >>> k.coeffs
    (Fraction(15, 16),)
    >>> k.moments(2)
    (Fraction(1, 1), Fraction(0, 1), Fraction(1, 7))
    """

    s: int
    coeffs: tuple[Fraction, ...]
    poly: tuple[Fraction, ...]

    @property
    def degree(self) -> int:
        return len(self.poly) - 1

    @functools.cached_property
    def _poly_f(self) -> np.ndarray:
        return np.array([float(c) for c in self.poly])

    @functools.cached_property
    def _p_f(self) -> np.ndarray:
        return np.array([float(c) for c in self.coeffs])

    def poly_derivative(self, m: int) -> np.ndarray:
        """Float monomial coefficients of kappa^(m) on [-1, 1] (the polynomial, not cut off)."""
        c = self._poly_f
        return np.polynomial.polynomial.polyder(c, m) if m else c.copy()

    def __call__(self, t: Any) -> np.ndarray:
        """kappa(t) = p(t^2) (1 - t^2)^2 for |t| < 1 (P_s(t) = p(t^2)), 0 otherwise (vectorized)."""
        t = np.asarray(t, dtype=float)
        t2 = t * t
        one = 1.0 - t2
        val = np.polynomial.polynomial.polyval(t2, self._p_f) * one * one
        return np.where(one > 0.0, val, 0.0)

    def derivative(self, t: Any) -> np.ndarray:
        """kappa'(t) = 2t (1 - t^2) [p'(t^2)(1 - t^2) - 2 p(t^2)] for |t| < 1 (P_s(t) = p(t^2)), 0 otherwise."""
        t = np.asarray(t, dtype=float)
        t2 = t * t
        one = 1.0 - t2
        p = np.polynomial.polynomial.polyval(t2, self._p_f)
        dp = np.polynomial.polynomial.polyval(t2, np.polynomial.polynomial.polyder(self._p_f)) if self._p_f.size > 1 else 0.0
        val = 2.0 * t * one * (dp * one - 2.0 * p)
        return np.where(one > 0.0, val, 0.0)

    def _eval_near(self, t: np.ndarray, deriv: bool) -> np.ndarray:
        """kappa (or kappa') on the direct-sum windows (|t| <= 1 + rounding), in place; the cut-off is max(1 - t^2, 0)."""
        t2 = t * t
        one = np.maximum(1.0 - t2, 0.0)
        c = self._p_f
        p = np.full_like(t, c[-1])
        for ck in c[-2::-1]:
            p *= t2
            p += ck
        if not deriv:
            p *= one
            p *= one
            return p
        # kappa' = 2t(1 - t^2)[p'(t^2)(1 - t^2) - 2 p(t^2)]
        dc = np.polynomial.polynomial.polyder(c) if c.size > 1 else np.zeros(1)
        dp = np.full_like(t, dc[-1])
        for ck in dc[-2::-1]:
            dp *= t2
            dp += ck
        dp *= one
        dp -= 2.0 * p
        dp *= one
        dp *= 2.0 * t
        return dp

    def moments(self, jmax: int) -> tuple[Fraction, ...]:
        """(int t^j kappa(t) dt for j = 0..jmax), exact polynomial integration."""
        jmax = check_int_at_least("jmax", jmax, 0)
        out = []
        for j in range(jmax + 1):
            out.append(sum((c * Fraction(2, j + d + 1) for d, c in enumerate(self.poly) if (j + d) % 2 == 0), Fraction(0)))
        return tuple(out)

    @property
    def moment_s(self) -> Fraction:
        """mu_s = int t^s kappa (nonzero: the kernel has order exactly s)."""
        return self.moments(self.s)[self.s]

    @staticmethod
    def _integrate_square(c: Sequence[Fraction]) -> Fraction:
        tot = Fraction(0)
        for i, a in enumerate(c):
            for j, b in enumerate(c):
                if (i + j) % 2 == 0:
                    tot += a * b * Fraction(2, i + j + 1)
        return tot

    @property
    def roughness(self) -> Fraction:
        """R(kappa) = int kappa^2 (the variance constant of rho_hat), exact."""
        return self._integrate_square(self.poly)

    @property
    def derivative_roughness(self) -> Fraction:
        """R(kappa') = int kappa'^2 (the variance constant of rho_hat'), exact."""
        return self._integrate_square([d * c for d, c in enumerate(self.poly)][1:])

    @functools.cached_property
    def jump_second_derivative(self) -> Fraction:
        """kappa''(1-) = 8 P(1): the jump of kappa'' at t = +-1 (why kappa is C^1 but not C^2)."""
        return 8 * sum(self.coeffs, Fraction(0))

    def sup_abs(self, m: int) -> float:
        """Upper bound of sup_{-1<=t<=1} |kappa^(m)(t)| (one-sided limits included)."""
        return _poly_sup_bound(self.poly_derivative(m))


@functools.lru_cache(maxsize=None)
def _kernel_cached(s: int) -> Kernel:
    r = s // 2
    a = [[_bump_moment(k + j) for k in range(r)] for j in range(r)]
    rhs = [Fraction(1)] + [Fraction(0)] * (r - 1)
    p = _solve_exact(a, rhs)
    poly = [Fraction(0)] * (s + 3)
    for k, ak in enumerate(p):
        poly[2 * k] += ak
        poly[2 * k + 2] -= 2 * ak
        poly[2 * k + 4] += ak
    return Kernel(s=s, coeffs=tuple(p), poly=tuple(poly))


def order_s_kernel(s: int) -> Kernel:
    """The order-s kernel kappa_s(t) = P_s(t)(1 - t^2)^2 of section 4.3 (cached).

    P_s is the even polynomial of degree s - 2 with int kappa_s = 1 and
    int t^(2j) kappa_s = 0 for j = 1..s/2 - 1 (odd moments vanish by symmetry),
    solved in exact rational arithmetic.

    >>> order_s_kernel(4).coeffs
    (Fraction(105, 64), Fraction(-315, 64))
    """
    return _kernel_cached(_check_order(s))


# =============================================================================
# bandwidths
# =============================================================================
def lemma_bandwidth(n1: int, s: int, c_h: float = 1.0) -> float:
    """h_{n1} = c_h (log n1 / n1)^{1/(2s+1)} of lem:uniform-kde-rates.

    n1 >= 2 (log 1 = 0 would give h = 0); s is the smoothness exponent (integer >= 2).

    >>> round(lemma_bandwidth(100, 2), 6)
    0.540318
    """
    n1 = check_int_at_least("n1", n1, 2)
    s = _check_smoothness(s)
    c_h = check_positive("c_h", c_h)
    return c_h * (math.log(n1) / n1) ** (1.0 / (2 * s + 1))


def algorithm2_bandwidth(sample: Any, s: int, c_h: float = 1.0) -> float:
    """h = c_h * sigma_hat_B * (log n1 / n1)^{1/(2s+1)} of Algorithm 2 (section 5.3).

    sigma_hat_B = stdev(B_1..B_n1) is the sample standard deviation with ddof = 1
    (the unbiased-variance convention); n1 >= 2 and the sample must not be constant.

    >>> algorithm2_bandwidth([0.9, 1.1], 2) == 0.1 * 2 ** 0.5 * (math.log(2) / 2) ** 0.2
    True
    """
    x = _check_sample(sample)
    check_int_at_least("n1 (sample size)", x.size, 2)
    sd = float(np.std(x, ddof=1))
    if not sd > 0.0:
        raise ValueError(f"sample must not be constant: its standard deviation is {sd!r}, so h would be 0 (valid range: sd > 0)")
    return sd * lemma_bandwidth(x.size, s, c_h)


# =============================================================================
# the estimate
# =============================================================================
def _check_sample(sample: Any) -> np.ndarray:
    x = check_finite_array("sample", sample)
    if x.ndim != 1:
        raise ValueError(f"sample must be one-dimensional (B_1..B_n1), got shape {x.shape}")
    if x.size < 1:
        raise ValueError("sample must be non-empty: n1 = 0 (valid range: n1 >= 1)")
    return x


def _check_support(support: Any) -> Optional[tuple[float, float]]:
    if support is None:
        return None
    try:
        lo, hi = (float(v) for v in support)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"support must be a pair (lo, hi) of reals, got {support!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ValueError(f"support must satisfy finite lo < hi, got {support!r}")
    return (lo, hi)


def _as_output(b: Any, arr: np.ndarray, out: np.ndarray) -> Any:
    if np.ndim(b) == 0:
        return float(out.reshape(()))
    return out.reshape(arr.shape)


def _max_window_count(xs: np.ndarray, width: float) -> int:
    """max_b #{i: B_i in [b, b + width]} for a sorted sample (attained with b at a sample)."""
    return int(np.max(np.searchsorted(xs, xs + width, side="right") - np.arange(xs.size)))


def _taylor_rows(kernel: Kernel, M: int, nrows: int) -> np.ndarray:
    """q_m(l) = kappa^(m)(l/M) / (m! M^m) for l = -M..M-1, m = 0..nrows-1 (rows)."""
    lgrid = np.arange(-M, M, dtype=float) / M
    rows = np.empty((nrows, 2 * M))
    for m in range(nrows):
        rows[m] = np.polynomial.polynomial.polyval(lgrid, kernel.poly_derivative(m)) / (math.factorial(m) * float(M) ** m)
    return rows


@dataclass(frozen=True)
class _Grid:
    origin: float
    spacing: float
    M: int
    n_cells: int
    table: np.ndarray  # (n_cells, nrows) Taylor coefficients in the cell offset u
    cell_start: np.ndarray  # sorted-sample index where each cell starts, length n_cells + 1
    xpos: np.ndarray  # sorted sample in index units (B - origin)/spacing


def _build_grid(xs: np.ndarray, h: float, kernel: Kernel, M: int, nrows: int) -> _Grid:
    n = xs.size
    delta = h / M
    origin = float(xs[0]) - h - delta
    n_cells = int(math.ceil((float(xs[-1]) + h + delta - origin) / delta)) + 1
    xpos = (xs - origin) / delta
    j = np.clip(np.floor(xpos).astype(np.int64), 0, n_cells - 1)
    u = xpos - j
    counts = np.bincount(j, weights=1.0 - u, minlength=n_cells + 1) + np.bincount(j + 1, weights=u, minlength=n_cells + 1)
    rows = _taylor_rows(kernel, M, nrows)
    nfft = int(2 ** math.ceil(math.log2(counts.size + rows.shape[1])))
    fc = np.fft.rfft(counts, nfft)
    table = np.empty((n_cells, nrows))
    scale = 1.0 / (n * h)
    for m in range(nrows):
        full = np.fft.irfft(fc * np.fft.rfft(rows[m], nfft), nfft)
        table[:, m] = full[M : M + n_cells] * scale
    cell_start = np.concatenate([[0], np.cumsum(np.bincount(j, minlength=n_cells))])
    table.setflags(write=False)
    return _Grid(origin, delta, M, n_cells, table, cell_start, xpos)


@dataclass(frozen=True, eq=False)
class KDE:
    """rho_hat_{n1,h} of section 4.3 with exact and binned-FFT evaluation.

    Built by :func:`kde`.  ``sample`` is the sorted sample (read-only).
    ``pdf_error_bound`` / ``dpdf_error_bound``: proven bounds on |binned - exact| over
    all b; ``meets_rtol``: both are <= rtol * (max over grid nodes, minus the bound).
    ``points_per_bandwidth`` = M (grid spacing h/M), ``n_cells`` = grid size.
    """

    sample: np.ndarray = field(repr=False)
    h: float
    s: int
    kernel: Kernel
    support: Optional[tuple[float, float]]
    rtol: float
    points_per_bandwidth: int
    n_cells: int
    spacing: float
    pdf_error_bound: float
    dpdf_error_bound: float
    max_pdf_nodes: float
    max_abs_dpdf_nodes: float
    meets_rtol: bool
    _grid: _Grid = field(repr=False)

    @property
    def n1(self) -> int:
        return int(self.sample.size)

    @property
    def estimate_support(self) -> tuple[float, float]:
        """[min B - h, max B + h]: rho_hat vanishes outside."""
        return (float(self.sample[0]) - self.h, float(self.sample[-1]) + self.h)

    # ------------------------------------------------------------- exact
    def _exact(self, b: Any, deriv: bool) -> Any:
        arr = check_finite_array("b", b)
        q = arr.ravel()
        out = np.zeros(q.size)
        if q.size == 0:
            return _as_output(b, arr, out)
        order = np.argsort(q, kind="stable")
        qs = q[order]
        xs, h, n = self.sample, self.h, self.n1
        lo = np.searchsorted(xs, qs - h, side="left")
        hi = np.searchsorted(xs, qs + h, side="right")
        scale = 1.0 / (n * h * h) if deriv else 1.0 / (n * h)
        res = np.zeros(q.size)
        i, Q = 0, q.size
        while i < Q:
            width = max(int(hi[i] - lo[i]), 1)
            j = min(Q, i + max(1, _EXACT_BLOCK // width))
            while j > i + 1 and (j - i) * (int(hi[j - 1]) - int(lo[i])) > _EXACT_BLOCK:
                j = i + (j - i) // 2
            a0, a1 = int(lo[i]), int(hi[j - 1])
            if a1 > a0:
                t = (qs[i:j, None] - xs[None, a0:a1]) / h
                res[i:j] = self.kernel._eval_near(t, deriv).sum(axis=1) * scale
            i = j
        out[order] = res
        return _as_output(b, arr, out)

    def pdf_exact(self, b: Any) -> Any:
        """rho_hat(b) = 1/(n1 h) sum_i kappa((b - B_i)/h) by direct summation (O(n1) per query at most)."""
        return self._exact(b, deriv=False)

    def dpdf_exact(self, b: Any) -> Any:
        """rho_hat'(b) = 1/(n1 h^2) sum_i kappa'((b - B_i)/h) by direct summation."""
        return self._exact(b, deriv=True)

    # ------------------------------------------------------------ binned
    def _binned(self, b: Any, deriv: bool) -> Any:
        arr = check_finite_array("b", b)
        q_all = arr.ravel()
        out = np.zeros(q_all.size)
        g = self._grid
        lo_s, hi_s = self.estimate_support
        for c0 in range(0, q_all.size, _QUERY_CHUNK):
            qb = q_all[c0 : c0 + _QUERY_CHUNK]
            inside = (qb > lo_s) & (qb < hi_s)
            if not np.any(inside):
                continue
            idx_in = np.flatnonzero(inside)
            qq = (qb[idx_in] - g.origin) / g.spacing
            k = np.clip(np.floor(qq).astype(np.int64), 0, g.n_cells - 1)
            u = qq - k
            coef = g.table[k]  # (Q, D+1)
            D = coef.shape[1] - 1
            if deriv:
                val = D * coef[:, D]
                for m in range(D - 1, 0, -1):
                    val = val * u + m * coef[:, m]
                val = val / g.spacing
            else:
                val = coef[:, D].copy()
                for m in range(D - 1, -1, -1):
                    val = val * u + coef[:, m]
            val = val + self._kink_correction(qq, k, u, deriv)
            res = np.zeros(qb.size)
            res[idx_in] = val
            out[c0 : c0 + qb.size] = res
        return _as_output(b, arr, out)

    def _kink_correction(self, qq: np.ndarray, k: np.ndarray, u: np.ndarray, deriv: bool) -> np.ndarray:
        """exact minus binned contribution of the samples in cells k -+ M (those contain b -+ h)."""
        g = self._grid
        M = g.M
        cells = np.concatenate([k - M, k + M])
        qid = np.concatenate([np.arange(k.size), np.arange(k.size)])
        ok = (cells >= 0) & (cells < g.n_cells)
        cells, qid = cells[ok], qid[ok]
        start = g.cell_start[cells]
        cnt = g.cell_start[cells + 1] - start
        total = int(cnt.sum())
        if total == 0:
            return np.zeros(k.size)
        rep = np.repeat(np.arange(cells.size), cnt)
        offs = np.arange(total) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        sidx = start[rep] + offs
        qi = qid[rep]
        x = g.xpos[sidx]
        j = np.floor(x)
        ui = x - j
        pos = qq[qi]
        kk = k[qi] + u[qi]  # == pos up to rounding; the table is built in these index units
        f = self.kernel.derivative if deriv else self.kernel
        exact = f((pos - x) / M)
        binned = (1.0 - ui) * f((kk - j) / M) + ui * f((kk - j - 1.0) / M)
        scale = 1.0 / (self.n1 * self.h * self.h) if deriv else 1.0 / (self.n1 * self.h)
        return np.bincount(qi, weights=(exact - binned) * scale, minlength=k.size)

    def pdf(self, b: Any) -> Any:
        """Binned-FFT rho_hat(b): O(1) per query; |pdf - pdf_exact| <= pdf_error_bound; 0 beyond min B - h, max B + h."""
        return self._binned(b, deriv=False)

    def dpdf(self, b: Any) -> Any:
        """Binned-FFT rho_hat'(b): O(1) per query; |dpdf - dpdf_exact| <= dpdf_error_bound."""
        return self._binned(b, deriv=True)


def _bounds(xs: np.ndarray, h: float, kernel: Kernel, M: int) -> tuple[float, float]:
    """Binning error bounds (pdf, dpdf) for points-per-bandwidth M (see the module docstring)."""
    n = xs.size
    delta = h / M
    nmax = _max_window_count(xs, 2.0 * (h + delta))
    e0 = delta**2 / 8.0 * kernel.sup_abs(2) * nmax / (n * h**3)
    e1 = delta**2 / 8.0 * kernel.sup_abs(3) * nmax / (n * h**4)
    return float(e0), float(e1)


def kde(
    sample: Any,
    h: float,
    s: int = 2,
    support: Optional[tuple[float, float]] = None,
    rtol: float = DEFAULT_RTOL,
    points_per_bandwidth: Optional[int] = None,
) -> KDE:
    """Build rho_hat_{n1,h} (section 4.3) with the order-s kernel of :func:`order_s_kernel`.

    Grid choice (``points_per_bandwidth=None``): a pilot grid with M = 16 gives
    max rho_hat and max|rho_hat'| (minus their binning bounds); M is then the
    smallest integer with both bounds of the module docstring <= rtol times those
    maxima; after the build the check is repeated with the final grid's maxima and
    M enlarged if needed.  The grid spacing is h/M and the grid covers
    [min B - h - h/M, max B + h + 2h/M].  The table is capped at 2^23 entries;
    if that cap binds, ``meets_rtol`` is False and the bounds say how far off it is.

    ``support`` (optional): the known support [b_min, b_max]; a sample value outside
    it is a ValueError.

    >>> import numpy as np
    >>> est = kde(np.array([1.0]), 0.5)
    >>> round(est.pdf_exact(1.0), 12) == round(15 / 16 / 0.5, 12)
    True
    """
    x = _check_sample(sample)
    h = check_positive("h (bandwidth)", h)
    kernel = order_s_kernel(s)
    sup = _check_support(support)
    if sup is not None:
        bad = (x < sup[0]) | (x > sup[1])
        if np.any(bad):
            raise ValueError(
                f"sample has {int(bad.sum())} value(s) outside support [{sup[0]}, {sup[1]}], e.g. {float(x[bad][0])!r}"
            )
    rtol = check_positive("rtol", rtol)
    xs = np.sort(x)
    xs.setflags(write=False)
    nrows = kernel.degree + 1
    # n_cells ~ ((max B - min B)/h + 2) M + 4: the largest M whose table fits the cap
    span = (float(xs[-1]) - float(xs[0])) / h + 2.0
    m_cap = int((_MAX_TABLE_ENTRIES / nrows - 8) / span)
    if m_cap < 2:
        raise ValueError(
            f"h (bandwidth) = {h!r} is too small for the sample range {float(xs[-1]) - float(xs[0])!r}: the binned "
            f"grid would exceed {_MAX_TABLE_ENTRIES} table entries (valid range: h >= "
            f"{(float(xs[-1]) - float(xs[0])) * 2 * nrows / _MAX_TABLE_ENTRIES:.3g})"
        )
    m_min = min(_M_MIN, m_cap)
    if points_per_bandwidth is not None:
        M = check_int_at_least("points_per_bandwidth", points_per_bandwidth, 2)
        if M > m_cap:
            raise ValueError(
                f"points_per_bandwidth = {M} makes the binned table exceed {_MAX_TABLE_ENTRIES} entries "
                f"(valid range: [2, {m_cap}] for this sample and h)"
            )
        grid = _build_grid(xs, h, kernel, M, nrows)
    else:
        pilot = _build_grid(xs, h, kernel, m_min, 2)
        p0, p1 = _bounds(xs, h, kernel, m_min)
        a0 = float(np.max(pilot.table[:, 0]))
        a1 = float(np.max(np.abs(pilot.table[:, 1]))) / pilot.spacing
        a0 = a0 - p0 if a0 - p0 > 0.5 * a0 else 0.5 * a0
        a1 = a1 - p1 if a1 - p1 > 0.5 * a1 else 0.5 * a1
        need = max(p0 / (rtol * a0), p1 / (rtol * a1)) * m_min**2
        M = min(max(m_min, int(math.ceil(math.sqrt(need)))), m_cap)
        for _ in range(_MAX_REFINEMENTS + 1):
            grid = _build_grid(xs, h, kernel, M, nrows)
            e0, e1 = _bounds(xs, h, kernel, M)
            m0 = float(np.max(grid.table[:, 0]))
            m1 = float(np.max(np.abs(grid.table[:, 1]))) / grid.spacing
            ratio = max(e0 / (rtol * max(m0 - e0, 1e-300)), e1 / (rtol * max(m1 - e1, 1e-300)))
            if ratio <= 1.0 or M >= m_cap:
                break
            M = min(m_cap, int(math.ceil(M * math.sqrt(ratio) * 1.02)))
    e0, e1 = _bounds(xs, h, kernel, M)
    m0 = float(np.max(grid.table[:, 0]))
    m1 = float(np.max(np.abs(grid.table[:, 1]))) / grid.spacing
    ok = bool(e0 <= rtol * (m0 - e0) and e1 <= rtol * (m1 - e1))
    return KDE(
        sample=xs,
        h=h,
        s=kernel.s,
        kernel=kernel,
        support=sup,
        rtol=rtol,
        points_per_bandwidth=M,
        n_cells=grid.n_cells,
        spacing=grid.spacing,
        pdf_error_bound=e0,
        dpdf_error_bound=e1,
        max_pdf_nodes=m0,
        max_abs_dpdf_nodes=m1,
        meets_rtol=ok,
        _grid=grid,
    )


# =============================================================================
# sup-norm errors and rates (lem:uniform-kde-rates)
# =============================================================================
class _DensityLike(Protocol):
    def pdf(self, b: np.ndarray) -> np.ndarray: ...
    def dpdf(self, b: np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True)
class SupErrors:
    """nu = sup_I |rho_hat - rho| and nu' = sup_I |rho_hat' - rho'| on a grid of I (lem:uniform-kde-rates).

    Unpacks as ``nu, nu_prime = sup_errors(...)``.
    """

    nu: float
    nu_prime: float
    b_nu: float
    b_nu_prime: float
    interval: tuple[float, float]
    n_grid: int

    def __iter__(self) -> Iterator[float]:
        return iter((self.nu, self.nu_prime))


def _check_interval(interval: Any, name: str = "interval") -> tuple[float, float]:
    try:
        a, b = (float(v) for v in interval)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a pair (lo, hi) of reals, got {interval!r}") from exc
    if not (math.isfinite(a) and math.isfinite(b) and a < b):
        raise ValueError(f"{name} must satisfy finite lo < hi, got {interval!r}")
    return (a, b)


def sup_errors(est: KDE, rho: _DensityLike, interval: tuple[float, float], n_grid: int = 4001, exact: bool = False) -> SupErrors:
    """Sup over a uniform grid of n_grid points of I of |rho_hat - rho| and |rho_hat' - rho'|.

    ``exact=False`` uses the binned evaluation (its error is <= est.pdf_error_bound,
    negligible against nu); ``exact=True`` the direct sum.  The grid sup is a lower
    bound of the true sup (missing at most ~ (|I|/n_grid) * sup|rho_hat'' - rho''|).
    """
    a, b = _check_interval(interval)
    n_grid = check_int_at_least("n_grid", n_grid, 2)
    t = np.linspace(a, b, n_grid)
    f = est.pdf_exact if exact else est.pdf
    df = est.dpdf_exact if exact else est.dpdf
    e0 = np.abs(np.asarray(f(t)) - np.asarray(rho.pdf(t)))
    e1 = np.abs(np.asarray(df(t)) - np.asarray(rho.dpdf(t)))
    i0, i1 = int(np.argmax(e0)), int(np.argmax(e1))
    return SupErrors(float(e0[i0]), float(e1[i1]), float(t[i0]), float(t[i1]), (a, b), n_grid)


@dataclass(frozen=True, eq=False)
class KDERates:
    """Measured sup-norm KDE errors per n1 (quantiles over seeds) and fitted log-log slopes.

    ``slope_nu`` / ``slope_nu_prime``: least-squares slope of log(median nu) against
    log(log n1 / n1); the predictions of lem:uniform-kde-rates are
    ``predicted_nu = s/(2s+1)`` and ``predicted_nu_prime = (s-1)/(2s+1)``.
    ``nu[i, r]``: seed r at n1_values[i].  ``quantiles`` are the levels of
    ``nu_quantiles`` / ``nu_prime_quantiles`` (rows: n1, columns: levels).
    ``max_h_over_margin`` > 1 means the largest bandwidth reached the endpoint
    zone (the KDE's boundary bias can then enter I).
    """

    s: int
    c_h: float
    bandwidth: str
    interval: tuple[float, float]
    n1_values: tuple[int, ...]
    n_seeds: int
    h_median: np.ndarray
    nu: np.ndarray
    nu_prime: np.ndarray
    quantiles: tuple[float, ...]
    nu_median: np.ndarray
    nu_prime_median: np.ndarray
    nu_quantiles: np.ndarray
    nu_prime_quantiles: np.ndarray
    slope_nu: float
    slope_nu_prime: float
    predicted_nu: float
    predicted_nu_prime: float
    max_h_over_margin: float


def measure_kde_rates(
    rho: Any,
    s: int,
    n1_values: Sequence[int],
    seeds: int | Sequence[int],
    c_h: float = 1.0,
    interval: Optional[tuple[float, float]] = None,
    *,
    seed: int = 0,
    bandwidth: str = "algorithm2",
    quantiles: tuple[float, ...] = (0.1, 0.5, 0.9),
    n_grid: int = 2001,
    rtol: float = DEFAULT_RTOL,
) -> KDERates:
    """nu_{n1}, nu'_{n1} of lem:uniform-kde-rates over seeds and their log-log slopes.

    For each n1 and replication r, draws B_1..B_n1 ~ rho with the Generator of
    ``SeedSequence(.).spawn``: ``seeds`` an int R means R replications spawned from
    ``SeedSequence(seed)``; a sequence of ints uses ``SeedSequence(seed_r)``.  Each
    replication's SeedSequence is spawned once more into one child per n1.  The
    bandwidth is ``algorithm2_bandwidth`` (default) or ``lemma_bandwidth``.
    Default I: the middle half of rho's support, [lo + w/4, hi - w/4] (w = hi - lo),
    a fixed interior interval (pass I = [b_min + tau/2, b_max - tau/2] for the paper's).
    Nothing is asserted about the slopes: they are measured and reported.
    """
    s_k = _check_order(s)
    c_h = check_positive("c_h", c_h)
    if bandwidth not in ("algorithm2", "lemma"):
        raise ValueError(f"bandwidth must be 'algorithm2' or 'lemma', got {bandwidth!r}")
    ns = tuple(check_int_at_least("n1_values entry", n, 2) for n in n1_values)
    if len(ns) < 2:
        raise ValueError(f"n1_values needs at least 2 sample sizes to fit a slope, got {list(n1_values)!r}")
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        R = check_int_at_least("seeds", seeds, 1)
        reps = np.random.SeedSequence(seed).spawn(R)
    else:
        reps = [np.random.SeedSequence(check_int_at_least("seeds entry", v, 0)) for v in seeds]
        if not reps:
            raise ValueError("seeds must be a positive count or a non-empty sequence of seeds")
    lo, hi = rho.support
    if interval is None:
        w = hi - lo
        interval = (lo + 0.25 * w, hi - 0.25 * w)
    I = _check_interval(interval)
    if not (lo <= I[0] and I[1] <= hi):
        raise ValueError(f"interval {I} must lie inside rho's support [{lo}, {hi}]")
    margin = min(I[0] - lo, hi - I[1])
    children = [r.spawn(len(ns)) for r in reps]
    nu = np.empty((len(ns), len(reps)))
    nup = np.empty_like(nu)
    hs = np.empty_like(nu)
    for i, n in enumerate(ns):
        for r in range(len(reps)):
            x = rho.sample(np.random.default_rng(children[r][i]), n)
            h = algorithm2_bandwidth(x, s_k, c_h) if bandwidth == "algorithm2" else lemma_bandwidth(n, s_k, c_h)
            est = kde(x, h, s_k, rtol=rtol)
            e = sup_errors(est, rho, I, n_grid=n_grid)
            nu[i, r], nup[i, r], hs[i, r] = e.nu, e.nu_prime, h
    xlog = np.log(np.log(np.array(ns, dtype=float)) / np.array(ns, dtype=float))
    med0 = np.median(nu, axis=1)
    med1 = np.median(nup, axis=1)
    slope0 = float(np.polyfit(xlog, np.log(med0), 1)[0])
    slope1 = float(np.polyfit(xlog, np.log(med1), 1)[0])
    q = tuple(float(v) for v in quantiles)
    return KDERates(
        s=s_k,
        c_h=c_h,
        bandwidth=bandwidth,
        interval=I,
        n1_values=ns,
        n_seeds=len(reps),
        h_median=np.median(hs, axis=1),
        nu=nu,
        nu_prime=nup,
        quantiles=q,
        nu_median=med0,
        nu_prime_median=med1,
        nu_quantiles=np.quantile(nu, q, axis=1).T,
        nu_prime_quantiles=np.quantile(nup, q, axis=1).T,
        slope_nu=slope0,
        slope_nu_prime=slope1,
        predicted_nu=s_k / (2 * s_k + 1),
        predicted_nu_prime=(s_k - 1) / (2 * s_k + 1),
        max_h_over_margin=float(np.max(hs)) / margin if margin > 0 else math.inf,
    )
