"""The sup-norm errors nu_{n1}, nu'_{n1} of lem:uniform-kde-rates, measured on a grid of an interval I.

lem:uniform-kde-rates bounds, on an interior interval I, nu = sup_I |rho_hat - rho| =
O((log n1/n1)^{s/(2s+1)}) and nu' = sup_I |rho_hat' - rho'| = O((log n1/n1)^{(s-1)/(2s+1)}) at
the bandwidth of :func:`numerics.kde.bandwidth.lemma_bandwidth`.  :func:`sup_errors` measures both
for one estimate (the rate experiment over n1 and seeds is ``verify.experiments.kde_rates``).

Example
-------
>>> import numpy as np
>>> from numerics import paper_density
>>> from numerics.kde import algorithm2_bandwidth, kde
>>> from numerics.kde.sup_norm import sup_errors
>>> rho = paper_density("D2")
>>> x = rho.sample(np.random.default_rng(0), 2000)
>>> nu, nu_prime = sup_errors(kde(x, algorithm2_bandwidth(x, 2)), rho, (0.8, 1.2))
>>> bool(0 < nu < nu_prime)
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, Protocol

import numpy as np

from numerics.kde.estimate import KDE
from numerics.kde.inputs import check_interval
from numerics.validation import check_int_at_least

__all__ = ["SupErrors", "sup_errors"]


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


def sup_errors(est: KDE, rho: _DensityLike, interval: tuple[float, float], n_grid: int = 4001, exact: bool = False) -> SupErrors:
    """Sup over a uniform grid of n_grid points of I of |rho_hat - rho| and |rho_hat' - rho'|.

    ``exact=False`` uses the binned evaluation (its error is <= est.pdf_error_bound,
    negligible against nu); ``exact=True`` the direct sum.  The grid sup is a lower
    bound of the true sup (missing at most ~ (|I|/n_grid) * sup|rho_hat'' - rho''|).
    """
    a, b = check_interval(interval)
    n_grid = check_int_at_least("n_grid", n_grid, 2)
    t = np.linspace(a, b, n_grid)
    f = est.pdf_exact if exact else est.pdf
    df = est.dpdf_exact if exact else est.dpdf
    e0 = np.abs(np.asarray(f(t)) - np.asarray(rho.pdf(t)))
    e1 = np.abs(np.asarray(df(t)) - np.asarray(rho.dpdf(t)))
    i0, i1 = int(np.argmax(e0)), int(np.argmax(e1))
    return SupErrors(float(e0[i0]), float(e1[i1]), float(t[i0]), float(t[i1]), (a, b), n_grid)
