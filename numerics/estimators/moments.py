"""Population moments of the estimators and the sup of their variance over N_delta.

:func:`estimator_moments`: E[est], E[est^2], Var[est] under B ~ rho by graded Gauss-Legendre
quadrature, for est = psi (section 4.1), psi~ (def:symmetric-pairing-estimator) or the plug-in
psi~_{rho_hat, R} (def:plug-in-symmetric-pairing-estimator).  :func:`sup_paired_variance`: the sup
over a K-grid of N_delta of Var[psi~] -- the sigma^2 that Algorithm 1's mini-batch rule
(thm:sample-complexity-density-known) and the C_sigma of Algorithm 2 (prop:uniform-variance-bound)
are fed in the experiments, instead of the literal bound sigma_star^2 of eq. (sigma2_bound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Sequence, Union

import numpy as np

from numerics.estimators.checks import DensityLike, check_radius, density_fn, support_of
from numerics.estimators.naive import psi_s
from numerics.estimators.pairing import paired_s, pairing_zone
from numerics.validation import check_eps, check_gain, check_int_at_least

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = ["EstimatorMoments", "estimator_moments", "SupVariance", "sup_paired_variance"]


@dataclass(frozen=True)
class EstimatorMoments:
    """E[est], E[est^2], Var[est] under B ~ rho, by deterministic quadrature (float or array in K).

    ``error_estimate`` = max(|mean - mean_coarse|, |second - second_coarse| / max(1, |second|))
    against a rule with fewer Gauss nodes per panel; ``n_nodes`` nodes per gain.
    """

    kind: str
    K: Union[float, np.ndarray]
    eps: float
    mean: Union[float, np.ndarray]
    second_moment: Union[float, np.ndarray]
    variance: Union[float, np.ndarray]
    error_estimate: Union[float, np.ndarray]
    n_nodes: int


#: Gauss-Legendre nodes per panel; geometric panels with ratio 1/2 keep the nearest pole of the
#: eps-scale rational integrand >= 1 panel-width away, so 20 nodes give ~1e-20 per panel.
_N_GL = 20
_GRADE_Q = 0.5
#: the support is also cut into this many equal pieces, so that no panel is wider than 1/16 of it
#: (narrow densities, e.g. a truncated normal with small sigma, need it far from the pole).
_N_UNIFORM = 16


def _panel_nodes(
    bs: np.ndarray, K: np.ndarray, eps: float, lo: float, hi: float, radius: np.ndarray,
    breaks_b: Sequence[float], grade_ends: tuple[bool, bool], n_gl: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature nodes s (offsets from b_s) and weights, shape (nK, n_panels * n_gl).

    Panels split at the support ends, at 16 equally spaced points, at b_s, at +-radius, at every
    kink b and its reflection 2 b_s - b, and at +-scale*q^j, j = 1..L, graded geometrically toward b_s down to
    eps/(4|K|) (the width of the eps-scale peak), padded to a common count across gains.
    """
    s_lo, s_hi = lo - bs, hi - bs
    scale = np.maximum(np.abs(s_lo), np.abs(s_hi))
    floor = eps / (4.0 * np.abs(K))
    L = int(max(0, math.ceil(math.log(float(np.max(scale / floor))) / math.log(1.0 / _GRADE_Q))))
    L = min(L, 1100)  # q^1100 < 1e-300: below that the panels are empty anyway
    g = scale[:, None] * _GRADE_Q ** np.arange(1, L + 1)[None, :]
    cols = [s_lo[:, None], s_hi[:, None], np.zeros_like(bs)[:, None], radius[:, None], -radius[:, None], g, -g]
    for x in breaks_b:
        cols.append((x - bs)[:, None])
        cols.append((bs - x)[:, None])
    width = hi - lo
    cols.append(s_lo[:, None] + width * np.arange(1, _N_UNIFORM)[None, :] / _N_UNIFORM)  # cap panel widths
    if grade_ends[0]:
        cols.append(s_lo[:, None] + width * _GRADE_Q ** np.arange(1, 60)[None, :])
    if grade_ends[1]:
        cols.append(s_hi[:, None] - width * _GRADE_Q ** np.arange(1, 60)[None, :])
    pts = np.sort(np.clip(np.concatenate(cols, axis=1), s_lo[:, None], s_hi[:, None]), axis=1)
    a, b = pts[:, :-1], pts[:, 1:]
    x0, w0 = np.polynomial.legendre.leggauss(n_gl)
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    nodes = (mid[:, :, None] + half[:, :, None] * x0).reshape(len(bs), -1)
    weights = (half[:, :, None] * w0).reshape(len(bs), -1)
    return nodes, weights


def estimator_moments(
    kind: str,
    rho: "Density",
    K: Any,
    eps: Any,
    *,
    rho_hat: Optional[DensityLike] = None,
    R: Any = None,
    tau: Any = None,
    extra_breakpoints: Sequence[float] = (),
    n_gl: int = _N_GL,
) -> EstimatorMoments:
    """Mean, second moment and variance of an estimator under B ~ rho, by graded Gauss-Legendre.

    ``kind``: ``"naive"`` (psi), ``"paired"`` (psi~ of def:symmetric-pairing-estimator) or
    ``"plugin"`` (psi~_{rho_hat, R}; needs ``rho_hat`` and ``R``).  ``extra_breakpoints``: points
    where ``rho_hat`` is not smooth (added with their reflections).  Vectorized over K (the panel
    layout is built per gain).  Measured: within 4e-14 of numerics.grad for eps in [1e-12, 1] on piecewise-smooth
    rho (the tests compare with scipy.integrate.quad and with numerics.grad).

    >>> import numerics
    >>> m = estimator_moments("naive", numerics.paper_density("D1"), -1.0, 1e-6)
    >>> round(float(m.variance * 1e-6), 4)     # ~ pi rho(b_s) / (2 |K|^3) = 1.5708
    1.5708
    """
    if kind not in ("naive", "paired", "plugin"):
        raise ValueError(f"kind must be 'naive', 'paired' or 'plugin', got {kind!r}")
    e = check_eps(eps, allow_zero=False)
    k_in = check_gain(K)
    n_gl = check_int_at_least("n_gl", n_gl, 8)
    k = np.atleast_1d(k_in).ravel()
    lo, hi = support_of(rho)
    bs, delta, _ = pairing_zone(k, (lo, hi))
    breaks = list(rho.kinks)
    if kind == "naive":
        radius = np.zeros_like(k)
        dens = density_fn(rho, "rho")
    elif kind == "paired":
        radius = delta
        dens = density_fn(rho, "rho")
    else:
        if rho_hat is None or R is None:
            raise ValueError("kind='plugin' needs rho_hat (a density estimate) and R (the pairing radius)")
        radius = np.minimum(check_radius(R, tau), delta)
        dens = density_fn(rho_hat, "rho_hat")
        breaks += [float(x) for x in extra_breakpoints]
    ends = tuple(bool(v) for v in getattr(rho, "endpoint_singular", (False, False)))
    pdf = density_fn(rho, "rho")

    def integrate(m: int) -> tuple[np.ndarray, np.ndarray]:
        s, w = _panel_nodes(bs, k, e, lo, hi, radius, breaks, ends, m)
        kk, bb, rr = k[:, None], bs[:, None], radius[:, None]
        est = psi_s(s, bb, kk, e) if kind == "naive" else paired_s(s, bb, kk, e, dens, rr, lo, hi)
        wr = w * pdf(np.clip(bb + s, lo, hi))
        return np.sum(wr * est, axis=1), np.sum(wr * est * est, axis=1)

    mean, second = integrate(n_gl)
    mean_c, second_c = integrate(max(8, n_gl - 6))
    err = np.maximum(np.abs(mean - mean_c), np.abs(second - second_c) / np.maximum(1.0, np.abs(second)))
    var = second - mean**2
    n_nodes = int(_panel_nodes(bs[:1], k[:1], e, lo, hi, radius[:1], breaks, ends, n_gl)[0].shape[1])

    def out(x: np.ndarray) -> Union[float, np.ndarray]:
        return float(x[0]) if k_in.ndim == 0 else x.reshape(k_in.shape)

    return EstimatorMoments(kind, out(k), e, out(mean), out(second), out(var), out(err), n_nodes)


# ---------------------------------------------------------------- sup of the variance over N_delta
@dataclass(frozen=True)
class SupVariance:
    """max over ``n_grid`` equally spaced gains of N_delta of Var[est] (``value``), attained at ``k_argmax``."""

    value: float
    k_argmax: float
    n_grid: int


def sup_paired_variance(
    rho: "Density",
    k_center: float,
    delta: float,
    eps: float,
    n_grid: int,
    *,
    kind: str = "paired",
    rho_hat: Optional[DensityLike] = None,
    R: Any = None,
    tau: Any = None,
) -> SupVariance:
    """sup over K in linspace(k_center - delta, k_center + delta, n_grid) of Var[psi~(B; K, eps)], B ~ rho.

    The grid sup of :func:`estimator_moments` ``(kind, rho, K, eps).variance`` (``kind="plugin"``
    with ``rho_hat``, ``R``, ``tau`` for psi~_{rho_hat, R}); the first grid point wins a tie.
    Used as sigma^2 for Algorithm 1 at eps = eta/(3 C_b_bar): the literal sigma_star^2 of
    eq. (sigma2_bound) is a valid but far larger constant (~7e6 on D2).

    >>> import numerics
    >>> sv = sup_paired_variance(numerics.paper_density("D1"), -1.0, 0.1, 1e-3, 5)
    >>> sv.n_grid, sv.k_argmax in (-1.1, -1.05, -1.0, -0.95, -0.9), sv.value > 0
    (5, True, True)
    """
    n = check_int_at_least("n_grid", n_grid, 1)
    Kg = np.linspace(k_center - delta, k_center + delta, n)
    var = np.asarray(estimator_moments(kind, rho, Kg, eps, rho_hat=rho_hat, R=R, tau=tau).variance)
    i = int(np.argmax(var))
    return SupVariance(float(var[i]), float(Kg[i]), n)
