"""PiecewisePolynomial: evaluation, derivatives, exact extrema, merging."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.trajectory import PiecewisePolynomial, taylor_shift

coef = st.floats(-10, 10, allow_nan=False)


def test_evaluate_matches_hand_computed_cubic() -> None:
    p = PiecewisePolynomial(np.array([1.0, 4.0]), np.array([[[15.0, 0.0, 20.0, -40.0 / 9.0]]]))
    t = np.array([1.0, 2.5, 4.0])
    tau = t - 1.0
    expected = 15 + 20 * tau**2 - 40 / 9 * tau**3
    assert np.allclose(p.evaluate(t)[:, 0], expected, rtol=0, atol=1e-12)
    assert np.allclose(p.evaluate(t, 1)[:, 0], 40 * tau - 40 / 3 * tau**2, atol=1e-12)
    assert np.allclose(p.evaluate(t, 2)[:, 0], 40 - 80 / 3 * tau, atol=1e-12)
    assert np.allclose(p.evaluate(t, 3)[:, 0], -80 / 3, atol=1e-12)


def test_rejects_bad_shapes_and_values() -> None:
    with pytest.raises(ValueError, match="strictly increasing"):
        PiecewisePolynomial(np.array([0.0, 0.0]), np.zeros((1, 1, 2)))
    with pytest.raises(ValueError, match="finite"):
        PiecewisePolynomial(np.array([0.0, 1.0]), np.full((1, 1, 2), np.nan))
    with pytest.raises(ValueError, match="coefficients"):
        PiecewisePolynomial(np.array([0.0, 1.0, 2.0]), np.zeros((1, 1, 2)))


@given(st.lists(coef, min_size=2, max_size=6), st.floats(0.1, 5.0))
def test_max_abs_is_the_dense_maximum(coeffs: list[float], h: float) -> None:
    p = PiecewisePolynomial(np.array([0.0, h]), np.array([[coeffs]]))
    for d in (0, 1, 2):
        peak, when = p.max_abs(d)
        dense = np.abs(p.evaluate(np.linspace(0, h, 20001), d)[:, 0]).max()
        # The exact maximum is never below any sample, and a dense grid comes close to it.
        assert peak[0] >= dense - 1e-9 * max(1.0, dense)
        assert peak[0] <= dense + 1e-3 * max(1.0, dense)
        assert abs(abs(p.evaluate([when[0]], d)[0, 0]) - peak[0]) <= 1e-9 * max(1.0, peak[0])


@given(
    st.lists(st.lists(st.lists(coef, min_size=4, max_size=4), min_size=2, max_size=2),
             min_size=1, max_size=3),
    st.lists(st.floats(0.1, 3.0), min_size=3, max_size=3),
)  # fmt: skip
def test_value_range_is_scipys_extrema(
    pieces: list[list[list[float]]], widths: list[float]
) -> None:
    """Lowest and highest value and velocity per coordinate, against scipy's PPoly roots."""
    from numpy.polynomial import polynomial as npoly
    from scipy.interpolate import PPoly

    coefficients = np.array(pieces)  # (M, 2, 4), ascending powers
    breakpoints = np.concatenate([[0.0], np.cumsum(widths[: len(pieces)])])
    p = PiecewisePolynomial(breakpoints, coefficients)
    for d in (0, 1):
        lowest, highest = p.value_range(d)
        for j in range(2):
            oracle = PPoly(coefficients[:, j, ::-1].T.copy(), breakpoints).derivative(d)
            stationary = oracle.derivative().roots(discontinuity=False, extrapolate=False)
            times = np.concatenate([breakpoints, stationary[np.isfinite(stationary)]])
            # PPoly takes the right piece at a breakpoint: each piece's own end value too
            ends = [
                npoly.polyval(width, npoly.polyder(coefficients[m, j], d))
                for m, width in enumerate(np.diff(breakpoints))
            ]
            values = np.concatenate([oracle(times), ends])
            scale = 1.0 + np.abs(values).max()
            assert lowest[j] == pytest.approx(values.min(), abs=1e-9 * scale)
            assert highest[j] == pytest.approx(values.max(), abs=1e-9 * scale)


@given(st.lists(coef, min_size=1, max_size=7), st.floats(-3, 3), st.floats(-2, 2))
def test_taylor_shift_reexpands(coeffs: list[float], shift: float, s: float) -> None:
    c = np.array(coeffs)
    shifted = taylor_shift(c, shift)
    a = np.polynomial.polynomial.polyval(shift + s, c)
    b = np.polynomial.polynomial.polyval(s, shifted)
    assert abs(a - b) <= 1e-9 * max(1.0, abs(a))


def test_stack_coordinates_merges_breakpoints() -> None:
    j0 = (np.array([0.0, 1.0, 3.0]), np.array([[0.0, 1.0], [1.0, 0.0]]))
    j1 = (np.array([0.0, 2.0, 3.0]), np.array([[0.0, 0.0, 1.0], [4.0, 4.0, 0.0]]))
    p = PiecewisePolynomial.stack_coordinates([j0, j1])
    assert np.allclose(p.breakpoints, [0.0, 1.0, 2.0, 3.0])
    t = np.linspace(0, 3, 31)
    q0 = np.where(t < 1, t, 1.0)
    q1 = np.where(t < 2, t**2, 4 + 4 * (t - 2))
    assert np.allclose(p.evaluate(t), np.c_[q0, q1], atol=1e-12)


def test_concatenate_requires_contiguity() -> None:
    a = PiecewisePolynomial(np.array([0.0, 1.0]), np.ones((1, 1, 2)))
    b = PiecewisePolynomial(np.array([1.0, 2.0]), np.ones((1, 1, 3)))
    joined = PiecewisePolynomial.concatenate([a, b])
    assert joined.order == 3 and joined.segments == 2
    with pytest.raises(ValueError, match="contiguous"):
        PiecewisePolynomial.concatenate([a, b.shifted(0.5)])


@given(st.integers(1, 5), st.integers(1, 4), st.integers(1, 7), st.integers(0, 2**32 - 1))
def test_evaluate_orders_equals_polyval_per_segment(
    segments: int, dof: int, k: int, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    breaks = np.cumsum(np.concatenate([[rng.uniform(-2, 2)], rng.uniform(0.1, 2, segments)]))
    c = rng.normal(size=(segments, dof, k))
    p = PiecewisePolynomial(breaks, c)
    sorted_times = np.linspace(breaks[0] - 0.1, breaks[-1] + 0.1, 41)
    for times in (sorted_times, rng.permutation(sorted_times), [float(breaks[-1])]):
        orders = (0, 1, 2, k)
        values = p.evaluate_orders(times, orders)
        t = np.atleast_1d(np.asarray(times, dtype=float))
        seg = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, segments - 1)
        for d, got in zip(orders, values, strict=True):
            assert got.shape == (t.size, dof)
            for i in range(t.size):
                for j in range(dof):
                    row = np.polynomial.polynomial.polyder(c[seg[i], j], d) if d else c[seg[i], j]
                    want = np.polynomial.polynomial.polyval(t[i] - breaks[seg[i]], row)
                    size = np.polynomial.polynomial.polyval(abs(t[i] - breaks[seg[i]]), abs(row))
                    assert abs(got[i, j] - want) <= 1e-13 * max(1.0, size)
            assert np.allclose(got, p.evaluate(times, d), rtol=1e-13, atol=1e-13)
