"""min_jerk / min_snap: closed forms, limits over the whole motion, minimal free times."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.certificate import certify
from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import TrajectorySpec, plan_trajectory
from solvers.trajectory._bernstein import bernstein_matrix, subinterval_matrix
from solvers.trajectory._time_scale import smallest_scale
from tests.solvers.trajectory._limits_checks import check_limits

WAYPOINTS = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, -1.0], [1.5, 0.0]])
LIMITS = {1: np.ones(2), 2: np.ones(2), 3: np.ones(2)}


def _spec(waypoints=WAYPOINTS, limits=None, objective="jerk", **kw) -> TrajectorySpec:
    limits = {} if limits is None else limits
    return TrajectorySpec(
        method="min_jerk",
        waypoints=np.asarray(waypoints, dtype=float),
        max_velocity=limits.get(1),
        max_acceleration=limits.get(2),
        max_jerk=limits.get(3),
        options={"objective": objective},
        **kw,
    )


def _end_states(result, waypoints) -> None:
    traj = result.trajectory
    t = traj.breakpoints
    np.testing.assert_allclose(traj.evaluate([t[0]])[0], waypoints[0], atol=1e-8)
    np.testing.assert_allclose(traj.evaluate([t[-1]])[0], waypoints[-1], atol=1e-8)
    for d in (1, 2):
        np.testing.assert_allclose(traj.evaluate([t[0], t[-1]], d), 0.0, atol=1e-8)


def test_unlimited_single_segment_is_the_classic_minimum_jerk_polynomial() -> None:
    result = plan_trajectory(_spec([[0.0], [2.0]], times=np.array([0.0, 3.0])))
    s = np.linspace(0.0, 1.0, 11)
    expected = 2.0 * (10 * s**3 - 15 * s**4 + 6 * s**5)
    np.testing.assert_allclose(result.trajectory.evaluate(3.0 * s)[:, 0], expected, atol=1e-12)


def test_unlimited_single_segment_min_snap_is_the_septic() -> None:
    result = plan_trajectory(_spec([[0.0], [1.0]], times=np.array([0.0, 1.0]), objective="snap"))
    s = np.linspace(0.0, 1.0, 11)
    expected = 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7
    np.testing.assert_allclose(result.trajectory.evaluate(s)[:, 0], expected, atol=1e-12)


@pytest.mark.parametrize("objective", ["jerk", "snap"])
def test_given_times_hold_the_limits_everywhere(objective: str) -> None:
    limits = {1: np.ones(2), 2: np.ones(2)}
    result = plan_trajectory(
        _spec(limits=limits, objective=objective, durations=np.array([4.0, 4.0, 4.0]))
    )
    check_limits(result, limits)
    _end_states(result, WAYPOINTS)
    order = 6 if objective == "jerk" else 8
    assert result.trajectory.order == order
    assert result.promises.continuity_order == (2 if objective == "jerk" else 3)


@pytest.mark.parametrize("objective", ["jerk", "snap"])
def test_free_times_are_minimal_for_the_time_scale(objective: str) -> None:
    result = plan_trajectory(_spec(limits=LIMITS, objective=objective))
    check_limits(result, LIMITS)
    _end_states(result, WAYPOINTS)
    durations = np.diff(result.trajectory.breakpoints)
    with pytest.raises(Infeasible) as err:
        plan_trajectory(_spec(limits=LIMITS, objective=objective, durations=durations * 0.98))
    minimum = err.value.extras["minimum_duration"]
    assert minimum == pytest.approx(result.trajectory.duration, rel=5e-3)


def test_too_short_duration_is_refused_with_the_minimum() -> None:
    limits = {1: np.ones(2), 2: np.ones(2)}
    durations = np.array([1.0, 1.0, 1.0])
    with pytest.raises(Infeasible) as err:
        plan_trajectory(_spec(limits=limits, durations=durations))
    joint = err.value.extras["joint"]
    minimum = err.value.extras["minimum_duration"]
    assert f"joint {joint}" in err.value.detail and "limits.velocity" in err.value.detail
    assert minimum > 3.0
    ok = plan_trajectory(_spec(limits=limits, durations=durations * minimum / 3.0 * 1.002))
    check_limits(ok, limits)


def test_free_times_need_limits() -> None:
    with pytest.raises(InvalidInput, match="needs limits"):
        plan_trajectory(_spec())


def test_certificate_catches_a_broken_limit() -> None:
    result = plan_trajectory(_spec(limits=LIMITS))
    promises = result.promises
    tighter = {d: b * 0.9 for d, b in promises.limits.items()}
    traj = result.trajectory
    cert = certify(traj.breakpoints, traj.coefficients, type(promises)(limits=tighter))
    assert not cert.ok


@given(st.lists(st.floats(-3, 3), min_size=6, max_size=6), st.floats(0.1, 0.9), st.floats(0.1, 1))
def test_bernstein_coefficients_bound_the_polynomial(coeffs, lo, width) -> None:
    hi = min(1.0, lo + width)
    a = np.asarray(coeffs)
    beta = subinterval_matrix(5, lo, hi) @ a
    s = np.linspace(lo, hi, 201)
    values = np.polynomial.polynomial.polyval(s, a)
    assert values.max() <= beta.max() + 1e-12 and values.min() >= beta.min() - 1e-12
    ends = bernstein_matrix(5) @ a
    assert ends[0] == pytest.approx(a[0]) and ends[-1] == pytest.approx(a.sum())


@st.composite
def min_jerk_cases(draw: st.DrawFn) -> dict:
    dof = draw(st.integers(1, 3))
    n = draw(st.integers(2, 4))
    waypoints = np.array([[draw(st.floats(-2, 2)) for _ in range(dof)] for _ in range(n)])
    limits = {1: np.array([draw(st.floats(0.5, 3)) for _ in range(dof)])}
    limits[2] = np.array([draw(st.floats(0.5, 5)) for _ in range(dof)])
    if draw(st.booleans()):
        limits[3] = np.array([draw(st.floats(1, 20)) for _ in range(dof)])
    objective = draw(st.sampled_from(["jerk", "snap"]))
    return {"waypoints": waypoints, "limits": limits, "objective": objective}


@settings(max_examples=8)
@given(min_jerk_cases())
def test_random_min_jerk_answers_hold_limits_and_end_states(case: dict) -> None:
    if np.abs(np.diff(case["waypoints"], axis=0)).max() < 1e-3:
        return
    result = plan_trajectory(
        _spec(case["waypoints"], limits=case["limits"], objective=case["objective"])
    )
    check_limits(result, case["limits"])
    _end_states(result, case["waypoints"])
    traj = result.trajectory
    for i, t in enumerate(traj.breakpoints):
        np.testing.assert_allclose(traj.evaluate([t])[0], case["waypoints"][i], atol=1e-8)


@given(st.floats(0.01, 100.0), st.floats(0.01, 100.0))
def test_smallest_scale_brackets_the_edge_from_above(edge: float, guess: float) -> None:
    found = smallest_scale(lambda s: s >= edge, guess)
    assert edge <= found <= edge * 1.001


def test_min_snap_with_a_ten_to_one_segment_time_ratio_converges() -> None:
    """Regression: the reduced snap Hessian (condition ~5e6 for segment times 1:10)
    left OSQP unconverged even 2x above the edge ("OSQP did not settle")."""
    waypoints = np.array([[-1.75], [-1.9375], [1.78125]])
    limits = {1: np.array([1.0]), 2: np.array([2.5]), 3: np.array([5.0])}
    result = plan_trajectory(_spec(waypoints, limits=limits, objective="snap"))
    check_limits(result, limits)
    _end_states(result, waypoints)
    traj = result.trajectory
    for i, t in enumerate(traj.breakpoints):
        np.testing.assert_allclose(traj.evaluate([t])[0], waypoints[i], atol=1e-8)
    assert not any("stretched by 2 " in note for note in result.notes)
