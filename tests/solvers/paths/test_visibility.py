"""The visibility method: exact shortest paths, degenerate geometry, errors, certificates."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import Polygon

from solvers.errors import GoalInCollision, NoPath, StartInCollision, TooLarge
from solvers.paths import (
    PathProblem,
    Robot,
    box_obstacle,
    circle_obstacle,
    plan_path,
    polygon_obstacle,
)
from solvers.paths.methods.visibility import build_visibility_graph
from tests.solvers.paths._independent import (
    assert_path_clear,
    brute_force_length,
    free_point,
    make_problem,
    random_polygons,
)

BOX = shapely.box(0.0, 0.0, 100.0, 100.0)


def _end(rng: np.random.Generator, free: shapely.Geometry, lattice: bool) -> np.ndarray:
    """A free point, or (degenerate) a boundary vertex or, on the lattice, an edge midpoint."""
    kind = int(rng.integers(0, 3))
    if kind == 0:
        return free_point(rng, free, lattice)
    rings = [r for p in getattr(free, "geoms", [free]) for r in [p.exterior, *p.interiors]]
    coords = np.asarray(rings[int(rng.integers(len(rings)))].coords)
    k = int(rng.integers(len(coords) - 1))
    if kind == 2 and lattice:
        return 0.5 * (coords[k] + coords[k + 1])  # exact: integer ends
    return coords[k].copy()


@given(seed=st.integers(0, 2**32 - 1), lattice=st.booleans())
def test_lengths_equal_brute_force(seed: int, lattice: bool) -> None:
    """Random (overlapping, non-convex or axis-aligned) polygons: the oracle's length to 1e-9."""
    rng = np.random.default_rng(seed)
    free = BOX.difference(shapely.union_all(random_polygons(rng, lattice)))
    graph = build_visibility_graph(free)
    for _ in range(4):
        start, goal = _end(rng, free, lattice), _end(rng, free, lattice)
        found = graph.shortest_path(start, goal)
        expected = brute_force_length(free, start, goal)
        if math.isinf(expected):
            assert found is None
            continue
        assert found is not None
        assert abs(found.length - expected) <= 1e-9 * max(1.0, expected)
        assert np.array_equal(found.points[0], start) and np.array_equal(found.points[-1], goal)
        steps = np.diff(found.points, axis=0)
        assert found.length == pytest.approx(float(np.sum(np.hypot(*steps.T))), abs=1e-12)
        assert free.buffer(1e-9).covers(shapely.LineString(found.points))


def _length(polygons: list[Polygon], start: list[float], goal: list[float]) -> float:
    free = BOX.difference(shapely.union_all(polygons))
    found = build_visibility_graph(free).shortest_path(np.array(start), np.array(goal))
    assert found is not None
    assert abs(found.length - brute_force_length(free, np.array(start), np.array(goal))) < 1e-9
    return found.length


def test_start_on_an_obstacle_edge() -> None:
    square = shapely.box(40, 40, 60, 60)
    # on the left edge, around the top-left and top-right corners to the right side
    assert _length([square], [40, 50], [70, 50]) == pytest.approx(10 + 20 + math.hypot(10, 10))
    # along the edge itself
    assert _length([square], [40, 45], [40, 55]) == pytest.approx(10.0)


def test_start_at_an_obstacle_vertex() -> None:
    square = shapely.box(40, 40, 60, 60)
    assert _length([square], [40, 40], [60, 60]) == pytest.approx(40.0)


def test_touching_polygons_block_like_one() -> None:
    left, right = shapely.box(20, 20, 40, 40), shapely.box(40, 20, 60, 40)
    assert _length([left, right], [10, 30], [70, 30]) == pytest.approx(2 * math.hypot(10, 10) + 40)


def test_corner_touching_polygons_leave_a_point_passage() -> None:
    """The free space is closed: the segment through the touching corner is collision-free."""
    a, b = shapely.box(20, 20, 40, 40), shapely.box(40, 40, 60, 60)
    assert _length([a, b], [30, 50], [50, 30]) == pytest.approx(math.hypot(20, 20))


def test_collinear_vertices_change_nothing() -> None:
    plain = shapely.box(40, 40, 60, 60)
    dense = Polygon(
        [(40, 40), (45, 40), (50, 40), (60, 40), (60, 50), (60, 60), (50, 60), (40, 60)]
    )
    assert _length([dense], [30, 30], [70, 70]) == pytest.approx(
        _length([plain], [30, 30], [70, 70])
    )


def test_only_tangent_reflex_vertices_are_kept() -> None:
    """An L-shaped obstacle: its concave corner is no node; every edge is bitangent."""
    ell = Polygon([(20, 20), (60, 20), (60, 30), (30, 30), (30, 60), (20, 60)])
    graph = build_visibility_graph(BOX.difference(ell))
    nodes = {tuple(p) for p in graph.nodes.tolist()}
    assert (30.0, 30.0) not in nodes
    assert {(20.0, 20.0), (60.0, 20.0), (60.0, 30.0), (30.0, 60.0), (20.0, 60.0)} <= nodes
    for i, j in graph.edges:
        for a, b in ((i, j), (j, i)):
            v = graph.vertex[a]
            p = graph.nodes[a]
            d = graph.nodes[b] - p
            sides = [
                np.sign(d[0] * (q[1] - p[1]) - d[1] * (q[0] - p[0]))
                for q in (
                    graph.boundary.points[graph.boundary.prev[v]],
                    graph.boundary.points[graph.boundary.next[v]],
                )
            ]
            assert sides[0] * sides[1] >= 0


def _problem(
    obstacles: list, robot: Robot, start: list[float], goal: list[float], **settings: object
) -> PathProblem:
    return make_problem("visibility", obstacles, robot, start, goal, **settings)


MIXED = [
    box_obstacle((5, 5), (2, 6), 0.3, 0),
    circle_obstacle((2, 7), 1.0, 1),
    polygon_obstacle(np.array([[7.0, 1.0], [9.0, 1.0], [8.0, 3.0]]), 2),
]


@pytest.mark.parametrize(
    ("robot", "start", "goal", "clearance"),
    [
        (Robot("point"), [1, 1], [9, 9], 0.0),
        (Robot("point"), [1, 1], [9, 9], 0.1),
        (Robot("circle", radius=0.3), [1, 1], [9, 9], 0.1),
        (Robot("rectangle", length=0.6, width=0.2, heading=0.5), [1, 1], [9, 9], 0.05),
        (Robot("rod", length=0.4, turns=True), [1, 1, 0.0], [9, 9, 2.0], 0.05),
    ],
)
def test_paths_are_clear_for_every_robot(
    robot: Robot, start: list[float], goal: list[float], clearance: float
) -> None:
    problem = _problem(MIXED, robot, start, goal, clearance=clearance)
    result = plan_path(problem)
    assert result.certificate.ok
    gap = assert_path_clear(
        result.path, problem.world, robot, clearance, problem.start, problem.goal
    )
    assert result.min_clearance == pytest.approx(gap, abs=1e-9)
    # shortest: no other method's path is shorter; here, at least the straight line bounds it
    assert result.length >= math.dist(start[:2], goal[:2]) - 1e-12


def test_circle_obstacle_is_approximated_from_outside() -> None:
    """A disc robot grazing a circle obstacle keeps the clearance with the exact circle."""
    robot = Robot("circle", radius=0.5)
    problem = _problem([circle_obstacle((5, 5), 2.0, 0)], robot, [1, 5], [9, 5], clearance=0.25)
    result = plan_path(problem)
    gap = assert_path_clear(result.path, problem.world, robot, 0.25, problem.start, problem.goal)
    assert gap >= 0.25 - 1e-12
    # within 1 % of the exact length around the grown circle (R = 2.75)
    r, d = 2.75, 4.0
    tangent = math.sqrt(d * d - r * r)
    arc = r * (math.pi - 2 * math.acos(r / d))
    exact = 2 * tangent + arc
    assert exact <= result.length <= exact * 1.01


def test_start_exactly_at_clearance_joins_the_free_space() -> None:
    """A start exactly ``clearance`` from a box edge lies in the polygons' outer margin."""
    robot = Robot("circle", radius=0.5)
    box = box_obstacle((5, 5), (2, 2), 0.0, 0)
    problem = _problem([box], robot, [3.25, 5.0], [8.5, 5.0], clearance=0.25)
    result = plan_path(problem)
    assert result.certificate.ok
    assert_path_clear(result.path, problem.world, robot, 0.25, problem.start, problem.goal)


def test_no_path_is_quick_and_says_why() -> None:
    # a closed ring of four boxes around the start
    walls = [
        box_obstacle((5, 3.5), (4, 1), 0.0, 0),
        box_obstacle((5, 6.5), (4, 1), 0.0, 1),
        box_obstacle((3.5, 5), (1, 4), 0.0, 2),
        box_obstacle((6.5, 5), (1, 4), 0.0, 3),
    ]
    began = time.perf_counter()
    with pytest.raises(NoPath) as info:
        plan_path(_problem(walls, Robot("point"), [5, 5], [1, 1]))
    assert time.perf_counter() - began < 30.0
    assert "start lies in part" in info.value.detail and "disconnected" in info.value.detail


def test_start_and_goal_in_collision() -> None:
    box = box_obstacle((5, 5), (2, 2), 0.0, 0)
    with pytest.raises(StartInCollision):
        plan_path(_problem([box], Robot("circle", radius=0.5), [5, 5], [9, 9]))
    with pytest.raises(GoalInCollision):
        plan_path(_problem([box], Robot("circle", radius=0.5), [1, 1], [4.6, 5.0]))


def test_debug_returns_the_graph() -> None:
    problem = _problem(MIXED, Robot("point"), [1, 1], [9, 9])
    problem = PathProblem(**{**problem.__dict__, "debug": True})
    result = plan_path(problem)
    debug = result.planned.debug
    assert debug is not None
    nodes = np.array(debug["nodes"])
    edges = np.array(debug["edges"])
    assert nodes.shape[1] == 2 and edges.shape[1] == 2
    assert edges.max() < nodes.shape[0]


def test_node_cap_is_a_clean_too_large() -> None:
    free = BOX.difference(shapely.box(40, 40, 60, 60))
    with pytest.raises(TooLarge) as info:
        build_visibility_graph(free, max_nodes=3)
    assert info.value.extras == {"limit": 3, "nodes": 4}
    assert "max_visibility_nodes" in info.value.detail


def test_start_on_an_obstacle_edge_end_to_end() -> None:
    """A point robot starting on a box's edge (clearance 0) wraps the box; certificate ok."""
    box = box_obstacle((5, 5), (2, 2), 0.0, 0)
    problem = _problem([box], Robot("point"), [4.0, 5.0], [6.0, 5.0])
    result = plan_path(problem)
    assert result.certificate.ok
    assert result.length == pytest.approx(1 + 2 + 1)  # up the left edge, across the top, down
    assert result.min_clearance == pytest.approx(0.0, abs=1e-12)
    assert_path_clear(result.path, problem.world, problem.robot, 0.0, problem.start, problem.goal)


def test_segment_tests_agree_with_shapely_on_a_large_batch() -> None:
    """A batch large enough for the quick raster rejection: same answers as ``covers``."""
    from solvers.paths._boundary import _RASTER_FROM, Boundary

    rng = np.random.default_rng(5)
    free = BOX.difference(shapely.union_all(random_polygons(rng) + random_polygons(rng)))
    count = 2 * _RASTER_FROM
    ends = np.array([free_point(rng, free) for _ in range(400)])
    pick = rng.integers(0, len(ends), (count, 2))
    pick = pick[pick[:, 0] != pick[:, 1]]
    a, b = ends[pick[:, 0]], ends[pick[:, 1]]
    boundary = Boundary(free)
    quick = boundary._surely_blocked(a, b)
    assert boundary._raster is not None and quick.any()
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    expected = shapely.covers(free, lines)
    assert not np.any(quick & expected)  # sound: nothing free is rejected
    assert np.array_equal(boundary.segments_free(a, b), expected)
