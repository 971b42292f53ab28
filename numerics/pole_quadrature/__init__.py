r"""Integrals against kernels with a moving pole: the parity-shell quadrature.

Every population quantity of the paper is an integral

.. math:: \int_{b_{\min}}^{b_{\max}} f(b)\, k\bigl(v(b,K)\bigr)\,db, \qquad v(b,K) = 1 + bK,

whose kernel ``k`` is singular (``1/v``, ``log|v|``) or sharply peaked
(``v/(v^2+eps^2)``, ``log(v^2+eps^2)/2``) at the moving pole
``b_sing(K) = -1/K``.  With ``s = b - b_sing`` one has ``v = K s`` exactly, and
the *parity shell* of section 3 (proof of Theorem 3.3, Appendix A) pairs the
points ``b_sing + s`` and ``b_sing - s``:

.. math::
   \int f\,k\,db = \underbrace{\int_0^{r} \bigl[f(b_s+s)\,k(Ks) + f(b_s-s)\,k(-Ks)\bigr]ds}_{\text{paired shell}}
   \;+\; \underbrace{\int_r^{D} f(b_s \pm t)\,k(\pm K t)\,dt}_{\text{unpaired remainder}},

with ``r = min(b_s - b_min, b_max - b_s)`` the pole-to-edge margin and ``D`` the
larger distance.  For the Cauchy kernel ``k = 1/v`` the paired integrand is
``[f(b_s+s) - f(b_s-s)]/(Ks)``: the ``1/s`` parts cancel *before* integration,
so the principal value is an ordinary integral of a bounded function.  The
remainder is integrated in ``u = log t``, which is exact for the ``1/t``
behaviour however close the pole sits to an endpoint (1e-9 or closer).

Nodes: composite Gauss--Legendre, split at every kink of ``f`` (mapped to its
distance from the pole), with panels of unit length in ``u`` on the
logarithmic pieces; near ``s = 0`` a Gauss--Legendre panel of width
``eps/(2|K|)`` followed by logarithmic panels resolves the ``eps``-scale peak
of the regularized kernels.  Endpoints where ``f`` is not analytic
(``Density.endpoint_singular``) get geometrically graded panels.

Everything is vectorized over gains: the node layout is the same for every
gain, only its affine/logarithmic map differs.  With error=True,
:func:`pole_integral` also returns an error estimate (the difference to a
refined rule, see :mod:`numerics.pole_quadrature.integral`).

Modules: :mod:`~numerics.pole_quadrature.kernels` (the kernels k(v)),
:mod:`~numerics.pole_quadrature.distance` (error-free pole distances),
:mod:`~numerics.pole_quadrature.rules` (Gauss--Legendre panels, grading, rule sizes),
:mod:`~numerics.pole_quadrature.slots` (one slot of the distance from the pole),
:mod:`~numerics.pole_quadrature.pv_fast` (the Cauchy principal value for smooth f),
:mod:`~numerics.pole_quadrature.integral` (the dispatching :func:`pole_integral`).

Example
-------
PV of 1/(1+bK) against the uniform density on [0.5, 1.5] at K = -1
(pole at b = 1, symmetric): the principal value is log(0.5/0.5)/K = 0.

>>> import numpy as np
>>> from numerics.pole_quadrature import pole_integral
>>> one = lambda b: np.ones_like(b)
>>> float(abs(pole_integral(one, np.array([-1.0]), 0.5, 1.5, (), "pv")[0])) < 1e-15
True
"""

from numerics.pole_quadrature.distance import one_plus_cK, pole_distances
from numerics.pole_quadrature.integral import pole_integral
from numerics.pole_quadrature.kernels import KERNELS
from numerics.pole_quadrature.rules import composite_rule, gauss_legendre

__all__ = ["pole_integral", "KERNELS", "gauss_legendre", "composite_rule", "one_plus_cK", "pole_distances"]
