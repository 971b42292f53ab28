"""Independent reference methods of the checks (quadrature rules, high-precision evaluations)."""
