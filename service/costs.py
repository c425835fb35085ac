"""Cost estimates before solving: refuse with 413 what cannot fit its budget.

A planner call that cannot end within its budget only wastes a planner slot
until the pool kills it (and memory on the way: a ``min_jerk`` QP of 300
waypoints x 16 joints swung between 2 and 11.5 GB). Before such a call is
admitted, its work is estimated from the request's size alone, in units of
about 1 ms on one unloaded core, and refused with a 413 ``too-large`` problem
naming the estimate, the cap and the setting when it exceeds
``max_work_per_second`` x the call's budget [s].

Every model below was measured on this project's 2-core machine (in process,
plan + certificate + answer, the largest sizes the schemas allow):

- ``min_jerk`` with limits: joints x u^2, ``u = (N - 1)(degree + 1)``
  (:func:`solvers.trajectory.min_jerk_work`; 10 x 16 snap ran 71 s).
- ``time_optimal`` through waypoints: N x (7 + 0.5 joints) (1000 x 6: 10.2 s,
  1000 x 16: 15.4 s, 100 x 16: 1.3 s).
- the other trajectory methods (banded or closed-form, the certificate
  dominating): 0.25 x N x joints (cubic 1000 x 16: 3.8 s, quintic 2.6 s).
- ``visibility``: 0.02 x V^2 over the obstacles' vertices V (one 1000-vertex
  star polygon: 19.5 s, 100 vertices 0.12 s; 400 random boxes, V = 1600:
  3.5 s, 15 times under the estimate: the worst measured case sets it).
- ``potential_field``: max_iterations x (0.04 + 1e-4 V) (a descent stuck
  among 100 and 400 boxes ran its 20,000 steps in 1.8 and 3.8 s).
- ``grid``: cells x heading slices / 8000 (4 million cells, one slice:
  0.5 s), plus 0.1 per obstacle vertex and slice.
- ``quadtree``: cells / 8000 plus 0.065 x the sum over obstacles of the
  cells along their boundary x vertices^0.25 (one 1000-vertex zigzag
  polygon at 0.1 m cells: 45 s; 100 vertices: 2.5 s).
- ``triangulation``: 0.0032 x V^1.57 (one polygon of 1000 and 4000 vertices:
  0.17 and 1.5 s); ``topological``: 0.013 x V^1.55 (0.6 and 5.0 s).

The default cap (``max_work_per_second`` 50,000, some 50 times what a budget
holds) turns away only the hopeless; a request under it that still runs long
stops on its budget with ``solver-timeout``, or is killed by the pool.
Operators who want "refuse what will not fit on an idle core" set it to
1000.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from schemas.arm import ArmPlanRequest
from schemas.navigation import NavigationGrid, SimulationRequest
from schemas.paths import PathRequest
from schemas.scenes import MoveItScene
from solvers.errors import TooLarge
from solvers.trajectory import min_jerk_work

__all__ = [
    "INLINE_METHODS",
    "Estimate",
    "arm_estimate",
    "path_estimate",
    "refuse_costly_arm",
    "refuse_costly_path",
    "refuse_costly_simulation",
    "refuse_costly_trajectory",
    "refuse_over_cap",
    "runs_inline",
    "sensed_range_cells",
    "simulation_estimate",
    "trajectory_estimate",
]

#: Vertices of the polygon a circle obstacle becomes (``circumscribed_disc``'s order).
CIRCLE_VERTICES = 64
#: Default ``max_iterations`` of ``potential_field`` (``solvers.paths.methods.potential_field``).
POTENTIAL_ITERATIONS = 20_000
#: Occupancy characters as bits: free (``.``, ``G``, ``S``) ``0``, any other ASCII ``1``.
_AS_BITS = str.maketrans({chr(c): "0" if chr(c) in ".GS" else "1" for c in range(128)})
_NOT_ZERO = re.compile("[^0]")
#: Grid cells a path method reaches when the request gives no ``resolution`` (its caps).
DEFAULT_CELLS = 4_000_000


@dataclass(frozen=True)
class Estimate:
    """The estimated work of one planner call [units of about 1 ms on one unloaded core]."""

    work: float
    what: str  # "visibility with 1,600 obstacle vertices"
    model: str  # how ``work`` was computed, for the problem's detail
    loc: tuple[str | int, ...]  # the field to shrink
    advice: str


def refuse_over_cap(estimate: Estimate | None, budget: float, work_per_second: float) -> None:
    """Raise :class:`TooLarge` when ``estimate`` exceeds ``work_per_second x budget``.

    ``budget`` [s]: the call's deadline; ``work_per_second``: the setting
    ``max_work_per_second`` (0: no estimate).
    """
    if estimate is None or work_per_second <= 0:
        return
    cap = work_per_second * budget
    if estimate.work <= cap:
        return
    raise TooLarge(
        f"{estimate.what} is an estimated {estimate.work:,.0f} units of work ({estimate.model}, "
        f"about 1 ms each on one core); the cap for a budget of {budget:g} s is {cap:,.0f} "
        f"(max_work_per_second = {work_per_second:g} per second of budget): {estimate.advice}",
        loc=estimate.loc,
        extras={"limit": cap, "estimate": estimate.work, "time_budget": budget},
    )


def trajectory_estimate(
    method: str, waypoints: int, joints: int, *, objective: str, limited: bool
) -> Estimate:
    """The work of a joint-space request of ``waypoints x joints`` with ``method``."""
    advice = "use fewer waypoints or joints per request, or split the motion"
    size = f"{waypoints} waypoints x {joints} joints"
    if method == "min_jerk":
        kind = "with limits" if limited else "without limits"
        model = (
            "joints x coefficients per joint squared"
            if limited
            else "(coefficients per joint)^3 / 1.4e6"
        )
        return Estimate(
            min_jerk_work(waypoints, joints, objective, limited),
            f"min_jerk (objective {objective}, {kind}) with {size}",
            model,
            ("waypoints",),
            advice,
        )
    if method == "time_optimal" and waypoints > 2:
        return Estimate(
            waypoints * (7.0 + 0.5 * joints),
            f"time_optimal through {size}",
            "waypoints x (7 + 0.5 joints)",
            ("waypoints",),
            advice,
        )
    return Estimate(
        0.25 * waypoints * joints,
        f"{method} with {size}",
        "0.25 x waypoints x joints",
        ("waypoints",),
        advice,
    )


#: Methods whose two-waypoint plan is a closed form for the given times.
INLINE_METHODS = ("linear", "cubic", "quintic")


def runs_inline(
    method: str,
    waypoints: int,
    joints: int,
    span: float | None,
    sample_rate: float,
    max_numbers: int,
) -> bool:
    """Whether a request is small enough to plan in the server process, without the hop.

    A two-waypoint ``linear``, ``cubic`` or ``quintic`` with its times given
    is a closed form: plan, certificate and answer took 0.2 to 0.5 ms (2 to 6
    joints, in process, load average 4), less than the hop to a planner
    process and back. Its samples (``span`` [s] x ``sample_rate``, three
    numbers a joint each) must stay under ``max_numbers`` (the setting
    ``inline_max_numbers``; 0: every call goes to the pool).
    """
    if max_numbers <= 0 or method not in INLINE_METHODS or waypoints != 2 or span is None:
        return False
    samples = span * sample_rate + 2.0 if sample_rate > 0 else 0.0
    return samples * joints * 3 <= max_numbers


def refuse_costly_trajectory(
    method: str,
    waypoints: int,
    joints: int,
    *,
    objective: str,
    limited: bool,
    budget: float,
    work_per_second: float,
) -> None:
    """Raise :class:`TooLarge` when a joint-space request's estimated work exceeds its cap."""
    estimate = trajectory_estimate(method, waypoints, joints, objective=objective, limited=limited)
    refuse_over_cap(estimate, budget, work_per_second)


def _vertices(request: PathRequest) -> int:
    """The obstacles' vertices: polygons as given, boxes 4, circles their polygon's.

    An occupancy grid adds 4 a run of blocked cells in a row (each run is a
    rectangle before the runs merge), counted from its rows' characters.
    """
    count = 0
    for spec in request.obstacles:
        if spec.type == "polygon":
            count += len(spec.vertices)
        elif spec.type == "circle":
            count += CIRCLE_VERTICES
        else:
            count += 4
    rows = getattr(request.occupancy, "rows", None)
    if isinstance(rows, list):
        for row in rows:
            count += 4 * _blocked_runs(row)
    return count


def _blocked_runs(row: str) -> int:
    """Runs of blocked characters (anything but ``.``, ``G``, ``S``) in one occupancy row.

    The row becomes ``0`` (free) and ``1`` (blocked) in C (``str.translate``);
    a run starts at the row's first ``1`` or at every ``01``.
    """
    bits = row.translate(_AS_BITS)
    if not row.isascii():
        bits = _NOT_ZERO.sub("1", bits)
    return bits.count("01") + bits.startswith("1")


def _cells(request: PathRequest) -> float:
    """Grid cells of the search: the bounds over the resolution, or the occupancy's cells."""
    rows = getattr(request.occupancy, "rows", None)
    if isinstance(rows, list) and request.resolution is None:
        return float(len(rows) * max(len(r) for r in rows))
    if request.bounds is not None and request.resolution is not None:
        x0, y0, x1, y1 = request.bounds
        return math.ceil(abs(x1 - x0) / request.resolution) * math.ceil(
            abs(y1 - y0) / request.resolution
        )
    return float(DEFAULT_CELLS)


def path_estimate(request: PathRequest) -> Estimate:
    """The work of a path (or plan) request's search, from its obstacles and grid."""
    vertices = _vertices(request)
    method = request.method
    turning = len(request.start) == 3
    if method == "visibility":
        return Estimate(
            0.02 * vertices**2,
            f"visibility with {vertices:,} obstacle vertices",
            "0.02 x vertices^2",
            ("obstacles",),
            "use fewer or simpler obstacles, or the triangulation method",
        )
    if method == "potential_field":
        iterations = int(request.options.get("max_iterations", POTENTIAL_ITERATIONS))
        return Estimate(
            iterations * (0.04 + 1e-4 * vertices),
            f"potential_field with {vertices:,} obstacle vertices and {iterations:,} iterations",
            "max_iterations x (0.04 + 1e-4 x vertices)",
            ("obstacles",),
            "use fewer obstacles or a smaller max_iterations",
        )
    if method == "quadtree":
        cells = _cells(request)
        boundary = _boundary_work(request, _cell_size(request, cells))
        return Estimate(
            cells / 8000.0 + 0.065 * boundary,
            f"quadtree over {cells:,.0f} cells with {vertices:,} obstacle vertices",
            "cells / 8000 + 0.065 x the sum over obstacles of boundary cells x vertices^0.25",
            ("resolution",),
            "use a coarser resolution or simpler obstacles",
        )
    if method == "grid":
        slices = request.theta_slices if turning else 1
        cells = _cells(request)
        return Estimate(
            cells * slices / 8000.0 + 0.1 * vertices * slices,
            f"grid over {cells:,.0f} cells x {slices} heading slices with {vertices:,} "
            "obstacle vertices",
            "cells x slices / 8000 + 0.1 x vertices x slices",
            ("resolution",),
            "use a coarser resolution, fewer theta_slices or fewer obstacles",
        )
    if method == "triangulation":
        return Estimate(
            0.0032 * vertices**1.57,
            f"triangulation with {vertices:,} obstacle vertices",
            "0.0032 x vertices^1.57",
            ("obstacles",),
            "use fewer or simpler obstacles",
        )
    return Estimate(
        0.013 * vertices**1.55,
        f"{method} with {vertices:,} obstacle vertices",
        "0.013 x vertices^1.55",
        ("obstacles",),
        "use fewer or simpler obstacles",
    )


def _cell_size(request: PathRequest, cells: float) -> float:
    """The search's cell side [m]: the request's resolution, else the bounds over ``cells``."""
    if request.resolution is not None:
        return float(request.resolution)
    if request.bounds is not None:
        x0, y0, x1, y1 = request.bounds
        return max(math.sqrt(abs((x1 - x0) * (y1 - y0)) / cells), 1e-9)
    return 1.0  # an occupancy grid's own cells


def _boundary_work(request: PathRequest, cell: float) -> float:
    """Sum over the obstacles of the cells along their boundary x vertices^0.25.

    A quadtree splits every cell its obstacles' boundaries cross and tests it
    against the obstacle's edges: a 1000-vertex zigzag polygon of 12,000 m
    boundary at 0.1 m cells ran 45 s, 100 vertices (1,210 m) 2.5 s (this
    term, x 0.065); 400 boxes at 0.5 m cells 0.14 s (estimated 0.34 s).
    """
    total = 0.0
    for spec in request.obstacles:
        if spec.type == "polygon":
            points = np.asarray(spec.vertices, dtype=float)
            perimeter = float(np.linalg.norm(points - np.roll(points, 1, axis=0), axis=1).sum())
            count = len(spec.vertices)
        elif spec.type == "circle":
            perimeter, count = 2.0 * math.pi * spec.radius, CIRCLE_VERTICES
        else:
            perimeter, count = 2.0 * (spec.size[0] + spec.size[1]), 4
        total += (perimeter / cell + 1.0) * count**0.25
    return total


def path_budget(request: PathRequest | SimulationRequest, solve_timeout: float) -> float:
    """A path or simulation request's budget [s]: ``time_budget`` capped by ``solve_timeout``."""
    if request.time_budget is None:
        return solve_timeout
    return min(solve_timeout, request.time_budget)


def refuse_costly_path(request: PathRequest, solve_timeout: float, work_per_second: float) -> None:
    """Raise :class:`TooLarge` when a path or plan request's search cannot fit its budget."""
    refuse_over_cap(path_estimate(request), path_budget(request, solve_timeout), work_per_second)


def sensed_range_cells(rows: int, cols: int) -> float:
    """The longest sensor range [cells] that sees anything on a ``rows x cols`` grid.

    Every cell centre is within the grid's diagonal of every other, so a
    longer range sees the same cells (a range of 1e6 m would otherwise make a
    sensor disc of (2 x 1e6 + 1)^2 offsets before the loop starts).
    """
    return math.hypot(rows, cols) + 1.0


def _simulation_grid(request: SimulationRequest) -> tuple[int, int, float]:
    """The true map's rows, columns and cell side [m], from the body alone."""
    truth = request.truth
    if isinstance(truth, NavigationGrid):
        if isinstance(truth.rows, int):
            return truth.rows, int(truth.cols or 0), float(truth.resolution)
        return len(truth.rows), max(len(r) for r in truth.rows), float(truth.resolution)
    return truth.info.height, truth.info.width, float(truth.info.resolution)


def simulation_estimate(request: SimulationRequest) -> Estimate:
    """The least work of a navigation simulation: its map, and sensing along the straight line.

    cells / 8000 (the true map's states, the optimal length's search, the
    loop's arrays: 1,000 x 1,000 cells ran 0.07 to 0.13 s with the start
    beside the goal) plus D x disc / 5e5, where D is the start-to-goal
    distance in lattice steps (the fewest steps the loop can take) and disc
    the cells the sensor covers (pi range^2 in cells, the range capped by
    :func:`sensed_range_cells`): each step looks at every covered cell, 1.2
    to 2.7 ns a cell (corner to corner with the whole grid in range: 300^2
    cells 0.68 s, estimated 0.34; 600^2 2.4 s, estimated 2.7; 1000^2 18.2 s
    in 1.47 D steps, estimated 12.5). Replans are not in it (their count
    depends on what the robot finds), so the estimate is a lower bound: what
    passes stops on its budget.
    """
    rows, cols, cell = _simulation_grid(request)
    cells = float(rows * cols)
    reach = min(request.sensor.range / cell, sensed_range_cells(rows, cols))
    disc = math.pi * reach**2
    steps = max(abs(request.goal[0] - request.start[0]), abs(request.goal[1] - request.start[1]))
    steps = math.ceil(steps / cell)
    return Estimate(
        cells / 8000.0 + steps * disc / 5e5,
        f"a navigation simulation over {cells:,.0f} cells, {steps:,} steps at the least, "
        f"a sensor of {disc:,.0f} cells",
        "cells / 8000 + steps x sensor cells / 5e5",
        ("sensor", "range"),
        "use a shorter sensor range, a coarser map or a nearer goal",
    )


def refuse_costly_simulation(
    request: SimulationRequest, solve_timeout: float, work_per_second: float
) -> None:
    """Raise :class:`TooLarge` when a navigation simulation cannot fit its budget."""
    refuse_over_cap(
        simulation_estimate(request), path_budget(request, solve_timeout), work_per_second
    )


def arm_estimate(request: ArmPlanRequest) -> Estimate:
    """The work of an arm plan's scene: 0.35 per primitive + mesh faces / 200.

    Each scene primitive (an object, or one primitive of a MoveIt collision
    object) is a collision object built before the planner starts and
    measured against the arm at every check: 256 MoveIt objects of 10, 40 and
    100 boxes (2,560 to 25,600, a 3.3 MB body) ran 0.81, 3.6 and 8.8 s with a
    0.5 s ``time_budget`` (0.31 to 0.35 ms a primitive); a mesh's faces go
    into its bounding volume tree (37,200 faces 0.17 s, 149,000 0.59 s). The
    planner's own search keeps to the budget and is not counted.
    """
    scene = request.scene
    primitives = faces = 0
    if isinstance(scene, MoveItScene):
        primitives = sum(len(obj.primitives) for obj in scene.collision_objects)
    elif scene is not None:
        primitives = len(scene.objects)
        faces = sum(len(obj.faces or ()) for obj in scene.objects)
    return Estimate(
        0.35 * primitives + faces / 200.0,
        f"an arm plan among {primitives:,} scene primitives with {faces:,} mesh faces",
        "0.35 x primitives + mesh faces / 200",
        ("scene",),
        "use fewer or merged obstacles, or simpler meshes",
    )


def refuse_costly_arm(
    request: ArmPlanRequest, solve_timeout: float, work_per_second: float
) -> None:
    """Raise :class:`TooLarge` when an arm plan's scene cannot fit its budget."""
    budget = min(request.time_budget, solve_timeout)
    refuse_over_cap(arm_estimate(request), budget, work_per_second)
