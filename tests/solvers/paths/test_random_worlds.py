"""Random worlds for grid and quadtree: a verified, independently clear path or a clean refusal."""

from __future__ import annotations

import itertools
import math

import numpy as np
import shapely
from hypothesis import event, given, settings
from hypothesis import strategies as st

from solvers.errors import GoalInCollision, NoPath, StartInCollision
from solvers.paths import (
    Obstacle,
    PathProblem,
    Robot,
    World,
    box_obstacle,
    circle_obstacle,
    plan_path,
    polygon_obstacle,
)
from tests.solvers.paths.grid_oracles import assert_turning_path_clear

ROBOTS = [
    Robot("point"),
    Robot("circle", radius=0.3),
    Robot("rod", length=1.0, heading=0.4),
    Robot("rectangle", length=0.8, width=0.3, heading=-0.9),
]


@st.composite
def worlds(draw: st.DrawFn) -> World:
    rng = np.random.default_rng(draw(st.integers(0, 2**31 - 1)))
    obstacles: list[Obstacle] = []
    for index in range(draw(st.integers(0, 5))):
        kind = draw(st.sampled_from(["polygon", "circle", "box"]))
        centre = rng.uniform(1.0, 9.0, 2)
        if kind == "circle":
            obstacles.append(circle_obstacle(centre, float(rng.uniform(0.2, 1.2)), index))
        elif kind == "box":
            size = rng.uniform(0.2, 2.0, 2)
            obstacles.append(box_obstacle(centre, size, float(rng.uniform(-3, 3)), index))
        else:
            # star-shaped about its centre (angles in order, gaps < pi): simple, rarely convex
            angles = np.linspace(0, 2 * math.pi, 7, endpoint=False) + rng.uniform(0, 0.4, 7)
            radii = rng.uniform(0.3, 1.5, 7)
            ring = centre + np.column_stack([np.cos(angles), np.sin(angles)]) * radii[:, None]
            obstacles.append(polygon_obstacle(ring, index))
    return World.build((0.0, 0.0, 10.0, 10.0), obstacles)


def _independent_gap(world: World, robot: Robot, path: np.ndarray) -> float:
    """Smallest gap along the path from the real robot, sampled every 1 mm, to exact obstacles."""
    gaps = []
    walls = shapely.box(*world.bounds).exterior
    for a, b in itertools.pairwise(path):
        steps = max(2, math.ceil(float(np.hypot(*(b - a)[:2])) / 1e-3))
        for s in np.linspace(0.0, 1.0, steps):
            q = a + s * (b - a)
            body = robot.footprint(float(q[0]), float(q[1]))
            if robot.shape == "circle":
                body = body.buffer(robot.radius, quad_segs=64)
            parts = [body.distance(walls)]
            for o in world.obstacles:
                if o.kind == "circle":
                    assert o.center is not None and o.radius is not None
                    parts.append(body.distance(shapely.Point(o.center)) - o.radius)
                else:
                    parts.append(-1.0 if body.intersects(o.region) else body.distance(o.region))
            gaps.append(min(parts))
    return min(gaps)


@settings(max_examples=25, deadline=None)
@given(
    worlds(),
    st.sampled_from(range(len(ROBOTS))),
    st.sampled_from(["grid", "quadtree"]),
    st.floats(0.0, 0.2),
    st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)),
    st.tuples(st.floats(0.5, 9.5), st.floats(0.5, 9.5)),
)
def test_random_world_gives_a_clear_path_or_a_clean_refusal(
    world: World,
    robot_index: int,
    method: str,
    clearance: float,
    start: tuple[float, float],
    goal: tuple[float, float],
) -> None:
    robot = ROBOTS[robot_index]
    problem = PathProblem(
        method, world, robot, np.array(start), np.array(goal), resolution=0.2, clearance=clearance
    )
    try:
        result = plan_path(problem)
    except (NoPath, StartInCollision, GoalInCollision) as refusal:
        event(type(refusal).__name__)
        return
    event("path")
    assert result.certificate.ok
    assert np.array_equal(result.path[0], problem.start)
    assert np.array_equal(result.path[-1], problem.goal)
    # sampled, so allow what a point between two samples 1 mm apart can hide
    assert _independent_gap(world, robot, result.path) >= clearance - 1e-3


@settings(max_examples=8, deadline=None)
@given(
    worlds(),
    st.tuples(st.floats(0.8, 9.2), st.floats(0.8, 9.2), st.floats(-3.0, 3.0)),
    st.tuples(st.floats(0.8, 9.2), st.floats(0.8, 9.2), st.floats(-3.0, 3.0)),
)
def test_random_world_turning_rod(
    world: World, start: tuple[float, float, float], goal: tuple[float, float, float]
) -> None:
    rod = Robot("rod", length=1.2, turns=True)
    problem = PathProblem(
        "grid", world, rod, np.array(start), np.array(goal), resolution=0.25, theta_slices=12
    )
    try:
        result = plan_path(problem)
    except (NoPath, StartInCollision, GoalInCollision) as refusal:
        event(type(refusal).__name__)
        return
    event("path")
    assert result.certificate.ok
    assert_turning_path_clear(result.path, rod, world)
