"""Baselines the paper sets its method against: the learners and objectives it argues are worse.

* :mod:`numerics.baselines.regularizations` -- the alternatives to the Cauchy-regularized cost with the
  paired estimator: the risk-sensitive family (section 1.2) and the Moreau envelope (section 5.6
  "Why this regularization");
* :mod:`numerics.baselines.zeroth_order` -- the two-point zeroth-order projected PG of the
  multiplicative-noise LQR literature (section 5.1), fed by the cost-only oracles of
  :mod:`numerics.baselines.cost_oracles`.

Each baseline is one self-contained module of this package; import from the module itself, e.g.
``from numerics.baselines.regularizations import risk_sensitive_cost``.
"""
