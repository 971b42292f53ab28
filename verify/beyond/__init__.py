"""Measurements beyond the paper: the comparisons it only argues.

* :mod:`verify.beyond.zeroth_order` -- section 5.1: first-order (oracle, Algorithm 2) against
  zeroth-order two-point policy gradient, N(eta) on one axis: the runs;
* :mod:`verify.beyond.zeroth_order_accuracy` -- their exponents of N against the achieved accuracy,
  the guarantee E[J(K_hat) - J*] <= eta, and the figure.
* :mod:`verify.beyond.regularization` -- section 5.6 "Why this regularization": Cauchy, Moreau
  and risk-sensitive regularizations, bias at the optimum and estimator variance.
"""
