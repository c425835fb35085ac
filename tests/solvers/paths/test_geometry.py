"""World, C-space and collision module: exactness and the safe side of every approximation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import InvalidInput, SolverFailed, TooLarge
from solvers.paths import (
    ConfigurationSpace,
    Robot,
    World,
    box_obstacle,
    circle_obstacle,
    minkowski_segment,
    occupancy_from_rows,
    polygon_obstacle,
)
from solvers.paths.collision import FclScene, PlanarDistances

NOTCHED = np.array([[2, 2], [4, 2], [4, 4], [3, 3], [2, 4]], dtype=float)


def test_polygon_orientation_does_not_matter() -> None:
    ccw = polygon_obstacle(NOTCHED, 0)
    cw = polygon_obstacle(NOTCHED[::-1].copy(), 0)
    assert ccw.region.equals(cw.region) and ccw.region.area == pytest.approx(3.0)


def test_self_intersecting_polygon_is_rejected_with_its_index() -> None:
    with pytest.raises(InvalidInput) as err:
        polygon_obstacle(np.array([[0, 0], [1, 1], [1, 0], [0, 1]], dtype=float), 7)
    assert err.value.loc == ("obstacles", 7, "vertices")
    assert "obstacles[7] is not a simple polygon" in err.value.detail


def test_box_corners_and_circle_containment() -> None:
    box = box_obstacle((1.0, 2.0), (2.0, 1.0), math.pi / 2, 0)
    assert box.region.bounds == pytest.approx((0.5, 1.0, 1.5, 3.0))
    circle = circle_obstacle((0.0, 0.0), 1.0, 1)
    # the polygon circumscribes the disc: its edges are tangent to the circle, none inside
    assert circle.region.exterior.distance(shapely.Point(0, 0)) == pytest.approx(1.0, abs=1e-12)
    assert circle.region.contains(shapely.Point(0, 0).buffer(1.0 - 1e-9, quad_segs=256))


def test_occupancy_rows_grow_with_y_and_crlf_is_stripped() -> None:
    grid = occupancy_from_rows(["..@\r", "G.S\r"], 0.5, (1.0, 2.0), 100)
    assert grid.blocked.tolist() == [[False, False, True], [False, False, False]]
    (cell,) = grid.obstacles()
    assert cell.region.bounds == pytest.approx((2.0, 2.0, 2.5, 2.5))  # row 0 at the origin's y
    assert grid.bounds == (1.0, 2.0, 2.5, 3.0)
    with pytest.raises(TooLarge):
        occupancy_from_rows(["." * 11] * 10, 1.0, (0.0, 0.0), 100)
    with pytest.raises(InvalidInput) as err:
        occupancy_from_rows(["...", ".."], 1.0, (0.0, 0.0), 100)
    assert err.value.loc == ("occupancy", "rows", 1)


@given(
    st.floats(-math.pi, math.pi),
    st.floats(0.1, 2.0),
    st.lists(st.tuples(st.floats(0, 6), st.floats(0, 6)), min_size=5, max_size=40),
)
def test_minkowski_with_a_segment_matches_the_definition(
    angle: float, half: float, probes: list[tuple[float, float]]
) -> None:
    polygon = shapely.Polygon(NOTCHED)
    a = (half * math.cos(angle), half * math.sin(angle))
    summed = minkowski_segment(polygon, a)
    for x, y in probes:
        segment = shapely.LineString([(x - a[0], y - a[1]), (x + a[0], y + a[1])])
        hit = segment.distance(polygon)
        inside = summed.distance(shapely.Point(x, y))
        # a point is in P + S iff the segment x - t a, |t| <= 1, meets P
        if hit > 1e-9:
            assert inside > 0.0 or hit < 1e-7
        if inside > 1e-9:
            assert hit > 0.0 or inside < 1e-7


@given(
    st.sampled_from(["point", "circle", "rod", "rectangle"]),
    st.floats(0.0, 0.3),
    st.lists(st.tuples(st.floats(0.2, 9.8), st.floats(0.2, 9.8)), min_size=10, max_size=30),
)
def test_outside_the_c_obstacles_the_real_robot_keeps_the_clearance(
    shape: str, clearance: float, probes: list[tuple[float, float]]
) -> None:
    world = World.build(
        (0.0, 0.0, 10.0, 10.0),
        [
            polygon_obstacle(NOTCHED, 0),
            circle_obstacle((7.0, 7.0), 1.0, 1),
            box_obstacle((7.0, 2.0), (1.0, 2.0), 0.3, 2),
        ],
    )
    robot = Robot(shape, radius=0.4, width=0.5, length=1.2, heading=0.7)  # type: ignore[arg-type]
    cspace = ConfigurationSpace(world, robot, clearance)
    for x, y in probes:
        if not cspace.is_free(x, y):
            continue
        body = robot.footprint(x, y)
        gaps = [o.distance(body) for o in world.all_obstacles]
        assert min(gaps) - robot.inflation >= clearance - 1e-9


def test_turning_slices_cover_every_heading_of_their_interval() -> None:
    world = World.build((0.0, 0.0, 10.0, 10.0), [box_obstacle((5.0, 5.0), (1.0, 3.0), 0.2, 0)])
    robot = Robot("rectangle", width=0.4, length=2.0, turns=True)
    cspace = ConfigurationSpace(world, robot, 0.1, theta_slices=12)
    assert len(cspace.slices) == 12 and cspace.slice_of(2 * math.pi - 0.01) == 0
    rng = np.random.default_rng(3)
    for _ in range(300):
        x, y = rng.uniform(1, 9, 2)
        theta = rng.uniform(-math.pi, 3 * math.pi)
        if cspace.is_free(x, y, theta):
            body = robot.footprint(x, y, theta)
            assert min(o.distance(body) for o in world.all_obstacles) >= 0.1 - 1e-9


def test_fcl_and_shapely_agree_on_distance_and_penetration() -> None:
    obstacles = [
        polygon_obstacle(NOTCHED, 0),
        circle_obstacle((7.0, 7.0), 1.0, 1),
        box_obstacle((7.0, 2.0), (1.0, 2.0), 0.3, 2),
    ]
    scene = FclScene(obstacles, half_height=100.0)
    planar = PlanarDistances(obstacles)
    rng = np.random.default_rng(11)
    for _ in range(60):
        a = rng.uniform(0, 10, 2)
        b = a + rng.uniform(-1, 1, 2)
        shapes = [shapely.Point(a), shapely.LineString([a, b])]
        for shape in shapes:
            exact, _ = planar.nearest([shape])
            fcl_gap = scene.signed_distance(shape, 0.0)
            if exact[0] > 1e-6:
                assert fcl_gap == pytest.approx(exact[0], abs=1e-5)
            else:
                assert fcl_gap <= 1e-6
    # a disc robot overlapping the box by 0.2: negative depth, not FCL's -1 sentinel
    depth = scene.signed_distance(shapely.Point(7.0, 2.0), 0.2)
    assert depth < -0.2
    with pytest.raises(SolverFailed):
        scene.signed_distance(shapely.Point(math.nan, 1.0), 0.0)


@given(st.integers(0, 2**31 - 1), st.floats(0.0, 0.9))
def test_occupancy_boxes_cover_exactly_the_blocked_cells(seed: int, density: float) -> None:
    blocked = np.random.default_rng(seed).random((9, 13)) < density
    rows = ["".join("@" if b else "." for b in row) for row in blocked]
    grid = occupancy_from_rows(rows, 0.5, (-1.0, 2.0), 1000)
    boxes = [o.region for o in grid.obstacles()]
    assert sum(b.area for b in boxes) == pytest.approx(0.25 * blocked.sum())  # no overlaps
    union = shapely.union_all(boxes) if boxes else shapely.Polygon()
    for i, j in np.ndindex(blocked.shape):
        centre = shapely.Point(-1.0 + (j + 0.5) * 0.5, 2.0 + (i + 0.5) * 0.5)
        assert union.contains(centre) == blocked[i, j]


@pytest.mark.parametrize("clearance", [1e-300, 1e-177, 1e-20, 1e-9, 0.5])
def test_tiny_clearances_still_grow_every_obstacle(clearance: float) -> None:
    world = World.build((0.0, 0.0, 10.0, 10.0), [box_obstacle((5.0, 5.0), (1.0, 1.0), 0.3, 0)])
    cspace = ConfigurationSpace(world, Robot("point"), clearance)
    for original, grown in zip(world.all_obstacles, cspace.obstacles, strict=True):
        assert not grown.is_empty and grown.covers(original.region)
