"""Independent references for the code under test (:mod:`numerics` is never imported here).

* :mod:`proofs_checks.references.mp`  -- mpmath at a stated precision: densities, PV /
  finite-part quadrature by subtraction of the pole, J, J', J'' and K*;
* :mod:`proofs_checks.references.arb` -- python-flint Arb balls: exact re-encodings of the
  densities, closed-form and contour PV integrals, certified K*, H(K*), J*;
* :mod:`proofs_checks.references.graded_gl` -- float64 Gauss-Legendre rules graded towards the
  pole, for the numeric proof-step checks.

The comparisons of :mod:`numerics` against the Arb balls are in
:mod:`proofs_checks.certificates`.  Submodules are imported on demand (``flint`` only with
``arb``).
"""

__all__: list[str] = []
