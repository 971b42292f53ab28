"""Measurements beyond the paper's own experiments, each testing a comparison the paper argues in prose.

* :mod:`verify.beyond.zeroth_order` -- section 5.1 / section 1.4 ("Comparison with multiplicative-noise
  LQR"): N(eta) of the first-order paired-estimator PG (Algorithm 1), Algorithm 2 and the zeroth-order
  two-point PG of the LQR literature (numerics.zeroth_order) on D1-D3, on one axis.

The claims built on these measurements are registered by :mod:`verify.claims.beyond`.
"""

from __future__ import annotations

__all__: list[str] = []
