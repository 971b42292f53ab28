"""The channel: the gain density rho on [b_min, b_max] of section 2.1 and its families.

* :mod:`numerics.channel.density`: the :class:`Density` class and the :class:`AssumptionReport`
  on Assumptions 1-2;
* :mod:`numerics.channel.families`: uniform, Beta, truncated normal, triangular and the
  paper's test densities D1-D4, SM5 (:func:`paper_density`);
* :mod:`numerics.channel.from_callable`: a validated Density from a user's pdf;
* :mod:`numerics.channel.from_samples`: the KDE of observed gains as a Density (:func:`from_samples`).

Example
-------
>>> from numerics.channel import PAPER_DENSITY_NAMES, paper_density
>>> [paper_density(n).family for n in PAPER_DENSITY_NAMES]
['uniform', 'beta', 'truncnorm', 'triangular', 'uniform']
"""

from numerics.channel.density import SMOOTH, AssumptionReport, Density
from numerics.channel.families import PAPER_DENSITY_NAMES, beta, paper_density, triangular, truncated_normal, uniform
from numerics.channel.from_callable import from_callable
from numerics.channel.from_samples import KDEDensity, from_samples

__all__ = [
    "Density",
    "AssumptionReport",
    "uniform",
    "beta",
    "truncated_normal",
    "triangular",
    "from_callable",
    "from_samples",
    "KDEDensity",
    "paper_density",
    "PAPER_DENSITY_NAMES",
    "SMOOTH",
]
