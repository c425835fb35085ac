"""The ``grid`` method: occupancy at a resolution, A* with octile costs.

Cells are squares of side ``r = resolution`` laid from the lower-left corner of
the bounds (or the occupancy grid's origin); cell ``(i, j)`` has centre
``origin + ((j + 1/2) r, (i + 1/2) r)``. A cell is blocked when its open square
meets a C-obstacle (:mod:`solvers.paths.raster`); for an occupancy world at
its own resolution the blocked cells are the occupancy's, dilated exactly by
the robot's radius plus the clearance. Free space is closed: for a translating
robot in a rasterized world, a cell whose square meets a C-obstacle but whose
centre lies in no C-obstacle's interior (the robot keeps at least the
clearance there, equality included) is free, and its moves are kept only where the piece
between the centres meets no C-obstacle's interior
(:func:`solvers.paths.raster.clear_moves`): a passage exactly
``2 (r + clearance)`` wide whose centreline runs through a row of centres is
found. (An aligned occupancy world and a turning robot's slices keep the
open-square rule.)

Moves go between free cell centres: straight (cost ``r``) and, with
``connectivity = 8``, diagonal (cost ``sqrt(2) r``) when both side cells are
free (unless ``corner_cutting``). A turning robot searches (slice, row, col):
turning by one slice in place costs ``TURN_WEIGHT * reach * 2 pi / n``. Its
slices are *lifted* (unwrapped, from one turn below to one turn above the
start's and goal's slices, no wrap-around): the path's theta is not wrapped,
so the search must arrive at the goal's own unwrapped slice, not at the same
slice a whole turn away (see :func:`lift_slices`). The
search is A* with the octile heuristic ``(dx + dy) + (sqrt 2 - 2) min(dx, dy)``
(admissible and consistent), compiled with numba (:mod:`solvers.paths._astar`).

With per-cell ``costs`` (multipliers ``>= 1`` on the occupancy's own cells),
a move from cell ``a`` to a neighbour ``b`` costs its length times
``(cost[a] + cost[b]) / 2`` (a joining piece likewise, between the point's cell
and the joined one) and the search minimizes the total: plain A* (jump point
search assumes uniform costs) with the octile heuristic times the smallest
cost, still admissible and consistent, so the total is the optimum.

A start or goal off a cell centre joins the lattice by a straight piece to the
centre of its own cell or of one of the 8 around it, whichever is clear with
the robot's real shape (turning robots first turn in place to the slice
heading). Collinear steps are merged, so the returned path has a vertex only
where the direction changes; its length equals the lattice cost times ``r``.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from solvers.errors import InvalidInput, NoPath
from solvers.paths._astar import Lattice, move_mask, prepared_lattice
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import Budget, PathProblem, PlannedPath, empty_motion
from solvers.paths.raster import (
    Parts,
    boundary_centres,
    clear_moves,
    rasterize,
    rasterize_cells,
)
from solvers.paths.registry import (
    GRID_OPTIONS,
    NUMBA_KERNELS,
    PATH_METHODS,
    TURNING_ROBOTS,
    USES_RESOLUTION,
)
from solvers.paths.verify import segment_clearances, sweep_tolerance

__all__ = ["GridLattice", "build_lattice", "dilate_occupancy", "plan_grid"]

#: Weight of turning in place against moving, per metre of the robot's farthest point.
TURN_WEIGHT = 0.1
#: Cells per side of the default grid when neither a resolution nor an occupancy is given.
DEFAULT_CELLS = 200


class GridLattice:
    """Blocked cells ``(slices, rows, cols)`` at ``resolution`` [m] from ``origin``."""

    def __init__(
        self,
        blocked: NDArray[np.bool_],
        origin: tuple[float, float],
        resolution: float,
        cspace: ConfigurationSpace,
        boundary: NDArray[np.bool_] | None = None,
        parts: Parts | None = None,
        costs: NDArray[np.float64] | None = None,
    ) -> None:
        self.blocked = blocked
        self.origin = origin
        self.resolution = resolution
        self.cspace = cspace
        #: free cells whose square meets a C-obstacle (their moves are checked one by one)
        self.boundary = boundary
        self.parts = parts
        #: per-cell cost multipliers ``(rows, cols)``, ``None``: uniform
        self.costs = costs

    @property
    def shape(self) -> tuple[int, int, int]:
        """``(slices, rows, cols)``."""
        s, r, c = self.blocked.shape
        return int(s), int(r), int(c)

    def centre(self, i: int, j: int) -> tuple[float, float]:
        """Centre [m] of cell ``(i, j)``."""
        r = self.resolution
        return (self.origin[0] + (j + 0.5) * r, self.origin[1] + (i + 0.5) * r)

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """Cell containing ``(x, y)`` (points on the far edges go to the last cell)."""
        _, rows, cols = self.shape
        j = min(cols - 1, max(0, math.floor((x - self.origin[0]) / self.resolution)))
        i = min(rows - 1, max(0, math.floor((y - self.origin[1]) / self.resolution)))
        return int(i), int(j)


def _resolution(problem: PathProblem) -> float:
    occupancy = problem.world.occupancy
    if problem.resolution is not None:
        return float(problem.resolution)
    if occupancy is not None:
        return occupancy.resolution
    x0, y0, x1, y1 = problem.world.bounds
    return max(x1 - x0, y1 - y0) / DEFAULT_CELLS


def dilate_occupancy(blocked: NDArray[np.bool_], reach_cells: float) -> NDArray[np.bool_]:
    """Cells whose open square comes closer than ``reach_cells`` to a blocked square or a wall.

    Two cells ``(di, dj)`` apart are ``hypot(max(|di| - 1, 0), max(|dj| - 1, 0))``
    cells apart; a wall is ``i`` cells below row ``i`` (and so on).
    """
    if reach_cells <= 0.0:
        return blocked.copy()
    if reach_cells > max(blocked.shape):
        # every cell is closer than that to a wall (at most half the side away): all blocked,
        # without a structuring element of (2 reach + 3)^2 cells
        return np.ones_like(blocked, dtype=bool)
    k = math.ceil(reach_cells) + 1
    offsets = np.arange(-k, k + 1)
    gap_i = np.maximum(np.abs(offsets) - 1, 0)
    gap = np.hypot(gap_i[:, None], gap_i[None, :])
    out = ndimage.binary_dilation(blocked, structure=gap < reach_cells)
    rows, cols = blocked.shape
    wall_i = np.minimum(np.arange(rows), np.arange(rows)[::-1])
    wall_j = np.minimum(np.arange(cols), np.arange(cols)[::-1])
    out[wall_i < reach_cells, :] = True
    out[:, wall_j < reach_cells] = True
    return np.asarray(out, dtype=bool)


def build_lattice(problem: PathProblem, cspace: ConfigurationSpace, budget: Budget) -> GridLattice:
    """Rasterize the C-space at the problem's resolution (see the module docstring)."""
    lattice = _rasterized(problem, cspace, budget)
    if problem.costs is not None:
        occupancy = problem.world.occupancy
        own_grid = (
            occupancy is not None
            and lattice.resolution == occupancy.resolution
            and lattice.origin == occupancy.origin
            and lattice.shape[1:] == occupancy.shape == problem.costs.shape
        )
        if not own_grid:
            raise InvalidInput(
                f"costs are per cell of the occupancy grid: the search must run at the "
                f"occupancy's own resolution, not {lattice.resolution:g} m; leave resolution "
                "out or set it to the occupancy's",
                loc=("costs",),
                extras={"resolution": lattice.resolution},
            )
        lattice.costs = problem.costs
    return lattice


def _rasterized(problem: PathProblem, cspace: ConfigurationSpace, budget: Budget) -> GridLattice:
    world = problem.world
    r = _resolution(problem)
    occupancy = world.occupancy
    x0, y0, x1, y1 = world.bounds
    origin = (x0, y0) if occupancy is None else occupancy.origin
    rows = max(1, math.ceil((y1 - origin[1]) / r - 1e-9))
    cols = max(1, math.ceil((x1 - origin[0]) / r - 1e-9))
    slices = cspace.theta_slices if cspace.turning else 1
    problem.limits.check_cells(
        rows * cols * slices,
        f"grid at resolution {r:g} m ({rows} x {cols} cells x {slices} slices)",
        ("resolution",),
    )
    aligned = (
        occupancy is not None
        and r == occupancy.resolution
        and occupancy.shape == (rows, cols)
        and occupancy.bounds == world.bounds
        and not cspace.turning
        and not problem.robot.elongated
    )
    if aligned:
        assert occupancy is not None
        reach = problem.robot.inflation + problem.clearance
        blocked = dilate_occupancy(occupancy.blocked, reach / r)[None]
    else:
        problem.limits.check_shapes(len(world.all_obstacles), slices)
        if not cspace.turning:
            parts = Parts(cspace.parts())
            budget.check("rasterizing the grid")
            layer, mixed = rasterize_cells(parts, origin, r, (rows, cols), budget.check)
            ci, cj = np.nonzero(mixed)
            on = boundary_centres(parts, origin, r, ci, cj)
            boundary = np.zeros_like(layer)
            boundary[ci[on], cj[on]] = True
            return GridLattice((layer & ~boundary)[None], origin, r, cspace, boundary, parts)
        layers = []
        for k in range(slices):
            budget.check("rasterizing the grid")
            parts = Parts(cspace.parts(k))
            layers.append(rasterize(parts, origin, r, (rows, cols), budget.check))
        blocked = np.stack(layers)
    return GridLattice(blocked, origin, r, cspace)


def lift_slices(free: NDArray[np.bool_], low: int, high: int) -> NDArray[np.bool_]:
    """Free cells of the unwrapped slices ``low .. high``, then one blocked layer.

    Layer ``t`` is slice ``(low + t) mod n``; the last layer is all blocked so
    that the search's wrap-around (from the top layer to the bottom one) never
    joins two layers whose unwrapped headings differ by a multiple of 2 pi.
    """
    n, rows, cols = free.shape
    layers = free[np.arange(low, high + 1) % n]
    return np.concatenate([layers, np.zeros((1, rows, cols), dtype=bool)])


def _nearest_angle(theta: float, reference: float) -> float:
    """Shift ``reference`` by a multiple of 2 pi to lie within pi of ``theta``."""
    return reference + 2.0 * math.pi * round((theta - reference) / (2.0 * math.pi))


Joint = tuple[tuple[int, int, int], float, list[NDArray[np.float64]]]
"""A lattice node, the cost [cells] of joining it, and the pieces from the point to its centre."""


def _joints(
    problem: PathProblem, lattice: GridLattice, point: NDArray[np.float64], which: str
) -> list[Joint]:
    """Lattice nodes that ``point`` joins by clear straight pieces.

    Candidates are the point's own cell and, unless the point is that free
    cell's centre, the 8 around it (a turning robot
    first turns in place to the heading of its slice); each piece is checked
    with the robot's real shape. Raises when none is clear.
    """
    cspace = lattice.cspace
    _, rows, cols = lattice.shape
    r = lattice.resolution
    ci, cj = lattice.cell_of(point[0], point[1])
    k = cspace.slice_of(float(point[2])) if cspace.turning else 0
    joints: list[Joint] = []
    at_centre = lattice.centre(ci, cj) == (point[0], point[1]) and not lattice.blocked[k, ci, cj]
    if at_centre and not cspace.turning:
        # on the lattice already: the joining piece has length 0, and the dispatcher has
        # checked the point's own clearance (>= problem.clearance, the robot's real shape)
        return [((k, ci, cj), 0.0, [point, np.array([point[0], point[1]])])]
    reach = 0 if at_centre else 1  # a point at a free centre is on the lattice already
    for i in range(max(0, ci - reach), min(rows, ci + reach + 1)):
        for j in range(max(0, cj - reach), min(cols, cj + reach + 1)):
            if lattice.blocked[k, i, j]:
                continue
            cx, cy = lattice.centre(i, j)
            cost = math.dist((cx, cy), (point[0], point[1])) / r
            if lattice.costs is not None:  # the piece from the point's cell to cell (i, j)
                cost *= 0.5 * float(lattice.costs[ci, cj] + lattice.costs[i, j])
            if cspace.turning:
                theta_k = _nearest_angle(float(point[2]), cspace.slice_theta(k))
                turned = np.array([point[0], point[1], theta_k])
                pieces = [point, turned, np.array([cx, cy, theta_k])]
                cost += _turn_cost(problem, cspace) * abs(theta_k - point[2]) / cspace.slice_width
            else:
                pieces = [point, np.array([cx, cy])]
            chain = np.array(pieces)
            if np.all(segment_clearances(chain, problem.world, problem.robot) >= problem.clearance):
                joints.append(((k, i, j), cost, pieces))
    if joints:
        joints.sort(key=lambda joint: joint[1])
        return joints
    where = ", ".join(f"{float(v):g}" for v in point)
    raise NoPath(
        f"{which} = [{where}] is clear, but no free grid cell at resolution {r:g} m "
        "around it can be reached in a straight line; use a finer resolution",
        loc=(which,),
    )


def _turn_cost(problem: PathProblem, cspace: ConfigurationSpace) -> float:
    """Cost [cells] of turning by one slice in place."""
    if not cspace.turning:
        return 1.0
    step = TURN_WEIGHT * problem.robot.reach * cspace.slice_width / _resolution(problem)
    return max(step, 1e-6)


def _merge_straight_runs(nodes: NDArray[np.int64]) -> NDArray[np.int64]:
    """Drop interior lattice nodes whose incoming and outgoing moves are the same move."""
    if len(nodes) < 3:
        return nodes
    steps = np.diff(nodes, axis=0)
    keep = np.ones(len(nodes), dtype=bool)
    keep[1:-1] = np.any(steps[1:] != steps[:-1], axis=1)
    return nodes[keep]


Joints = list[Joint]


def _lift(
    problem: PathProblem, lattice: GridLattice, starts: Joints, goals: Joints
) -> tuple[NDArray[np.bool_], Joints, Joints]:
    """Free nodes to search, and the joints on them (a turning robot's slices unwrapped)."""
    cspace = lattice.cspace
    free = ~lattice.blocked
    if not cspace.turning:
        return free, starts, goals
    slices, rows, cols = lattice.shape
    # unwrapped slice of each joint's heading (joint pieces end at a slice centre)
    lifted_start = round(float(starts[0][2][-1][2]) / cspace.slice_width)
    lifted_goal = round(float(goals[0][2][-1][2]) / cspace.slice_width)
    low = min(lifted_start, lifted_goal) - slices
    high = max(lifted_start, lifted_goal) + slices
    problem.limits.check_cells(
        rows * cols * (high - low + 2),
        f"grid at resolution {lattice.resolution:g} m ({rows} x {cols} cells x "
        f"{high - low + 1} unwrapped heading slices from the start's to the goal's, "
        "one turn either side)",
        ("resolution",),
    )
    lifted_starts = [((lifted_start - low, i, j), c, p) for (_, i, j), c, p in starts]
    lifted_goals = [((lifted_goal - low, i, j), c, p) for (_, i, j), c, p in goals]
    return lift_slices(free, low, high), lifted_starts, lifted_goals


def _search(
    problem: PathProblem,
    lattice: GridLattice,
    free: NDArray[np.bool_],
    starts: Joints,
    goals: Joints,
) -> tuple[NDArray[np.int64], int, float, bool]:
    """Lattice nodes from a start joint to a goal joint, expanded count, cost, whether JPS ran.

    Raises :class:`NoPath` when the start's free region does not reach the goal.
    """
    diagonal = problem.connectivity == 8
    turn_cost = _turn_cost(problem, lattice.cspace)
    ends = ([(node, c) for node, c, _ in starts], [(node, c) for node, c, _ in goals])
    if lattice.costs is not None:
        # weighted A* (jump point search assumes uniform costs); never a shared lattice
        search = Lattice(
            free, diagonal=diagonal, corner_cutting=problem.corner_cutting, weights=lattice.costs
        )
        nodes, expanded, cost = search.search(*ends, turn_cost=turn_cost)
        jump_points = False
    elif lattice.boundary is not None and lattice.parts is not None and lattice.boundary.any():
        # freed boundary cells keep only their proven-clear moves: a private lattice
        base = move_mask(free, diagonal, problem.corner_cutting)[0]
        moves = clear_moves(
            lattice.parts, lattice.origin, lattice.resolution, free[0], lattice.boundary, base
        )[None]
        search = Lattice(
            free, diagonal=diagonal, corner_cutting=problem.corner_cutting, moves=moves
        )
        nodes, expanded, cost = search.search(*ends, turn_cost=turn_cost)
        jump_points = search.jump_points
    else:
        with prepared_lattice(
            free, diagonal=diagonal, corner_cutting=problem.corner_cutting
        ) as prepared:
            nodes, expanded, cost = prepared.search(*ends, turn_cost=turn_cost)
            jump_points = prepared.jump_points
    if len(nodes) == 0:
        _, rows, cols = lattice.shape
        raise NoPath(
            f"no path on the {rows} x {cols} grid at resolution {lattice.resolution:g} m "
            f"({connectivity_text(problem)}): the start's free region does not reach the goal "
            f"after expanding {expanded} cells",
            loc=("goal",),
            extras={"expanded": expanded},
        )
    return nodes, expanded, cost, jump_points


def _trace(
    problem: PathProblem,
    lattice: GridLattice,
    nodes: NDArray[np.int64],
    starts: Joints,
    goals: Joints,
) -> NDArray[np.float64]:
    """The request's path: start joint, merged lattice runs, goal joint; ends exact."""
    cspace = lattice.cspace
    r = lattice.resolution
    start_pieces = next(p for node, _, p in starts if node == tuple(nodes[0]))
    goal_pieces = next(p for node, _, p in goals if node == tuple(nodes[-1]))
    walk = _merge_straight_runs(nodes)
    xs = lattice.origin[0] + (walk[:, 2] + 0.5) * r
    ys = lattice.origin[1] + (walk[:, 1] + 0.5) * r
    if cspace.turning:
        # layers are unwrapped slices: the walk arrives at the goal joint's own heading
        first = float(start_pieces[-1][2])
        thetas = first + (walk[:, 0] - walk[0, 0]) * cspace.slice_width
        # the goal's layer at the goal joint's heading exactly (no rounding drift)
        thetas[walk[:, 0] == walk[-1, 0]] = float(goal_pieces[-1][2])
        body = np.column_stack([xs, ys, thetas])
        tail = [goal_pieces[1], problem.goal]
    else:
        body = np.column_stack([xs, ys])
        tail = [problem.goal]
    rows_out = [*start_pieces[:-1], *body, *tail]
    path = _dedupe(np.array(rows_out, dtype=float))
    if len(path) == 1:  # start == goal: one piece of length 0
        path = np.vstack([path, path])
    path[0] = problem.start
    path[-1] = problem.goal
    return path


def _report(
    problem: PathProblem, lattice: GridLattice, cost: float, expanded: int
) -> tuple[list[str], dict[str, object] | None]:
    """The notes of the answer, and the cells for drawing when the request asked for them."""
    slices, rows, cols = lattice.shape
    r = lattice.resolution
    what = "weighted cost" if lattice.costs is not None else "lattice cost"
    notes = [
        f"{rows} x {cols} cells of {r:g} m" + (f" x {slices} heading slices" if slices > 1 else ""),
        f"{what} {cost * r:.12g} m (joining pieces included)",
    ]
    if lattice.cspace.turning:
        notes.append(f"sweep tolerance {sweep_tolerance(problem.world):.3g} m kept as margin")
    if not problem.debug:
        return notes, None
    debug: dict[str, object] = {
        "cells": {
            "origin": list(lattice.origin),
            "resolution": r,
            "rows": rows,
            "cols": cols,
            "blocked": ["".join("@" if b else "." for b in row) for row in lattice.blocked[0]]
            if rows * cols <= 250_000
            else [],
        },
        "expanded": expanded,
    }
    return notes, debug


@PATH_METHODS.register(
    "grid",
    fields={"resolution", "connectivity", "corner_cutting", "theta_slices", "costs"},
    flags={TURNING_ROBOTS, USES_RESOLUTION, GRID_OPTIONS, NUMBA_KERNELS},
    summary="A* / jump point search on an occupancy lattice, octile costs",
)
def plan_grid(problem: PathProblem, cspace: ConfigurationSpace, budget: Budget) -> PlannedPath:
    """Plan on the occupancy lattice (see the module docstring): one step per function."""
    if (empty := empty_motion(problem)) is not None:
        empty.cost = 0.0 if problem.costs is not None else None
        return empty
    t0 = time.perf_counter()
    lattice = build_lattice(problem, cspace, budget)
    t1 = time.perf_counter()
    starts = _joints(problem, lattice, problem.start, "start")
    goals = _joints(problem, lattice, problem.goal, "goal")
    budget.check("connecting the start and goal")
    free, starts, goals = _lift(problem, lattice, starts, goals)
    nodes, expanded, cost, jump_points = _search(problem, lattice, free, starts, goals)
    t2 = time.perf_counter()
    path = _trace(problem, lattice, nodes, starts, goals)
    notes, debug = _report(problem, lattice, cost, expanded)
    weighted = lattice.costs is not None
    return PlannedPath(
        path=path,
        formulation=f"shortest path on a {problem.connectivity}-connected grid, "
        + ("per-cell weighted octile costs, " if weighted else "octile costs, ")
        + ("corner cutting allowed" if problem.corner_cutting else "no corner cutting"),
        solver="waypath jump point search (numba)" if jump_points else "waypath A* (numba)",
        iterations=expanded,
        notes=notes,
        timings={"rasterize": t1 - t0, "search": t2 - t1},
        debug=debug,
        cost=cost * lattice.resolution if weighted else None,
    )


def connectivity_text(problem: PathProblem) -> str:
    """Human summary of the move set."""
    cut = "corner cutting" if problem.corner_cutting else "no corner cutting"
    return f"{problem.connectivity}-connected, {cut}"


def _dedupe(path: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop consecutive repeated rows."""
    if len(path) < 2:
        return path
    keep = np.ones(len(path), dtype=bool)
    keep[1:] = np.any(np.diff(path, axis=0) != 0.0, axis=1)
    return path[keep]
