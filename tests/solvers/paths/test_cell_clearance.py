"""The array clearance of paths on occupancy worlds against shapely on the cells themselves."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from solvers.errors import NoPath
from solvers.paths import PathProblem, Robot, World, occupancy_from_rows, plan_path, verify_path
from solvers.paths._astar import Lattice, prepared_lattice
from solvers.paths.cell_clearance import grid_clearance
from solvers.paths.world import circle_obstacle


def _world(blocked: np.ndarray, resolution: float, origin: np.ndarray) -> World:
    rows = ["".join("@" if b else "." for b in row) for row in blocked]
    grid = occupancy_from_rows(rows, resolution, origin, 10**6)
    return World.build(grid.bounds, grid.obstacles(), grid)


def _oracle(path: np.ndarray, world: World) -> np.ndarray:
    """Per piece: shapely's distance to the blocked cells (one box each) and to the walls."""
    grid = world.occupancy
    assert grid is not None
    r, (ox, oy) = grid.resolution, grid.origin
    i, j = np.nonzero(grid.blocked)
    boxes = shapely.box(ox + j * r, oy + i * r, ox + (j + 1) * r, oy + (i + 1) * r)
    cells = shapely.union_all(boxes)
    x0, y0, x1, y1 = world.bounds
    walls = shapely.box(x0, y0, x1, y1).exterior
    pieces = shapely.linestrings(np.stack([path[:-1], path[1:]], axis=1))
    to_cells = shapely.distance(pieces, cells) if len(i) else np.full(len(pieces), np.inf)
    return np.minimum(to_cells, shapely.distance(pieces, walls))


def _random_case(rng: np.random.Generator) -> tuple[World, np.ndarray]:
    rows, cols = (int(v) for v in rng.integers(3, 30, 2))
    resolution = float(rng.choice([1.0, 0.25, 0.7, 3.0]))
    origin = rng.uniform(-50.0, 50.0, 2)
    blocked = rng.random((rows, cols)) < rng.uniform(0.0, 0.1)
    world = _world(blocked, resolution, origin)
    x0, y0, x1, y1 = world.bounds
    count = int(rng.integers(2, 9))
    path = np.column_stack([rng.uniform(x0, x1, count), rng.uniform(y0, y1, count)])
    if rng.random() < 0.5:  # on cell centres, as grid paths are
        path = (np.floor((path - origin) / resolution) + 0.5) * resolution + origin
    return world, path


def test_exact_against_shapely_on_random_grids() -> None:
    rng = np.random.default_rng(7)
    measured = refused = 0
    for _ in range(400):
        world, path = _random_case(rng)
        robot = Robot("circle", radius=0.05) if rng.random() < 0.3 else Robot("point")
        want = _oracle(path, world)
        scale = max(1.0, float(np.max(np.abs(path))))
        for every_piece in (False, True):
            got = grid_clearance(path, world, robot, every_piece=every_piece)
            if got is None:
                # only when a piece touches or enters a blocked cell
                assert float(np.min(want)) <= 1e-12 * scale
                refused += 1
                continue
            measured += 1
            assert got.minimum == pytest.approx(float(np.min(want)), abs=1e-12 * scale)
            assert got.piece in np.flatnonzero(want <= np.min(want) + 1e-12 * scale)
            if every_piece:
                np.testing.assert_allclose(got.per_piece, want, atol=1e-12 * scale, rtol=0)
            else:  # a lower bound everywhere, exact up to its bound
                assert np.all(got.per_piece <= want + 1e-12 * scale)
                exact = want <= got.bound
                np.testing.assert_allclose(
                    got.per_piece[exact], want[exact], atol=1e-12 * scale, rtol=0
                )
    assert measured > 250 and refused > 50, (measured, refused)


def test_paths_hugging_walls_on_a_maze_like_grid() -> None:
    rng = np.random.default_rng(3)
    blocked = rng.random((40, 40)) < 0.3
    blocked[0], blocked[-1] = False, False
    world = _world(blocked, 0.5, np.array([2.0, -1.0]))
    free = np.argwhere(~blocked)
    for _ in range(20):
        a, b = free[rng.choice(len(free), 2, replace=False)]
        start = np.array([2.0 + (a[1] + 0.5) * 0.5, -1.0 + (a[0] + 0.5) * 0.5])
        goal = np.array([2.0 + (b[1] + 0.5) * 0.5, -1.0 + (b[0] + 0.5) * 0.5])
        try:
            result = plan_path(PathProblem("grid", world, Robot("point"), start, goal))
        except NoPath:  # disconnected pairs are fine here
            continue
        got = grid_clearance(result.path, world, Robot("point"), every_piece=True)
        assert got is not None
        np.testing.assert_allclose(got.per_piece, _oracle(result.path, world), atol=1e-12)
        check = next(c for c in result.certificate.checks if c.quantity == "distance")
        assert check.actual == pytest.approx(float(np.min(_oracle(result.path, world))), abs=1e-12)
        assert "blocked cells" in check.note


def test_touching_or_entering_falls_back_to_shapely() -> None:
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[2, 2] = True
    world = _world(blocked, 1.0, np.zeros(2))
    through = np.array([[0.5, 2.5], [4.5, 2.5]])  # crosses the cell
    corner = np.array([[0.5, 0.5], [2.0, 2.0]])  # ends at its corner
    for path in (through, corner):
        assert grid_clearance(path, world, Robot("point")) is None
        cert = verify_path(path, world, Robot("point"), 0.0, path[0], path[-1])
        clearance = next(c for c in cert.checks if c.quantity == "distance")
        assert clearance.note.startswith("shapely")
    deep = verify_path(through, world, Robot("point"), 0.0, through[0], through[-1])
    assert not deep.ok and deep.min_clearance == pytest.approx(-0.5)


def test_not_applicable_worlds() -> None:
    blocked = np.zeros((4, 4), dtype=bool)
    blocked[1, 1] = True
    world = _world(blocked, 1.0, np.zeros(2))
    path = np.array([[0.5, 3.5], [3.5, 3.5]])
    assert grid_clearance(path, world, Robot("point")) is not None
    assert grid_clearance(path, world, Robot("rod", length=0.2)) is None
    outside = np.array([[0.5, 3.5], [4.5, 3.5]])
    assert grid_clearance(outside, world, Robot("point")) is None
    grid = world.occupancy
    assert grid is not None
    wider = World.build((0.0, 0.0, 6.0, 6.0), grid.obstacles(), grid)  # bounds beyond the cells
    assert grid_clearance(path, wider, Robot("point")) is None
    extra = World.build(grid.bounds, [*grid.obstacles(), circle_obstacle([3.0, 3.0], 0.2, 0)], grid)
    assert grid_clearance(path, extra, Robot("point")) is None


def test_empty_grid_measures_the_walls() -> None:
    world = _world(np.zeros((3, 6), dtype=bool), 1.0, np.zeros(2))
    path = np.array([[0.5, 1.5], [5.0, 1.5], [5.9, 0.4]])
    got = grid_clearance(path, world, Robot("circle", radius=0.1), every_piece=True)
    assert got is not None and got.nearest == "the workspace bounds"
    np.testing.assert_allclose(got.per_piece, _oracle(path, world), atol=1e-15)


def test_prepared_lattice_is_shared_and_never_used_twice_at_once() -> None:
    free = np.ones((1, 6, 6), dtype=bool)
    free[0, 2, 1:5] = False
    with prepared_lattice(free.copy()) as first:
        with prepared_lattice(free.copy()) as busy:  # same map while the first is in use
            assert busy is not first
        nodes, _, cost = first.search([((0, 0, 0), 0.0)], [((0, 5, 5), 0.0)])
    with prepared_lattice(free.copy()) as again:
        assert again is first
    fresh = Lattice(free).search([((0, 0, 0), 0.0)], [((0, 5, 5), 0.0)])
    np.testing.assert_array_equal(nodes, fresh[0])
    assert cost == fresh[2]
    with prepared_lattice(free, diagonal=False) as four:
        assert four is not first
