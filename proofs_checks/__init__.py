"""The independent half of the suite: sympy identities, mpmath constants, Arb enclosures, proof steps.

One module (or small package) per result of the paper, holding all its methods:
:mod:`~proofs_checks.pv_gradient`, :mod:`~proofs_checks.regularized_objective`,
:mod:`~proofs_checks.hessian_decomposition`, :mod:`~proofs_checks.pl_constant`,
:mod:`~proofs_checks.persistence`, :mod:`~proofs_checks.pl_inequality`,
:mod:`~proofs_checks.naive_variance`, :mod:`~proofs_checks.pairing`,
:mod:`~proofs_checks.pointwise_delta`, :mod:`~proofs_checks.plugin_bias`,
:mod:`~proofs_checks.plugin_variance`, :mod:`~proofs_checks.plug_and_solve`,
:mod:`~proofs_checks.budgets`.  Shared machinery: :mod:`~proofs_checks.symbolic` (sympy),
:mod:`~proofs_checks.exponent_algebra`, :mod:`~proofs_checks.eps_limits` (mpmath eps -> 0 limits),
:mod:`~proofs_checks.basin` (N_delta and the paper's constants), :mod:`~proofs_checks.kde_cases`,
:mod:`~proofs_checks.sweep`, :mod:`~proofs_checks.references`.  :mod:`~proofs_checks.suites`
groups the checks into the audit's suites and runs them.
"""
