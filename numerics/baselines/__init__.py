"""Baselines the paper compares its estimators and algorithms with (not the paper's own method).

* :mod:`numerics.baselines.zeroth_order` -- the two-point zeroth-order projected PG of section 5.1,
  fed by the cost-only oracles of :mod:`numerics.baselines.cost_oracles`.
"""
