"""Smoothing QP and exact timing onto limits, checked with shapely and the certificate."""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, box

from solvers.certificate import CheckResult
from solvers.plans import (
    densify,
    motion_clearance,
    simplify_polyline,
    smooth_polyline,
    time_polyline,
)
from solvers.plans.pipeline import _stop_and_go
from solvers.plans.timing import REFUTED
from solvers.trajectory import PiecewisePolynomial, certify_motion

Refute = Callable[[np.ndarray, float], tuple[int, float] | None]

WALL = box(4.0, 0.0, 6.0, 6.0)
PATH = np.array([[1.0, 1.0], [3.5, 6.5], [6.5, 6.5], [9.0, 1.0]])
CLEARANCE = 0.3


def _free_radius(points: np.ndarray) -> np.ndarray:
    return np.array([WALL.distance(Point(p)) for p in points])


def _piece_clearance(points: np.ndarray) -> np.ndarray:
    return np.array([LineString([a, b]).distance(WALL) for a, b in itertools.pairwise(points)])


def _pieces_free(points: np.ndarray) -> np.ndarray:
    return _piece_clearance(points) >= CLEARANCE


def _length(points: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def test_densify_keeps_the_geometry() -> None:
    dense = densify(PATH, 0.25)
    assert np.all(np.linalg.norm(np.diff(dense, axis=0), axis=1) <= 0.25 + 1e-12)
    assert _length(dense) == pytest.approx(_length(PATH))
    assert np.array_equal(dense[0], PATH[0]) and np.array_equal(dense[-1], PATH[-1])


def test_smoothing_is_shorter_free_and_keeps_the_ends() -> None:
    result = smooth_polyline(PATH, _free_radius, _pieces_free, max_spacing=0.5, margin=CLEARANCE)
    pts = result.points
    assert np.array_equal(pts[0], PATH[0]) and np.array_equal(pts[-1], PATH[-1])
    assert _length(pts) < _length(PATH)
    # independent check: the whole polyline keeps the clearance from the wall
    assert LineString(pts).distance(WALL) >= CLEARANCE - 1e-9


def test_smoothing_pins_only_the_ends_of_a_piece_that_no_smaller_move_frees() -> None:
    dense = densify(PATH, 0.5)
    stuck = len(dense) // 2  # piece ``stuck`` is free only where both ends stay put

    def pieces_free(points: np.ndarray) -> np.ndarray:
        free = _pieces_free(points)
        moved = np.any(points[stuck : stuck + 2] != dense[stuck : stuck + 2])
        free[stuck] = free[stuck] and not moved
        return free

    result = smooth_polyline(PATH, _free_radius, pieces_free, max_spacing=0.5, margin=CLEARANCE)
    assert result.rounds <= 5  # three halvings, then pinned (not all 12 rounds)
    np.testing.assert_array_equal(result.points[stuck : stuck + 2], dense[stuck : stuck + 2])
    assert result.pinned < len(dense) - 2  # the rest is still smoothed
    assert _length(result.points) < _length(PATH)
    assert LineString(result.points).distance(WALL) >= CLEARANCE - 1e-9


def test_smoothing_falls_back_to_a_free_path_when_every_move_collides() -> None:
    result = smooth_polyline(
        PATH,
        _free_radius,
        lambda p: np.zeros(len(p) - 1, dtype=bool),
        max_spacing=1.0,
        margin=CLEARANCE,
        max_rounds=3,
    )
    assert np.allclose(result.points, densify(PATH, 1.0))


@given(st.floats(0.2, 5.0), st.floats(0.2, 5.0), st.floats(0.2, 5.0), st.floats(0.2, 5.0))
def test_timing_meets_the_limits_exactly(vx: float, vy: float, ax: float, ay: float) -> None:
    vmax, amax = np.array([vx, vy]), np.array([ax, ay])
    motion = time_polyline(densify(PATH, 1.0), vmax, amax)
    cert = certify_motion(motion).certificate
    assert cert.ok
    limits = [c for c in cert.checks if c.kind == "limit"]
    assert len(limits) == 4
    # one limit is active (the stretch is the smallest that meets them all)
    assert max(c.actual / c.expected for c in limits) == pytest.approx(1.0, rel=1e-6)


def test_motion_clearance_is_a_lower_bound() -> None:
    motion = time_polyline(densify(PATH, 0.5), np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    weights = np.ones(2)
    check, bound = motion_clearance(
        motion.trajectory, _piece_clearance, 0.0, resolution=0.05, deviation_weights=weights
    )
    dense = motion.trajectory.evaluate(np.linspace(0, motion.trajectory.duration, 40001))
    true_min = float(np.min(_free_radius(dense)))
    assert bound <= true_min + 1e-12
    assert bound >= true_min - 1e-3  # and not a uselessly loose one
    assert check.ok and check.kind == "clearance"
    failing, _ = motion_clearance(
        motion.trajectory,
        _piece_clearance,
        true_min + 0.01,
        resolution=0.05,
        deviation_weights=weights,
    )
    assert not failing.ok


def _gap_to_piece(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    return float(LineString([a, b]).distance(Point(point)))


def test_simplify_keeps_every_dropped_point_within_its_tolerance() -> None:
    rng = np.random.default_rng(5)
    for _ in range(30):
        t = np.linspace(0.0, 1.0, int(rng.integers(3, 200)))
        wiggle = rng.uniform(0.0, 2.0)
        points = np.column_stack([10.0 * t, wiggle * np.sin(rng.uniform(1, 12) * t)])
        tolerance = rng.uniform(0.0, 0.2, len(points))
        kept = simplify_polyline(points, tolerance)
        np.testing.assert_array_equal(kept[[0, -1]], points[[0, -1]])
        index = [int(np.flatnonzero(np.all(points == k, axis=1))[0]) for k in kept]
        assert index == sorted(index)
        for i, j in itertools.pairwise(index):
            for k in range(i + 1, j):
                assert _gap_to_piece(points[k], points[i], points[j]) <= tolerance[k] + 1e-12
    line = np.column_stack([np.linspace(0, 5, 50), np.zeros(50)])
    assert len(simplify_polyline(line, np.full(50, 1e-9))) == 2
    bent = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]])
    assert len(simplify_polyline(bent, np.zeros(3))) == 3


def _refute_by_wall(positions: np.ndarray, floor: float) -> tuple[int, float] | None:
    gaps = _free_radius(positions)
    i = int(np.argmin(gaps))
    return (i, float(gaps[i])) if gaps[i] < floor else None


@pytest.mark.parametrize("refute", [None, _refute_by_wall])
def test_motion_clearance_coarse_first_is_still_a_lower_bound(refute: Refute | None) -> None:
    # a requirement the motion meets is never refuted: the proof runs as without ``refute``
    motion = time_polyline(densify(PATH, 0.5), np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    dense = motion.trajectory.evaluate(np.linspace(0, motion.trajectory.duration, 40001))
    true_min = float(np.min(_free_radius(dense)))
    for settle in (0.0, 1e-3, 1.0):
        check, bound = motion_clearance(
            motion.trajectory,
            _piece_clearance,
            0.5 * true_min,
            resolution=0.05,
            deviation_weights=np.ones(2),
            settle=settle,
            refute=refute,
        )
        assert check.ok and bound <= true_min + 1e-12
        assert bound >= true_min - max(settle, 1e-3)


def test_motion_clearance_refuted_by_a_configuration_the_motion_passes() -> None:
    motion = time_polyline(densify(PATH, 0.5), np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    dense = motion.trajectory.evaluate(np.linspace(0, motion.trajectory.duration, 40001))
    true_min = float(np.min(_free_radius(dense)))
    failing, at_most = _prove(motion.trajectory, true_min + 0.05, 0.0, _refute_by_wall)
    assert not failing.ok and (failing.note or "").startswith(REFUTED)
    assert at_most >= true_min - 1e-12  # a configuration's clearance: never below the truth
    assert at_most < true_min + 0.05
    assert failing.actual == at_most and failing.t is not None


def _prove(
    trajectory: PiecewisePolynomial,
    required: float,
    settle: float = 1e-3,
    refute: Refute | None = None,
) -> tuple[CheckResult, float]:
    """``motion_clearance`` against the wall, 5 cm steps, weights 1."""
    return motion_clearance(
        trajectory,
        _piece_clearance,
        required,
        resolution=0.05,
        deviation_weights=np.ones(2),
        settle=settle,
        refute=refute,
    )


def _dense_truth(trajectory: PiecewisePolynomial) -> float:
    dense = trajectory.evaluate(np.linspace(trajectory.start_time, trajectory.end_time, 40001))
    return float(np.min(_free_radius(dense)))


def test_motion_along_straight_pieces_is_proven_by_the_pieces() -> None:
    motion = _stop_and_go(PATH, np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    truth = _dense_truth(motion.trajectory)
    pieces = float(np.min(_piece_clearance(PATH)))
    check, bound = _prove(motion.trajectory, 0.5 * truth)
    assert check.ok and "straight piece" in (check.note or "")
    assert bound <= truth + 1e-12
    assert bound == pytest.approx(pieces, abs=1e-9)  # the motion stays on the path


def test_a_straight_segment_that_overshoots_its_end_is_bounded_beyond_it() -> None:
    # one segment along y = 3 towards the wall (x >= 4): sigma(s) = 3 s - 2 s^2 peaks at 9/8
    start, stop = np.array([0.0, 3.0]), np.array([2.4, 3.0])
    d = stop - start
    coefficients = np.zeros((1, 2, 3))
    coefficients[0, :, 0] = start
    coefficients[0, :, 1] = 3.0 * d
    coefficients[0, :, 2] = -2.0 * d
    trajectory = PiecewisePolynomial(np.array([0.0, 1.0]), coefficients)
    truth = _dense_truth(trajectory)
    assert truth == pytest.approx(4.0 - 1.125 * 2.4, abs=1e-6)  # closer than the end's 1.6 m
    check, bound = _prove(trajectory, 0.2)
    assert check.ok and "straight piece" in (check.note or "")
    # the Bernstein hull of sigma is [0, 1.5]: the piece reaches x = 3.6, below the truth
    assert bound <= truth + 1e-12
    assert bound == pytest.approx(4.0 - 1.5 * 2.4, abs=1e-9)


def test_a_curved_motion_is_not_taken_for_straight_pieces() -> None:
    motion = time_polyline(PATH, np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    check, bound = _prove(motion.trajectory, 0.0)
    assert "swept chords" in (check.note or "")
    assert bound <= _dense_truth(motion.trajectory) + 1e-12
