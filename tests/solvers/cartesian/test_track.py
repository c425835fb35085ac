"""Conveyor tracking: the meeting condition and the tracking checked by independent FK."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from solvers.cartesian import (
    ConveyorPart,
    certify_track,
    default_min_manipulability,
    plan_track,
)
from solvers.cartesian._track import TrackPlanner, TrackResult, _feasible
from solvers.cartesian.retrack import retrack
from solvers.errors import Infeasible, SolverTimeout
from solvers.kinematics import Pose, Robot, Task, hand_transform, preset


def _fk_2r(q: np.ndarray) -> np.ndarray:
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    return np.stack([np.cos(q1) + np.cos(q12), np.sin(q1) + np.sin(q12)], 1)


def test_planar_2r_meets_the_part_and_follows_it() -> None:
    robot = preset("planar_2r")
    start = np.array([0.0, 1.5])
    part = ConveyorPart(np.array([1.5, -0.8]), np.array([0.0, 0.1]))
    threshold = default_min_manipulability(robot)
    result = plan_track(robot, start, part, tracking_time=2.0, min_manipulability=threshold)
    certified, report = certify_track(robot, result)
    assert certified.certificate.ok
    traj = result.motion.trajectory
    t_meet = result.meeting_time
    assert traj.start_time == 0.0
    assert traj.end_time == pytest.approx(t_meet + 2.0, abs=1e-12)
    # at rest at t = 0 in the start configuration
    assert traj.evaluate([0.0])[0] == pytest.approx(start, abs=1e-12)
    assert traj.evaluate([0.0], 1)[0] == pytest.approx([0, 0], abs=1e-12)
    # meeting: hand position by trigonometry, hand velocity by a central difference of it
    hand = _fk_2r(traj.evaluate([t_meet]))[0]
    assert hand == pytest.approx(part.position + t_meet * part.velocity, abs=1e-9)
    h = 1e-6
    after = _fk_2r(traj.evaluate([t_meet + h, t_meet + 2 * h]))
    forward = (-3 * hand + 4 * after[0] - after[1]) / (2 * h)
    assert forward == pytest.approx(part.velocity, abs=1e-6)
    # following: dense trigonometric FK against the part's position
    dense = np.linspace(t_meet, t_meet + 2.0, 4001)
    gap = np.linalg.norm(
        _fk_2r(traj.evaluate(dense)) - (part.position + dense[:, None] * part.velocity), axis=1
    )
    assert gap.max() <= report.bound <= 1e-4
    # limits, by sampling (the certificate does it exactly)
    every = np.linspace(0.0, traj.end_time, 20001)
    assert np.all(np.abs(traj.evaluate(every, 1)) <= robot.limits.velocity * (1 + 1e-9))
    assert np.all(np.abs(traj.evaluate(every, 2)) <= robot.limits.acceleration * (1 + 1e-9))


def test_meeting_time_is_the_earliest_feasible() -> None:
    robot = preset("planar_2r")
    start = np.array([0.0, 1.5])
    part = ConveyorPart(np.array([1.5, -0.8]), np.array([0.0, 0.1]))
    threshold = default_min_manipulability(robot)
    result = plan_track(robot, start, part, tracking_time=2.0, min_manipulability=threshold)
    planner = TrackPlanner(robot, start, part, Task.POSITION, 2.0, 0.05, threshold)
    knots = result.knot_times.size - 1
    assert _feasible(planner, result.meeting_time, knots)[0] is not None
    for earlier in (result.meeting_time - 1e-4, result.meeting_time * 0.9, result.meeting_time / 2):
        candidate, why = _feasible(planner, earlier, knots)
        assert candidate is None and why


def test_six_axis_meeting_pose_and_velocity() -> None:
    robot = preset("ur5e")
    start = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    here = Pose.of(robot, start)
    part = ConveyorPart(here.position + np.array([0.1, -0.2, -0.1]), np.array([0.0, 0.1, 0.0]))
    result = plan_track(
        robot, start, part, tracking_time=1.0, min_manipulability=default_min_manipulability(robot)
    )
    certified, _ = certify_track(robot, result)
    assert certified.certificate.ok
    traj = result.motion.trajectory
    t = result.meeting_time
    meet = hand_transform(robot, traj.evaluate([t])[0])
    assert meet[:3, 3] == pytest.approx(part.position + t * part.velocity, abs=1e-9)
    assert meet[:3, :3] == pytest.approx(here.orientation, abs=1e-9)  # orientation held
    h = 1e-6
    ahead = hand_transform(robot, traj.evaluate([t + h])[0])
    assert (ahead[:3, 3] - meet[:3, 3]) / h == pytest.approx(part.velocity, abs=1e-5)


@pytest.mark.parametrize(
    ("position", "velocity", "options", "error", "text"),
    [
        (
            [3.0, -0.8],
            [0.0, 0.1],
            {"max_meeting_time": 5.0},
            Infeasible,
            "up to max_meeting_time = 5 s",
        ),
        ([2.5, 0.0], [1.0, 0.0], {}, Infeasible, "leaves the arm's reach for good"),
        ([1.5, -0.8], [0.0, 0.1], {"time_budget": 0.0}, SolverTimeout, "used its budget of 0 s"),
    ],
)
def test_refusals(
    position: list[float],
    velocity: list[float],
    options: dict[str, float],
    error: type[Exception],
    text: str,
) -> None:
    part = ConveyorPart(np.array(position), np.array(velocity))
    with pytest.raises(error, match=re.escape(text)):
        plan_track(
            preset("planar_2r"),
            np.array([0.0, 1.5]),
            part,
            tracking_time=1.0,
            min_manipulability=0.04,
            **options,
        )


def _planar_track() -> tuple[Robot, TrackResult]:
    robot = preset("planar_2r")
    part = ConveyorPart(np.array([1.5, -0.8]), np.array([0.0, 0.1]))
    threshold = default_min_manipulability(robot)
    result = plan_track(
        robot, np.array([0.0, 1.5]), part, tracking_time=2.0, min_manipulability=threshold
    )
    return robot, result


def test_every_tracking_line_states_its_tolerance_scale_and_error() -> None:
    """The meeting, knot and tracking lines: ok is exactly residual <= tolerance."""
    robot, result = _planar_track()
    certified, report = certify_track(robot, result)
    lines = {c.quantity: c for c in certified.certificate.checks}
    for quantity in ("hand_position", "hand_velocity", "tracking_distance"):
        line = lines[quantity]
        assert line.tolerance is not None and line.scale is not None, quantity
        assert line.ok == (line.residual <= line.tolerance), quantity
    speed = lines["hand_velocity"]
    part_speed = float(np.linalg.norm(result.part.velocity))
    assert speed.scale == max(1.0, part_speed)
    assert speed.tolerance == pytest.approx(1e-9 * speed.scale, rel=1e-15)
    distance = lines["tracking_distance"]
    assert distance.tolerance == 0.0 and distance.scale == result.tracking_tolerance
    # the exact largest distance lies in [measured, proven bound]: error is their gap
    assert distance.error == pytest.approx(report.bound - report.max_sampled, abs=0.0)
    assert 0.0 <= distance.error <= distance.actual


def test_a_failing_knot_line_fails_its_own_tolerance() -> None:
    """Knots off the part: the line shown is a failing knot, its residual above its tolerance."""
    robot, result = _planar_track()
    far = replace(result.part, position=result.part.position + np.array([1e-3, 0.0]))
    certified, _ = certify_track(robot, replace(result, part=far), strict=False)
    checks = certified.certificate.checks
    knots = [c for c in checks if c.kind == "via" and "knots" in (c.note or "")]
    assert knots and not knots[0].ok
    assert knots[0].residual > knots[0].tolerance


def test_a_retargeted_track_starts_in_the_old_state_and_certifies() -> None:
    """retrack: the same planner from the old motion's state at ``at``; continuity across it."""
    robot, result = _planar_track()
    old = result.motion.trajectory
    at = 1.0
    seen = ConveyorPart(np.array([1.4, -0.6]), np.array([0.0, 0.12]))
    new, whole = retrack(
        robot,
        old,
        at,
        seen,
        tracking_time=1.0,
        min_manipulability=default_min_manipulability(robot),
    )
    certified, _ = certify_track(robot, new)
    assert certified.certificate.ok
    assert new.meeting_time > at
    traj = new.motion.trajectory
    assert traj.start_time == at
    for order in (0, 1, 2):  # the new motion leaves the old one's exact state at `at`
        want = old.evaluate([at], order)[0]
        assert traj.evaluate([at], order)[0] == pytest.approx(want, abs=1e-12)
    hand = _fk_2r(traj.evaluate([new.meeting_time]))[0]
    assert hand == pytest.approx(seen.position + new.meeting_time * seen.velocity, abs=1e-9)
    assert whole.evaluate([0.5])[0] == pytest.approx(old.evaluate([0.5])[0], abs=0.0)
