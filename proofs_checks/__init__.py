"""The independent half of the suite: sympy identities, mpmath constants, Arb enclosures."""
