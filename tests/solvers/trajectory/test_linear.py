"""Linear interpolation (直線補間): the course's command algorithm and its samples."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import InvalidInput
from solvers.trajectory import TrajectorySpec, plan_trajectory
from solvers.trajectory.linear import command_steps, linear
from solvers.trajectory.sampling import sample
from tests.solvers.trajectory._motion_checks import check_motion, close, peak, value


def commands(start: np.ndarray, goal: np.ndarray, wmax: np.ndarray, rate: float) -> np.ndarray:
    """The course's algorithm written out: rows q_start + n dq / m for n = 0..m."""
    dq = goal - start
    m = max(1, math.ceil(round(float(np.max(np.abs(dq) / wmax)) * rate, 9)))
    return np.array([start + n * dq / m for n in range(m + 1)])


def test_two_joints_slowest_sets_the_steps() -> None:
    waypoints = np.array([[0.0, 0.0], [1.0, 3.0]])
    wmax = np.array([1.0, 2.0])  # T_seg = max(1 / 1, 3 / 2) = 1.5 s
    result = linear(waypoints, wmax, sample_rate=10.0)
    check_motion(result, continuity=0, sample_rate=10.0)
    assert result.trajectory.breakpoints.tolist() == [0.0, 1.5]
    s = sample(result.trajectory, 10.0, 1000)
    expected = commands(waypoints[0], waypoints[1], wmax, 10.0)
    assert s.position.shape == expected.shape == (16, 2)
    assert np.allclose(s.position, expected, rtol=0, atol=1e-12)
    assert peak(result, 1, 1) == pytest.approx(2.0)


def test_steps_round_up_so_the_speed_stays_within_the_limit() -> None:
    assert command_steps(0.123, 100.0) == 13
    assert command_steps(0.0, 100.0) == 1
    assert command_steps(0.3, 10.0) == 3  # 0.3 * 10 = 3.0000000000000004 is three steps
    result = linear(np.array([[0.0], [0.123]]), np.array([1.0]), sample_rate=100.0)
    assert result.trajectory.duration == pytest.approx(0.13)
    assert peak(result, 0, 1) < 1.0


def test_velocity_jumps_at_waypoints_and_is_not_promised() -> None:
    result = linear(np.array([[0.0], [1.0], [0.0]]), np.array([1.0]))
    check_motion(result, continuity=0)
    assert value(result, 0.5, 0, 1) == pytest.approx(1.0)
    assert value(result, 1.5, 0, 1) == pytest.approx(-1.0)
    assert any("discontinuous" in n for n in result.notes)


def test_times_are_used_when_given() -> None:
    spec = TrajectorySpec(
        "linear", np.array([[0.0], [2.0], [1.0]]), times=np.array([1.0, 2.0, 4.0])
    )
    result = plan_trajectory(spec)
    check_motion(result, continuity=0)
    assert value(result, 1.5, 0) == pytest.approx(1.0)
    assert value(result, 3.0, 0) == pytest.approx(1.5)


def test_refusals() -> None:
    waypoints = np.array([[0.0], [1.0]])
    with pytest.raises(InvalidInput) as info:
        plan_trajectory(TrajectorySpec("linear", waypoints))
    assert info.value.loc == ("limits", "velocity")
    with pytest.raises(InvalidInput) as info:
        plan_trajectory(
            TrajectorySpec(
                "linear", waypoints, max_velocity=np.ones(1), max_acceleration=np.ones(1)
            )
        )
    assert info.value.loc == ("limits", "acceleration")
    with pytest.raises(InvalidInput, match="no duration"):
        linear(np.array([[0.0], [0.0]]), np.ones(1))


@st.composite
def linear_requests(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, float]:
    dof = draw(st.integers(1, 4))
    n = draw(st.integers(2, 5))
    coord = st.floats(-3.0, 3.0)
    waypoints = np.array([[draw(coord) for _ in range(dof)] for _ in range(n)])
    wmax = np.array([draw(st.floats(0.1, 5.0)) for _ in range(dof)])
    rate = draw(st.sampled_from([10.0, 50.0, 125.0, 1000.0]))
    return waypoints, wmax, rate


@given(linear_requests())
def test_random_samples_are_the_commands(request: tuple[np.ndarray, np.ndarray, float]) -> None:
    waypoints, wmax, rate = request
    result = plan_trajectory(
        TrajectorySpec("linear", waypoints, max_velocity=wmax, sample_rate=rate)
    )
    check_motion(result, continuity=0, sample_rate=rate)
    s = sample(result.trajectory, rate, 10**6)
    expected = [commands(waypoints[0], waypoints[1], wmax, rate)]
    for k in range(1, waypoints.shape[0] - 1):
        expected.append(commands(waypoints[k], waypoints[k + 1], wmax, rate)[1:])
    rows = np.concatenate(expected)
    assert s.position.shape == rows.shape
    assert np.allclose(s.position, rows, rtol=0, atol=1e-9)
    assert np.allclose(s.t, np.arange(rows.shape[0]) / rate, rtol=0, atol=1e-12)
    for j in range(waypoints.shape[1]):
        assert peak(result, j, 1) <= wmax[j] * (1 + 1e-9)
    for i, t in enumerate(result.trajectory.breakpoints):
        assert all(
            close(value(result, float(t), j), waypoints[i, j]) for j in range(waypoints.shape[1])
        )
