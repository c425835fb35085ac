"""The quadtree method: an exact decomposition, a connected free graph and clear paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import InvalidInput, NoPath
from solvers.paths import (
    ConfigurationSpace,
    PathProblem,
    Robot,
    World,
    box_obstacle,
    circle_obstacle,
    plan_path,
)
from solvers.paths.methods.quadtree import build_quadtree
from solvers.paths.raster import FREE, FULL
from tests.solvers.paths.worlds import polyline_gap, room


def test_leaves_tile_the_bounds_and_are_classified_exactly() -> None:
    world = room()
    robot = Robot("circle", radius=0.2)
    cspace = ConfigurationSpace(world, robot, 0.05)
    problem = PathProblem("quadtree", world, robot, np.zeros(2), np.zeros(2), resolution=0.25)
    tree = build_quadtree(problem, cspace)
    rows, cols = tree.shape
    assert (
        int(
            np.sum(
                np.minimum(tree.sizes, rows - tree.rows0)
                * np.minimum(tree.sizes, cols - tree.cols0)
            )
        )
        == rows * cols
    )
    region = cspace.obstacle_union
    for i, j, size, state in zip(tree.rows0, tree.cols0, tree.sizes, tree.states, strict=True):
        square = shapely.box(j * 0.25, i * 0.25, (j + size) * 0.25, (i + size) * 0.25)
        overlap = square.intersection(region).area
        if state == FREE:
            assert overlap == pytest.approx(0.0, abs=1e-12)
        elif state == FULL:
            assert overlap == pytest.approx(square.area)
        else:
            assert size == 1
    assert int(tree.sizes.max()) > 1  # it did merge open space into big cells
    # each graph edge joins two free leaves through a point on both of their boundaries
    for (a, b), m in zip(tree.edges, tree.midpoints, strict=True):
        assert tree.free[a] and tree.free[b]
        for leaf in (a, b):
            i, j, s = tree.rows0[leaf], tree.cols0[leaf], tree.sizes[leaf]
            cell = shapely.box(j * 0.25, i * 0.25, (j + s) * 0.25, (i + s) * 0.25)
            assert cell.boundary.distance(shapely.Point(m)) < 1e-12


@pytest.mark.parametrize("resolution", [0.5, 0.2, 0.08])
def test_room_paths_are_clear(resolution: float) -> None:
    world = room()
    start, goal = np.array([1.0, 1.0]), np.array([9.0, 9.0])
    result = plan_path(
        PathProblem(
            "quadtree",
            world,
            Robot("circle", radius=0.2),
            start,
            goal,
            resolution=resolution,
            clearance=0.05,
            debug=True,
        )
    )
    assert result.certificate.ok
    assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
    gap = polyline_gap(world, result.path, 0.2)
    assert gap >= 0.05 - 1e-9 and result.min_clearance == pytest.approx(gap, abs=1e-9)
    assert result.planned.debug is not None and result.planned.debug["cells"]
    assert math.dist(start, goal) <= result.length <= 2.0 * math.dist(start, goal)


@given(
    st.lists(
        st.tuples(st.floats(1.0, 9.0), st.floats(1.0, 9.0), st.floats(0.3, 1.2)),
        min_size=1,
        max_size=6,
    ),
    st.floats(0.0, 0.3),
)
def test_random_discs_give_clear_paths_or_no_path(
    discs: list[tuple[float, float, float]], radius: float
) -> None:
    obstacles = [circle_obstacle((x, y), r, k) for k, (x, y, r) in enumerate(discs)]
    world = World.build((0.0, 0.0, 10.0, 10.0), obstacles)
    start, goal = np.array([0.5, 0.5]), np.array([9.5, 9.5])
    robot = Robot("circle", radius=radius) if radius > 0 else Robot("point")
    if (
        polyline_gap(world, np.array([start, start]), radius) < 0
        or polyline_gap(world, np.array([goal, goal]), radius) < 0
    ):
        return
    try:
        result = plan_path(PathProblem("quadtree", world, robot, start, goal, resolution=0.2))
    except NoPath:
        return
    assert result.certificate.ok
    assert polyline_gap(world, result.path, radius) >= -1e-9


def test_wall_means_no_path_and_turning_robots_are_refused() -> None:
    world = World.build((0.0, 0.0, 10.0, 10.0), [box_obstacle((5.0, 5.0), (0.5, 10.0), 0.0, 0)])
    with pytest.raises(NoPath):
        plan_path(
            PathProblem(
                "quadtree", world, Robot("point"), np.array([1.0, 1.0]), np.array([9.0, 9.0])
            )
        )
    rod = Robot("rod", length=1.0, turns=True)
    with pytest.raises(InvalidInput) as err:
        plan_path(
            PathProblem(
                "quadtree", world, rod, np.array([1.0, 1.0, 0.0]), np.array([2.0, 2.0, 0.0])
            )
        )
    assert err.value.loc == ("method",)
