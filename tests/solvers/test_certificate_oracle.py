"""Answers re-verified by an independent, exact implementation of docs/certificate.md."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

from service.adapters.motion import verification_model
from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory
from tests.solvers._certificate_oracle import reverify

ARR = np.array


def wire_answer(spec: TrajectorySpec) -> dict[str, Any]:
    """Plan, certify (not strict) and return the answer as the wire shows it."""
    certified = certify_motion(plan_trajectory(spec), strict=False)
    traj = certified.motion.trajectory
    return {
        "breakpoints": traj.breakpoints.tolist(),
        "coefficients": traj.coefficients.tolist(),
        "verification": verification_model(certified.certificate).model_dump(),
    }


W4 = ARR([[0.0, 1.0], [2.0, -1.0], [0.5, 3.0], [1.0, 0.0]])
T4 = ARR([0, 1, 3.0, 4.0])
LIMITS = {"max_velocity": ARR([1.0, 1.0]), "max_acceleration": ARR([2.0, 2.0])}
SPECS = {
    "min_jerk": TrajectorySpec("min_jerk", W4, times=T4),
    "multi_lspb": TrajectorySpec("multi_lspb", W4, times=T4, blend_acceleration=ARR([20.0, 20.0])),
    "linear": TrajectorySpec("linear", W4, times=T4),
    "ptp": TrajectorySpec("ptp", W4[:2], **LIMITS),
    "cubic c2 with jerk limit": TrajectorySpec(
        "cubic", W4, times=T4, via_velocities="continuous_acceleration", max_jerk=ARR([1e3, 1e3])
    ),
    "time_optimal through vias": TrajectorySpec("time_optimal", W4, **LIMITS),
    "cubic": TrajectorySpec(
        "cubic", ARR([[0.0, 1.0], [2.0, -1.0], [0.5, 3.0]]), times=ARR([0, 1, 3.0])
    ),
    "quintic": TrajectorySpec(
        "quintic", ARR([[0.0], [1.0], [1.5], [0.0]]), durations=ARR([1, 1e-6, 1])
    ),
    "cubic fast": TrajectorySpec(
        "cubic", ARR([[0.0], [1.0]]), durations=ARR([1e3]), velocities=ARR([[1e6], [1e6]])
    ),
    "time_optimal": TrajectorySpec(
        "time_optimal",
        ARR([[0.0, -0.5, 1.0], [1.2, 0.4, -0.6]]),
        max_velocity=ARR([1.0, 0.8, 1.2]),
        max_acceleration=ARR([2.0, 1.5, 3.0]),
        max_jerk=ARR([10.0, 8.0, 20.0]),
    ),
    "lspb": TrajectorySpec(
        "lspb", ARR([[0.0], [2.0]]), times=ARR([0.0, 2.0]), blend_acceleration=ARR([2.0])
    ),
}


@pytest.mark.parametrize("name", sorted(SPECS))
def test_answers_re_verify_exactly(name: str) -> None:
    report = reverify(wire_answer(SPECS[name]))
    assert report.checks > 0
    assert not report.problems, report.problems


def test_the_oracle_catches_a_false_number() -> None:
    answer = wire_answer(SPECS["cubic"])
    tampered = copy.deepcopy(answer)
    line = next(c for c in tampered["verification"]["checks"] if c["kind"] == "boundary")
    line["actual"] += 1e-6
    assert reverify(tampered).problems
    broken = copy.deepcopy(answer)
    broken["coefficients"][0][0][0] += 1e-3  # the start position moves: an ok line is false
    assert any("ok but" in p for p in reverify(broken).problems)
