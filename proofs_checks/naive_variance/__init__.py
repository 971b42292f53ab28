"""thm:variance-scaling-naive-estimator: Var[psi] ~ pi rho(b_s)/(2|K|^3 eps) and its remainder R(K).

:mod:`~proofs_checks.naive_variance.exact` takes the kernel integrals exactly (sympy);
:mod:`~proofs_checks.naive_variance.limits` measures the constants at 25 digits (mpmath, Richardson in eps).
"""
