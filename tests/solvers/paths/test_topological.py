"""The topological method: regions, network, topological path, geometric path; the turning rod."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from solvers.errors import NoPath
from solvers.paths import (
    ConfigurationSpace,
    PathProblem,
    Robot,
    box_obstacle,
    plan_path,
)
from solvers.paths.methods import topological
from solvers.paths.methods.topological import classify_headings, convex_regions
from solvers.paths.methods.triangulation import triangulate_free
from tests.solvers.paths._independent import ROOM, assert_path_clear, make_problem

# a wall at x = 5 with a slot 1.2 m wide: a 2 m rod passes it only turned
SLOT = [
    box_obstacle((5.0, 2.2), (0.4, 4.4), 0.0, 0),
    box_obstacle((5.0, 7.8), (0.4, 4.4), 0.0, 1),
]
ROD = Robot("rod", length=2.0, turns=True)


def _problem(
    obstacles: list, robot: Robot, start: list[float], goal: list[float], **settings: object
) -> PathProblem:
    return make_problem("topological", obstacles, robot, start, goal, **settings)


@pytest.mark.parametrize("slices", [16, 32])
def test_turning_rod_passes_the_slot_only_by_turning(slices: int) -> None:
    start, goal = [2.0, 5.0, math.pi / 2], [8.0, 5.0, math.pi / 2]
    problem = _problem(SLOT, ROD, start, goal, clearance=0.05, theta_slices=slices, debug=True)
    result = plan_path(problem)
    assert result.certificate.ok
    assert_path_clear(result.path, problem.world, ROD, 0.05, problem.start, problem.goal)
    # upright (2 m) it cannot fit the 1.2 m slot: where it crosses the wall it is turned
    for a, b in zip(result.path[:-1], result.path[1:], strict=True):
        if min(a[0], b[0]) <= 5.0 <= max(a[0], b[0]):
            assert abs(math.cos(a[2])) > 0.2 and abs(math.cos(b[2])) > 0.2
    assert max(abs(p[2] - math.pi / 2) for p in result.path) > 0.5
    # the same rod without turning has no way through
    fixed = Robot("rod", length=2.0, heading=math.pi / 2)
    with pytest.raises(NoPath):
        plan_path(_problem(SLOT, fixed, start[:2], goal[:2], clearance=0.05))


def test_debug_has_classes_network_and_route() -> None:
    problem = _problem(
        SLOT, ROD, [2.0, 5.0, math.pi / 2], [8.0, 5.0, math.pi / 2], theta_slices=16, debug=True
    )
    result = plan_path(problem)
    debug = result.planned.debug
    assert debug is not None
    classes = {r["class"] for r in debug["regions"]}
    assert classes == {"free", "semi-free", "obstacle"}
    network = {(a, b, c, d) for a, b, c, d in debug["network"]}
    route = [tuple(node) for node in debug["route"]]
    for (j1, c1), (j2, c2) in itertools.pairwise(route):
        assert abs(j1 - j2) == 1  # neighbouring slices
        assert (j1, c1, j2, c2) in network or (j2, c2, j1, c1) in network


def test_heading_classes_partition_the_bounds() -> None:
    cspace = ConfigurationSpace(
        make_problem("topological", SLOT, ROD, [0, 0, 0], [0, 0, 0]).world, ROD, 0.05, 16
    )
    classes = classify_headings(cspace)
    box = shapely.box(*cspace.bounds)
    total = sum(g.area for g in classes.values())
    assert total == pytest.approx(box.area, rel=1e-9)
    # the slot's middle: some headings only; far from the wall: every heading
    assert classes["semi-free"].covers(shapely.Point(5.0, 5.0))
    assert classes["free"].covers(shapely.Point(2.0, 5.0))
    assert classes["obstacle"].covers(shapely.Point(5.0, 1.0))


def test_translating_regions_are_convex_and_tile_free_space() -> None:
    problem = _problem(ROOM, Robot("circle", radius=0.2), [1, 1], [9, 9])
    free = ConfigurationSpace(problem.world, problem.robot, 0.0).free
    regions = convex_regions(triangulate_free(free))
    polys = [Polygon(regions.tri.vertices[p]) for p in regions.polygons]
    for poly in polys:
        assert poly.is_valid
        assert poly.convex_hull.area == pytest.approx(poly.area, rel=1e-9)
    assert shapely.union_all(polys).symmetric_difference(free).area < 1e-9 * free.area
    assert len(polys) < len(regions.tri.triangles)  # merging happened
    for a, b, u, v in regions.links:
        edge = shapely.LineString(regions.tri.vertices[[u, v]])
        assert polys[a].buffer(1e-9).covers(edge) and polys[b].buffer(1e-9).covers(edge)


@pytest.mark.parametrize("limit", [topological.BFS_LIMIT, 0])
@pytest.mark.parametrize(
    ("robot", "start", "goal"),
    [
        (Robot("point"), [1, 1], [9, 9]),
        (Robot("circle", radius=0.3), [1, 9], [9, 1]),
        (Robot("rectangle", length=0.8, width=0.3, turns=True), [1, 1, 0.0], [9, 9, 2.0]),
    ],
)
def test_paths_are_clear_with_bfs_and_astar(
    robot: Robot, start: list[float], goal: list[float], limit: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(topological, "BFS_LIMIT", limit)
    problem = _problem(ROOM, robot, start, goal, clearance=0.05)
    result = plan_path(problem)
    assert result.planned.solver == ("BFS" if limit else "waypath A*")
    assert_path_clear(result.path, problem.world, robot, 0.05, problem.start, problem.goal)


def test_no_path() -> None:
    wall = [box_obstacle((5, 5), (0.5, 10.0), 0.0, 0)]
    with pytest.raises(NoPath):
        plan_path(_problem(wall, Robot("point"), [1, 5], [9, 5]))
    with pytest.raises(NoPath) as info:
        plan_path(_problem(wall, ROD, [2.5, 5, 0.0], [7.5, 5, 0.0], theta_slices=8))
    assert "region network" in info.value.detail
    assert np.isfinite(info.value.extras["regions"])  # type: ignore[arg-type]
