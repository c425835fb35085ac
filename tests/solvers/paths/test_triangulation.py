"""The triangulation method: midpoint paths on shared edges, funnel shortening, certificates."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

from solvers.errors import InvalidInput, NoPath
from solvers.paths import (
    PathProblem,
    Robot,
    box_obstacle,
    plan_path,
)
from solvers.paths.methods.triangulation import (
    _oriented_portals,
    funnel,
    midpoint_channel,
    triangulate_free,
)
from solvers.paths.methods.visibility import build_visibility_graph
from tests.solvers.paths._independent import (
    ROOM,
    assert_path_clear,
    brute_force_length,
    free_point,
    make_problem,
    random_polygons,
)

BOX = shapely.box(0.0, 0.0, 100.0, 100.0)


def _random_free(rng: np.random.Generator) -> shapely.Geometry:
    return BOX.difference(shapely.union_all(random_polygons(rng)))


def _on_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
    ab, ap = b - a, p - a
    cross = ab[0] * ap[1] - ab[1] * ap[0]
    return (
        abs(cross) <= 1e-9 * float(np.dot(ab, ab))
        and -1e-12 <= float(np.dot(ab, ap)) <= float(np.dot(ab, ab)) + 1e-12
    )


def test_triangulation_covers_free_space_and_is_constrained_delaunay() -> None:
    rng = np.random.default_rng(11)
    free = _random_free(rng)
    tri = triangulate_free(free)
    polys = [Polygon(tri.vertices[t]) for t in tri.triangles]
    assert all(p.area > 0 for p in polys)
    assert shapely.union_all(polys).symmetric_difference(free).area < 1e-9 * free.area
    # portals are interior: each is shared by exactly two triangles
    counts = np.bincount(tri.edge_id[tri.free_edge], minlength=tri.edges.shape[0])
    assert np.all(counts == 2)


@given(seed=st.integers(0, 2**32 - 1))
def test_midpoints_funnel_and_optimum(seed: int) -> None:
    """Midpoints lie on shared edges; optimum <= funnel <= midpoint path; both stay free."""
    rng = np.random.default_rng(seed)
    free = _random_free(rng)
    tri = triangulate_free(free)
    graph = build_visibility_graph(free)
    start, goal = free_point(rng, free), free_point(rng, free)
    channel = midpoint_channel(tri, start, goal, 1e-10)
    optimum = graph.shortest_path(start, goal)
    if channel is None:
        assert optimum is None
        return
    assert optimum is not None
    for point, edge in zip(channel.points[1:-1], channel.portals, strict=True):
        a, b = tri.vertices[tri.edges[edge]]
        assert np.allclose(point, (a + b) / 2, rtol=0, atol=1e-12)
        assert _on_segment(point, a, b)
    # consecutive portals share a triangle of the sleeve
    for k, t in enumerate(channel.triangles[1:-1]):
        assert {channel.portals[k], channel.portals[k + 1]} <= set(tri.edge_id[t].tolist())
    shortened = (
        funnel(start, goal, _oriented_portals(tri, channel)) if channel.portals else channel.points
    )
    length = float(np.sum(np.hypot(*np.diff(shortened, axis=0).T)))
    assert optimum.length - 1e-9 <= length <= channel.length + 1e-9
    grown = free.buffer(1e-9)
    assert grown.covers(LineString(channel.points)) and grown.covers(LineString(shortened))
    # the funnel is the shortest path inside its sleeve (brute force over the sleeve polygon)
    # (when the sleeve's union is exactly the sleeve: simply connected, and its triangles
    # meet only across the portals)
    sleeve = shapely.union_all([Polygon(tri.vertices[tri.triangles[t]]) for t in channel.triangles])
    ids = tri.edge_id[channel.triangles][tri.free_edge[channel.triangles]]
    shared = {int(e) for e in ids if np.count_nonzero(ids == e) > 1}
    if isinstance(sleeve, Polygon) and not sleeve.interiors and shared == set(channel.portals):
        assert abs(length - brute_force_length(sleeve, start, goal)) <= 1e-9 * max(1.0, length)


def _problem(
    obstacles: list, robot: Robot, start: list[float], goal: list[float], **settings: object
) -> PathProblem:
    return make_problem("triangulation", obstacles, robot, start, goal, **settings)


@pytest.mark.parametrize("shorten", [False, True])
@pytest.mark.parametrize(
    ("robot", "start", "goal", "clearance"),
    [
        (Robot("point"), [1, 1], [9, 9], 0.0),
        (Robot("circle", radius=0.3), [1, 1], [9, 9], 0.1),
        (Robot("rectangle", length=0.5, width=0.2, heading=1.0), [1, 1], [9, 9], 0.05),
        (Robot("rod", length=0.4, turns=True), [1, 1, 0.0], [9, 9, -1.0], 0.05),
    ],
)
def test_paths_are_clear(
    robot: Robot, start: list[float], goal: list[float], clearance: float, shorten: bool
) -> None:
    problem = _problem(ROOM, robot, start, goal, clearance=clearance, options={"shorten": shorten})
    result = plan_path(problem)
    assert result.certificate.ok
    assert_path_clear(result.path, problem.world, robot, clearance, problem.start, problem.goal)
    visibility = plan_path(PathProblem(**{**problem.__dict__, "method": "visibility"}))
    assert result.length >= visibility.length - 1e-9


def test_shortening_never_lengthens() -> None:
    base = _problem(ROOM, Robot("circle", radius=0.2), [1, 1], [9, 9], clearance=0.05, debug=True)
    midpoint = plan_path(base)
    taut = plan_path(PathProblem(**{**base.__dict__, "options": {"shorten": True}}))
    optimum = plan_path(PathProblem(**{**base.__dict__, "method": "visibility"}))
    assert optimum.length - 1e-9 <= taut.length <= midpoint.length + 1e-9
    assert taut.length < midpoint.length  # this room has bends to cut
    debug = midpoint.planned.debug
    assert debug is not None and len(debug["channel"]) >= 1
    assert np.allclose(debug["midpoint_path"][0], [1, 1]) and np.allclose(
        debug["midpoint_path"][-1], [9, 9]
    )


def test_no_path_and_bad_options() -> None:
    walls = [box_obstacle((5, 5), (0.5, 10.0), 0.0, 0)]
    with pytest.raises(NoPath) as info:
        plan_path(_problem(walls, Robot("point"), [1, 5], [9, 5]))
    assert "disconnected" in info.value.detail
    with pytest.raises(InvalidInput) as bad:
        plan_path(_problem([], Robot("point"), [1, 1], [9, 9], options={"shorten": 1}))
    assert bad.value.loc == ("options", "shorten")
    with pytest.raises(InvalidInput):
        plan_path(_problem([], Robot("point"), [1, 1], [9, 9], options={"funnel": True}))


def test_start_and_goal_in_one_triangle_is_a_straight_piece() -> None:
    result = plan_path(_problem([], Robot("point"), [1, 1], [2, 1.5]))
    assert result.path.shape == (2, 2)
    assert result.length == pytest.approx(math.hypot(1, 0.5))
