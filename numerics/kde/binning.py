"""The binned-FFT evaluation of the KDE (section 5.6, "Computational complexity vs. sample complexity").

Linear binning of the sample on a grid of spacing Delta = h/M (M an integer, the *points per
bandwidth*), one FFT convolution per Taylor coefficient, then O(1) evaluation per query.  Because
h = M Delta, the binned estimate restricted to a grid cell [g_k, g_k + Delta) is *exactly* a
polynomial of degree s + 2 in the cell offset u, with coefficients

    a_m[k] = 1/(n1 h) * sum_l c[k - l] * kappa^(m)(l/M) / (m! M^m),  l = -M..M-1,

(c = linearly binned counts).  The table a_m[k] is built with ``numpy.fft`` (zero-padded), and a
query costs one Horner evaluation.  The only approximation left is the linear binning.  Binning
replaces each sample's contribution B -> kappa((b - B)/h) by its piecewise-linear interpolant on the
grid; on the two cells that contain the kernel's breakpoints b -+ h that interpolant has an
O(Delta) error for the derivative (kappa' has a kink there), so for rho_tilde' those (O(1)
expected) samples are corrected exactly at query time, found in O(1) from a cell index.  kappa
itself is C^1 with a bounded second derivative (kappa = p(t^2)(1 - t^2)^2: kappa'(+-1) = 0), so
its linear interpolant obeys the Delta^2/8 sup|kappa''| bound on every cell, the breakpoint cells
included, and rho_tilde needs no correction.  Everything then satisfies the interpolation bound,
which gives the a-posteriori guarantee

    |rho_tilde - rho_hat| <= Delta^2/8 * sup|kappa''|  * N / (n1 h^3),
    |rho_tilde' - rho_hat'| <= Delta^2/8 * sup|kappa'''| * N / (n1 h^4),

where N = the largest number of samples in a window of length 2(h + Delta)
(:func:`binning_bounds`).  :func:`choose_points_per_bandwidth` picks M so that both bounds are
<= rtol times max rho_hat and max |rho_hat'|.

Example
-------
>>> import numpy as np
>>> from numerics.kde.binning import build_grid
>>> from numerics.kde.kernels import order_s_kernel
>>> g = build_grid(np.array([0.0, 1.0]), 0.5, order_s_kernel(2), 16, 5)
>>> g.spacing, g.n_cells, g.table.shape       # Delta = h/M; cells cover [min B - h - Delta, max B + h + 2 Delta]
(0.03125, 67, (67, 5))
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from numerics.kde.kernels import Kernel

__all__ = ["BinnedGrid", "build_grid", "binning_bounds", "table_cap", "choose_points_per_bandwidth", "MAX_TABLE_ENTRIES"]

#: smallest points-per-bandwidth M (the pilot grid and the floor of the final grid).
_M_MIN = 16

#: cap on the binned table (cells x Taylor coefficients, float64): 2^23 entries = 64 MiB (the look-up rows
#: carry 4 more columns per cell, the breakpoint cells' count and first sample: (nrows + 4)/nrows times that).
MAX_TABLE_ENTRIES = 2**23

#: the binned build is retried with a larger M at most this many times when the a-posteriori check fails.
_MAX_REFINEMENTS = 4

#: query chunk of the binned evaluation (memory bound).
_QUERY_CHUNK = 2**14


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
class BinnedGrid:
    """The binned table of one KDE: Taylor coefficients per grid cell and the binned sample.

    ``table[k, m]`` = a_m[k] of the module docstring; ``cell_start`` the sorted-sample index where each
    cell starts (length n_cells + 1); ``xpos`` the sorted sample in index units (B - origin)/spacing.
    ``wide`` = [table | aux]: ``table`` is its view; ``aux[k]`` = (count, first sample) of the cells
    k - M and k + M (those hold b -+ h for b in cell k), so that one row look-up serves a query.
    """

    origin: float
    spacing: float
    M: int
    n_cells: int
    table: np.ndarray
    cell_start: np.ndarray
    xpos: np.ndarray
    h: float
    kernel: Kernel
    start_padded: np.ndarray
    wide: np.ndarray

    def node_maxima(self) -> tuple[float, float]:
        """(max_k a_0[k], max_k |a_1[k]| / Delta): rho_hat and |rho_hat'| at the grid nodes."""
        return float(np.max(self.table[:, 0])), float(np.max(np.abs(self.table[:, 1]))) / self.spacing

    def evaluate(self, q_all: np.ndarray, deriv: bool, estimate_support: tuple[float, float]) -> np.ndarray:
        """rho_tilde (or rho_tilde') at the flat queries ``q_all``; 0 outside ``estimate_support``."""
        return self._evaluate(q_all, estimate_support, not deriv, deriv)[1 if deriv else 0]

    def evaluate_both(self, q_all: np.ndarray, estimate_support: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """(rho_tilde, rho_tilde') at the flat queries from one cell look-up each; 0 outside ``estimate_support``."""
        p, d = self._evaluate(q_all, estimate_support, True, True)
        return p, d

    def _evaluate(self, q_all: np.ndarray, support: tuple[float, float], want_pdf: bool, want_dpdf: bool) -> tuple:
        """Chunked Horner evaluation of the cell polynomials (and rho_tilde' with its breakpoint correction)."""
        n = q_all.size
        p_out = np.empty(n) if want_pdf else None
        d_out = np.empty(n) if want_dpdf else None
        lo_s, hi_s = support
        D = self.table.shape[1] - 1
        for c0 in range(0, n, _QUERY_CHUNK):
            qb = q_all[c0 : c0 + _QUERY_CHUNK]
            inside = None
            if not (qb.min() > lo_s and qb.max() < hi_s):  # some queries outside: evaluate a safe point, zero them below
                inside = (qb > lo_s) & (qb < hi_s)
                qb = np.where(inside, qb, 0.5 * (lo_s + hi_s))
            qq = (qb - self.origin) / self.spacing  # > 1 inside the support: truncation is floor
            k = qq.astype(np.int64)
            np.clip(k, 0, self.n_cells - 1, out=k)
            u = qq - k
            cols = np.take(self.wide, k, axis=0).T.copy()  # one row look-up per query, then contiguous columns
            if want_pdf:
                val = cols[D].copy()
                for m in range(D - 1, -1, -1):
                    val *= u
                    val += cols[m]
                p_out[c0 : c0 + qb.size] = val if inside is None else np.where(inside, val, 0.0)
            if want_dpdf:
                val = D * cols[D]
                for m in range(D - 1, 0, -1):
                    val *= u
                    val += m * cols[m]
                val /= self.spacing
                # kappa is C^1 with bounded kappa'': the pdf needs no breakpoint correction
                val += self._kink_correction(qq, k, u, True, aux=cols[D + 1 :])
                d_out[c0 : c0 + qb.size] = val if inside is None else np.where(inside, val, 0.0)
        return p_out, d_out

    def _kink_correction(self, qq: np.ndarray, k: np.ndarray, u: np.ndarray, deriv: bool, aux: Optional[np.ndarray] = None) -> np.ndarray:
        """exact minus binned contribution of the samples in cells k -+ M (those contain b -+ h).

        A sample at x = j + w (index units) in cell j = k - M enters the binned rho_tilde' through its
        right node only, w kappa'((M + u - 1)/M) (kappa' vanishes beyond 1); one in cell j = k + M through
        its left node only, (1 - w) kappa'((u - M)/M).  The first sample of both cells comes with the
        query's table row (``aux``: an empty cell's "first sample" lies 2M beyond it, where kappa' = 0);
        further samples (a few per cent of the cells) are visited by slot, from the cell starts.
        """
        M, xpos, kernel = self.M, self.xpos, self.kernel
        if aux is None:
            aux = np.take(self.wide, k, axis=0)[:, self.table.shape[1] :].T
        sp = self.start_padded  # sp[c + M] = cell_start[c]; empty cells beyond both ends
        total = np.zeros(k.size)
        for side, off, node_t, left in ((0, 0, (M - 1.0 + u) / M, False), (2, 2 * M, (u - M) / M, True)):
            cnt, x0 = aux[side], aux[side + 1]
            node = kernel._eval_near(node_t, deriv)  # kappa' at the one node of the binned sample
            total += kernel._eval_near((qq - x0) / M, deriv)
            w = x0 - np.floor(x0)
            if left:
                w = np.minimum(cnt, 1.0) - w  # 1 - w, and 0 for an empty cell (x0 an integer there)
            w *= node
            total -= w
            sel = (cnt > 1.0).nonzero()[0]
            start = np.take(sp, np.take(k, sel) + off)
            cnt_sel = np.take(cnt, sel)
            r = 1
            while sel.size:
                x = np.take(xpos, start + r)
                corr = kernel._eval_near((np.take(qq, sel) - x) / M, deriv)
                w = x - np.floor(x)
                if left:
                    w = 1.0 - w
                w *= np.take(node, sel)
                corr -= w
                total[sel] += corr  # sel holds each query once
                r += 1
                keep = cnt_sel > r
                sel, start, cnt_sel = sel[keep], start[keep], cnt_sel[keep]
        n1, h = self.xpos.size, self.h
        total *= 1.0 / (n1 * h * h) if deriv else 1.0 / (n1 * h)
        return total


def build_grid(xs: np.ndarray, h: float, kernel: Kernel, M: int, nrows: int) -> BinnedGrid:
    """The table of the first ``nrows`` Taylor coefficients for the sorted sample ``xs``, spacing h/M."""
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
    wide = np.empty((n_cells, nrows + 4))
    table = wide[:, :nrows]
    scale = 1.0 / (n * h)
    for m in range(nrows):
        full = np.fft.irfft(fc * np.fft.rfft(rows[m], nfft), nfft)
        table[:, m] = full[M : M + n_cells] * scale
    cell_start = np.concatenate([[0], np.cumsum(np.bincount(j, minlength=n_cells))])
    start_padded = np.concatenate([np.zeros(M, dtype=np.int64), cell_start, np.full(M, n, dtype=np.int64)])
    cnt = np.diff(cell_start).astype(float)
    first = np.where(cnt > 0, xpos[np.minimum(cell_start[:-1], n - 1)], 0.0)
    rows_k = np.arange(n_cells)
    for col, shift in ((nrows, -M), (nrows + 2, M)):  # (count, first sample) of cell k - M, then of cell k + M
        c = rows_k + shift
        ok = (c >= 0) & (c < n_cells)
        cc = np.clip(c, 0, n_cells - 1)
        wide[:, col] = np.where(ok, cnt[cc], 0.0)
        wide[:, col + 1] = np.where(wide[:, col] > 0, first[cc], (c + shift + shift).astype(float))  # empty: 2M beyond
    wide.setflags(write=False)
    return BinnedGrid(origin, delta, M, n_cells, table, cell_start, xpos, h, kernel, start_padded, wide)


def binning_bounds(xs: np.ndarray, h: float, kernel: Kernel, M: int) -> tuple[float, float]:
    """Binning error bounds (pdf, dpdf) for points-per-bandwidth M (see the module docstring)."""
    n = xs.size
    delta = h / M
    nmax = _max_window_count(xs, 2.0 * (h + delta))
    e0 = delta**2 / 8.0 * kernel.sup_abs(2) * nmax / (n * h**3)
    e1 = delta**2 / 8.0 * kernel.sup_abs(3) * nmax / (n * h**4)
    return float(e0), float(e1)


def table_cap(xs: np.ndarray, h: float, nrows: int) -> int:
    """The largest M whose table fits MAX_TABLE_ENTRIES (n_cells ~ ((max B - min B)/h + 2) M + 4).

    A ValueError if not even M = 2 fits (h too small for the sample's range).
    """
    span = (float(xs[-1]) - float(xs[0])) / h + 2.0
    m_cap = int((MAX_TABLE_ENTRIES / nrows - 8) / span)
    if m_cap < 2:
        raise ValueError(
            f"h (bandwidth) = {h!r} is too small for the sample range {float(xs[-1]) - float(xs[0])!r}: the binned "
            f"grid would exceed {MAX_TABLE_ENTRIES} table entries (valid range: h >= "
            f"{(float(xs[-1]) - float(xs[0])) * 2 * nrows / MAX_TABLE_ENTRIES:.3g})"
        )
    return m_cap


def choose_points_per_bandwidth(
    xs: np.ndarray, h: float, kernel: Kernel, rtol: float, nrows: int, m_cap: int
) -> tuple[int, BinnedGrid]:
    """The grid of the smallest M (<= m_cap) whose binning bounds are <= rtol times the node maxima.

    A pilot grid with M = 16 gives max rho_hat and max|rho_hat'| (minus their binning bounds); M is
    then the smallest integer with both bounds <= rtol times those maxima (the bounds scale as
    1/M^2); after the build the check is repeated with the final grid's maxima and M enlarged (at
    most ``_MAX_REFINEMENTS`` times) if needed.
    """
    m_min = min(_M_MIN, m_cap)
    pilot = build_grid(xs, h, kernel, m_min, 2)
    p0, p1 = binning_bounds(xs, h, kernel, m_min)
    a0, a1 = pilot.node_maxima()
    a0 = a0 - p0 if a0 - p0 > 0.5 * a0 else 0.5 * a0
    a1 = a1 - p1 if a1 - p1 > 0.5 * a1 else 0.5 * a1
    need = max(p0 / (rtol * a0), p1 / (rtol * a1)) * m_min**2
    M = min(max(m_min, int(math.ceil(math.sqrt(need)))), m_cap)
    for attempt in range(_MAX_REFINEMENTS + 1):
        grid = build_grid(xs, h, kernel, M, nrows)
        e0, e1 = binning_bounds(xs, h, kernel, M)
        m0, m1 = grid.node_maxima()
        ratio = max(e0 / (rtol * max(m0 - e0, 1e-300)), e1 / (rtol * max(m1 - e1, 1e-300)))
        if ratio <= 1.0 or M >= m_cap or attempt == _MAX_REFINEMENTS:
            break  # the last attempt keeps its M: the M returned is always the grid's
        M = min(m_cap, int(math.ceil(M * math.sqrt(ratio) * 1.02)))
    return M, grid
