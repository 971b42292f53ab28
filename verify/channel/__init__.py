r"""``verify channel SPEC``: the paper's objects and algorithm parameters for any actuation channel.

Given a gain density rho on [b_min, b_max] (section 2.1), report

* which of the standing assumptions hold (:meth:`numerics.Density.assumptions`; A3 = H(K*) > 0);
* K* (eq. pv_foc), J* and the Hadamard Hessian H(K*) (eq. hess_Kstar) from :func:`numerics.k_star`,
  with a certified Arb enclosure (:func:`proofs_checks.references.arb.enclosures_for`) when rho is
  analytic on its pieces with exact rational parameters (uniform, integer-shape Beta, triangular,
  truncated normal, D1-D4, SM5);
* a recommended basin N_delta = [K* - delta, K* + delta] (rule :data:`DELTA_RULE`) and its local
  constants mu0, L0, tau, C_b, sigma_star^2 (:func:`numerics.local_constants`, sections 3.3, 4.2, 5.2);
* the parameters of Algorithm 1 (alg:density-known-pg, section 5.2) and Algorithm 2
  (alg:density-unknown-pg, section 5.3) for a target ``--eta``;
* for a channel estimated from data (``--gains-file``, :func:`numerics.from_samples`): 95% intervals
  of K*, H(K*), J* and the basin constants (bootstrap and delta method, :mod:`~verify.channel.uncertainty`)
  and parameters chosen to hold over them (:mod:`~verify.channel.robust`), with a warning when they cannot;
* with ``--learn``: Algorithm 1, Algorithm 2 and plug-and-solve (prop:plug-and-solve-rate, section
  5.5) run on samples from the channel from a start that does not use K*
  (:data:`~verify.channel.learning.START_RULE`): K_hat with its spread, the share of runs that
  succeeded (and why the others failed), and the guarantee ratio E[J(K_hat) - J*]/eta with its 95%
  interval (BCa bootstrap over the independent runs);
* with ``--figures DIR``: the density, J(K) and dJ/dK, the learning curves (:mod:`~verify.channel.figures`).

SPEC forms (:func:`parse_spec`): ``beta:2,5@0.3,1.8``; ``truncnorm:1.2,0.4@0.5,2`` (mu, sigma @ lo, hi);
``triangular:0.4,0.7,1.9`` (lo, apex, hi); ``uniform:0.5,1.5`` or ``uniform@0.5,1.5``; a paper name
``D1``..``D4``, ``SM5``; ``module:function`` (returns a numerics.Density, or is a vectorized pdf, then
``--support lo,hi`` is required); or ``--gains-file PATH`` (observed gains: the KDE of section 4.3 with
s = 2 and Algorithm 2's bandwidth stands in for rho; ``--learn`` then resamples the data).

Modules: :mod:`~verify.channel.spec` (SPEC strings, gains files), :mod:`~verify.channel.source`
(the Density and its Arb twin), :mod:`~verify.channel.analysis` (K*, N_delta, the parameters),
:mod:`~verify.channel.learning` (the runs), :mod:`~verify.channel.kde_functionals`,
:mod:`~verify.channel.uncertainty`, :mod:`~verify.channel.robust` (data-driven channels),
:mod:`~verify.channel.figures` and :mod:`~verify.channel.report` (JSON, text, Markdown).
The command itself is :mod:`verify.cli.channel`; exit status 0 success, 2 bad input (a one-line
message, no traceback) or an internal failure.

Example
-------
>>> from verify.channel import parse_spec
>>> parse_spec("beta:2,5@0.3,1.8").params
('2', '5')
"""

from __future__ import annotations

import importlib
from typing import Any

#: public name -> the submodule that defines it; imported on first use (PEP 562), so that importing
#: verify.channel.defaults (the CLI's parser) does not import numerics and scipy.stats
_WHERE = {
    **dict.fromkeys(("DEFAULT_ETA", "DELTA_GRID_FRACTIONS", "DELTA_RULE", "MU0_FRACTION", "TAU_FRACTION", "ChannelReport",
                     "DeltaChoice", "analyze", "recommend_delta"), "analysis"),
    "learn": "learning",
    **dict.fromkeys(("summary_text", "to_json_dict", "write_json", "write_markdown"), "report"),
    **dict.fromkeys(("Channel", "build_channel"), "source"),
    **dict.fromkeys(("FAMILIES", "ChannelSpec", "SpecError", "load_gains", "parse_spec"), "spec"),
}


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        value = getattr(importlib.import_module(f"verify.channel.{_WHERE[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'verify.channel' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "SpecError",
    "ChannelSpec",
    "Channel",
    "DeltaChoice",
    "ChannelReport",
    "DELTA_RULE",
    "DELTA_GRID_FRACTIONS",
    "MU0_FRACTION",
    "TAU_FRACTION",
    "DEFAULT_ETA",
    "FAMILIES",
    "parse_spec",
    "load_gains",
    "build_channel",
    "recommend_delta",
    "analyze",
    "learn",
    "to_json_dict",
    "summary_text",
    "write_json",
    "write_markdown",
]
