r"""A channel density from observed gains: the KDE of section 4.3 as a :class:`~numerics.Density`.

:func:`from_samples` turns a sample B_1..B_n of gains into the order-s kernel density estimate

    rho_hat(b) = 1/(n h Z) sum_i kappa_s((b - B_i)/h)  on [b_min, b_max],   Z = its mass there,

(the KDE of section 4.3, restricted to the support and renormalised) and returns it as a
:class:`KDEDensity`, a :class:`~numerics.Density` that every population-level function takes
(:func:`numerics.k_star`, :func:`numerics.cost`, :func:`numerics.grad`, :func:`numerics.hessian`,
:func:`numerics.local_constants`).  Its :meth:`KDEDensity.assumptions` reports which properties
come from the *estimator* rather than from the channel: the biweight-type kernels are only C^1, so
rho_hat is C^1 whatever the channel is; Assumption 2 is then reported as *not decided* (``a2 is
None``) with that reason, not as failing.

Quadrature panels are at most h/8 long (the estimate varies on the scale h; with h/2 the PV Hessian
of a KDE was 2e-3 off, with h/8 it agrees with the exact one-gain integrals to 1e-5).
Bandwidth ``"rule"``: Algorithm 2's h = c_h stdev(B) (log n/n)^(1/(2s+1))
(:func:`numerics.kde.algorithm2_bandwidth`); a float is used as h.  Support: given, or [min B, max B].
Draws (:meth:`Density.sample`): ``draws="kde"`` inverse-cdf sampling of rho_hat (the density itself),
``draws="bootstrap"`` resampling of the observed gains.

Example
-------
>>> import numpy as np, numerics
>>> x = numerics.beta(2.0, 5.0, 0.3, 1.8).sample(np.random.default_rng(0), 2000)
>>> rho = from_samples(x, support=(0.3, 1.8))
>>> rho.family, rho.assumptions().a2 is None
('kde', True)
>>> abs(numerics.k_star(rho).k_star - (-1.3154)) < 0.1
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, Optional, Union

import numpy as np

from numerics.channel.density import AssumptionReport, Density, check_support

__all__ = ["KDEDensity", "from_samples", "BANDWIDTH_RULE"]

BANDWIDTH_RULE = "h = c_h * stdev(B) * (log n / n)^(1/(2s+1)) (Algorithm 2, numerics.kde.algorithm2_bandwidth)"
#: Gauss-Legendre cells for the mass Z and the cdf table (8 nodes each)
_CELLS = 2**14


@dataclass(frozen=True, eq=False)
class KDEDensity(Density):
    """A :class:`Density` backed by a KDE of observed gains; ``estimate`` is the
    :class:`numerics.kde.KDE`, ``mass`` its mass Z on the support, ``bandwidth_rule`` how h was chosen,
    ``support_source`` where [lo, hi] came from."""

    estimate: Any = field(default=None, repr=False)
    mass: float = 1.0
    bandwidth_rule: str = ""
    support_source: str = ""

    @property
    def samples(self) -> np.ndarray:
        """The observed gains (sorted, read-only)."""
        return self.estimate.sample

    @property
    def h(self) -> float:
        return float(self.estimate.h)

    @property
    def order(self) -> int:
        return int(self.estimate.s)

    def assumptions(self) -> AssumptionReport:
        """Assumptions 1-2 for the estimate, saying which facts belong to the estimator.

        A1 (compact support in (0, inf)) holds by construction.  rho_hat > 0 on the support is a fact
        about the estimate (and of the order-s kernel's sign), and C^2 cannot be decided from data:
        rho_hat is C^1 because kappa_s is (kappa'' jumps at +-1), an artefact of the estimator, not
        evidence about the channel; ``c2`` and ``a2`` are therefore None (not decided).
        """
        base = Density.assumptions(self)
        parts = ["A1 holds (support " + ("given" if self.support_source == "given" else "= the data's range") + ")"]
        if base.positive_on_closed_interval:
            parts.append(f"the estimate is > 0 on the support (min {base.min_pdf:.3g} at b = {base.argmin_pdf:.4g})")
        else:
            parts.append(f"the estimate vanishes at b = {base.argmin_pdf:.4g} (min {base.min_pdf:.3g}): no data within h = {self.h:.3g} there")
        parts.append(f"C^2 not decided: the order-{self.order} kernel makes the KDE C^1, an artefact of the estimator, "
                     "not evidence about the channel")
        return AssumptionReport(base.a1, base.positive_on_closed_interval, None, None, base.min_pdf, base.argmin_pdf,
                                self.smoothness, "; ".join(parts))

    def __repr__(self) -> str:  # pragma: no cover - cosmetic
        return f"KDEDensity({self.name!r} on [{self.lo}, {self.hi}], n={self.samples.size}, h={self.h:.4g})"


def _bandwidth(x: np.ndarray, order: int, bandwidth: Union[str, float], c_h: float) -> tuple[float, str]:
    from numerics.kde import algorithm2_bandwidth

    if isinstance(bandwidth, str):
        if bandwidth != "rule":
            raise ValueError(f"bandwidth must be 'rule' or a positive float, got {bandwidth!r}")
        return algorithm2_bandwidth(x, order, c_h), BANDWIDTH_RULE.replace("c_h", f"c_h = {c_h:g}, c_h", 1)
    h = float(bandwidth)
    if not (math.isfinite(h) and h > 0):
        raise ValueError(f"bandwidth must be 'rule' or a positive float, got {bandwidth!r}")
    return h, "given"


def from_samples(samples: Any, support: Optional[tuple[float, float]] = None, order: int = 2,
                 bandwidth: Union[str, float] = "rule", *, c_h: float = 1.0, draws: str = "kde",
                 name: Optional[str] = None) -> KDEDensity:
    """The KDE of ``samples`` (section 4.3) on ``support`` as a :class:`KDEDensity` (module docstring).

    ``order``: the kernel order s (even, numerics.kde.order_s_kernel); ``bandwidth``: "rule" or h;
    ``draws``: "kde" (inverse cdf of rho_hat) or "bootstrap" (resample the gains).  A value outside
    ``support``, an estimate that is negative somewhere (orders s >= 4 can be) or with no mass on the
    support is a ValueError naming the parameter.

    >>> from_samples([1.0, 1.2, 1.1], support=(0.5, 0.9))
    Traceback (most recent call last):
    ...
    ValueError: sample has 3 value(s) outside support [0.5, 0.9], e.g. 1.0
    """
    from numerics.kde import kde
    from numerics.kde.inputs import check_sample

    x = check_sample(samples)
    if x.size < 2:
        raise ValueError(f"samples must hold at least 2 gains (valid range: n >= 2), got {x.size}")
    if draws not in ("kde", "bootstrap"):
        raise ValueError(f"draws must be 'kde' or 'bootstrap', got {draws!r}")
    if support is None:
        lo, hi = check_support(float(np.min(x)), float(np.max(x)))
        sup_src = "data"
    else:
        lo, hi = check_support(*support)
        sup_src = "given"
    h, rule = _bandwidth(x, order, bandwidth, c_h)
    est = kde(x, h, order, support=(lo, hi))
    g = np.linspace(lo, hi, _CELLS + 1)
    x0, w0 = np.polynomial.legendre.leggauss(8)
    mid, half = 0.5 * (g[1:] + g[:-1]), 0.5 * (g[1:] - g[:-1])
    vals = est.pdf(mid[:, None] + half[:, None] * x0)
    if np.min(vals) < -est.pdf_error_bound:
        bad = float((mid[:, None] + half[:, None] * x0)[np.unravel_index(np.argmin(vals), vals.shape)])
        raise ValueError(f"order = {order}: the order-{order} KDE is negative at b = {bad:.6g} (not a density); "
                         "use order = 2 (a nonnegative kernel)")
    cell = np.sum(vals * w0, axis=1) * half
    Z = float(np.sum(cell))
    if not Z > 0:
        raise ValueError(f"support [{lo}, {hi}] carries no mass of the KDE (bandwidth h = {h:.4g})")
    cum = np.concatenate([[0.0], np.cumsum(np.maximum(cell, 0.0))])
    cum /= cum[-1]
    data = est.sample

    def pdf(b: np.ndarray) -> np.ndarray:
        return np.maximum(est.pdf(b), 0.0) / Z

    def dpdf(b: np.ndarray) -> np.ndarray:
        return est.dpdf(b) / Z

    def cdf(b: np.ndarray) -> np.ndarray:
        return np.interp(b, g, cum)

    def sampler(rng: np.random.Generator, n: int) -> np.ndarray:
        if draws == "bootstrap":
            return data[rng.integers(0, data.size, size=n)]
        return np.interp(rng.random(n), cum, g)

    label = name or f"KDE[n={x.size}, s={order}, h={h:.4g}]"
    base = Density(name=label, lo=lo, hi=hi, _pdf=pdf, _dpdf=dpdf, _sampler=sampler, _cdf=cdf, kinks=(), smoothness=1.0,
                   endpoint_singular=(False, False), family="kde", params=(h,), scale=min(h / 8.0, (hi - lo) / 16.0))
    return KDEDensity(**{f.name: getattr(base, f.name) for f in fields(Density)}, estimate=est, mass=Z,
                      bandwidth_rule=rule, support_source=sup_src)
