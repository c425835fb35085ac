"""C-obstacles of a disc robot: straight edges grown by exactly r, corners only outward.

Oracles are shapely distances to the original obstacle: a point at ``r - eps``
from an edge's midpoint (along its outward normal) is inside the grown
polygon, one at ``r + eps`` is outside (the old ``r / cos(pi / 32)`` growth
failed the second); every point of the true Minkowski sum is covered; and no
vertex of the grown polygon is nearer than ``r`` or farther than
``r / cos(pi / 32)`` from the obstacle. Then a corridor of width ``2 r`` plus
a margin is found by every method, and (closed free space) one exactly ``2 r``
wide too, with a true certificate, while ``2 r - 1e-9`` is refused.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon
from shapely.geometry.polygon import orient

from solvers.errors import NoPath
from solvers.paths import PATH_METHODS, PathProblem, Robot, World, box_obstacle, plan_path
from solvers.paths.obstacles import ARC_SEGMENTS, safe_buffer
from solvers.paths.registry import USES_RESOLUTION

EPS = 1e-9
SHAPES = {
    "box": shapely.box(4.0, 0.0, 6.0, 4.5),
    "rotated box": box_obstacle((3.0, 4.0), (2.0, 1.0), 0.7, 0).region,
    "L (concave)": Polygon([(2, 2), (4.5, 2), (4.5, 3), (3, 3), (3, 5), (2, 5)]),
    "sharp triangle": Polygon([(0, 0), (5, 0.4), (0, 0.8)]),
    "with a hole": Polygon([(0, 0), (6, 0), (6, 6), (0, 6)], [[(2, 2), (2, 4), (4, 4), (4, 2)]]),
}


def _edges(shape: Polygon) -> list[tuple[np.ndarray, np.ndarray]]:
    """(midpoint, outward normal) of every edge of every ring (region on the left)."""
    out = []
    shape = orient(shape, 1.0)
    for ring in (shape.exterior, *shape.interiors):
        pts = np.asarray(ring.coords)
        for p, q in itertools.pairwise(pts):
            t = (q - p) / np.linalg.norm(q - p)
            out.append(((p + q) / 2, np.array([t[1], -t[0]])))
    return out


@pytest.mark.parametrize("radius", [0.05, 0.3, 1.0])
@pytest.mark.parametrize("name", sorted(SHAPES))
def test_edges_move_by_exactly_r_and_corners_only_outward(name: str, radius: float) -> None:
    shape = SHAPES[name]
    grown = safe_buffer(shape, radius)
    for mid, normal in _edges(shape):
        inner, outer = mid + (radius - EPS) * normal, mid + (radius + EPS) * normal
        if shape.distance(Point(outer)) < radius + EPS / 2:  # another part is nearer
            continue
        assert grown.covers(Point(inner)), (name, mid)
        assert not grown.covers(Point(outer)), (name, mid)
    # the true Minkowski sum (its arcs sampled inside, 1e-12 short of r) is covered
    true_sum = shape.buffer(radius * (1.0 - 1e-12), quad_segs=256)
    assert grown.covers(true_sum)
    rings = [grown.exterior, *grown.interiors] if isinstance(grown, Polygon) else []
    assert rings, grown.geom_type
    gaps = [shape.distance(Point(c)) for ring in rings for c in ring.coords]
    assert min(gaps) >= radius * (1.0 - 1e-12)
    assert max(gaps) <= radius / math.cos(math.pi / (4 * ARC_SEGMENTS)) * (1.0 + 1e-12)


R = 0.5


def _corridor(width: float) -> World:
    """Two boxes from the walls leave one passage ``width`` [m] high at y in [4.5, 4.5 + w]."""
    low = box_obstacle((5.0, 2.25), (2.0, 4.5), 0.0, 0)
    top = 4.5 + width
    high = box_obstacle((5.0, (top + 10.0) / 2), (2.0, 10.0 - top), 0.0, 1)
    return World.build((0.0, 0.0, 10.0, 10.0), [low, high])


@pytest.mark.parametrize(
    ("method", "width", "resolution"),
    [
        ("visibility", 2 * R * (1 + 1e-6), None),
        ("triangulation", 2 * R * (1 + 1e-6), None),
        ("topological", 2 * R * (1 + 1e-6), None),
        ("grid", 2 * R + 0.125, 0.125),  # exactly one free row of cells
        ("quadtree", 2 * R + 0.125, 0.125),
    ],
)
def test_a_passage_2r_wide_is_found_with_a_certificate(
    method: str, width: float, resolution: float | None
) -> None:
    y = 4.5 + width / 2
    problem = PathProblem(
        method=method,
        world=_corridor(width),
        robot=Robot("circle", radius=R),
        start=np.array([1.0, y]),
        goal=np.array([9.0, y]),
        resolution=resolution,
    )
    result = plan_path(problem)
    assert result.certificate.ok
    spare = (width - 2 * R) / 2
    assert 0.0 <= result.min_clearance <= spare + 1e-12  # it went through the passage
    inside = [p for p in result.path if 4.0 <= p[0] <= 6.0]
    line = shapely.LineString(result.path)
    assert line.intersects(shapely.box(4.0, 4.5, 6.0, 4.5 + width)) or inside


def test_the_no_path_message_states_the_real_growth() -> None:
    problem = PathProblem(
        method="visibility",
        world=_corridor(2 * R - 0.1),
        robot=Robot("circle", radius=R),
        start=np.array([1.0, 5.0]),
        goal=np.array([9.0, 5.0]),
        clearance=0.05,
    )
    with pytest.raises(NoPath) as info:
        plan_path(problem)
    assert "radius 0.5 m plus clearance 0.05 m = 0.55 m" in info.value.detail


# Closed free space: walls y in [-0.25, 1] and [1 + gap, 4.25] between x = 4 and 6, a disc of
# radius 1; with gap = 2 the passage is exactly 2 r wide, its centreline y = 2 runs through
# the cell centres of a 0.5 m grid laid from the bounds' corner (-0.25, -0.25). Every float
# here is exact.
EXACT_R = 1.0


def _slot(gap: float) -> World:
    low = box_obstacle((5.0, 0.375), (2.0, 1.25), 0.0, 0)
    top = 1.0 + gap
    high = box_obstacle((5.0, (top + 4.25) / 2), (2.0, 4.25 - top), 0.0, 1)
    return World.build((-0.25, -0.25, 10.25, 4.25), [low, high])


def _slot_problem(method: str, gap: float) -> PathProblem:
    return PathProblem(
        method=method,
        world=_slot(gap),
        robot=Robot("circle", radius=EXACT_R),
        start=np.array([1.0, 2.0]),
        goal=np.array([9.0, 2.0]),
        resolution=0.5 if PATH_METHODS.info(method).has(USES_RESOLUTION) else None,
    )


def _through_the_slot(method: str) -> bool:
    return method != "potential_field"  # its steps keep a positive gap (see its docstring)


@pytest.mark.parametrize("method", PATH_METHODS.names())
def test_a_passage_exactly_2r_wide_is_free_space(method: str) -> None:
    """Closed free space: the robot passes keeping exactly r from both walls, certified."""
    problem = _slot_problem(method, 2.0)
    if not _through_the_slot(method):
        with pytest.raises(NoPath):
            plan_path(problem)
        return
    result = plan_path(problem)
    assert result.certificate.ok
    assert result.min_clearance == 0.0  # exactly r from the walls: shapely's distance is exact
    line = shapely.LineString(result.path[:, :2])
    assert line.covers(shapely.LineString([(4.0, 2.0), (6.0, 2.0)]))  # along the centreline
    # independent oracle: every vertex and the whole polyline keep r from both walls
    walls = [shapely.box(4.0, -0.25, 6.0, 1.0), shapely.box(4.0, 3.0, 6.0, 4.25)]
    assert min(line.distance(w) for w in walls) == EXACT_R


@pytest.mark.parametrize("method", PATH_METHODS.names())
def test_a_passage_a_nanometre_narrower_is_refused(method: str) -> None:
    """2 r - 1e-9: no configuration in the passage keeps r from both walls."""
    with pytest.raises(NoPath):
        plan_path(_slot_problem(method, 2.0 - 1e-9))
