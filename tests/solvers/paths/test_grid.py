"""The grid method against a brute-force Dijkstra, on geometry, and its failure modes."""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import (
    GoalInCollision,
    InvalidInput,
    NoPath,
    SolverTimeout,
    StartInCollision,
    TooLarge,
)
from solvers.paths import (
    PathLimits,
    PathProblem,
    Robot,
    World,
    box_obstacle,
    circle_obstacle,
    occupancy_from_rows,
    plan_path,
)
from solvers.paths._astar import Lattice, astar
from tests.solvers.paths.grid_oracles import (
    assert_grid_path_clear,
    assert_turning_path_clear,
    dijkstra_length,
)
from tests.solvers.paths.worlds import polyline_gap, room


def _occupancy_world(rows: list[str], resolution: float = 1.0) -> World:
    grid = occupancy_from_rows(rows, resolution, (0.0, 0.0), 4_000_000)
    return World.build(grid.bounds, grid.obstacles(), grid)


def _rows(free: np.ndarray) -> list[str]:
    return ["".join("." if f else "@" for f in row) for row in free]


@st.composite
def random_grids(draw: st.DrawFn) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    rows = draw(st.integers(2, 14))
    cols = draw(st.integers(2, 14))
    density = draw(st.floats(0.0, 0.45))
    seed = draw(st.integers(0, 2**31 - 1))
    free = np.random.default_rng(seed).random((rows, cols)) >= density
    cells = np.argwhere(free)
    if len(cells) == 0:
        free[0, 0] = True
        cells = np.argwhere(free)
    a = draw(st.integers(0, len(cells) - 1))
    b = draw(st.integers(0, len(cells) - 1))
    return free, (int(cells[a][0]), int(cells[a][1])), (int(cells[b][0]), int(cells[b][1]))


@given(random_grids(), st.sampled_from([(True, False), (True, True), (False, False)]))
def test_astar_cost_equals_dijkstra(case: tuple, moves: tuple[bool, bool]) -> None:
    free, start, goal = case
    diagonal, cut = moves
    expected = dijkstra_length(free, start, goal, diagonal=diagonal, corner_cutting=cut)
    nodes, _, cost = astar(
        free[None], [((0, *start), 0.0)], [((0, *goal), 0.0)], diagonal=diagonal, corner_cutting=cut
    )
    if math.isinf(expected):
        assert len(nodes) == 0 and math.isinf(cost)
        return
    assert cost == pytest.approx(expected, rel=1e-12, abs=1e-12)
    steps = np.diff(nodes[:, 1:], axis=0)
    assert np.all(np.abs(steps).max(axis=1) == 1)
    if not diagonal:
        assert np.all(np.abs(steps).sum(axis=1) == 1)
    assert free[nodes[:, 1], nodes[:, 2]].all()


@given(random_grids())
def test_jump_point_search_equals_plain_astar(case: tuple) -> None:
    free, start, goal = case
    jps = astar(free[None], [((0, *start), 0.0)], [((0, *goal), 0.0)], jump_points=True)
    plain = astar(free[None], [((0, *start), 0.0)], [((0, *goal), 0.0)], jump_points=False)
    assert jps[2] == pytest.approx(plain[2], rel=1e-12, abs=1e-12) or (
        math.isinf(jps[2]) and math.isinf(plain[2])
    )
    if len(jps[0]):
        steps = np.abs(np.diff(jps[0][:, 1:], axis=0))
        assert np.all(steps.max(axis=1) == 1)  # expanded to unit moves
        assert free[jps[0][:, 1], jps[0][:, 2]].all()


def test_lattice_reuse_gives_the_same_answers() -> None:
    rng = np.random.default_rng(5)
    free = rng.random((40, 50)) > 0.25
    cells = np.argwhere(free)
    for jump in (True, False):
        lattice = Lattice(free[None], jump_points=jump)
        for _ in range(30):
            a, b = cells[rng.integers(len(cells), size=2)]
            expected = dijkstra_length(free, tuple(a), tuple(b))
            _, _, cost = lattice.search([((0, *a), 0.0)], [((0, *b), 0.0)])
            assert cost == pytest.approx(expected, rel=1e-12) or math.isinf(expected)


@given(random_grids(), st.floats(0.0, 3.0), st.floats(0.0, 3.0))
def test_astar_with_several_sources_and_targets(case: tuple, c1: float, c2: float) -> None:
    free, start, goal = case
    rows, cols = free.shape
    others = [
        (i, j)
        for i in range(goal[0] - 1, goal[0] + 2)
        for j in range(goal[1] - 1, goal[1] + 2)
        if 0 <= i < rows and 0 <= j < cols and free[i, j] and (i, j) != goal
    ][:1]
    targets = [((0, *goal), c1)] + [((0, *o), c2) for o in others]
    expected = min(dijkstra_length(free, start, t[1:]) + c for t, c in targets)
    nodes, _, cost = astar(free[None], [((0, *start), 0.5)], targets)
    if math.isinf(expected):
        assert len(nodes) == 0
        return
    assert cost == pytest.approx(expected + 0.5, rel=1e-12, abs=1e-12)
    assert tuple(nodes[0]) == (0, *start)
    assert tuple(nodes[-1]) in [t for t, _ in targets]


@given(random_grids(), st.sampled_from([4, 8]))
def test_planned_length_and_clearance_on_random_grids(case: tuple, connectivity: int) -> None:
    free, (si, sj), (gi, gj) = case
    world = _occupancy_world(_rows(free), resolution=0.5)
    start = np.array([(sj + 0.5) * 0.5, (si + 0.5) * 0.5])
    goal = np.array([(gj + 0.5) * 0.5, (gi + 0.5) * 0.5])
    expected = dijkstra_length(free, (si, sj), (gi, gj), diagonal=connectivity == 8)
    problem = PathProblem("grid", world, Robot("point"), start, goal, connectivity=connectivity)
    if math.isinf(expected):
        with pytest.raises(NoPath):
            plan_path(problem)
        return
    result = plan_path(problem)
    assert result.certificate.ok
    assert result.length == pytest.approx(0.5 * expected, rel=1e-9, abs=1e-12)
    assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
    assert_grid_path_clear(result.path, ~free, resolution=0.5)


def test_rows_grow_with_y() -> None:
    # row 0 is at the origin's y: a wall in row 1 with a gap at its right end
    rows = ["....", "@@@.", "...."]
    world = _occupancy_world(rows)
    result = plan_path(
        PathProblem("grid", world, Robot("point"), np.array([0.5, 0.5]), np.array([0.5, 2.5]))
    )
    assert float(result.path[:, 0].max()) == 3.5  # it went round the gap at x = 3.5
    assert result.length == pytest.approx(8.0)  # no corner cutting round the wall end


def test_corner_cutting_is_shorter_and_still_clear_for_a_point() -> None:
    rows = ["..", ".@", "..", "@.", ".."]
    free = np.array([[c == "." for c in r] for r in rows])
    world = _occupancy_world(rows)
    start, goal = np.array([0.5, 0.5]), np.array([1.5, 4.5])
    plain = plan_path(PathProblem("grid", world, Robot("point"), start, goal))
    cut = plan_path(PathProblem("grid", world, Robot("point"), start, goal, corner_cutting=True))
    assert cut.length < plain.length
    assert plain.length == pytest.approx(dijkstra_length(free, (0, 0), (4, 1)))
    assert cut.length == pytest.approx(dijkstra_length(free, (0, 0), (4, 1), corner_cutting=True))
    assert cut.min_clearance == pytest.approx(0.0, abs=1e-12)  # it touches a corner


@pytest.mark.parametrize("radius, clearance", [(0.0, 0.0), (0.3, 0.1), (0.5, 0.25)])
def test_circle_robot_among_geometry(radius: float, clearance: float) -> None:
    world = room()
    robot = Robot("circle", radius=radius) if radius else Robot("point")
    start, goal = np.array([1.0, 1.0]), np.array([9.0, 9.0])
    result = plan_path(
        PathProblem("grid", world, robot, start, goal, resolution=0.1, clearance=clearance)
    )
    assert result.certificate.ok
    gap = polyline_gap(world, result.path, radius)
    assert gap >= clearance - 1e-9
    assert result.min_clearance == pytest.approx(gap, abs=1e-9)
    straight = math.dist(start, goal)
    assert straight <= result.length <= straight * 1.5


def test_start_off_centre_joins_its_cell() -> None:
    world = room()
    start, goal = np.array([0.537, 0.911]), np.array([9.42, 9.013])
    result = plan_path(PathProblem("grid", world, Robot("point"), start, goal, resolution=0.25))
    assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
    assert result.certificate.ok


def test_start_equals_goal() -> None:
    world = room()
    p = np.array([1.25, 1.25])
    result = plan_path(PathProblem("grid", world, Robot("point"), p, p.copy(), resolution=0.5))
    assert result.length == 0.0 and len(result.path) == 2


def test_errors_name_the_field() -> None:
    world = room()
    robot = Robot("circle", radius=0.4)
    with pytest.raises(StartInCollision) as e1:
        plan_path(PathProblem("grid", world, robot, np.array([2.5, 3.0]), np.array([9.0, 9.0])))
    assert e1.value.loc == ("start",) and "obstacles[0]" in e1.value.detail
    with pytest.raises(GoalInCollision) as e2:
        plan_path(PathProblem("grid", world, robot, np.array([1.0, 1.0]), np.array([6.5, 6.0])))
    assert e2.value.loc == ("goal",)
    with pytest.raises(InvalidInput) as e3:
        plan_path(PathProblem("grid", world, robot, np.array([12.0, 3.0]), np.array([1.0, 1.0])))
    assert "start = [12, 3] lies outside bounds [0, 0, 10, 10]" in e3.value.detail
    with pytest.raises(TooLarge) as e4:
        plan_path(
            PathProblem(
                "grid",
                world,
                robot,
                np.array([1.0, 1.0]),
                np.array([9.0, 9.0]),
                resolution=0.001,
                limits=PathLimits(max_cells=1_000_000),
            )
        )
    assert "max_cells" in e4.value.detail and e4.value.loc == ("resolution",)


def test_no_path_is_quick() -> None:
    # a wall across the map: the search exhausts the left half and stops
    rows = ["." * 255 + "@" + "." * 256 for _ in range(512)]
    world = _occupancy_world(rows)
    started = time.perf_counter()
    with pytest.raises(NoPath) as err:
        plan_path(
            PathProblem("grid", world, Robot("point"), np.array([0.5, 0.5]), np.array([511.5, 0.5]))
        )
    assert "no path" in err.value.detail
    assert time.perf_counter() - started < 30.0  # generous: a shared, noisy machine


def test_rod_keeping_its_heading() -> None:
    world = World.build(
        (0.0, 0.0, 10.0, 10.0),
        [
            box_obstacle((5.0, 2.2), (0.4, 4.4), 0.0, 0),
            box_obstacle((5.0, 7.8), (0.4, 4.4), 0.0, 1),
        ],
    )
    start, goal = np.array([2.0, 5.0]), np.array([8.0, 5.0])
    horizontal = plan_path(
        PathProblem("grid", world, Robot("rod", length=2.0), start, goal, resolution=0.1)
    )
    assert horizontal.certificate.ok and 6.0 <= horizontal.length <= 6.0 + 0.1
    with pytest.raises(NoPath):
        plan_path(
            PathProblem(
                "grid",
                world,
                Robot("rod", length=2.0, heading=math.pi / 2),
                start,
                goal,
                resolution=0.1,
            )
        )


def test_turning_rod_passes_a_slot_narrower_than_its_length() -> None:
    world = World.build(
        (0.0, 0.0, 10.0, 10.0),
        [
            box_obstacle((5.0, 2.2), (0.4, 4.4), 0.0, 0),
            box_obstacle((5.0, 7.8), (0.4, 4.4), 0.0, 1),
        ],
    )
    robot = Robot("rod", length=2.0, turns=True)
    start = np.array([2.0, 5.0, math.pi / 2])
    goal = np.array([8.0, 5.0, math.pi / 2])
    result = plan_path(
        PathProblem(
            "grid", world, robot, start, goal, resolution=0.2, clearance=0.05, theta_slices=16
        )
    )
    assert result.certificate.ok
    path = result.path
    assert np.array_equal(path[0], start) and np.array_equal(path[-1], goal)
    # it crossed the wall (x = 5) only when nearly horizontal: the slot is 1.2 wide
    crossing = [(a, b) for a, b in itertools.pairwise(path) if (a[0] - 5.0) * (b[0] - 5.0) <= 0]
    assert crossing
    for a, _ in crossing:
        assert abs(math.sin(a[2])) * 2.0 < 1.2
    # independent sampled check of the real rod against the walls
    walls = shapely.union_all([o.region for o in world.obstacles])
    for a, b in itertools.pairwise(path):
        for s in np.linspace(0.0, 1.0, 60):
            q = a + s * (b - a)
            rod = robot.footprint(q[0], q[1], q[2])
            assert rod.distance(walls) >= 0.05 - 2e-3


def test_turning_rod_arrives_at_the_goals_unwrapped_heading() -> None:
    # found by test_random_worlds: the search reached the goal's slice a whole
    # turn away (theta -2 pi for a goal at 0), and the last piece turned the
    # rod through the disc by 2 pi in place (certificate: -0.24 m at piece 12)
    world = World.build(
        (0.0, 0.0, 10.0, 10.0),
        [circle_obstacle((6.0956934985716344, 3.1582937101109625), 0.2409735239361947, 0)],
    )
    rod = Robot("rod", length=1.2, turns=True)
    start = np.array([3.0, 1.0, -2.0])
    goal = np.array([6.0, 3.5, 0.0])
    result = plan_path(
        PathProblem("grid", world, rod, start, goal, resolution=0.25, theta_slices=12)
    )
    assert result.certificate.ok
    path = result.path
    assert np.array_equal(path[0], start) and np.array_equal(path[-1], goal)
    width = 2.0 * math.pi / 12
    assert np.all(np.abs(np.diff(path[:, 2])[[0, -1]]) <= width / 2)  # short joining turns
    assert_turning_path_clear(path, rod, world)


def test_turning_rod_on_a_big_occupancy_is_refused_by_its_cap() -> None:
    rng = np.random.default_rng(2)
    blocked = rng.random((120, 120)) < 0.3
    blocked[:3, :3] = blocked[-3:, -3:] = False  # room for the rod at both ends
    rows = ["".join("@" if b else "." for b in row) for row in blocked]
    world = _occupancy_world(rows)
    rod = Robot("rod", length=1.0, turns=True)
    with pytest.raises(TooLarge) as err:
        plan_path(
            PathProblem(
                "grid",
                world,
                rod,
                np.array([1.5, 1.5, 0.0]),
                np.array([118.5, 118.5, 0.0]),
                theta_slices=64,
            )
        )
    assert "max_shape_work" in err.value.detail and err.value.loc == ("theta_slices",)


def test_the_time_budget_stops_growing_obstacles() -> None:
    discs = [
        circle_obstacle((0.5 + (k % 20) * 0.5, 0.5 + (k // 20) * 0.5), 0.1, k) for k in range(400)
    ]
    world = World.build((0.0, 0.0, 10.5, 10.5), discs)
    rod = Robot("rectangle", length=0.3, width=0.05, turns=True)
    started = time.perf_counter()
    with pytest.raises(SolverTimeout) as err:
        plan_path(
            PathProblem(
                "grid",
                world,
                rod,
                np.array([10.3, 10.3, 0.0]),
                np.array([10.3, 0.2, 0.0]),
                theta_slices=40,
                limits=PathLimits(time_budget=0.5),
            )
        )
    assert err.value.loc == ("time_budget",)
    assert time.perf_counter() - started < 20.0


@given(st.integers(0, 2**31 - 1), st.floats(0.05, 2.5))
def test_occupancy_dilation_is_the_exact_cell_rule(seed: int, reach: float) -> None:
    from solvers.paths.methods.grid import dilate_occupancy

    blocked = np.random.default_rng(seed).random((7, 8)) < 0.15
    dilated = dilate_occupancy(blocked, reach)
    walls = shapely.box(0, 0, 8, 7).exterior
    cells = [shapely.box(j, i, j + 1, i + 1) for i, j in zip(*np.nonzero(blocked), strict=True)]
    for i, j in np.ndindex(blocked.shape):
        square = shapely.box(j, i, j + 1, i + 1)
        gap = min([square.distance(walls), *(square.distance(c) for c in cells)])
        # blocked iff the open cell comes closer than `reach` to a blocked cell or a wall
        assert dilated[i, j] == (blocked[i, j] or gap < reach), (i, j, gap)


def test_a_start_on_the_wall_touches_but_joins() -> None:
    # clearance 0: touching the wall is allowed, as the certificate allows it
    world = room()
    start, goal = np.array([0.0, 0.0]), np.array([10.0, 10.0])
    for method in ("grid", "quadtree"):
        result = plan_path(PathProblem(method, world, Robot("point"), start, goal, resolution=0.25))
        assert result.certificate.ok and result.min_clearance == 0.0
        assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)


def test_start_equals_goal_off_a_cell_centre_is_the_empty_motion() -> None:
    p = np.array([1.3, 1.1])
    for method in ("grid", "quadtree"):
        result = plan_path(PathProblem(method, room(), Robot("point"), p, p.copy(), resolution=0.5))
        assert result.length == 0.0 and result.path.tolist() == [p.tolist(), p.tolist()]
        assert result.certificate.ok


def test_dilation_beyond_the_grid_blocks_every_cell_at_once() -> None:
    from solvers.paths.methods.grid import dilate_occupancy

    free = np.zeros((3, 5), dtype=bool)
    # a 3 x 5 grid: every cell is within 2.5 cells of a wall, as the full rule finds too
    assert dilate_occupancy(free, 2.5).all()
    assert dilate_occupancy(free, 4e8).all()  # a 1e-9 m cell under a 0.4 m robot
    assert not dilate_occupancy(free, 0.5).all()
