"""The sample-complexity results of section 5: rates, budget lines and the steps of their proofs.

:mod:`~proofs_checks.budgets.rates` (exponents in eta, sympy), :mod:`~proofs_checks.budgets.exact`
(the budget lines of both theorems, sympy), :mod:`~proofs_checks.budgets.steps` (Steps 1-5 of
thm:total-sample-complexity-pl-basin on N_delta, numerics).
"""
