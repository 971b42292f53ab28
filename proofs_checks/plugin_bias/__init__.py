"""prop:uniform-bias-bound: the plug-in estimator's bias |beta(K)| <= C_beta nu' R.

:mod:`~proofs_checks.plugin_bias.exact` proves the parity structure (sympy);
:mod:`~proofs_checks.plugin_bias.steps` checks each displayed step with seeded KDEs on N_delta.
"""
