r"""The objective of sections 2--3: J, J_eps, the PV gradient and the finite-part Hessian.

With ``v(b, K) = 1 + bK``, ``h(b) = b rho(b)`` and ``g(b) = 2 b rho(b) + b^2 rho'(b)``:

* ``cost``      J(K) = ∫ rho log|v| db  (eq. cost_param);  J_eps(K) = ∫ rho ½ log(v² + eps²) db  (eq. reg_cost)
* ``grad``      dJ/dK = PV ∫ b rho / v db  (eq. grad, prop:non-lebesgue-gradient(b));
                dJ_eps/dK = ∫ rho b v / (v² + eps²) db  (prop:properties-J-epsilon(a))
* ``hessian``   B_eps(K) + I_eps(K)  (thm:hessian-decomposition, eqs. hess_B, hess_I); at eps = 0 the
                Hadamard finite part eq. (hess_Kstar) when the pole is inside, the ordinary second
                derivative otherwise (the same integration by parts, no singularity)
* ``hessian_parts``  B_eps, I_eps and the raw integral ∫ rho b² (eps² − v²)/(v² + eps²)² db (eq. hess_raw)

All integrals go through :func:`numerics.pole_quadrature.pole_integral` (the parity shell).  K may be
a float or an array; the result has the same shape (a float for a scalar K).

Example
-------
>>> import numerics
>>> d1 = numerics.paper_density("D1")
>>> round(numerics.grad(d1, -1.0), 12)     # uniform, pole at the centre: PV = -1
-1.0
>>> numerics.cost(d1, -1.0) <= numerics.cost(d1, -1.0, eps=1e-3)   # J <= J_eps
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Union

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

from numerics.channel.density import Density, check_density
from numerics.pole_quadrature import one_plus_cK, pole_distances, pole_integral
from numerics.validation import check_eps, flat_gains, reshape_gains

__all__ = ["cost", "grad", "hessian", "hessian_parts", "HessianParts", "b_sing", "pole_position"]

ArrayLike = Union[float, np.ndarray]


def b_sing(K: ArrayLike) -> ArrayLike:
    """The moving singularity b_sing(K) = -1/K (eq. bsing)."""
    arr, shape, scalar = flat_gains(K)
    return reshape_gains(-1.0 / arr, shape, scalar)


def pole_position(rho: Density, K: np.ndarray) -> np.ndarray:
    """Where the pole sits: -1 below/left of the support, 0 inside, +1 right, 2 on an endpoint, 3 on a kink.

    Uses the error-free distances (1 + cK)/K so that a pole 1e-15 inside is seen as inside.
    """
    K = np.asarray(K, dtype=float)
    d_lo, d_hi = pole_distances(rho.lo, rho.hi, K)
    pos = np.where(d_lo < 0, -1, np.where(d_hi < 0, 1, 0))
    pos = np.where((d_lo == 0) | (d_hi == 0), 2, pos)
    for c in rho.kinks:
        pos = np.where((pos == 0) & (one_plus_cK(c, K) == 0), 3, pos)
    return pos


# The quadrature only evaluates f at nodes inside [b_min, b_max], so the unmasked fast path is safe.
def _powi(x: np.ndarray, k: int) -> np.ndarray:
    out = np.ones_like(x)
    for _ in range(k):
        out = out * x
    return out


def _fast_h_g(rho: Density):
    """(h, g) = (b rho, 2 b rho + b^2 rho') as fused closures for the uniform and integer-shape Beta
    families, in factored form (relative accuracy near the endpoints where rho vanishes)."""
    L = rho.hi - rho.lo
    lo = rho.lo
    if rho.family == "uniform":
        c = 1.0 / L
        return (lambda b: c * b), (lambda b: 2.0 * c * b)
    if rho.family == "beta" and rho.poly_degree is not None and max(rho.params) <= 17:
        a, bb = rho.params
        ia, ib = int(a) - 1, int(bb) - 1
        c0 = math.exp(-float(scipy.special.betaln(a, bb))) / L

        def h(b: np.ndarray) -> np.ndarray:
            t = (b - lo) / L
            return c0 * b * _powi(t, ia) * _powi(1.0 - t, ib)

        def g(b: np.ndarray) -> np.ndarray:
            t = (b - lo) / L
            u = 1.0 - t
            rho_ = _powi(t, ia) * _powi(u, ib)
            d_ = (ia * _powi(t, ia - 1) * _powi(u, ib) if ia else 0.0) - (ib * _powi(t, ia) * _powi(u, ib - 1) if ib else 0.0)
            return c0 * b * (2.0 * rho_ + b * d_ / L)

        return h, g
    return None


def _f_h(rho: Density):
    fast = _fast_h_g(rho)
    if fast is not None:
        return fast[0]
    return lambda b: b * rho.pdf_inside(b)


def _f_g(rho: Density):
    fast = _fast_h_g(rho)
    if fast is not None:
        return fast[1]
    return lambda b: b * (2.0 * rho.pdf_inside(b) + b * rho.dpdf_inside(b))


def _integral(rho: Density, f, K: np.ndarray, kernel: str, eps: float, extra_degree: int = 0) -> np.ndarray:
    deg = None if rho.poly_degree is None else rho.poly_degree + extra_degree
    return pole_integral(f, K, rho.lo, rho.hi, rho.kinks, kernel, eps, rho.endpoint_singular, rho.scale, deg)  # type: ignore[arg-type]


def cost(rho: Density, K: ArrayLike, eps: float = 0.0) -> ArrayLike:
    """J(K) (eps = 0, eq. cost_param) or J_eps(K) (eps > 0, eq. reg_cost).

    >>> import numerics
    >>> round(numerics.cost(numerics.paper_density("D1"), -1.0), 12)   # ∫_{0.5}^{1.5} log|1-b| db
    -1.69314718056
    """
    rho = check_density(rho)
    eps = check_eps(eps)
    k, shape, scalar = flat_gains(K)
    val = _integral(rho, rho.pdf_inside, k, "log" if eps == 0.0 else "reglog", eps)
    return reshape_gains(val, shape, scalar)


def grad(rho: Density, K: ArrayLike, eps: float = 0.0) -> ArrayLike:
    """dJ/dK as the Cauchy principal value (eps = 0) or dJ_eps/dK (eps > 0).

    At eps = 0 with the pole exactly on an endpoint e the derivative exists only
    when rho(e) = 0 (else ∫ |phi_K| diverges logarithmically at the edge): ValueError otherwise.
    """
    rho = check_density(rho)
    eps = check_eps(eps)
    k, shape, scalar = flat_gains(K)
    if eps == 0.0:
        pos = pole_position(rho, k)
        edge = pos == 2
        if np.any(edge):
            e = -1.0 / k[edge]
            bad = rho.pdf(np.where(np.abs(e - rho.lo) < np.abs(e - rho.hi), rho.lo, rho.hi)) != 0
            if np.any(bad):
                kb = float(k[edge][bad][0])
                raise ValueError(
                    f"K = {kb!r} puts the pole b_sing = -1/K on the support endpoint {-1.0 / kb!r} where rho > 0: "
                    "dJ/dK diverges there (valid range: poles strictly inside (b_min, b_max), or outside it)"
                )
    val = _integral(rho, _f_h(rho), k, "pv" if eps == 0.0 else "reg", eps, 1)
    return reshape_gains(val, shape, scalar)


@dataclass(frozen=True)
class HessianParts:
    """The two terms of Theorem 3.3 and the raw integral they decompose.

    boundary: B_eps(K) (eq. hess_B);  integral: I_eps(K) (eq. hess_I, a PV at eps = 0);
    raw: eq. (hess_raw) — ``None`` at eps = 0 with the pole inside (the integral diverges there).
    The raw form suffers a cancellation of relative size ~ 1e-16/eps (its kernel has mass
    ~1/eps of both signs); B_eps + I_eps does not.
    """

    boundary: ArrayLike
    integral: ArrayLike
    raw: Optional[ArrayLike]

    @property
    def total(self) -> ArrayLike:
        return self.boundary + self.integral  # type: ignore[operator]


def _boundary_term(rho: Density, k: np.ndarray, eps: float) -> np.ndarray:
    out = np.zeros_like(k)
    for e, sgn in ((rho.hi, 1.0), (rho.lo, -1.0)):
        v = one_plus_cK(e, k)
        r = float(rho.pdf(np.array(e)))
        with np.errstate(divide="ignore", invalid="ignore"):
            term = r * e * e * v / (v * v + eps * eps)
        # pole on this endpoint with rho(e) = 0: the limit of rho b^2 v/v^2 is g(e)/K (checked = 0 by caller)
        term = np.where((v == 0) & (eps == 0.0), 0.0, term)
        out += sgn * term
    return out / k


def _check_hessian_exists(rho: Density, k: np.ndarray) -> None:
    pos = pole_position(rho, k)
    if np.any(pos == 3):
        kb = k[pos == 3][0]
        raise ValueError(
            f"K = {float(kb)!r} puts the pole on a kink of rho (b = {float(-1.0 / kb)!r}) where g = 2b rho + b^2 rho' jumps: "
            "the finite-part Hessian does not exist there (valid range: poles off the kinks, or eps > 0)"
        )
    if np.any(pos == 2):
        g = _f_g(rho)
        for kb in k[pos == 2]:
            e = rho.lo if abs(-1.0 / kb - rho.lo) < abs(-1.0 / kb - rho.hi) else rho.hi
            if rho.pdf(np.array(e)) != 0 or g(np.array(e)) != 0:
                raise ValueError(
                    f"K = {float(kb)!r} puts the pole on the support endpoint {float(e)!r}: the finite-part Hessian "
                    "diverges there (valid range: poles strictly inside (b_min, b_max), or outside it, or eps > 0)"
                )


def _decomposition(rho: Density, k: np.ndarray, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """(B_eps, I_eps) on a flat array of validated gains, after the existence check at eps = 0."""
    if eps == 0.0:
        _check_hessian_exists(rho, k)
    B = _boundary_term(rho, k, eps)
    I = -_integral(rho, _f_g(rho), k, "pv" if eps == 0.0 else "reg", eps, 1) / k
    return B, I


def hessian_parts(rho: Density, K: ArrayLike, eps: float) -> HessianParts:
    """B_eps(K), I_eps(K) of Theorem 3.3 and the raw integral of eq. (hess_raw)."""
    rho = check_density(rho)
    eps = check_eps(eps)
    k, shape, scalar = flat_gains(K)
    B, I = _decomposition(rho, k, eps)
    raw: Optional[ArrayLike]
    if eps == 0.0 and np.any(np.isin(pole_position(rho, k), (0, 2, 3))):
        raw = None
    else:
        raw = reshape_gains(_integral(rho, lambda b: b * b * rho.pdf_inside(b), k, "raw", eps), shape, scalar)
    return HessianParts(reshape_gains(B, shape, scalar), reshape_gains(I, shape, scalar), raw)


def hessian(rho: Density, K: ArrayLike, eps: float = 0.0) -> ArrayLike:
    """d²J_eps/dK² = B_eps + I_eps (Theorem 3.3); at eps = 0 the Hadamard finite part, eq. (hess_Kstar).

    >>> import numerics
    >>> d1 = numerics.paper_density("D1")
    >>> h = numerics.hessian(d1, -1.0)
    >>> abs(h - numerics.hessian(d1, -1.0, eps=1e-9)) < 1e-6     # continuity at eps = 0
    True
    """
    rho = check_density(rho)
    eps = check_eps(eps)
    k, shape, scalar = flat_gains(K)
    B, I = _decomposition(rho, k, eps)
    return reshape_gains(B + I, shape, scalar)
