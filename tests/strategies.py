"""Hypothesis strategies for channels and gains, constrained by construction (no filtering)."""

from hypothesis import strategies as st

import numerics


@st.composite
def supports(draw):
    lo = draw(st.floats(0.2, 2.0))
    width = draw(st.floats(0.2, 2.0))
    return lo, lo + width


@st.composite
def channels(draw):
    """Beta (integer shapes), truncated-normal and triangular channels on random supports."""
    lo, hi = draw(supports())
    kind = draw(st.sampled_from(["beta", "truncnorm", "triangular", "uniform"]))
    if kind == "beta":
        a = draw(st.integers(1, 5))
        b = draw(st.integers(1, 5))
        return numerics.beta(a, b, lo, hi)
    if kind == "truncnorm":
        mu = draw(st.floats(lo, hi))
        sigma = draw(st.floats(0.1, 1.0))
        return numerics.truncated_normal(mu, sigma, lo, hi)
    if kind == "triangular":
        apex = draw(st.floats(lo, hi))
        return numerics.triangular(lo, apex, hi)
    return numerics.uniform(lo, hi)


@st.composite
def inside_gains(draw, rho, margin=1e-3):
    """A gain whose pole lies inside the support, at least `margin` (relative) from the ends and kinks."""
    L = rho.hi - rho.lo
    u = draw(st.floats(margin, 1.0 - margin))
    b = rho.lo + u * L
    for c in rho.kinks:
        if abs(b - c) < margin * L:
            b = c + margin * L if b >= c else c - margin * L
    return -1.0 / b


@st.composite
def outside_gains(draw, rho):
    """A gain whose pole lies outside the support (left, right, or K > 0)."""
    which = draw(st.sampled_from(["left", "right", "positive"]))
    L = rho.hi - rho.lo
    if which == "positive":
        return draw(st.floats(0.05, 5.0))
    d = draw(st.floats(1e-3, 2.0)) * L
    b = rho.lo - d if which == "left" else rho.hi + d
    if b <= 0:
        b = rho.lo / 2
    return -1.0 / b
