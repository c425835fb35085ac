"""PTP: trapezoids from the limits, synchronised or not, stopping at each waypoint."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import InvalidInput, TooLarge
from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory
from solvers.trajectory._blends import MAX_PIECES
from solvers.trajectory.ptp import ptp
from tests.solvers.trajectory._motion_checks import check_motion, close, peak, value


def own_time(dq: float, vmax: float, amax: float) -> float:
    d = abs(dq)
    return 2.0 * math.sqrt(d / amax) if d * amax <= vmax**2 else d / vmax + vmax / amax


def test_two_joints_sync_time_slowest_sets_the_time() -> None:
    waypoints = np.array([[0.0, 0.0], [2.0, -0.5]])
    result = ptp(waypoints, np.array([1.0, 1.0]), np.array([1.0, 4.0]), "time")
    check_motion(result, continuity=1)
    assert result.trajectory.duration == pytest.approx(3.0)  # joint 0: 2 / 1 + 1 / 1
    assert peak(result, 1, 2) == pytest.approx(4.0)  # stretched with its own acceleration limit
    assert peak(result, 1, 1) < 1.0


def test_sync_none_each_joint_arrives_at_its_own_time_and_holds() -> None:
    waypoints = np.array([[0.0, 0.0], [2.0, -0.5]])
    result = ptp(waypoints, np.array([1.0, 1.0]), np.array([1.0, 4.0]), "none")
    check_motion(result, continuity=1)
    arrival = own_time(-0.5, 1.0, 4.0)
    assert arrival == pytest.approx(0.5 / 1.0 + 1.0 / 4.0)  # a trapezoid: 0.5 * 4 > 1^2
    for t in (arrival, 2.0, 3.0):
        assert value(result, t, 1) == pytest.approx(-0.5, abs=1e-12)
    assert value(result, 0.5 * arrival, 1) == pytest.approx(-0.25, abs=1e-12)


def test_waypoints_are_consecutive_stops() -> None:
    waypoints = np.array([[0.0], [1.0], [1.0], [-1.0]])
    result = ptp(waypoints, np.array([2.0]), np.array([2.0]))
    check_motion(result, continuity=1)
    t1 = own_time(1.0, 2.0, 2.0)
    assert value(result, t1, 0) == pytest.approx(1.0)
    assert value(result, t1, 0, 1) == pytest.approx(0.0, abs=1e-12)
    assert result.trajectory.duration == pytest.approx(t1 + own_time(2.0, 2.0, 2.0))
    assert any("takes no time" in note for note in result.notes)


def test_limits_are_required_and_times_refused() -> None:
    spec = TrajectorySpec("ptp", np.array([[0.0], [1.0]]), max_velocity=np.array([1.0]))
    with pytest.raises(InvalidInput) as info:
        plan_trajectory(spec)
    assert info.value.loc == ("limits", "acceleration")
    spec = TrajectorySpec(
        "ptp",
        np.array([[0.0], [1.0]]),
        times=np.array([0.0, 1.0]),
        max_velocity=np.array([1.0]),
        max_acceleration=np.array([1.0]),
    )
    with pytest.raises(InvalidInput, match="sets its own times"):
        plan_trajectory(spec)


def test_no_motion_at_all_is_refused() -> None:
    with pytest.raises(InvalidInput, match="no motion"):
        ptp(np.array([[1.0, 2.0], [1.0, 2.0]]), np.ones(2), np.ones(2))


@st.composite
def ptp_requests(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    dof = draw(st.integers(1, 5))
    n = draw(st.integers(2, 4))
    coord = st.floats(-5.0, 5.0)
    waypoints = np.array([[draw(coord) for _ in range(dof)] for _ in range(n)])
    waypoints[1, 0] = waypoints[0, 0] + draw(st.sampled_from([-2.0, 0.3, 1e-4]))
    vmax = np.array([draw(st.floats(0.05, 10.0)) for _ in range(dof)])
    amax = np.array([draw(st.floats(0.05, 50.0)) for _ in range(dof)])
    return waypoints, vmax, amax, draw(st.sampled_from(["time", "none"]))


@given(ptp_requests())
def test_random_ptp_holds_limits_and_stops(request: tuple[np.ndarray, ...]) -> None:
    waypoints, vmax, amax, sync = request
    result = plan_trajectory(
        TrajectorySpec("ptp", waypoints, max_velocity=vmax, max_acceleration=amax, sync=str(sync))
    )
    check_motion(result, continuity=1, sample_rate=11.0)
    n, dof = waypoints.shape
    t = 0.0
    for k in range(n - 1):
        segment = max(
            own_time(float(waypoints[k + 1, j] - waypoints[k, j]), vmax[j], amax[j])
            for j in range(dof)
        )
        t += segment
        for j in range(dof):
            assert close(value(result, t, j), float(waypoints[k + 1, j]))
            assert abs(value(result, t, j, 1)) <= 1e-9 * max(1.0, vmax[j])
    assert result.trajectory.duration == pytest.approx(t, rel=1e-12)
    for j in range(dof):
        assert peak(result, j, 1) <= vmax[j] * (1 + 1e-9)
        assert peak(result, j, 2) <= amax[j] * (1 + 1e-9)
    checks = certify_motion(result).certificate.checks
    limits = {c.quantity for c in checks if c.kind == "limit"}
    assert limits == {"velocity", "acceleration"}


def test_an_answer_over_the_polynomial_cap_is_refused() -> None:
    rng = np.random.default_rng(7)
    waypoints = rng.uniform(-1.0, 1.0, (120, 16))
    with pytest.raises(TooLarge) as info:
        ptp(waypoints, np.ones(16), 2.0 * np.ones(16))
    assert info.value.extras["limit"] == MAX_PIECES
    assert "segments" in info.value.detail and "16 joints" in info.value.detail


def test_a_short_triangle_late_in_the_motion_keeps_its_acceleration_limit() -> None:
    # joint 1's second move is a velocity triangle of 2 x 7.5e-5 s that starts at t = 9 526 s,
    # where a piece's duration is only known to 1.8e-12 s and there is no cruise to take
    # time from (the class of answers that exceeded their acceleration limit by ~1e-8 in
    # a random sweep; see the kernel's _lower_peaks)
    waypoints = np.array([[0.0, 0.0], [9526.0, 0.0], [9526.0, 1.1e-7]])
    result = ptp(waypoints, np.array([1.0, 23.494927830369967]), np.array([1.0, 19.5591085493163]))
    certificate = certify_motion(result, strict=False).certificate
    assert certificate.ok, certificate.failures()
