"""mpmath second methods of the numeric proof steps (issue 11 point 8).

Each numeric proof-step check of :mod:`proofs_checks.suites` ("proof_steps") evaluates a displayed step
of a proof on a float64 grid (numerics' cost, gradient, Hessian, paired estimator, KDE).  The modules
here re-evaluate the same step with mpmath at the grid's worst point -- the densities of
:mod:`proofs_checks.references.mp`, the step's formula written out in mpmath, tanh-sinh quadrature --
and hand it to :func:`proofs_checks.independent.attach`, so the check passes only when both agree:

* :mod:`~.core`     -- mpmath primitives: densities, psi, h = b rho, g = 2 b rho + b^2 rho', sup norms, quadrature;
* :mod:`~.pairing`  -- prop:unbiased-variance-psi-tilde (the paired estimator's steps);
* :mod:`~.pl`       -- lem:uniform-PL-constant (Appendix A) and thm:uniform-epsilon-pl-inequality;
* :mod:`~.budget`   -- thm:total-sample-complexity-pl-basin Steps 1-5 and the persistence steps;
* :mod:`~.kde`      -- the KDE steps (lem:pointwise-bound-delta, prop:uniform-bias-bound, prop:uniform-variance-bound,
  prop:plug-and-solve-rate), with the KDE summed exactly in mpmath;
* :mod:`~.kde_integrals` / :mod:`~.kde_integral_steps` -- integrals of KDE integrands over S_K(R) (E[psi~], E[psi~^2], beta) in
  mpmath, split at the KDE's kinks, and the bias / variance / budget steps that integrate them;
* :mod:`~.plugin_pv`  -- the plug-in PV equation F(K, rho_hat) and dF/dK in closed form, sample by sample.
"""

__all__: list[str] = []
