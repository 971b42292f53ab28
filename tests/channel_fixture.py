"""Channels for tests/test_channel.py's MODULE:FUNCTION forms of ``verify channel``."""

from __future__ import annotations

import numpy as np

import numerics

__all__ = ["beta25", "wavy_pdf", "ramp_pdf", "negative_pdf", "unnormalized_pdf", "broken", "NOT_CALLABLE"]


def beta25() -> numerics.Density:
    """A function returning a numerics.Density: Beta(2, 5) on [0.3, 1.8]."""
    return numerics.beta(2.0, 5.0, 0.3, 1.8)


def wavy_pdf(b: np.ndarray) -> np.ndarray:
    """rho(b) = 1 + sin(2 pi (b - 1/2))/2 on [0.5, 1.5]: smooth, positive, integral 1 (a pdf; needs --support)."""
    return 1.0 + 0.5 * np.sin(2.0 * np.pi * (np.asarray(b) - 0.5))


def unnormalized_pdf(b: np.ndarray) -> np.ndarray:
    """Integrates to 2 on [0.5, 1.5]: from_callable must refuse it."""
    return np.full_like(np.asarray(b, dtype=float), 2.0)


def broken() -> numerics.Density:
    """A zero-argument function that does not return a Density."""
    return 42  # type: ignore[return-value]


NOT_CALLABLE = 3


def ramp_pdf(b: np.ndarray) -> np.ndarray:
    """rho(b) = 2 (b - 1/2) on [0.5, 1.5]: a pdf that vanishes at b_min (A2 fails whatever its smoothness)."""
    return 2.0 * (np.asarray(b, dtype=float) - 0.5)


def negative_pdf(b: np.ndarray) -> np.ndarray:
    """Negative near b_min: from_callable refuses it (its message carries numpy floats)."""
    return 1.5 - 2.0 * np.cos(np.pi * (np.asarray(b, dtype=float) - 0.5)) ** 8
