r"""The KDE's population functionals as linear functionals of the observed gains (section 4.3, prop:plug-and-solve-rate).

For the KDE rho_hat = (1/(n Z)) sum_i w_i kappa_h(b - B_i) on [b_min, b_max] (weights w_i: 1 for the
observed sample, the bootstrap counts for a resample) every population quantity of sections 2-3 is a
ratio of sums over the gains of one-gain integrals, with t = (b - B)/h, t_s = (b_sing(K) - B)/h:

    phi_K(B)  = PV int b kappa_h(b - B)/(1 + bK) db = (1/(K h)) PV int_{t_a}^{t_c} (B + h t) kappa(t)/(t - t_s) dt,
    j_K(B)    = int log|1 + bK| kappa_h(b - B) db = int kappa(t) [log|K h| + log|t - t_s|] dt,
    z(B)      = int_{b_min}^{b_max} kappa_h(b - B) db,        r_K(B) = kappa_h(b_sing(K) - B),

so dJ/dK(K) = sum w_i phi_K(B_i) / sum w_i z(B_i), J(K) = sum w j / sum w z, rho_hat(b_sing) = sum w r / sum w z,
and H(K) = d/dK of the PV gradient (the Hadamard Hessian, proof of prop:plug-and-solve-rate).
phi is the influence function phi_{K*,h} of that proof.  Each one-gain integral is exact: for a pole
near the bump (|t_s| <= 3) by the subtraction PV int p/(t - t_s) = int (p - p(t_s))/(t - t_s) + p(t_s)
log|(t_c - t_s)/(t_a - t_s)| with synthetic division, and int kappa log|t - t_s| by parts; otherwise
by 16-point Gauss-Legendre (the integrand is analytic within a Bernstein ellipse of parameter > 5.8:
error < 1e-20).  H and dH/dK are central differences of phi in K (step 1e-5 |K|; converged to ~1e-5 relative on a C^1 KDE).

Example
-------
>>> import numpy as np, numerics
>>> x = numerics.beta(2.0, 5.0, 0.3, 1.8).sample(np.random.default_rng(0), 500)
>>> rho = numerics.from_samples(x, support=(0.3, 1.8))
>>> f = one_gain_integrals(rho, np.array([-1.3]))
>>> g = f.phi[0].mean() / f.z.mean()
>>> bool(abs(g - float(numerics.grad(rho, -1.3))) < 1e-5)
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["OneGainIntegrals", "one_gain_integrals", "FD_STEP"]

#: relative step of the central differences in K
FD_STEP = 1e-5
#: |t_s| at or below this: the subtraction (closed form); beyond it Gauss-Legendre
_NEAR = 3.0
_GL_T, _GL_W = np.polynomial.legendre.leggauss(16)


@dataclass(frozen=True, eq=False)
class OneGainIntegrals:
    """Per (K, gain) arrays, shape (len(K), n): ``phi`` = phi_K(B_i), ``dphi``, ``d2phi`` its first two
    K-derivatives, ``j`` = j_K(B_i), ``r`` = r_K(B_i); ``z`` (n,) the mass of each bump on the support."""

    K: np.ndarray
    phi: np.ndarray
    dphi: np.ndarray
    d2phi: np.ndarray
    j: np.ndarray
    r: np.ndarray
    z: np.ndarray


def _polyint_between(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """int_a^b sum_m c[..., m] t^m dt (ascending coefficients on the last axis)."""
    m = np.arange(1, c.shape[-1] + 1)
    return np.sum(c / m * (b[..., None] ** m - a[..., None] ** m), axis=-1)


def _synthetic_division(c: np.ndarray, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q, p(t_s)) with p(t) - p(t_s) = (t - t_s) q(t); c ascending, broadcast against ts[..., None]."""
    deg = c.shape[-1] - 1
    q = np.empty(ts.shape + (deg,))
    acc = np.broadcast_to(c[..., deg], ts.shape).copy()
    for k in range(deg - 1, -1, -1):
        q[..., k] = acc
        acc = c[..., k] + ts * acc
    return q, acc


def _rowpoly(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    """sum_m c[i, m] t[i, ...]^m: row i of the coefficients at row i of t (Horner)."""
    c = c.reshape(c.shape[0], *([1] * (t.ndim - 1)), c.shape[-1])
    out = np.broadcast_to(c[..., -1], t.shape).copy()
    for k in range(c.shape[-1] - 2, -1, -1):
        out = out * t + c[..., k]
    return out


def _gl(f_of_t, ta: np.ndarray, tc: np.ndarray) -> np.ndarray:
    half, mid = 0.5 * (tc - ta), 0.5 * (tc + ta)
    t = mid[..., None] + half[..., None] * _GL_T
    return np.sum(f_of_t(t) * _GL_W, axis=-1) * half


def _phi(kc: np.ndarray, x: np.ndarray, h: float, K: np.ndarray, ta: np.ndarray, tc: np.ndarray) -> np.ndarray:
    """phi_K(B) for K (nK, 1) against gains x (n,): shape (nK, n)."""
    ts = (-1.0 / K - x) / h
    pc = np.zeros(x.shape + (kc.size + 1,))
    pc[..., :-1] = x[..., None] * kc
    pc[..., 1:] += h * kc                                    # p(t) = (B + h t) kappa(t)
    out = np.empty(np.broadcast(ts, ta).shape)
    near = np.abs(ts) <= _NEAR
    TA, TC, TS = (np.broadcast_to(a, out.shape) for a in (ta, tc, ts))
    PC = np.broadcast_to(pc, out.shape + (pc.shape[-1],))
    if np.any(near):
        q, p_ts = _synthetic_division(PC[near], TS[near])
        with np.errstate(divide="ignore"):
            lg = np.log(np.abs(TC[near] - TS[near])) - np.log(np.abs(TA[near] - TS[near]))
        out[near] = _polyint_between(q, TA[near], TC[near]) + np.where(p_ts == 0.0, 0.0, p_ts * lg)
    far = ~near
    if np.any(far):
        pf, tsf = PC[far], TS[far]
        out[far] = _gl(lambda t: _rowpoly(pf, t) / (t - tsf[:, None]), TA[far], TC[far])
    return out / (np.broadcast_to(K, out.shape) * h)


def _log_part(kc: np.ndarray, ts: np.ndarray, ta: np.ndarray, tc: np.ndarray) -> np.ndarray:
    """int_{t_a}^{t_c} kappa(t) log|t - t_s| dt (exact by parts near, Gauss-Legendre far)."""
    out = np.empty(ts.shape)
    near = np.abs(ts) <= _NEAR
    A = np.concatenate([[0.0], kc / np.arange(1, kc.size + 1)])  # antiderivative of kappa
    if np.any(near):
        tsn, tan, tcn = ts[near], ta[near], tc[near]
        P = np.broadcast_to(A, tsn.shape + A.shape).copy()
        P[..., 0] -= _rowpoly(P, tsn)                               # P(t) = A(t) - A(t_s), P(t_s) = 0
        q, _ = _synthetic_division(P, tsn)

        def edge(t: np.ndarray) -> np.ndarray:
            d = np.abs(t - tsn)
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(d > 0, _rowpoly(P, t) * np.log(d), 0.0)

        out[near] = edge(tcn) - edge(tan) - _polyint_between(q, tan, tcn)
    far = ~near
    if np.any(far):
        tsf = ts[far]
        out[far] = _gl(lambda t: np.polynomial.polynomial.polyval(t, kc) * np.log(np.abs(t - tsf[:, None])), ta[far], tc[far])
    return out


def one_gain_integrals(rho, K: np.ndarray) -> OneGainIntegrals:
    """The one-gain integrals of ``rho`` (a :class:`numerics.KDEDensity`) at the gains ``K`` (module docstring)."""
    kern = rho.estimate.kernel
    kc = kern.poly_derivative(0)
    x, h = np.asarray(rho.samples, dtype=float), rho.h
    K = np.asarray(K, dtype=float).reshape(-1, 1)
    ta = np.maximum(-1.0, (rho.lo - x) / h)
    tc = np.minimum(1.0, (rho.hi - x) / h)
    tc = np.maximum(tc, ta)
    z = _polyint_between(np.broadcast_to(kc, x.shape + kc.shape), ta, tc)
    dk = FD_STEP * np.abs(K)
    f0, fp, fm = (_phi(kc, x, h, K + s * dk, ta, tc) for s in (0.0, 1.0, -1.0))
    dphi = (fp - fm) / (2.0 * dk)
    d2phi = (fp - 2.0 * f0 + fm) / dk**2
    ts = np.broadcast_to((-1.0 / K - x) / h, f0.shape)
    TA, TC = np.broadcast_to(ta, f0.shape), np.broadcast_to(tc, f0.shape)
    j = np.log(np.abs(K) * h) * z + _log_part(kc, ts, TA, TC)
    r = np.asarray(kern(ts)) / h
    return OneGainIntegrals(K.ravel(), f0, dphi, d2phi, j, r, z)
