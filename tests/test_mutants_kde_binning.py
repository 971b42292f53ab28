"""Mutant-killing tests of numerics.kde.binning against independent references.

* The binned pdf / dpdf (``BinnedGrid.evaluate``, ``evaluate_both``) against a direct exact sum
  written here over every sample, with the paper's order-2 kernel kappa(t) = 15/16 (1 - t^2)^2 on
  |t| < 1 coded independently.  Tolerance: the module docstring's a-posteriori bound with the
  window count N replaced by n (N <= n), i.e. Delta^2/8 sup|kappa''| / h^3 and
  Delta^2/8 sup|kappa'''| / h^4 with sup|kappa''| = 15/2, sup|kappa'''| = 45/2 (exact for this
  kernel), plus 1e-12 absolute for FFT rounding.  The samples include ties (cells with several
  samples), empty cells and queries at, near and beyond the support ends.
* ``binning_bounds`` against its docstring formula with N counted by brute force.
* ``table_cap`` with ``MAX_TABLE_ENTRIES`` monkeypatched small: the documented largest M with
  nrows (span M + 8) <= MAX_TABLE_ENTRIES (span = range/h + 2), a built table at that M fits, and the
  ValueError (with its message) when not even M = 2 fits.
* ``choose_points_per_bandwidth``: the M of the documented pilot rule (M = 16 pilot, node maxima
  minus their bounds, floored at half the maxima, then ceil(16 sqrt(need))), the bound met by the
  returned grid, the floor 16, and the cap m_cap.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest

from numerics.kde.kernels import order_s_kernel

B = importlib.import_module("numerics.kde.binning")

SUP2, SUP3 = 15.0 / 2.0, 45.0 / 2.0  # sup |kappa''|, sup |kappa'''| of 15/16 (1 - t^2)^2 on [-1, 1]


def _k2(t):
    t = np.asarray(t, float)
    return np.where(np.abs(t) < 1.0, 15.0 / 16.0 * (1.0 - t * t) ** 2, 0.0)


def _dk2(t):
    t = np.asarray(t, float)
    return np.where(np.abs(t) < 1.0, -15.0 / 4.0 * t * (1.0 - t * t), 0.0)


def _direct(xs, h, q, deriv):
    t = (q[:, None] - xs[None, :]) / h
    if deriv:
        return np.sum(_dk2(t), axis=1) / (xs.size * h * h)
    return np.sum(_k2(t), axis=1) / (xs.size * h)


SAMPLES = {
    "ties": np.sort(np.array([0.0, 0.0, 0.0, 0.013, 0.013, 0.31, 0.5, 0.5, 0.5, 0.5, 0.77, 1.9, 2.0, 2.0])),
    "normal": np.sort(np.round(np.random.default_rng(7).normal(size=60), 3)),
    "single": np.array([0.25]),
    "shifted": np.sort(np.array([10.0, 10.02, 10.02, 10.4, 13.0, 13.0, 13.001])),
}


def _queries(xs, h, delta):
    lo, hi = xs[0] - h, xs[-1] + h
    rng = np.random.default_rng(11)
    q = [np.linspace(lo - 0.3, hi + 0.3, 1501), rng.uniform(lo, hi, 500)]
    # near the breakpoints b = B_i -+ h of every sample (the kink cells), and the support ends
    for x in xs:
        q.append(x + h + np.array([-1.5, -0.5, -0.01, 0.0, 0.01, 0.5]) * delta)
        q.append(x - h + np.array([-0.5, -0.01, 0.0, 0.01, 0.5, 1.5]) * delta)
    q.append(np.array([lo, hi, lo - 1e-9, hi + 1e-9, lo - 50.0, hi + 50.0]))
    return np.concatenate(q)


@pytest.mark.parametrize("name", sorted(SAMPLES))
@pytest.mark.parametrize("M", [16, 37])
def test_binned_pdf_dpdf_against_direct_sum(name, M):
    xs = SAMPLES[name]
    h = 0.23
    k = order_s_kernel(2)
    g = B.build_grid(xs, h, k, M, k.degree + 1)
    delta = h / M
    q = _queries(xs, h, delta)
    sup = (float(xs[0]) - h, float(xs[-1]) + h)
    tol0 = delta**2 / 8.0 * SUP2 / h**3 + 1e-12
    tol1 = delta**2 / 8.0 * SUP3 / h**4 + 1e-12
    ref0, ref1 = _direct(xs, h, q, False), _direct(xs, h, q, True)
    p = g.evaluate(q, False, sup)
    d = g.evaluate(q, True, sup)
    pb, db = g.evaluate_both(q, sup)
    assert np.max(np.abs(p - ref0)) <= tol0
    assert np.max(np.abs(d - ref1)) <= tol1
    np.testing.assert_array_equal(pb, p)
    np.testing.assert_array_equal(db, d)
    outside = (q <= sup[0]) | (q >= sup[1])
    assert np.all(p[outside] == 0.0) and np.all(d[outside] == 0.0)
    # a chunk with every query inside the support (the no-mask path)
    qi = q[~outside]
    assert np.max(np.abs(g.evaluate(qi, False, sup) - _direct(xs, h, qi, False))) <= tol0
    assert np.max(np.abs(g.evaluate(qi, True, sup) - _direct(xs, h, qi, True))) <= tol1


def test_binned_node_maxima_against_direct_sum():
    xs, h, M = SAMPLES["ties"], 0.23, 20
    k = order_s_kernel(2)
    g = B.build_grid(xs, h, k, M, k.degree + 1)
    nodes = g.origin + g.spacing * np.arange(g.n_cells)
    m0, m1 = g.node_maxima()
    delta = h / M
    assert abs(m0 - np.max(_direct(xs, h, nodes, False))) <= delta**2 / 8.0 * SUP2 / h**3 + 1e-12
    assert abs(m1 - np.max(np.abs(_direct(xs, h, nodes, True)))) <= delta**2 / 8.0 * SUP3 / h**4 + 1e-12
    assert g.spacing == h / M and g.M == M
    # the cells cover [min B - h - Delta, max B + h + 2 Delta] (module docstring)
    assert g.origin == xs[0] - h - delta
    assert g.n_cells == math.ceil((xs[-1] - xs[0] + 2 * h + 2 * delta) / delta) + 1


@pytest.mark.parametrize("s", [2, 4, 6])
@pytest.mark.parametrize("M", [2, 16, 29])
def test_binning_bounds_formula(s, M):
    k = order_s_kernel(s)
    for xs, h in ((SAMPLES["ties"], 0.23), (SAMPLES["normal"], 0.4), (SAMPLES["shifted"], 0.05)):
        delta = h / M
        width = 2.0 * (h + delta)
        N = max(int(np.sum((xs >= b) & (xs <= b + width))) for b in xs)
        e0, e1 = B.binning_bounds(xs, h, k, M)
        n = xs.size
        assert e0 == pytest.approx(delta**2 / 8.0 * k.sup_abs(2) * N / (n * h**3), rel=1e-12)
        assert e1 == pytest.approx(delta**2 / 8.0 * k.sup_abs(3) * N / (n * h**4), rel=1e-12)


def test_binning_bounds_window_is_2h_plus_2delta():
    # samples spaced so that a window of 2(h + Delta) holds one more sample than one of 2h + Delta
    h, M = 1.0, 4
    xs = np.array([0.0, 2.0 + 0.15])  # 2h < 2.15 < 2h + 2 Delta = 2.5
    e0, _ = B.binning_bounds(xs, h, order_s_kernel(2), M)
    assert e0 == pytest.approx((h / M) ** 2 / 8.0 * order_s_kernel(2).sup_abs(2) * 2 / (2 * h**3), rel=1e-12)
    xs = np.array([0.0, 2.6])  # beyond 2(h + Delta): one sample per window
    e0, _ = B.binning_bounds(xs, h, order_s_kernel(2), M)
    assert e0 == pytest.approx((h / M) ** 2 / 8.0 * order_s_kernel(2).sup_abs(2) * 1 / (2 * h**3), rel=1e-12)


def _cap_reference(xs, h, nrows, cap_entries):
    span = (xs[-1] - xs[0]) / h + 2.0
    M = 0
    while nrows * (span * (M + 1) + 8) <= cap_entries:
        M += 1
    return M


@pytest.mark.parametrize("nrows", [3, 5, 7])
def test_table_cap_small_budget(monkeypatch, nrows):
    monkeypatch.setattr(B, "MAX_TABLE_ENTRIES", 2**13)
    for xs, h in ((np.array([3.0, 3.5, 7.25]), 0.5), (np.array([-2.0, 1.0]), 0.3), (np.array([5.0]), 0.1)):
        cap = B.table_cap(xs, h, nrows)
        assert cap == _cap_reference(xs, h, nrows, 2**13)
        g = B.build_grid(xs, h, order_s_kernel(2), cap, nrows)
        assert g.table.size <= 2**13


def test_table_cap_error_and_smallest_cap(monkeypatch):
    monkeypatch.setattr(B, "MAX_TABLE_ENTRIES", 2**13)
    nrows = 5
    xs = np.array([1.0, 4.0])
    # M = 2 fits exactly: nrows (2 span + 8) <= 2^13 with span = 3/h + 2
    span2 = (2**13 / nrows - 8) / 2.0  # the span at which the cap is exactly 2
    h2 = 3.0 / (span2 - 2.0)
    assert B.table_cap(xs, h2 * 1.0000001, nrows) == 2
    h = 3.0 / (span2 - 2.0) / 1.01  # a little smaller: M = 2 no longer fits
    with pytest.raises(ValueError) as err:
        B.table_cap(xs, h, nrows)
    msg = str(err.value)
    assert f"h (bandwidth) = {h!r}" in msg and f"sample range {3.0!r}" in msg and str(2**13) in msg
    assert f"h >= {3.0 * 2 * nrows / 2**13:.3g}" in msg


def test_max_table_entries_documented():
    assert B.MAX_TABLE_ENTRIES == 2**23  # "2^23 entries = 64 MiB"
    xs = np.array([0.0, 1.0])
    assert B.table_cap(xs, 0.5, 5) == int((2**23 / 5 - 8) / 4.0)


def _pilot_M(xs, h, k, rtol):
    g = B.build_grid(xs, h, k, 16, 2)
    p0, p1 = B.binning_bounds(xs, h, k, 16)
    a0, a1 = g.node_maxima()
    A0 = a0 - p0 if a0 - p0 > 0.5 * a0 else 0.5 * a0
    A1 = a1 - p1 if a1 - p1 > 0.5 * a1 else 0.5 * a1
    return max(16, math.ceil(16.0 * math.sqrt(max(p0 / (rtol * A0), p1 / (rtol * A1))))), (a0 - p0 <= 0.5 * a0, a1 - p1 <= 0.5 * a1)


CHOOSE_CASES = [
    (np.sort(np.round(np.random.default_rng(5).normal(size=40), 2)), 0.3, 4, 1e-3, (False, False)),
    (np.sort(np.round(np.random.default_rng(6).normal(size=25), 2)), 0.2, 2, 3e-4, (False, False)),
    (np.array([-0.29, 0.51, 0.87, 1.6, 2.02]), 0.99122621604144, 12, 0.010179610215834679, (True, True)),
    # a1 - p1 in (0, 0.5 a1) with a1 large (h = 0.1): the floor test compares a1 - p1 with 0.5 a1, not 0.5 / a1
    (np.array([0.0015, 0.007, 0.0173, 0.0742, 0.0793, 0.0837, 0.1159, 0.1286, 0.147, 0.1599, 0.187, 0.1878, 0.1898,
               0.1964, 0.2061, 0.2075, 0.208, 0.2202, 0.2281, 0.2341, 0.242, 0.2427, 0.2434, 0.2607, 0.2615, 0.2619]),
     0.1, 8, 1e-3, (False, True)),
    # a1 - p1 in (0.5 a1, 0.75 a1): the unfloored a1 - p1 is used, the threshold is 0.5 a1
    (np.array([0.0596, 0.1758, 0.2304, 0.2338, 0.2388, 0.2639, 0.2693, 0.2902, 0.3093, 0.341, 0.3569, 0.3916,
               0.4047, 0.4541, 0.4657, 0.4739]), 0.1, 6, 1e-3, (False, False)),
]


@pytest.mark.parametrize("case", range(len(CHOOSE_CASES)))
def test_choose_points_per_bandwidth_pilot_rule(case):
    xs, h, s, rtol, branches = CHOOSE_CASES[case]
    k = order_s_kernel(s)
    nrows = k.degree + 1
    M_ref, br = _pilot_M(xs, h, k, rtol)
    assert br == branches  # the case exercises the documented branch
    M, g = B.choose_points_per_bandwidth(xs, h, k, rtol, nrows, 10**6)
    assert M == M_ref and g.M == M and g.table.shape[1] == nrows
    e0, e1 = B.binning_bounds(xs, h, k, M)
    m0, m1 = g.node_maxima()
    assert e0 <= rtol * (m0 - e0) and e1 <= rtol * (m1 - e1)


def test_choose_points_per_bandwidth_floor_and_cap():
    xs = SAMPLES["normal"]
    k = order_s_kernel(2)
    M, g = B.choose_points_per_bandwidth(xs, 0.4, k, 0.5, 5, 10**6)  # a loose rtol: the floor 16
    assert M == 16 and g.M == 16
    M, g = B.choose_points_per_bandwidth(xs, 0.4, k, 1e-8, 5, 40)  # needs far more than 40: capped
    assert M == 40 and g.M == 40
    M, g = B.choose_points_per_bandwidth(xs, 0.4, k, 1e-3, 5, 7)  # m_cap below the pilot's 16
    assert M == 7 and g.M == 7


def _ratio(xs, h, k, M, rtol):
    g = B.build_grid(xs, h, k, M, 2)
    e0, e1 = B.binning_bounds(xs, h, k, M)
    m0, m1 = g.node_maxima()
    return max(e0 / (rtol * (m0 - e0)), e1 / (rtol * (m1 - e1)))


# samples (found by search) whose pilot guess fails the final grid's check: one refinement
REFINE_CASES = [
    (np.array([0.187, 1.902, 2.312]), 2.3259017618388182),
    (np.array([0.112, 0.398, 1.18, 2.257]), 2.0496246213819367),
]


@pytest.mark.parametrize("case", range(len(REFINE_CASES)))
def test_choose_points_per_bandwidth_refinement(case):
    xs, rtol = REFINE_CASES[case]
    h, k = 1.0, order_s_kernel(12)
    Mg, _ = _pilot_M(xs, h, k, rtol)
    rg = _ratio(xs, h, k, Mg, rtol)
    assert rg > 1.0  # the case needs the refinement
    M, g = B.choose_points_per_bandwidth(xs, h, k, rtol, k.degree + 1, 10**6)
    assert g.M == M and _ratio(xs, h, k, M, rtol) <= 1.0
    # the bounds scale as 1/M^2: the refined M is M_g sqrt(ratio) enlarged by a small safety margin (5 %)
    assert Mg * math.sqrt(rg) <= M <= math.ceil(1.05 * Mg * math.sqrt(rg))
    # capped: the refinement stops at m_cap (between the guess and the refined M)
    M, g = B.choose_points_per_bandwidth(xs, h, k, rtol, k.degree + 1, Mg + 1)
    assert M == Mg + 1 and g.M == Mg + 1


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_exactly_zero_at_the_support_ends(name):
    # rho_hat and rho_hat' vanish at b = min B - h and b = max B + h: the binned values there are exactly 0
    # (not FFT round-off), also when every other query of the chunk lies inside the support
    xs, h = SAMPLES[name], 0.23
    k = order_s_kernel(2)
    g = B.build_grid(xs, h, k, 16, k.degree + 1)
    lo, hi = float(xs[0]) - h, float(xs[-1]) + h
    mid = np.linspace(lo, hi, 9)[1:-1]
    for q in (np.concatenate([[lo], mid]), np.concatenate([mid, [hi]]), np.array([lo, hi])):
        for p in (g.evaluate(q, False, (lo, hi)), g.evaluate(q, True, (lo, hi)), *g.evaluate_both(q, (lo, hi))):
            ends = (q == lo) | (q == hi)
            assert np.all(p[ends] == 0.0)


@pytest.mark.parametrize("name", sorted(SAMPLES))
def test_binned_pdf_equals_the_linearly_binned_sum(name):
    # the module docstring: on each cell the binned estimate is *exactly* the polynomial; so rho_tilde(b) =
    # 1/(n h) sum_j c_j kappa((b - g_j)/h) with c_j the linear-binning weights (written here), to FFT
    # round-off: 1e-12 times the largest term 1/(n h) sum_j c_j kappa(0)
    xs, h, M = SAMPLES[name], 0.23, 16
    k = order_s_kernel(2)
    g = B.build_grid(xs, h, k, M, k.degree + 1)
    delta = h / M
    x = (xs - g.origin) / delta
    j = np.floor(x).astype(int)
    u = x - j
    c = np.zeros(g.n_cells + 2)
    np.add.at(c, j, 1.0 - u)
    np.add.at(c, j + 1, u)
    nodes = g.origin + delta * np.arange(c.size)
    lo, hi = float(xs[0]) - h, float(xs[-1]) + h
    q = np.concatenate([np.linspace(lo, hi, 2001)[1:-1], np.random.default_rng(3).uniform(lo, hi, 300)])
    ref = np.array([np.sum(c * _k2((b - nodes) / h)) for b in q]) / (xs.size * h)
    p = g.evaluate(q, False, (lo, hi))
    assert np.max(np.abs(p - ref)) <= 1e-12 * 15.0 / 16.0 / h
