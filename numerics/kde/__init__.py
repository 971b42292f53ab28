"""Kernel density estimate with order-s polynomial kernels (section 4.3, Algorithm 2).

The estimate of section 4.3 (``43-kernel-density-estimate``) is

    rho_hat(b) = 1/(n1 h) * sum_i kappa((b - B_i)/h),
    rho_hat'(b) = 1/(n1 h^2) * sum_i kappa'((b - B_i)/h),

with an order-s kernel kappa (C^1, supported on [-1, 1], moments 1..s-1 zero).  The package, one
module per concept:

* :mod:`numerics.kde.kernels` -- the kernels kappa_s(t) = P_s(t)(1 - t^2)^2, P_s solved exactly
  from the moment conditions (:func:`order_s_kernel`);
* :mod:`numerics.kde.estimate` -- the estimate (:func:`kde`, :class:`KDE`): exact double-sum and
  binned-FFT evaluation with a proven bound between them;
* :mod:`numerics.kde.binning` -- the binned-FFT scheme of section 5.6 and its grid choice;
* :mod:`numerics.kde.bandwidth` -- the bandwidths of Algorithm 2 (:func:`algorithm2_bandwidth`:
  c_h * stdev * (log n1/n1)^{1/(2s+1)}, stdev with ddof = 1) and of lem:uniform-kde-rates
  (:func:`lemma_bandwidth`: c_h * (log n1/n1)^{1/(2s+1)});
* :mod:`numerics.kde.sup_norm` -- the sup-norm errors nu_{n1}, nu'_{n1} of lem:uniform-kde-rates
  on an interval (:func:`sup_errors`);
* :mod:`numerics.kde.inputs` -- validation of samples and intervals.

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

from numerics.kde.bandwidth import algorithm2_bandwidth, lemma_bandwidth
from numerics.kde.estimate import DEFAULT_RTOL, KDE, kde
from numerics.kde.kernels import MAX_KERNEL_ORDER, Kernel, order_s_kernel
from numerics.kde.sup_norm import SupErrors, sup_errors

__all__ = [
    "Kernel",
    "KDE",
    "SupErrors",
    "MAX_KERNEL_ORDER",
    "DEFAULT_RTOL",
    "order_s_kernel",
    "kde",
    "algorithm2_bandwidth",
    "lemma_bandwidth",
    "sup_errors",
]
