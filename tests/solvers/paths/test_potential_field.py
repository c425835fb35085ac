"""The potential field: reaches the goal in open maps, escapes or reports local minima, bounded."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.errors import InvalidInput, NoPath
from solvers.paths import (
    PathProblem,
    Robot,
    box_obstacle,
    plan_path,
)
from solvers.paths.methods.potential_field import FieldSettings, PotentialField
from tests.solvers.paths._independent import ROOM, assert_path_clear, make_problem

# a U opening to the left, the goal behind its bottom
U_TRAP = [
    box_obstacle((6.0, 5.0), (0.3, 4.0), 0.0, 0),
    box_obstacle((4.85, 6.85), (2.0, 0.3), 0.0, 1),
    box_obstacle((4.85, 3.15), (2.0, 0.3), 0.0, 2),
]
# the same U closed on the left: no way out
CLOSED = [*U_TRAP, box_obstacle((3.7, 5.0), (0.3, 4.0), 0.0, 3)]


def _problem(
    obstacles: list, robot: Robot, start: list[float], goal: list[float], **settings: object
) -> PathProblem:
    return make_problem("potential_field", obstacles, robot, start, goal, **settings)


@given(
    start=st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)),
    goal=st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)),
)
@settings(max_examples=15)
def test_reaches_the_goal_in_an_open_map(
    start: tuple[float, float], goal: tuple[float, float]
) -> None:
    robot = Robot("circle", radius=0.2)
    problem = _problem([], robot, list(start), list(goal), clearance=0.05)
    result = plan_path(problem)
    assert_path_clear(result.path, problem.world, robot, 0.05, problem.start, problem.goal)
    # nothing in the way: the shortened path is the straight piece
    assert result.length == pytest.approx(math.dist(start, goal), abs=1e-9)


@pytest.mark.parametrize(
    ("robot", "start", "goal"),
    [
        (Robot("point"), [1, 1], [9, 9]),
        (Robot("circle", radius=0.3), [1, 1], [9, 9]),
        (Robot("rectangle", length=0.5, width=0.2), [1, 9], [9, 1]),
        (Robot("rod", length=0.6, turns=True), [1, 1, 0.0], [9, 9, 1.0]),
    ],
)
def test_room_paths_are_clear(robot: Robot, start: list[float], goal: list[float]) -> None:
    problem = _problem(ROOM, robot, start, goal, clearance=0.05, options={"simplify": False})
    result = plan_path(problem)
    assert result.certificate.ok
    assert_path_clear(result.path, problem.world, robot, 0.05, problem.start, problem.goal)
    assert len(result.path) > 10  # the raw descent, step by step


def test_u_trap_is_escaped_by_wall_following() -> None:
    robot = Robot("circle", radius=0.2)
    problem = _problem(U_TRAP, robot, [4.5, 5.0], [9.0, 5.0], clearance=0.05, debug=True)
    result = plan_path(problem)
    assert_path_clear(result.path, problem.world, robot, 0.05, problem.start, problem.goal)
    debug = result.planned.debug
    assert debug is not None and len(debug["escapes"]) >= 1
    # it had to leave the U by its opening on the left
    assert min(p[0] for p in debug["raw_path"]) < 3.85


def test_local_minimum_without_escapes_is_a_clean_no_path_with_its_location() -> None:
    robot = Robot("circle", radius=0.2)
    problem = _problem(
        U_TRAP, robot, [4.5, 5.0], [9.0, 5.0], clearance=0.05, options={"escape_tries": 0}
    )
    with pytest.raises(NoPath) as info:
        plan_path(problem)
    stuck = info.value.extras["stuck_at"]
    # at the bottom of the U, facing the goal behind it
    assert isinstance(stuck, list) and 4.5 < stuck[0] < 5.85 and 4.0 < stuck[1] < 6.0
    assert "got stuck at" in info.value.detail and "escape_tries = 0" in info.value.detail
    assert info.value.extras["escapes"] == []


def test_closed_trap_fails_fast() -> None:
    robot = Robot("circle", radius=0.2)
    problem = _problem(CLOSED, robot, [4.5, 5.0], [9.0, 5.0], clearance=0.05)
    with pytest.raises(NoPath) as info:
        plan_path(problem)
    assert "disconnected" in info.value.detail
    assert "stuck_at" not in info.value.extras


def test_iterations_are_bounded() -> None:
    problem = _problem([], Robot("point"), [0.5, 0.5], [9.5, 9.5], options={"max_iterations": 5})
    with pytest.raises(NoPath) as info:
        plan_path(problem)
    assert "max_iterations = 5" in info.value.detail
    assert info.value.extras["iterations"] == 5


def test_options_are_checked() -> None:
    for options, loc in [
        ({"influence": -1.0}, ("options", "influence")),
        ({"max_iterations": 2.5}, ("options", "max_iterations")),
        ({"simplify": 1}, ("options", "simplify")),
        ({"wobble": 1}, ("options", "wobble")),
        ({"max_step": True}, ("options", "max_step")),
    ]:
        with pytest.raises(InvalidInput) as info:
            plan_path(_problem([], Robot("point"), [1, 1], [9, 9], options=options))
        assert info.value.loc == loc


def test_repulsion_points_away_from_the_obstacle() -> None:
    problem = _problem(
        [box_obstacle((5, 5), (2, 2), 0.0, 0)], Robot("point"), [6.5, 5.0], [6.5, 5.0]
    )
    field = PotentialField(
        problem.world,
        problem.robot,
        0.0,
        np.array([6.5, 5.0]),
        FieldSettings.from_problem(problem),
        False,
    )
    force, gap, normal = field.force(np.array([6.5, 5.0]))
    assert gap == pytest.approx(0.5, abs=1e-6)  # to the box's right face
    assert normal == pytest.approx([1.0, 0.0], abs=1e-4)
    assert force[0] > 0.0 and abs(force[1]) < 1e-6 * abs(force[0])
