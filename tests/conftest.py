"""Shared test configuration: hypothesis profiles, a seeded Generator, markers.

Profiles (choose with HYPOTHESIS_PROFILE):
  ci   -- deterministic (derandomize, no database, no deadline); the default
  dev  -- searching, more examples
"""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=25,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile("dev", deadline=None, max_examples=200)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def rng() -> np.random.Generator:
    """A Generator with a fixed seed: every stochastic test is reproducible."""
    return np.random.default_rng(np.random.SeedSequence(20261212))
