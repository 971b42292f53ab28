"""The symmetric-pairing estimator psi~ and its plug-in form (sections 4.2-4.5).

* density-aware pairing (def:symmetric-pairing-estimator), b_s = b_sing(K) = -1/K:
  Case 1 (b_s in (b_min, b_max)): delta_K = min(b_s - b_min, b_max - b_s), S_K = [b_s - delta_K, b_s + delta_K],
  B_bar = 2 b_s - B and
        psi~(B) = (rho(B) psi(B) + rho(B_bar) psi(B_bar)) / (rho(B) + rho(B_bar))   on S_K,
        psi~(B) = psi(B)                                                             on A_K = supp \\ S_K;
  Case 2 (b_s not in the open support): psi~ = psi.
* plug-in (def:plug-in-symmetric-pairing-estimator): rho -> any density estimate rho_hat and
  delta_K -> a pairing radius R in (0, tau/2]:  S_K(R) = [b_s - R, b_s + R].

How psi~ is evaluated (numerically stable, algebraically identical to the definition)
------------------------------------------------------------------------------------
With B = b_s + s (so 1 + BK = Ks and B_bar = b_s - s) the definition equals eq. (tildepsi_s),
which we evaluate as the even part of psi plus the odd part times an O(s) weight difference:

    psi~ = psi_e(s) + D(s) psi_o(s),   psi_e = K s^2/(K^2 s^2 + eps^2),   psi_o = -s/(K^2 s^2 + eps^2),
    D(s) = (rho(b_s+s) - rho(b_s-s)) / (rho(b_s+s) + rho(b_s-s)) = 2 w_rho(B) - 1

(psi_e, psi_o are the parts used in the proof of prop:uniform-bias-bound).  The literal formula
adds two O(1/eps) terms that cancel to O(1): a rounding of 1e-16 in 1 + BK then costs an absolute
error ~ 1e-16 |B| / (1+BK)^2, i.e. O(1) at eps = 1e-8.  The form above has absolute error
~ 1e-16 / eps at worst (from D) and is exact when rho is symmetric about b_s.  The pole is the
float ``b_s = -1/K``; ``1 + BK`` is taken as ``K (B - b_s)`` so that B and B_bar see the same pole.

One formula, two drivers.  :func:`odd_weight` (D) and :func:`paired_value` (psi_e + D psi_o) are
the arithmetic; :func:`paired_s` (the validated functions and the quadrature of the moments)
evaluates the density only on the pairing zone, :class:`PairedKernel` (the in-loop estimator of
the algorithms, validated once) everywhere with ``np.where`` -- the same operations in the same
order, so the values are bit-identical (tests/test_algorithms.py checks it).

Zero denominators.  Where rho(B) + rho(B_bar) = 0 (both zero: e.g. D2 with b_s at the midpoint, at
the two edges of S_K -- a null set) we set D = 1, i.e. psi~(B) = psi(B); where only rho(B_bar) = 0
the formula itself gives psi(B).  The reflected point b_s - s is clipped to the support: rounding
can push it a few ulp past b_min/b_max when B sits on the far edge of S_K.

Plug-in radius outside the support.  def:plug-in-symmetric-pairing-estimator presumes
R <= tau/2 <= delta_K, so S_K(R) lies in the support.  If R > delta_K (or the pole is outside the
support) we pair on S_K(min(R, delta_K)) (and use psi when the pole is outside); with rho_hat = rho
this keeps the estimator unbiased (the unbiasedness proof of prop:unbiased-variance-psi-tilde(a)
works for any interval symmetric about b_s inside the support).

Example
-------
>>> import numerics
>>> from numerics.estimators import paired_psi, naive_psi
>>> d1 = numerics.paper_density("D1")
>>> round(float(paired_psi(1.0 + 1e-9, -1.0, 1e-8, d1)), 6)    # bounded at the pole ...
-0.009901
>>> bool(abs(naive_psi(1.0 + 1e-9, -1.0, 1e-8)) > 1e6)         # ... where psi is O(1/eps)
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable, Optional, Sequence

import numpy as np

from numerics.estimators.checks import (
    DensityLike,
    check_radius,
    check_samples,
    checked_density,
    clip_ufunc,
    density_fn,
    support_of,
    support_pair,
)
from numerics.estimators.naive import Estimator
from numerics.validation import check_eps, check_finite_array, check_gain

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = [
    "pairing_zone",
    "odd_weight",
    "paired_value",
    "paired_s",
    "paired_psi",
    "plugin_paired_psi",
    "PairedKernel",
    "paired_estimator",
    "plugin_estimator",
    "PerRunEstimator",
    "pairing_weight",
    "weight_discrepancy",
]


# ---------------------------------------------------------------- geometry
def pairing_zone(K: Any, support: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(b_sing, delta_K, case1) of def:symmetric-pairing-estimator, elementwise in K.

    ``case1`` is True where b_sing(K) = -1/K lies in the open support; delta_K is 0 elsewhere.
    ``support`` is a Density or a pair (b_min, b_max).

    >>> [float(v) for v in pairing_zone(-1.0, (0.5, 1.8))]    # b_s = 1, delta_K = min(0.5, 0.8), case 1
    [1.0, 0.5, 1.0]
    """
    lo, hi = support_pair(support)
    k = check_gain(K)
    bs = -1.0 / k
    case1 = (bs > lo) & (bs < hi)
    delta = np.where(case1, np.minimum(bs - lo, hi - bs), 0.0)
    return bs, delta, case1


# ---------------------------------------------------------------- the arithmetic of psi~
def odd_weight(rp: np.ndarray, rm: np.ndarray) -> np.ndarray:
    """D = (rho(b_s+s) - rho(b_s-s)) / (rho(b_s+s) + rho(b_s-s)), and D = 1 where both vanish.

    >>> odd_weight(np.array([3.0, 0.0]), np.array([1.0, 0.0]))
    array([0.5, 1. ])
    """
    tot = rp + rm
    return np.true_divide(rp - rm, tot, out=np.ones_like(tot), where=tot > 0.0)


def paired_value(K: np.ndarray, s: np.ndarray, D: np.ndarray, den: np.ndarray) -> np.ndarray:
    """psi~ = psi_e + D psi_o = (K s^2 - s D) / den on the pairing zone, den = (K s)^2 + eps^2."""
    return (K * s * s - s * D) / den


def paired_s(
    s: np.ndarray, bs: np.ndarray, K: np.ndarray, eps: float, dens: Callable[[np.ndarray], np.ndarray],
    radius: np.ndarray, lo: float, hi: float,
) -> np.ndarray:
    """psi~ at B = b_s + s, pairing on |s| <= radius (radius 0 = no pairing); shapes broadcast.

    The density is evaluated on the pairing zone only (a plug-in rho_hat need not be >= 0 elsewhere).
    """
    shape = np.broadcast_shapes(np.shape(s), np.shape(bs), np.shape(K), np.shape(radius))
    s, bs, K, radius = (np.atleast_1d(x) for x in np.broadcast_arrays(s, bs, K, radius))
    u = K * s
    den = u * u + eps * eps
    out = (bs + s) * u / den
    pair = (radius > 0.0) & (np.abs(s) <= radius)
    if np.any(pair):
        sp, bp, kp, dp = s[pair], bs[pair], K[pair], den[pair]
        rp = dens(np.clip(bp + sp, lo, hi))
        rm = dens(np.clip(bp - sp, lo, hi))
        out[pair] = paired_value(kp, sp, odd_weight(rp, rm), dp)
    return out.reshape(shape)


class PairedKernel:
    """psi~ at (B, K) with pairing radius delta_K (or min(R, delta_K)), validated once (see the module docstring).

    The operations and their order are those of :func:`paired_s` with masks replaced by ``np.where``.
    """

    def __init__(self, eps: float, dens: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, R: Optional[float]):
        self.eps = eps
        self.eps2 = eps * eps
        self.dens = dens
        self.lo, self.hi = lo, hi
        self.R = R

    def __call__(self, B: np.ndarray, K: np.ndarray) -> np.ndarray:
        lo, hi = self.lo, self.hi
        bs = -1.0 / K
        # delta_K where the pole is inside (min(b_s - lo, hi - b_s) > 0), else no pairing
        radius = np.minimum(bs - lo, hi - bs)
        if self.R is not None:
            radius = np.minimum(self.R, radius)
        s = B - bs
        u = K * s
        den = u * u + self.eps2
        b = bs + s
        pair = (np.absolute(s) <= radius) & (radius > 0.0)
        rp = self.dens(clip_ufunc(b, lo, hi))
        rm = self.dens(clip_ufunc(bs - s, lo, hi))
        return np.where(pair, paired_value(K, s, odd_weight(rp, rm), den), b * u / den)


class PerRunEstimator:
    """est(B, K) for a batch of runs, each with its own estimator (a loop over runs: Algorithm 2's KDEs)."""

    def __init__(self, kernels: Sequence[Estimator]):
        self.kernels = list(kernels)

    def __call__(self, B: np.ndarray, K: np.ndarray) -> np.ndarray:
        out = np.empty(np.broadcast_shapes(B.shape, K.shape))
        for i, k in enumerate(self.kernels):
            out[i] = k(B[i : i + 1], K[i : i + 1])[0]
        return out


# ---------------------------------------------------------------- estimators
def paired_psi(B: Any, K: Any, eps: Any, rho: "Density") -> np.ndarray:
    """The density-aware symmetric-pairing estimator psi~(B; K, eps) of def:symmetric-pairing-estimator.

    ``B`` samples (any shape), ``K`` broadcastable against ``B`` (e.g. ``(n_seeds, 1)`` against
    ``(n_seeds, N)``), ``eps > 0``, ``rho`` the (known) density.  See the module docstring for the
    evaluation and the zero-denominator convention.
    """
    e = check_eps(eps, allow_zero=False)
    k = check_gain(K)
    lo, hi = support_of(rho)
    b = check_samples(B, (lo, hi))
    bs, delta, _ = pairing_zone(k, (lo, hi))
    return paired_s(b - bs, bs, k, e, density_fn(rho, "rho"), delta, lo, hi)


def plugin_paired_psi(
    B: Any, K: Any, eps: Any, rho_hat: DensityLike, R: Any, support: Any, tau: Any = None,
) -> np.ndarray:
    """The plug-in estimator psi~_{rho_hat, R}(B; K, eps) of def:plug-in-symmetric-pairing-estimator.

    ``rho_hat`` is any density estimate (a callable b -> rho_hat(b), e.g. a KDE's ``pdf``, or a
    Density); it must be finite and nonnegative where evaluated.  ``R > 0`` is the pairing radius,
    validated against ``R in (0, tau/2]`` when ``tau`` (lem:uniform-PL-constant(a)) is given.
    ``support`` is the known support (a Density or (b_min, b_max)).  Pairing uses
    S_K(min(R, delta_K)) (see the module docstring).  With rho_hat = rho and R = delta_K this is
    :func:`paired_psi`.
    """
    e = check_eps(eps, allow_zero=False)
    k = check_gain(K)
    r = check_radius(R, tau)
    lo, hi = support_pair(support)
    b = check_samples(B, (lo, hi))
    bs, delta, _ = pairing_zone(k, (lo, hi))
    return paired_s(b - bs, bs, k, e, density_fn(rho_hat, "rho_hat"), np.minimum(r, delta), lo, hi)


def paired_estimator(rho: "Density", eps: float) -> Estimator:
    """est(B, K) = psi~(B; K, eps) of def:symmetric-pairing-estimator (bit-identical to paired_psi).

    >>> import numpy as np, numerics
    >>> d2 = numerics.paper_density("D2"); B = np.array([[0.9, 1.2]]); K = np.array([[-0.93]])
    >>> bool(np.array_equal(paired_estimator(d2, 1e-5)(B, K), paired_psi(B, K, 1e-5, d2)))
    True
    """
    from numerics.channel import Density

    if not isinstance(rho, Density):
        raise ValueError(f"rho must be a numerics.Density, got {type(rho).__name__}")
    e = check_eps(eps, allow_zero=False)
    return PairedKernel(e, rho.pdf_inside, rho.lo, rho.hi, None)


def plugin_estimator(rho_hat: Callable[[np.ndarray], Any], R: float, support: Any, eps: float, tau: Optional[float] = None) -> Estimator:
    """est(B, K) = psi~_{rho_hat, R}(B; K, eps) of def:plug-in-symmetric-pairing-estimator.

    Same values as :func:`plugin_paired_psi` (pairing on S_K(min(R, delta_K))).  ``rho_hat`` is a
    callable b -> rho_hat(b) (checked finite and >= 0 at every call); ``R`` is validated against
    (0, tau/2] when ``tau`` is given.
    """
    r = check_radius(R, tau)
    if not callable(rho_hat):
        raise ValueError(f"rho_hat must be a callable b -> rho_hat(b), got {type(rho_hat).__name__}")
    lo, hi = support_pair(support)
    e = check_eps(eps, allow_zero=False)
    f = rho_hat.pdf if hasattr(rho_hat, "pdf") else rho_hat
    return PairedKernel(e, checked_density(f, "rho_hat"), lo, hi, r)


# ---------------------------------------------------------------- weights (section 4.5)
def pairing_weight(b: Any, K: Any, density: DensityLike) -> np.ndarray:
    """w(b) = density(b) / (density(b) + density(2 b_s - b)) (section 4.5); 1 where both vanish.

    ``density`` is rho (a Density) or rho_hat (any callable); meaningful on S_K(R).
    """
    k = check_gain(K)
    x = check_finite_array("b", b)
    f = density_fn(density, "density")
    bs = -1.0 / k
    s = x - bs
    p, m = f(np.broadcast_to(x, np.broadcast_shapes(x.shape, bs.shape))), f(bs - s)
    tot = p + m
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(tot > 0.0, p / tot, 1.0)


def weight_discrepancy(b: Any, K: Any, rho: DensityLike, rho_hat: DensityLike) -> np.ndarray:
    """Delta(b) = w_rho_hat(b) - w_rho(b) (section 4.5), evaluated as in lem:parity-weight-discrepancy:

        Delta = (rho_hat(b) rho(b_bar) - rho(b) rho_hat(b_bar)) / ([rho_hat(b) + rho_hat(b_bar)] [rho(b) + rho(b_bar)]),

    b_bar = 2 b_s - b; the numerator is antisymmetric and the denominator symmetric under
    b <-> b_bar, so Delta is odd through b_sing to rounding.  0 where a denominator factor vanishes.
    """
    k = check_gain(K)
    x = check_finite_array("b", b)
    f, g = density_fn(rho, "rho"), density_fn(rho_hat, "rho_hat")
    bs = -1.0 / k
    xb = np.broadcast_to(x, np.broadcast_shapes(x.shape, bs.shape))
    xr = bs - (xb - bs)
    rp, rm, hp, hm = f(xb), f(xr), g(xb), g(xr)
    den = (hp + hm) * (rp + rm)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0.0, (hp * rm - rp * hm) / den, 0.0)
