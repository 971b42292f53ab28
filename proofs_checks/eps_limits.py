r"""eps -> 0 limits at 25-30+ digits with mpmath: the shared machinery of the asymptotic constants.

A limit is measured on the geometric sequence eps_k = 1e-5 * 2^-k (k < LEVELS = 6) of mpmath
quadratures at ASYM_DPS = 36 digits and extrapolated by Richardson (every expansion is in integer
powers of eps: the log eps terms a near/far matching could produce cancel by the parity of the
kernels).  The sequences shared by several results are cached here: (J_eps(K*) - J(K*))/eps
(:func:`bias_seq`), K_eps* (:func:`keps_seq`), dJ_eps/dK(K*)/eps (:func:`pers_seq`), with the
predictions pi rho(b*)/|K*| (prop:properties-J-epsilon(c)) and -sgn(K*) pi f'(b*)/K*^2
(lem:persistence-regularized-minimizer, f = b rho).

A check takes ``density``: a paper name ("D1"...), a :class:`numerics.Density` or an
:class:`~proofs_checks.references.mp.MpDensity` (:func:`channel`).

Example
-------
>>> [float(e) for e in eps_list()[:2]]
[1e-05, 5e-06]
>>> rel_err(mpf(2), mpf(1))
1.0
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache
from typing import Callable, Optional, Sequence, Union

import mpmath
from mpmath import mpf

import numerics
from proofs_checks.references import mp as mpr

__all__ = [
    "ASYM_DPS",
    "IDENTITY_DPS",
    "EPS0",
    "LEVELS",
    "LIMIT_RTOL",
    "COEFF_RTOL",
    "IDENTITY_RTOL",
    "NUM_ABS",
    "NUM_EPS_RTOL",
    "NUM_EPS",
    "Channel",
    "channel",
    "eps_list",
    "fmt",
    "rel_err",
    "digits",
    "kstar",
    "f_prime",
    "richardson",
    "over_eps",
    "eps_scaled_seq",
    "bias_seq",
    "keps_seq",
    "pers_seq",
    "prediction_bias",
    "prediction_persistence",
]


#: working digits of every sequence element (36 + the reference's guard digits).
ASYM_DPS = 36
#: digits for the Theorem 3.3 identity (the brief: dps >= 40).
IDENTITY_DPS = 40
#: eps_k = EPS0 / 2^k, k < LEVELS.
EPS0 = Fraction(1, 10**5)
LEVELS = 6
#: a Richardson limit from 6 levels of eps <= 1e-5 (5 powers eliminated, truncation
#: ~ (eps0/(|K| dist))^6 2^-15 < 1e-30) at 36-digit data: 25 digits demanded.
LIMIT_RTOL = 1e-25
#: the same for a *derived correction coefficient* (one more division by eps: one level fewer).
COEFF_RTOL = 1e-18
#: Theorem 3.3 identity B_eps + I_eps = raw (the brief: 25 digits at dps >= 40).
IDENTITY_RTOL = 1e-25
#: float64 quadrature: 1e-14 absolute on cost and grad (the eps = 0 contract's absolute part);
#: a quotient by eps is held to NUM_ABS / eps.
NUM_ABS = 1e-14
#: numerics' Hessian parts for eps > 0 (the issue's contract, relative).
NUM_EPS_RTOL = 1e-12
#: the eps at which float64 counterparts are compared.
NUM_EPS = 1e-3

#: what a check accepts as ``density``
Channel = Union[str, "numerics.Density", mpr.MpDensity]


def channel(density: Channel) -> tuple[mpr.MpDensity, Optional["numerics.Density"], str]:
    """(mpmath density, numerics density or None, label) for a name / Density / MpDensity."""
    if isinstance(density, str):
        return mpr.mp_density(density), numerics.paper_density(density), density
    if isinstance(density, mpr.MpDensity):
        return density, None, density.name
    if isinstance(density, numerics.Density):
        md = mpr.mp_density_from_spec(density.family, density.params, density.lo, density.hi, name=density.name)
        return md, density, density.name
    raise ValueError(f"density must be a paper name, numerics.Density or MpDensity, got {type(density).__name__}")


def eps_list() -> list[Fraction]:
    return [EPS0 / 2**k for k in range(LEVELS)]


def fmt(x: mpf, n: int = 32) -> str:
    return mpmath.nstr(x, n)


def rel_err(a: mpf, b: mpf) -> float:
    with mpmath.workdps(ASYM_DPS):
        return float(abs(a - b) / abs(b)) if b != 0 else float(abs(a - b))


def digits(err: float) -> float:
    return float("inf") if err == 0 else -math.log10(err)


@lru_cache(maxsize=None)
def kstar(md: mpr.MpDensity) -> mpr.MpKStar:
    return mpr.k_star(md, dps=ASYM_DPS)


def f_prime(md: mpr.MpDensity, b: mpf) -> mpf:
    """f'(b) for f = b rho:  rho + b rho'."""
    return md.pdf(b) + b * md.dpdf(b)


def richardson(values: Sequence[mpf], powers: Optional[list[int]] = None) -> tuple[mpf, mpf]:
    lim, err, _ = mpr.richardson(list(values), 2, powers=powers, dps=ASYM_DPS)
    return lim, err


def over_eps(values: Sequence[mpf], offset: Optional[mpf] = None, dps: int = ASYM_DPS + 5) -> list[mpf]:
    """(v_k - offset)/eps_k for the values v_k at eps_k of :func:`eps_list` (no subtraction when
    ``offset`` is None), at ``dps`` digits."""
    with mpmath.workdps(dps):
        return [(v if offset is None else v - offset) * e.denominator / e.numerator for v, e in zip(values, eps_list())]


def eps_scaled_seq(md: mpr.MpDensity, quantity: Callable[..., mpf], offset: Optional[mpf] = None) -> tuple:
    """(quantity(md, K*, eps) - offset)/eps for eps in :func:`eps_list` (:func:`over_eps`), with
    ``quantity`` an mpmath reference taking (density, K, eps, dps) evaluated at ASYM_DPS + 5 digits."""
    k = kstar(md).k_star
    return tuple(over_eps([quantity(md, k, e, ASYM_DPS + 5) for e in eps_list()], offset))


@lru_cache(maxsize=None)
def bias_seq(md: mpr.MpDensity) -> tuple:
    return eps_scaled_seq(md, mpr.cost, kstar(md).j_star)


@lru_cache(maxsize=None)
def keps_seq(md: mpr.MpDensity) -> tuple:
    return tuple(mpr.k_eps_star(md, e, ASYM_DPS + 5) for e in eps_list())


@lru_cache(maxsize=None)
def pers_seq(md: mpr.MpDensity) -> tuple:
    return eps_scaled_seq(md, mpr.grad)


def prediction_bias(md: mpr.MpDensity) -> mpf:
    ks = kstar(md)
    with mpmath.workdps(ASYM_DPS):
        return mpmath.pi * md.pdf(ks.b_sing) / abs(ks.k_star)


def prediction_persistence(md: mpr.MpDensity) -> tuple[mpf, mpf]:
    """(signed limit -sgn(K*) pi f'(b*)/K*^2, paper's C_1 = pi |f'(b*)|/K*^2)."""
    ks = kstar(md)
    with mpmath.workdps(ASYM_DPS):
        fp = f_prime(md, ks.b_sing)
        c1 = mpmath.pi * abs(fp) / ks.k_star**2
        return -mpmath.sign(ks.k_star) * mpmath.pi * fp / ks.k_star**2, c1
