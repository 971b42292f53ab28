r"""The kernels k(v) of the population integrals, as functions of v = 1 + bK (sections 2-3).

=========  ==============================  =====================================================
name       k(v)                            where
=========  ==============================  =====================================================
``pv``     1/v                             dJ/dK, a Cauchy principal value (eq. grad)
``reg``    v/(v^2 + eps^2)                 dJ_eps/dK (prop:properties-J-epsilon(a))
``log``    log|v|                          J(K) (eq. cost_param)
``reglog`` log(v^2 + eps^2)/2              J_eps(K) (eq. reg_cost)
``raw``    (eps^2 - v^2)/(v^2 + eps^2)^2   the raw Hessian integrand (eq. hess_raw)
``abspow`` |v|^p                           power kernels (the parameter p travels in ``eps``)
``sgnpow`` sign(v) |v|^p
=========  ==============================  =====================================================

Example
-------
>>> import numpy as np
>>> from numerics.pole_quadrature.kernels import KERNELS
>>> [float(KERNELS[k](np.array(2.0), 0.0)) for k in ("pv", "log", "abspow")]
[0.5, 0.6931471805599453, 1.0]
"""

from __future__ import annotations

from typing import Callable, Literal

import numpy as np

__all__ = ["KERNELS", "KernelName", "NONANALYTIC_AT_POLE"]

KernelName = Literal["pv", "reg", "log", "reglog", "raw"]


def _k_pv(v: np.ndarray, eps: float) -> np.ndarray:
    return 1.0 / v


def _k_reg(v: np.ndarray, eps: float) -> np.ndarray:
    return v / (v * v + eps * eps)


def _k_log(v: np.ndarray, eps: float) -> np.ndarray:
    return np.log(np.abs(v))


def _k_reglog(v: np.ndarray, eps: float) -> np.ndarray:
    return 0.5 * np.log(v * v + eps * eps)


def _k_raw(v: np.ndarray, eps: float) -> np.ndarray:
    d = v * v + eps * eps
    return (eps * eps - v * v) / (d * d)


#: kernels as functions of v = 1 + bK: "pv" 1/v (principal value), "reg" v/(v^2+eps^2),
#: "log" log|v|, "reglog" log(v^2+eps^2)/2, "raw" (eps^2 - v^2)/(v^2+eps^2)^2 (eq. hess_raw).
KERNELS: dict[str, Callable[[np.ndarray, float], np.ndarray]] = {
    "pv": _k_pv,
    "reg": _k_reg,
    "log": _k_log,
    "reglog": _k_reglog,
    "raw": _k_raw,
    # power kernels: the parameter p travels in the ``eps`` argument
    "abspow": lambda v, p: np.abs(v) ** p,
    "sgnpow": lambda v, p: np.sign(v) * np.abs(v) ** p,
}

#: kernels that are not analytic at v = 0 whatever their parameter: logarithmic panels down to T_FLOOR
NONANALYTIC_AT_POLE = frozenset({"log", "abspow", "sgnpow"})
