"""The kernel density estimate rho_hat_{n1,h} of section 4.3, with exact and binned evaluation.

The estimate (section 4.3, ``43-kernel-density-estimate``) is

    rho_hat(b) = 1/(n1 h) * sum_i kappa((b - B_i)/h),
    rho_hat'(b) = 1/(n1 h^2) * sum_i kappa'((b - B_i)/h),

with the order-s kernel kappa_s of :mod:`numerics.kde.kernels`.  Two evaluations are offered:

* ``pdf_exact`` / ``dpdf_exact``: the double sum itself, restricted (sorted
  sample + ``searchsorted``) to the samples within h of each query: at most
  O(n1) work per query, chunked so memory stays bounded.
* ``pdf`` / ``dpdf``: the binned-FFT scheme of section 5.6 (:mod:`numerics.kde.binning`): O(1) per
  query, within the proven bounds ``pdf_error_bound`` / ``dpdf_error_bound`` of the direct sum.
  :func:`kde` chooses the grid so that both bounds are <= rtol * max rho_hat and
  <= rtol * max |rho_hat'| (default rtol = 1e-6), checks this after the build, and stores the
  bounds on the result.

Example
-------
>>> import numpy as np
>>> from numerics.kde.estimate import kde
>>> est = kde(np.array([0.9, 1.0, 1.3]), 0.25)
>>> bool(abs(est.pdf(1.1) - est.pdf_exact(1.1)) <= est.pdf_error_bound), est.meets_rtol
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from numerics.kde.binning import MAX_TABLE_ENTRIES, BinnedGrid, binning_bounds, build_grid, choose_points_per_bandwidth, table_cap
from numerics.kde.inputs import check_sample, check_support
from numerics.kde.kernels import Kernel, order_s_kernel
from numerics.validation import check_finite_array, check_int_at_least, check_positive

__all__ = ["DEFAULT_RTOL", "KDE", "kde"]

#: default accuracy target of the binned evaluation relative to max rho_hat (and max|rho_hat'|).
DEFAULT_RTOL = 1e-6

#: element budget of one exact-evaluation block (memory bound).
_EXACT_BLOCK = 2**22


def _as_output(b: Any, arr: np.ndarray, out: np.ndarray) -> Any:
    if np.ndim(b) == 0:
        return float(out.reshape(()))
    return out.reshape(arr.shape)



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
    _grid: BinnedGrid = field(repr=False)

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
        return _as_output(b, arr, self._grid.evaluate(arr.ravel(), deriv, self.estimate_support))

    def pdf(self, b: Any) -> Any:
        """Binned-FFT rho_hat(b): O(1) per query; |pdf - pdf_exact| <= pdf_error_bound; 0 beyond min B - h, max B + h."""
        return self._binned(b, deriv=False)

    def dpdf(self, b: Any) -> Any:
        """Binned-FFT rho_hat'(b): O(1) per query; |dpdf - dpdf_exact| <= dpdf_error_bound."""
        return self._binned(b, deriv=True)

    def pdf_and_dpdf(self, b: Any) -> tuple[Any, Any]:
        """``(pdf(b), dpdf(b))`` from one cell look-up per query (the same values, faster than two calls).

        >>> import numpy as np
        >>> est = kde(np.array([0.9, 1.0, 1.3]), 0.25)
        >>> p, d = est.pdf_and_dpdf(np.array([1.0, 1.1]))
        >>> bool(np.all(p == est.pdf(np.array([1.0, 1.1])))), bool(np.all(d == est.dpdf(np.array([1.0, 1.1]))))
        (True, True)
        """
        arr = check_finite_array("b", b)
        p, d = self._grid.evaluate_both(arr.ravel(), self.estimate_support)
        return _as_output(b, arr, p), _as_output(b, arr, d)


def _sorted_sample(x: np.ndarray, sup: Optional[tuple[float, float]]) -> np.ndarray:
    """The (validated) sample sorted and read-only; a value outside the known support ``sup`` is a ValueError."""
    if sup is not None:
        bad = (x < sup[0]) | (x > sup[1])
        if np.any(bad):
            raise ValueError(
                f"sample has {int(bad.sum())} value(s) outside support [{sup[0]}, {sup[1]}], e.g. {float(x[bad][0])!r}"
            )
    xs = np.sort(x)
    xs.setflags(write=False)
    return xs


def kde(
    sample: Any,
    h: float,
    s: int = 2,
    support: Optional[tuple[float, float]] = None,
    rtol: float = DEFAULT_RTOL,
    points_per_bandwidth: Optional[int] = None,
) -> KDE:
    """Build rho_hat_{n1,h} (section 4.3) with the order-s kernel of :func:`~numerics.kde.kernels.order_s_kernel`.

    Grid choice (``points_per_bandwidth=None``): the smallest M whose binning bounds are <= rtol
    times max rho_hat and max|rho_hat'| (:func:`~numerics.kde.binning.choose_points_per_bandwidth`:
    a pilot grid with M = 16, then M from the 1/M^2 scaling of the bounds, checked after the build
    and enlarged if needed).  The grid spacing is h/M and the grid covers
    [min B - h - h/M, max B + h + 2h/M].  The table is capped at 2^23 entries;
    if that cap binds, ``meets_rtol`` is False and the bounds say how far off it is.

    ``support`` (optional): the known support [b_min, b_max]; a sample value outside
    it is a ValueError.

    >>> import numpy as np
    >>> est = kde(np.array([1.0]), 0.5)
    >>> round(est.pdf_exact(1.0), 12) == round(15 / 16 / 0.5, 12)
    True
    """
    x = check_sample(sample)
    h = check_positive("h (bandwidth)", h)
    kernel = order_s_kernel(s)
    sup = check_support(support)
    xs = _sorted_sample(x, sup)
    rtol = check_positive("rtol", rtol)
    nrows = kernel.degree + 1
    m_cap = table_cap(xs, h, nrows)
    if points_per_bandwidth is not None:
        M = check_int_at_least("points_per_bandwidth", points_per_bandwidth, 2)
        if M > m_cap:
            raise ValueError(
                f"points_per_bandwidth = {M} makes the binned table exceed {MAX_TABLE_ENTRIES} entries "
                f"(valid range: [2, {m_cap}] for this sample and h)"
            )
        grid = build_grid(xs, h, kernel, M, nrows)
    else:
        M, grid = choose_points_per_bandwidth(xs, h, kernel, rtol, nrows, m_cap)
    e0, e1 = binning_bounds(xs, h, kernel, M)
    m0, m1 = grid.node_maxima()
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
