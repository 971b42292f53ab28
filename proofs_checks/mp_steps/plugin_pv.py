"""The plug-in PV equation F(K, rho_hat) = 0 of prop:plug-and-solve-rate in closed form, sample by sample.

For the biweight KDE rho_hat = 1/(n1 h) sum_i kappa((b - B_i)/h), kappa(u) = 15/16 (1 - u^2)^2, and w(b) = b/(1 + bK)
= 1/K + b_s/(K (b - b_s)) (b_s = -1/K), the principal value splits over the samples exactly:

    F(K, rho_hat) = PV int b rho_hat(b)/(1 + bK) db = 1/K - 1/(K^2 h n1) sum_i H(z_i),   z_i = (B_i - b_s)/h,
    H(z) = PV int_{-1}^{1} kappa(u)/(z + u) du = P(z) + kappa(z) log|(z + 1)/(z - 1)|,   P(z) = -15 z^3/8 + 25 z/8

(polynomial division of kappa(u) by u + z, the closed form sympy derives in
:func:`proofs_checks.plug_and_solve.check_plug_and_solve_functional_variance`; for |z| > 2 the moment series
H(z) = sum_j m_2j z^(-2j-1), m_k = int u^k kappa, avoids the cancellation), and

    dF/dK = -1/K^2 + 2/(K^3 h n1) sum_i H(z_i) + 1/(K^4 h^2 n1) sum_i H'(z_i),   H'(z) = P'(z) + 15/8 (1 - z^2) + kappa'(z) log|...|.

No quadrature and no binning: a different algorithm from numerics' binned-FFT KDE under the parity-shell PV rule.
The companions re-solve the plug-in equation with it (Newton on the closed form from the float64 root).

Example
-------
>>> import numpy as np
>>> import mpmath
>>> kap = lambda u: mpmath.mpf(15) / 16 * (1 - u * u) ** 2
>>> abs(float(hilbert(np.array([1.5]))[0]) - float(mpmath.quad(lambda u: kap(u) / (1.5 + u), [-1, 1]))) < 1e-14
True
>>> pv = mpmath.quad(lambda u: (kap(u) - kap(-0.25)) / (0.25 + u), [-1, -0.25, 1]) + kap(-0.25) * mpmath.log(1.25 / 0.75)
>>> abs(float(hilbert(np.array([0.25]))[0]) - float(pv)) < 1e-14
True
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, Callable

import numpy as np

from proofs_checks.basin import DELTA, N1_GRID, setup
from proofs_checks.independent import attach, worst_where
from proofs_checks.result import CheckResult

__all__ = ["hilbert", "hilbert_prime", "plugin_F", "plugin_dF", "plugin_root", "pas_ift", "pas_derivative_floor", "LABEL"]

#: agreement with the float64 side: numerics' binned KDE moves F by ~1e-5 relative (measured), the closed form is exact
_RTOL = 1e-3
#: ... and its plug-in Hessian (binned rho_hat' under the PV rule) by ~1e-3 relative at n1 = 1e3-1e4 (measured: 12.9432 vs the closed
#: form's 12.9322 at K_hat of D1, n1 = 1e3, where a central difference of the closed-form F gives 12.9322)
_RTOL_H = 1e-2

LABEL = "sympy closed form of the plug-in PV (kernel Hilbert transform, summed over the samples)"

#: even moments m_2j = int u^2j kappa(u) du of the biweight kernel (exact rationals), for the series at |z| > 2
_M = [float(Fraction(15, 8) * (Fraction(1, 2 * j + 1) - Fraction(2, 2 * j + 3) + Fraction(1, 2 * j + 5))) for j in range(30)]


def _log_ratio(z: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.log(np.abs((z + 1.0) / (z - 1.0)))


def hilbert(z: np.ndarray) -> np.ndarray:
    """H(z) = PV int kappa(u)/(z + u) du (closed form for |z| <= 2, moment series beyond)."""
    z = np.asarray(z, dtype=float)
    near = np.abs(z) <= 2
    out = np.empty_like(z)
    zn = z[near]
    k = 15.0 / 16.0 * (1 - zn * zn) ** 2
    lr = np.where(k == 0, 0.0, _log_ratio(zn))
    out[near] = -15.0 / 8.0 * zn ** 3 + 25.0 / 8.0 * zn + k * lr
    out[~near] = _series(z[~near], False)
    return out


def _series(zf: np.ndarray, deriv: bool) -> np.ndarray:
    """sum_j m_2j z^(-2j-1) (or its derivative) for |z| > 2, with as many terms as each band of |z| needs (4^-28, 16^-15, 256^-8)."""
    out = np.empty_like(zf)
    a = np.abs(zf)
    for lo, hi, n in ((2.0, 4.0, 28), (4.0, 16.0, 15), (16.0, np.inf, 8)):
        sel = (a > lo) & (a <= hi) if lo > 2 else (a <= hi)
        zs = zf[sel]
        inv2 = 1.0 / (zs * zs)
        term, acc = (inv2 if deriv else 1.0 / zs), np.zeros_like(zs)
        for j, m in enumerate(_M[:n]):
            acc += (-(2 * j + 1) * m if deriv else m) * term
            term = term * inv2
        out[sel] = acc
    return out


def hilbert_prime(z: np.ndarray) -> np.ndarray:
    """H'(z) = P'(z) + 15/8 (1 - z^2) + kappa'(z) log|(z + 1)/(z - 1)| (series for |z| > 2); H is C^1 (kappa(+-1) = kappa'(+-1) = 0)."""
    z = np.asarray(z, dtype=float)
    near = np.abs(z) <= 2
    out = np.empty_like(z)
    zn = z[near]
    kp = -15.0 / 4.0 * zn * (1 - zn * zn)
    lr = np.where(kp == 0, 0.0, _log_ratio(zn))
    out[near] = -45.0 / 8.0 * zn ** 2 + 25.0 / 8.0 + 15.0 / 8.0 * (1 - zn * zn) + kp * lr
    out[~near] = _series(z[~near], True)
    return out


def _z(x: np.ndarray, h: float, K: float) -> np.ndarray:
    return (x + 1.0 / K) / h


def plugin_F(x: Any, h: float, K: Any) -> Any:
    """F(K, rho_hat) for the biweight KDE of the sample ``x`` with bandwidth ``h`` (closed form; ``K`` a float or an array)."""
    x, k = np.asarray(x, dtype=float), np.asarray(K, dtype=float)
    z = _z(x[None, :], h, k.reshape(-1, 1))
    out = 1.0 / k.ravel() - hilbert(z.ravel()).reshape(z.shape).sum(axis=1) / (k.ravel() ** 2 * h * x.size)
    return float(out[0]) if k.ndim == 0 else out.reshape(k.shape)


def plugin_dF(x: Any, h: float, K: Any) -> Any:
    """dF/dK(K, rho_hat) (closed form; the plug-in Hadamard finite-part Hessian; ``K`` a float or an array)."""
    x, k = np.asarray(x, dtype=float), np.asarray(K, dtype=float)
    z = _z(x[None, :], h, k.reshape(-1, 1))
    kr, n = k.ravel(), x.size
    sh, shp = hilbert(z.ravel()).reshape(z.shape).sum(axis=1), hilbert_prime(z.ravel()).reshape(z.shape).sum(axis=1)
    out = -1.0 / kr ** 2 + 2 * sh / (kr ** 3 * h * n) + shp / (kr ** 4 * h * h * n)
    return float(out[0]) if k.ndim == 0 else out.reshape(k.shape)


def plugin_root(x: Any, h: float, K0: float, iters: int = 8) -> float:
    """The root of the closed-form F near ``K0`` by Newton's method with the closed-form dF/dK."""
    K = float(K0)
    for _ in range(iters):
        step = plugin_F(x, h, K) / plugin_dF(x, h, K)
        K -= step
        if abs(step) <= 1e-15 * abs(K):
            break
    return K


def _n1(w: dict) -> int:
    return int(w["n1"]) if "n1" in w else int(N1_GRID[0])


def pas_ift(r: CheckResult, name: str, pas: Callable[..., tuple]) -> CheckResult:
    """eq. (plug-and-solve-ift) at the worst n1: K_hat (closed-form Newton), F(K*, rho_hat) and the derivative's range on the
    9-point segment [K*, K_hat] in closed form; agrees when the required dF/dK(xi) lies in that range and matches float64."""
    from proofs_checks.kde_cases import kde_case

    w = worst_where(r)
    n1 = _n1(w)
    st, c = setup(name), kde_case(name, n1)
    kh_f, F0_f, _, hmin_f, hmax_f, _ = pas(name, n1, 0)
    if math.isnan(kh_f):
        return attach(r, f"{LABEL}: no float64 root", 0.0, True, "nothing to re-evaluate")
    x, h = c.est.sample, float(c.est.h)
    kh = plugin_root(x, h, kh_f)
    F0 = plugin_F(x, h, st.k_star)
    seg = np.linspace(min(st.k_star, kh), max(st.k_star, kh), 9)
    H = list(plugin_dF(x, h, seg))
    q, q_f = -F0 / (kh - st.k_star), -F0_f / (kh_f - st.k_star)
    inside = min(H) - 1e-6 * abs(q) <= q <= max(H) + 1e-6 * abs(q)
    close = abs(q - q_f) <= _RTOL * abs(q) and all(abs(a - b) <= _RTOL_H * abs(a) for a, b in ((min(H), hmin_f), (max(H), hmax_f)))
    return attach(r, f"{LABEL}: required dF/dK(xi) = -F(K*)/(K_hat - K*) with K_hat by Newton, worst n1", q, bool(close and (inside or not r.passed)),
                  f"n1={n1}: K_hat {kh:.12g} (float64 {kh_f:.12g}), required {q:.8g} in [{min(H):.8g}, {max(H):.8g}] "
                  f"(float64 {q_f:.8g} in [{hmin_f:.8g}, {hmax_f:.8g}])")


def pas_derivative_floor(r: CheckResult, name: str, pas: Callable[..., tuple]) -> CheckResult:
    """|dF/dK| >= mu0/2 at the worst n1: min of the closed-form dF/dK on the 9-point segment [K*, K_hat] against mu0/2."""
    from proofs_checks.kde_cases import kde_case

    w = worst_where(r)
    if "n1" not in w:
        return attach(r, f"{LABEL}: no n1 in the event", 0.0, True, "nothing to re-evaluate")
    n1 = int(w["n1"])
    st, c = setup(name), kde_case(name, n1)
    kh_f, *_ = pas(name, n1, 0)
    x, h = c.est.sample, float(c.est.h)
    kh = plugin_root(x, h, kh_f)
    seg = np.linspace(min(st.k_star, kh), max(st.k_star, kh), 9)
    hmin = float(np.min(np.abs(plugin_dF(x, h, seg))))
    ratio = st.mu0 / 2 / hmin
    fl = float(r.error)
    ok = abs(ratio - fl) <= _RTOL_H * max(1.0, fl) and (ratio <= float(r.tolerance) or not r.passed)
    return attach(r, f"{LABEL}: (mu0/2) / min |dF/dK| on [K*, K_hat], worst n1", ratio, bool(ok),
                  f"n1={n1}: ratio {ratio:.10g} vs float64 {fl:.10g} (rtol {_RTOL_H:g}; delta = {DELTA:g})")
