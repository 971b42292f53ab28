"""The defaults of ``verify channel`` that its command line shows (no heavy imports: the CLI's parser
is built without scipy.stats or numerics).

>>> DEFAULT_ETA, DEFAULT_MAX_SAMPLES, DEFAULT_RESAMPLES
(0.01, 10000000, 400)
"""

from __future__ import annotations

__all__ = ["DEFAULT_ETA", "DEFAULT_MAX_SAMPLES", "DEFAULT_RESAMPLES"]

#: the target accuracy eta of the algorithm parameters when --eta is not given
DEFAULT_ETA = 1e-2
#: default per-run sample cap for --learn (each of Algorithm 1 and 2)
DEFAULT_MAX_SAMPLES = 10**7
#: bootstrap resamples of a data-driven channel's intervals (--resamples)
DEFAULT_RESAMPLES = 400
