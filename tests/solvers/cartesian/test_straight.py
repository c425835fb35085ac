"""Straight lines in Cartesian space, checked by independent forward kinematics."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from solvers.cartesian import (
    certify_straight_line,
    default_min_manipulability,
    orientation_deviation,
    plan_straight_line,
)
from solvers.errors import Infeasible, InvalidInput, TooLarge, VerificationFailed
from solvers.kinematics import Pose, Robot, hand_transform, preset, quaternion_to_matrix


def _fk_2r(q: np.ndarray, l1: float = 1.0, l2: float = 1.0) -> np.ndarray:
    """Hand of a planar 2R arm by trigonometry, batched (N, 2)."""
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    return np.stack([l1 * np.cos(q1) + l2 * np.cos(q12), l1 * np.sin(q1) + l2 * np.sin(q12)], 1)


def _distance_to_segment(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    s = np.clip((points - a) @ d / (d @ d), 0, 1)
    return np.linalg.norm(points - (a + s[:, None] * d), axis=1)


def _plan(robot: Robot, start: list[float], goal: Pose, **kw: object):  # type: ignore[no-untyped-def]
    kw.setdefault("min_manipulability", default_min_manipulability(robot))
    return plan_straight_line(robot, np.array(start), goal, **kw)  # type: ignore[arg-type]


def test_course_algorithm_k_segments_on_a_2r() -> None:
    robot = preset("planar_2r")
    start = np.array([0.3, 1.2])
    goal = np.array([1.2, 0.9])
    result = _plan(robot, list(start), Pose(goal), segments=5)
    traj = result.motion.trajectory
    assert traj.segments == 5
    p0 = _fk_2r(start[None])[0]
    # every breakpoint puts the hand on the line at s = k / 5 (trigonometry, not the FK code)
    hands = _fk_2r(traj.evaluate(traj.breakpoints))
    wanted = p0 + np.linspace(0, 1, 6)[:, None] * (goal - p0)
    assert hands == pytest.approx(wanted, abs=1e-12)
    # T_seg = max_i |dq_i| / w_i,max
    vias = traj.evaluate(traj.breakpoints)
    expected = np.max(np.abs(np.diff(vias, axis=0)) / robot.limits.velocity, axis=1)
    assert np.diff(traj.breakpoints) == pytest.approx(expected, rel=1e-12)
    # the slowest joint of every segment runs exactly at its limit
    speeds = np.abs(traj.coefficients[:, :, 1])
    assert np.max(speeds / robot.limits.velocity, axis=1) == pytest.approx(np.ones(5))
    certified, report = certify_straight_line(robot, result)
    assert certified.certificate.ok
    dense = np.linspace(0, traj.duration, 20001)
    measured = _distance_to_segment(_fk_2r(traj.evaluate(dense)), p0, goal)
    assert measured.max() <= report.bound
    assert measured.max() == pytest.approx(report.max_sampled, rel=1e-3)


@pytest.mark.parametrize("timing", ["linear", "cubic", "quintic"])
def test_tolerance_mode_keeps_the_hand_within_tolerance(timing: str) -> None:
    robot = Robot.planar_arm([1.0, 0.8])
    start = np.array([0.2, 1.4])
    goal = np.array([1.4, 0.3])
    result = _plan(robot, list(start), Pose(goal), tolerance=1e-3, timing=timing)
    certified, report = certify_straight_line(robot, result)
    assert certified.certificate.ok
    traj = result.motion.trajectory
    dense = np.linspace(0, traj.duration, 40001)
    p0 = _fk_2r(start[None], 1.0, 0.8)[0]
    measured = _distance_to_segment(_fk_2r(traj.evaluate(dense), 1.0, 0.8), p0, goal)
    assert measured.max() <= 1e-3
    assert measured.max() <= report.bound + 1e-15
    # fewer points would not do: the coarser split of the same line strays further
    coarse = _plan(robot, list(start), Pose(goal), segments=1)
    coarse_traj = coarse.motion.trajectory
    dense = np.linspace(0, coarse_traj.duration, 4001)
    coarse_dev = _distance_to_segment(_fk_2r(coarse_traj.evaluate(dense), 1.0, 0.8), p0, goal)
    assert coarse_dev.max() > 1e-3
    assert result.via_s.size > 2
    if timing != "linear":
        for derivative, bound in ((1, robot.limits.velocity), (2, robot.limits.acceleration)):
            peaks, _ = traj.max_abs(derivative)
            assert np.all(peaks <= bound * (1 + 1e-9))


def test_line_through_the_base_of_a_2r_is_refused_at_the_singularity() -> None:
    robot = preset("planar_2r")
    # hand at (1.2, 0): q2 = acos((1.44 - 2) / 2); the line to (-1.2, 0) passes the base
    q2 = math.acos((1.44 - 2.0) / 2.0)
    start = [-q2 / 2, q2]
    with pytest.raises(Infeasible) as err:
        _plan(robot, start, Pose(np.array([-1.2, 0.0])), segments=4)
    s = err.value.extras["s"]
    assert 0.3 < s < 0.5  # where |sin q2| = |p|/... drops below the margin, before the base
    assert "too close to a singular configuration at s = " in err.value.detail
    point = np.array(err.value.extras["point"])
    assert point == pytest.approx([1.2 - 2.4 * s, 0.0], abs=1e-12)
    # manipulability of a 2R is l1 l2 |sin q2| (closed form) at the reported configuration
    q = np.array(err.value.extras["configuration"])
    assert err.value.extras["manipulability"] == pytest.approx(abs(math.sin(q[1])), abs=1e-12)
    assert err.value.extras["manipulability"] < default_min_manipulability(robot)


def test_line_to_the_workspace_boundary_is_refused() -> None:
    robot = preset("planar_2r")
    # straight out to full stretch: sin q2 -> 0 at the boundary
    with pytest.raises(Infeasible, match="too close to a singular configuration"):
        _plan(robot, [0.0, 1.0], Pose(np.array([2.0, 0.0])), segments=4)
    with pytest.raises(Infeasible) as err:
        _plan(robot, [0.0, 1.0], Pose(np.array([2.5, 0.3])), segments=4)
    assert "2.5" in err.value.detail and "from the base" in err.value.detail


def test_leaving_the_workspace_midway_says_where() -> None:
    # links 1 and 0.5: the annulus 0.5 <= r <= 1.5; this chord dips into the hole
    robot = Robot.planar_arm([1.0, 0.5])
    start_hand = np.array([1.0, 0.6])
    r = float(np.linalg.norm(start_hand))
    q2 = math.acos((r * r - 1.25) / 1.0)
    q1 = math.atan2(0.6, 1.0) - math.atan2(0.5 * math.sin(q2), 1 + 0.5 * math.cos(q2))
    assert _fk_2r(np.array([[q1, q2]]), 1.0, 0.5)[0] == pytest.approx(start_hand, abs=1e-12)
    with pytest.raises(Infeasible) as err:
        _plan(robot, [q1, q2], Pose(np.array([-1.0, 0.3])), segments=4)
    s = err.value.extras["s"]
    assert 0.3 < s < 0.7
    assert f"at s = {s:.4g} along the line" in err.value.detail
    assert np.array(err.value.extras["point"]) == pytest.approx(
        start_hand + s * (np.array([-1.0, 0.3]) - start_hand), abs=1e-12
    )


def test_planar_3r_orientation_follows_the_angle() -> None:
    robot = preset("planar_3r")
    start = np.array([0.3, 1.2, -0.5])
    result = _plan(robot, list(start), Pose(np.array([1.2, 0.9]), 0.5), segments=8)
    certified, _ = certify_straight_line(robot, result)
    assert certified.certificate.ok
    traj = result.motion.trajectory
    phi = traj.evaluate(traj.breakpoints).sum(axis=1)
    assert phi == pytest.approx(1.0 + np.linspace(0, 1, 9) * (0.5 - 1.0), abs=1e-12)
    # between via points: the angle against the line's angle at the nearest line point
    worst, _ = orientation_deviation(robot, result.line, traj.breakpoints, traj.coefficients)
    times = np.linspace(0, traj.duration, 20001)
    q = traj.evaluate(times)
    hand = np.stack(
        [
            np.cos(q[:, 0]) + np.cos(q[:, :2].sum(1)) + 0.5 * np.cos(q.sum(1)),
            np.sin(q[:, 0]) + np.sin(q[:, :2].sum(1)) + 0.5 * np.sin(q.sum(1)),
        ],
        1,
    )
    p0, p1 = result.line.start.position, result.line.goal.position
    s = np.clip((hand - p0) @ (p1 - p0) / ((p1 - p0) @ (p1 - p0)), 0, 1)
    dense = np.max(np.abs(q.sum(1) - (1.0 - 0.5 * s)))
    assert worst == pytest.approx(dense, rel=1e-2)
    assert 0 < worst < 0.05


def test_six_axis_line_with_slerp_orientation() -> None:
    robot = preset("puma560")
    start = np.array([0.0, math.pi / 4, -math.pi / 2, 0.0, math.pi / 4, 0.0])
    p0 = hand_transform(robot, start)
    goal_q = np.array([0.9659258262890683, 0.0, 0.25881904510252074, 0.0])
    goal = Pose(p0[:3, 3] + np.array([-0.1, 0.2, 0.1]), quaternion_to_matrix(goal_q))
    result = _plan(robot, list(start), goal, tolerance=5e-4, timing="cubic")
    certified, report = certify_straight_line(robot, result)
    assert certified.certificate.ok and report.bound <= 5e-4
    traj = result.motion.trajectory
    end = hand_transform(robot, traj.evaluate([traj.end_time])[0])
    assert end[:3, 3] == pytest.approx(goal.position, abs=1e-9)
    assert end[:3, :3] == pytest.approx(goal.orientation, abs=1e-9)
    dense = np.linspace(0, traj.duration, 3001)
    hands = hand_transform(robot, traj.evaluate(dense))[:, :3, 3]
    assert _distance_to_segment(hands, p0[:3, 3], goal.position).max() <= 5e-4


def test_tampered_answer_fails_its_certificate() -> None:
    robot = preset("planar_2r")
    result = _plan(robot, [0.3, 1.2], Pose(np.array([1.2, 0.9])), segments=3)
    coefficients = result.motion.trajectory.coefficients.copy()
    coefficients[1, 0, 0] += 1e-6  # the second via point moves off the line
    traj = replace(result.motion.trajectory, coefficients=coefficients)
    broken = replace(result, motion=replace(result.motion, trajectory=traj))
    with pytest.raises(VerificationFailed):
        certify_straight_line(robot, broken)
    certified, _ = certify_straight_line(robot, broken, strict=False)
    failed = {(c.kind, c.quantity) for c in certified.certificate.failures()}
    assert ("via", "hand_position") in failed


def test_bad_requests() -> None:
    robot = preset("planar_2r")
    with pytest.raises(InvalidInput, match="either segments or tolerance"):
        _plan(robot, [0.3, 1.2], Pose(np.array([1.2, 0.9])), segments=3, tolerance=1e-3)
    with pytest.raises(InvalidInput, match="goal equals the start pose"):
        _plan(robot, [0.0, 1.0], Pose(_fk_2r(np.array([[0.0, 1.0]]))[0]), segments=3)
    with pytest.raises(Infeasible, match=r"start\[1\] = 4 is outside joint 1's position limits"):
        _plan(robot, [0.0, 4.0], Pose(np.array([1.2, 0.9])), segments=3)
    with pytest.raises(TooLarge, match="max_points"):
        _plan(robot, [0.3, 1.2], Pose(np.array([1.2, -0.9])), tolerance=1e-7, max_points=8)


@pytest.mark.parametrize("name", ["puma560", "ur5e"])
def test_random_six_axis_lines_are_certified_or_refused(name: str) -> None:
    robot = preset(name)
    rng = np.random.default_rng(5)
    answered = 0
    for _ in range(6):
        start = rng.uniform(
            np.maximum(robot.limits.lower, -1.5), np.minimum(robot.limits.upper, 1.5)
        )
        p0 = hand_transform(robot, start)[:3, 3]
        goal = Pose(p0 + rng.uniform(-0.15, 0.15, 3))
        try:
            result = _plan(robot, list(start), goal, tolerance=2e-4)
        except Infeasible as exc:
            assert "at s = " in exc.detail or "goal" in exc.detail
            continue
        certified, report = certify_straight_line(robot, result)
        assert certified.certificate.ok
        traj = result.motion.trajectory
        dense = np.linspace(0, traj.duration, 4001)
        hands = hand_transform(robot, traj.evaluate(dense))
        assert _distance_to_segment(hands[:, :3, 3], p0, goal.position).max() <= report.bound
        # the orientation is held at the start's
        start_rotation = hand_transform(robot, start)[:3, :3]
        ends = hand_transform(robot, traj.evaluate(traj.breakpoints))[:, :3, :3]
        assert np.max(np.abs(ends - start_rotation)) < 1e-9
        answered += 1
    assert answered >= 3


def test_linear_timing_at_a_sample_rate_uses_whole_command_periods() -> None:
    robot = preset("planar_2r")
    result = _plan(robot, [0.3, 1.2], Pose(np.array([1.2, 0.9])), segments=5, sample_rate=50.0)
    traj = result.motion.trajectory
    steps = np.diff(traj.breakpoints) * 50.0
    assert steps == pytest.approx(np.round(steps), abs=1e-9)
    vias = traj.evaluate(traj.breakpoints)
    t_seg = np.max(np.abs(np.diff(vias, axis=0)) / robot.limits.velocity, axis=1)
    assert np.round(steps) == pytest.approx(np.maximum(1, np.ceil(t_seg * 50.0 - 1e-9)))
    certified, _ = certify_straight_line(robot, result)
    assert certified.certificate.ok
