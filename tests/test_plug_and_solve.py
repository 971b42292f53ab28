"""Plug-and-solve and the MLE plug-in (section 5.4, prop:plug-and-solve; section 5.3's parametric remark).

References: scipy.integrate.quad with the Cauchy weight (QAWC, an independent PV method) on the exact
KDE for the plug-in PV equation, central differences for its Hessian, K* from numerics.k_star, and
the Beta shapes the samples were drawn from.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.integrate

import numerics
from numerics.algorithms import mle_plugin, plug_and_solve, plugin_pv_gradient, plugin_pv_hessian
from numerics.streams import DirectStream

D2 = numerics.paper_density("D2")
KS2 = numerics.k_star(D2)
C2 = numerics.local_constants(D2, 0.14)
DELTA = 0.14

#: plug-and-solve at n1 = 5e4: |K_hat - K*| ~ sqrt(2 E[gap]/H) with E[gap] = O(n1^{-4/5}) ~ 2e-4 -> ~5e-3.
PNS_TOL = 0.02
#: the plug-in PV gradient (parity shell on the binned KDE) vs QAWC on the exact KDE: binning error 1e-6 x max rho_hat.
PV_TOL = 1e-5
#: plug-in finite-part Hessian vs a central difference of F with step 1e-5 (O(step^2 F''') + 1e-6 binning / step).
HESS_TOL = 1e-3
#: Beta MLE from 5000 samples: sd of a_hat, b_hat ~ 0.04; 0.25 is > 5 sd.
MLE_TOL = 0.25


# ------------------------------------------------------------------ plug-and-solve
def test_plugin_pv_gradient_against_qawc_and_hessian_against_differences():
    x = D2.sample(np.random.default_rng(2), 3000)
    ps = plug_and_solve(x, 2, D2.support, KS2.k_star, search_interval=(KS2.k_star - DELTA, KS2.k_star + DELTA))
    est = ps.kdes[0]
    dom = est.estimate_support
    for K in (KS2.k_star - 0.1, KS2.k_star, KS2.k_star + 0.12):
        bs = -1.0 / K
        ref = scipy.integrate.quad(lambda b: b * est.pdf_exact(b), dom[0], dom[1], weight="cauchy", wvar=bs,
                                   epsabs=1e-13, epsrel=1e-13, limit=400)[0] / K
        val = float(plugin_pv_gradient(est, K, dom)[0])
        assert abs(val - ref) < PV_TOL, (K, val, ref)
        d = 1e-5
        fd = (plugin_pv_gradient(est, K + d, dom)[0] - plugin_pv_gradient(est, K - d, dom)[0]) / (2 * d)
        hh = float(plugin_pv_hessian(est, K, dom)[0])
        assert abs(hh - fd) < HESS_TOL * max(1.0, abs(fd)), (K, hh, fd)
    assert ps.found[0] and ps.residual[0] < 1e-10


def test_plug_and_solve_large_n1_lands_near_kstar():
    x = D2.sample(np.random.default_rng(7), (2, 50000))
    ps = plug_and_solve(x, 2, D2.support, KS2.k_star + 0.05, search_interval=(KS2.k_star - DELTA, KS2.k_star + DELTA))
    assert np.all(ps.found)
    assert np.all(np.abs(ps.k_hat - KS2.k_star) < PNS_TOL), ps.k_hat - KS2.k_star
    assert np.all(ps.hessian > 0)


# ------------------------------------------------------------------ parametric plug-in
def test_mle_beta_fit_recovers_shapes():
    ks = KS2.k_star
    r = mle_plugin(1e-3, DirectStream(D2, 4, n_seeds=3), support=D2.support, delta=DELTA, k_center=ks, k0=ks + 0.05,
                   c_R=0.2, c_1=5.0, c_N=0.05, c_iter=1.0, L0=C2.L0, cb_bar=C2.cb_bar_kstar, tau=C2.tau_kstar)
    assert r.n1 == 5000 and r.N == math.ceil(0.05 / (0.2 * 1e-3)) and r.n_star == math.ceil(math.log(1e3))
    assert np.all(np.abs(r.a_hat - 2.0) < MLE_TOL) and np.all(np.abs(r.b_hat - 2.0) < MLE_TOL), (r.a_hat, r.b_hat)
    assert r.samples_used == r.n1 + r.n_star * r.N
