"""LSPB (拋物線與直線混合補間法): course oracles, edge cases, randomized properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import TrajectorySpec, plan_trajectory
from solvers.trajectory._blends import blend_time
from solvers.trajectory.lspb import lspb
from tests.solvers.trajectory._motion_checks import check_motion, close, peak, value


def plan(**kwargs: object) -> object:
    kwargs.setdefault("method", "lspb")
    return plan_trajectory(TrajectorySpec(**kwargs))  # type: ignore[arg-type]


def course(acceleration: float) -> object:
    return plan(
        waypoints=np.array([[15.0], [75.0]]),
        times=np.array([0.0, 3.0]),
        blend_acceleration=np.array([acceleration]),
    )


def test_course_blend_time_15_to_75_deg_in_3_s() -> None:
    result = course(40.0)
    assert result.trajectory.breakpoints == pytest.approx([0.0, 0.633975, 2.366025, 3.0], abs=1e-6)
    assert blend_time(60.0, 3.0, 40.0) == pytest.approx(0.633975, abs=1e-6)
    cruise = 40.0 * blend_time(60.0, 3.0, 40.0)
    assert value(result, 1.5, 0, 1) == pytest.approx(cruise, rel=1e-12)
    assert value(result, 1.5, 0) == pytest.approx(45.0, rel=1e-12)  # symmetric about the middle
    certificate = check_motion(result, continuity=1)
    feasibility = [c for c in certificate.checks if c.quantity == "blend_acceleration"]
    assert feasibility[0].expected == pytest.approx(26.666667, abs=1e-6)


def test_course_minimum_acceleration_is_refused_below() -> None:
    with pytest.raises(Infeasible) as info:
        course(20.0)
    err = info.value
    assert err.loc == ("blend_acceleration", 0)
    assert err.extras["minimum_acceleration"] == pytest.approx([26.666667], abs=1e-6)
    assert "blend_acceleration[0] = 20 is below the minimum 26.6667 for a 60 rad move in 3 s" in (
        err.detail
    )


def test_message_names_the_joint_that_is_short() -> None:
    with pytest.raises(Infeasible) as info:
        plan(
            waypoints=np.array([[0.0, 0.0], [1.0, 60.0]]),
            times=np.array([0.0, 3.0]),
            blend_acceleration=np.array([10.0, 20.0]),
        )
    assert info.value.loc == ("blend_acceleration", 1)
    assert info.value.extras["minimum_acceleration"] == pytest.approx([4.0 / 9.0, 80.0 / 3.0])
    assert info.value.detail.startswith("blend_acceleration[1] = 20 is below the minimum 26.6667")


def test_minimum_acceleration_gives_two_parabolas() -> None:
    result = course(4.0 * 60.0 / 9.0)
    assert result.trajectory.breakpoints.tolist() == [0.0, 1.5, 3.0]
    check_motion(result, continuity=1)
    assert value(result, 1.5, 0) == pytest.approx(45.0)


def test_negative_and_zero_moves() -> None:
    result = plan(
        waypoints=np.array([[75.0, 2.0, 0.0], [15.0, 2.0, -1.0]]),
        times=np.array([1.0, 4.0]),
        blend_acceleration=np.array([40.0, 1.0, 5.0]),
    )
    check_motion(result, continuity=1)
    assert value(result, 4.0, 0) == pytest.approx(15.0, abs=1e-12)
    assert value(result, 1.0 + 0.633975, 0, 1) == pytest.approx(-25.358984, abs=1e-5)
    assert all(value(result, t, 1) == 2.0 for t in (1.0, 2.0, 4.0))
    assert peak(result, 1, 1) == 0.0


def test_several_waypoints_stop_at_each() -> None:
    result = plan(
        waypoints=np.array([[0.0], [1.0], [0.5]]),
        durations=np.array([2.0, 1.0]),
        blend_acceleration=np.array([3.0]),
    )
    certificate = check_motion(result, continuity=1)
    assert value(result, 2.0, 0) == pytest.approx(1.0)
    assert value(result, 2.0, 0, 1) == pytest.approx(0.0, abs=1e-12)
    assert any(c.kind == "via" for c in certificate.checks)


def test_limit_acceleration_serves_as_blend_acceleration() -> None:
    result = plan(
        waypoints=np.array([[15.0], [75.0]]),
        times=np.array([0.0, 3.0]),
        max_acceleration=np.array([40.0]),
    )
    assert result.trajectory.breakpoints[1] == pytest.approx(0.633975, abs=1e-6)


def test_blend_over_the_acceleration_limit_is_refused() -> None:
    with pytest.raises(Infeasible) as info:
        plan(
            waypoints=np.array([[15.0], [75.0]]),
            times=np.array([0.0, 3.0]),
            blend_acceleration=np.array([40.0]),
            max_acceleration=np.array([30.0]),
        )
    assert info.value.loc == ("blend_acceleration", 0)
    assert "blend_acceleration[0] = 40 exceeds limits.acceleration[0] = 30" in info.value.detail


def test_cruise_over_the_velocity_limit_gives_the_shortest_fitting_duration() -> None:
    request = {
        "waypoints": np.array([[15.0], [75.0]]),
        "blend_acceleration": np.array([40.0]),
        "max_velocity": np.array([20.0]),
    }
    with pytest.raises(Infeasible) as info:
        plan(times=np.array([0.0, 3.0]), **request)  # cruises at 25.36
    err = info.value
    assert err.loc == ("limits", "velocity", 0)
    assert err.extras["peak"] == pytest.approx(25.358984, abs=1e-6)
    needed = err.extras["minimum_duration"]
    assert needed == pytest.approx(60.0 / 20.0 + 20.0 / 40.0)
    result = plan(times=np.array([0.0, needed]), **request)
    assert peak(result, 0, 1) == pytest.approx(20.0, rel=1e-9)
    with pytest.raises(Infeasible):
        plan(times=np.array([0.0, 0.999 * needed]), **request)


def test_rest_methods_refuse_what_they_cannot_honour() -> None:
    base = {
        "waypoints": np.array([[0.0], [1.0]]),
        "times": np.array([0.0, 2.0]),
        "blend_acceleration": np.array([5.0]),
    }
    with pytest.raises(InvalidInput) as info:
        plan(velocities=np.array([[0.0], [0.5]]), **base)
    assert info.value.loc == ("velocities", 1, 0)
    plan(velocities=np.array([[0.0], [np.nan]]), **base)  # null or zero is rest: fine
    with pytest.raises(InvalidInput) as info:
        plan(max_jerk=np.array([100.0]), **base)
    assert info.value.loc == ("limits", "jerk")


def test_missing_blend_acceleration_and_matrix_are_refused() -> None:
    with pytest.raises(InvalidInput, match="blend_acceleration"):
        plan(waypoints=np.array([[0.0], [1.0]]), times=np.array([0.0, 1.0]))
    with pytest.raises(InvalidInput, match="multi_lspb"):
        plan(
            waypoints=np.array([[0.0], [1.0]]),
            times=np.array([0.0, 1.0]),
            blend_acceleration=np.array([[5.0], [5.0]]),
        )
    with pytest.raises(InvalidInput, match=r"limits\.velocity"):
        plan(waypoints=np.array([[0.0], [1.0]]), max_acceleration=np.array([1.0]))


def test_from_limits_trapezoid_and_triangle() -> None:
    # joint 0 reaches its speed: T = 3 / 1 + 1 / 2; joint 1 does not: T = 2 sqrt(0.5 / 2)
    result = plan(
        waypoints=np.array([[0.0, 0.0], [3.0, 0.5]]),
        max_velocity=np.array([1.0, 2.0]),
        max_acceleration=np.array([2.0, 2.0]),
        sync="none",
    )
    check_motion(result, continuity=1)
    assert result.trajectory.duration == pytest.approx(3.5)
    assert peak(result, 0, 1) == pytest.approx(1.0)
    assert peak(result, 1, 1) == pytest.approx(1.0)  # sqrt(a |dq|) = 1 < 2: a triangle
    assert value(result, 1.0, 1) == pytest.approx(0.5)  # arrived at T = 2 sqrt(0.5 / 2) = 1
    assert value(result, 1.0, 1, 1) == pytest.approx(0.0, abs=1e-12)  # and holds


def test_from_limits_sync_time_ends_together_within_limits() -> None:
    result = plan(
        waypoints=np.array([[0.0, 0.0], [3.0, 0.5]]),
        max_velocity=np.array([1.0, 2.0]),
        max_acceleration=np.array([2.0, 2.0]),
        sync="time",
    )
    check_motion(result, continuity=1)
    assert result.trajectory.duration == pytest.approx(3.5)
    t = np.linspace(0.0, 3.4, 50)
    assert np.all(result.trajectory.evaluate(t, 0)[:, 1] < 0.5)  # still moving until the end
    assert peak(result, 1, 2) == pytest.approx(2.0)
    assert peak(result, 1, 1) <= 2.0


joints = st.integers(1, 4)


@st.composite
def timed_requests(draw: st.DrawFn, feasible: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    dof = draw(joints)
    n = draw(st.integers(2, 4))
    coord = st.floats(-10.0, 10.0, allow_nan=False)
    waypoints = np.array([[draw(coord) for _ in range(dof)] for _ in range(n)])
    # a * ulp(t) stays far below the 1e-9 tolerance: larger accelerations with tiny blends at
    # late absolute times are not representable and are refused as verification-failed
    durations = np.array([draw(st.floats(0.25, 20.0)) for _ in range(n - 1)])
    minimum = (4.0 * np.abs(np.diff(waypoints, axis=0)) / durations[:, None] ** 2).max(axis=0)
    if feasible:
        factor = np.array(
            [draw(st.sampled_from([1.0, 1.0 + 1e-6, 1.5, 4.0, 20.0])) for _ in range(dof)]
        )
        acceleration = np.maximum(minimum * factor, 1e-3)
    else:
        j = draw(st.integers(0, dof - 1))
        waypoints[1, j] = waypoints[0, j] + draw(st.sampled_from([-3.0, 0.5, 8.0]))  # joint j moves
        minimum = (4.0 * np.abs(np.diff(waypoints, axis=0)) / durations[:, None] ** 2).max(axis=0)
        acceleration = np.maximum(minimum, 1e-3)
        acceleration[j] = minimum[j] * draw(st.floats(0.05, 0.99))
    times = np.concatenate([[draw(st.floats(-5.0, 5.0))], np.cumsum(durations)])
    times[1:] += times[0]
    return waypoints, times, acceleration


@given(timed_requests(feasible=True))
def test_random_timed_lspb_holds_its_promises(request: tuple[np.ndarray, ...]) -> None:
    waypoints, times, acceleration = request
    result = lspb(waypoints, times, acceleration)
    check_motion(result, continuity=1, sample_rate=13.0)
    for i, t in enumerate(times):
        for j in range(waypoints.shape[1]):
            assert close(value(result, float(t), j), float(waypoints[i, j]))
            assert abs(value(result, float(t), j, 1)) <= 1e-9 * max(1.0, acceleration[j])
    for j in range(waypoints.shape[1]):
        assert peak(result, j, 2) <= acceleration[j] * (1.0 + 1e-9)


@given(timed_requests(feasible=False))
def test_random_short_blends_are_refused_with_the_minimum(request: tuple[np.ndarray, ...]) -> None:
    waypoints, times, acceleration = request
    with pytest.raises(Infeasible) as info:
        lspb(waypoints, times, acceleration)
    minimum = 4.0 * np.abs(np.diff(waypoints, axis=0)) / np.diff(times)[:, None] ** 2
    assert info.value.extras["minimum_acceleration"] == pytest.approx(minimum.max(axis=0).tolist())
    j = info.value.loc[1]
    assert isinstance(j, int) and acceleration[j] < minimum[:, j].max()


@given(
    st.lists(st.floats(-10.0, 10.0), min_size=2, max_size=2),
    st.floats(0.01, 10.0),
    st.floats(0.01, 10.0),
)
def test_random_time_optimal_is_the_closed_form(
    ends: list[float], vmax: float, amax: float
) -> None:
    dq = ends[1] - ends[0]
    if abs(dq) < 1e-6:
        return
    result = plan(
        waypoints=np.array([[ends[0]], [ends[1]]]),
        max_velocity=np.array([vmax]),
        max_acceleration=np.array([amax]),
    )
    check_motion(result, continuity=1)
    expected = (
        2.0 * math.sqrt(abs(dq) / amax)
        if abs(dq) * amax <= vmax**2
        else abs(dq) / vmax + vmax / amax
    )
    assert result.trajectory.duration == pytest.approx(expected, rel=1e-12)
    assert peak(result, 0, 1) <= vmax * (1 + 1e-9)
    assert peak(result, 0, 2) == pytest.approx(amax, rel=1e-9)
