"""The certificate: exact ends, honest clearance, and no false ok."""

from __future__ import annotations

import numpy as np
import pytest

from solvers.errors import VerificationFailed
from solvers.paths import (
    PathProblem,
    PlannedPath,
    Robot,
    World,
    box_obstacle,
    plan_path,
    register_method,
    verify_path,
)

WORLD = World.build((0.0, 0.0, 10.0, 10.0), [box_obstacle((5.0, 5.0), (2.0, 2.0), 0.0, 0)])
START, GOAL = np.array([1.0, 5.0]), np.array([9.0, 5.0])


@register_method("test_straight_line")
def _straight(problem: PathProblem, cspace: object, budget: object) -> PlannedPath:
    return PlannedPath(np.array([problem.start, problem.goal]), "straight line", "none")


@register_method("test_wrong_end")
def _wrong_end(problem: PathProblem, cspace: object, budget: object) -> PlannedPath:
    return PlannedPath(
        np.array([problem.start, [1.0, 9.0], problem.goal + 1e-12]), "off by 1e-12", "none"
    )


def test_straight_line_through_a_box_fails() -> None:
    cert = verify_path(np.array([START, GOAL]), WORLD, Robot("point"), 0.0, START, GOAL)
    assert not cert.ok and cert.min_clearance <= 0.0
    failed = [c for c in cert.checks if not c.ok]
    assert {c.quantity for c in failed} == {"distance", "distance (fcl)"}


def test_a_detour_passes_with_the_exact_clearance() -> None:
    start, goal = np.array([2.0, 5.0]), np.array([8.0, 5.0])
    path = np.array([start, [2.0, 8.0], [8.0, 8.0], goal])
    cert = verify_path(path, WORLD, Robot("circle", radius=0.5), 1.0, start, goal)
    assert cert.ok
    assert cert.min_clearance == pytest.approx(1.5)  # 2 from the box and the walls, minus 0.5
    assert cert.length == pytest.approx(3 + 6 + 3)
    tight = verify_path(path, WORLD, Robot("circle", radius=0.5), 1.5 + 1e-6, start, goal)
    assert not tight.ok


def test_rotating_rod_lower_bound_is_below_the_sampled_truth() -> None:
    world = World.build((0.0, 0.0, 10.0, 10.0), [box_obstacle((5.0, 7.0), (2.0, 1.0), 0.0, 0)])
    rod = Robot("rod", length=4.0, turns=True)
    path = np.array([[5.0, 4.0, 0.0], [5.0, 4.0, np.pi / 2]])  # turns up towards the box
    cert = verify_path(path, world, rod, 0.0, path[0], path[-1])
    # at theta = pi/2 the rod's tip is at y = 6: 0.5 below the box
    assert cert.ok and 0.5 - 1e-3 <= cert.min_clearance <= 0.5


def test_dispatcher_refuses_a_colliding_path_unless_not_strict() -> None:
    problem = PathProblem("test_straight_line", WORLD, Robot("point"), START, GOAL)
    with pytest.raises(VerificationFailed) as err:
        plan_path(problem)
    assert "clearance" in err.value.detail and err.value.extras["failed_checks"]
    loose = plan_path(
        PathProblem("test_straight_line", WORLD, Robot("point"), START, GOAL, strict=False)
    )
    assert loose.certificate.ok is False


def test_an_end_off_by_a_hair_fails_the_boundary_check() -> None:
    loose = plan_path(
        PathProblem("test_wrong_end", WORLD, Robot("point"), START, GOAL, strict=False)
    )
    boundary = [c for c in loose.certificate.checks if c.kind == "boundary" and not c.ok]
    assert boundary and all(c.residual == pytest.approx(1e-12, rel=0.5) for c in boundary)
