"""Baselines the paper sets its method against: the learners and objectives it argues are worse.

The alternatives to the Cauchy-regularized cost with the paired estimator: the risk-sensitive family
(section 1.2) and the Moreau envelope (section 5.6 "Why this regularization"), in
:mod:`numerics.baselines.regularizations`; and the zeroth-order two-point policy gradient of the
multiplicative-noise LQR literature (section 5.1).  Each baseline is one self-contained module of this
package; import from the module itself, e.g. ``from numerics.baselines.regularizations import
risk_sensitive_cost``.
"""
