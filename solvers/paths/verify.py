"""The certificate of a path: start and goal exact, and the clearance along every piece.

:func:`verify_path` looks only at the returned waypoints, the world's exact
obstacles and the robot's real shape; it shares no arithmetic with the
planners (no C-space, no grid). The path is the polyline through its rows in
configuration space: a piece from ``q_k`` to ``q_(k+1)`` moves the reference
point along the straight segment and, for a turning robot, the heading
linearly from ``theta_k`` to ``theta_(k+1)`` (theta is not wrapped: a path that
turns by more than pi says so in its numbers).

* Translating robot: the region swept by a convex shape moving along a segment
  is the convex hull of the shape at both ends, so its distance to the
  obstacles is exact (a disc robot: the segment's distance minus the radius).
* Turning robot: the piece is cut into ``m`` sub-steps; every point of the robot
  moves at most ``|dc| + reach |dtheta|`` along the whole piece, so at any
  heading in between it is within ``eps = (|dc| + reach |dtheta|) / (2 m)`` of
  the shape at the nearest sample: ``min over samples - eps`` is a proven lower
  bound of the clearance. ``m`` is chosen so that ``eps <= sweep_tolerance``.

Two independent distance computations are reported: shapely/GEOS (exact, the
``min_clearance``, every piece in one vectorized query) and python-fcl on tall
prisms (a cross-check within FCL's own tolerance) of the ``FCL_PIECES`` pieces
shapely finds nearest and of every piece shapely puts below the requested
clearance plus twice FCL's tolerance. Either one below the requested clearance
fails the certificate. The obstacle tree is built once per world.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import LineString, Point
from shapely.geometry.base import BaseGeometry

from solvers.certificate import Certificate, CheckResult
from solvers.errors import TooLarge
from solvers.paths.cell_clearance import grid_clearance
from solvers.paths.collision import FclScene, PlanarDistances
from solvers.paths.world import Robot, World

__all__ = [
    "PathCertificate",
    "path_length",
    "segment_clearances",
    "sweep_tolerance",
    "verify_path",
]

#: Relative tolerance of the exact (shapely) clearance check, times the world's size.
CLEARANCE_TOLERANCE = 1e-9
#: Relative tolerance of FCL's distance (GJK/EPA), times the world's size.
FCL_TOLERANCE = 1e-6
#: Most sub-steps the sweep of all turning pieces may take in total.
MAX_SWEEP_SAMPLES = 400_000


@dataclass(frozen=True)
class PathCertificate:
    """All checks of one path, the proven smallest clearance [m] and the planar length [m]."""

    ok: bool
    tolerance: float
    checks: tuple[CheckResult, ...]
    min_clearance: float
    length: float

    @property
    def certificate(self) -> Certificate:
        """The checks as the service-wide :class:`solvers.certificate.Certificate`."""
        return Certificate(ok=self.ok, tolerance=self.tolerance, checks=self.checks)


def world_scale(world: World) -> float:
    """Size of the workspace [m] (at least 1), the unit of the tolerances."""
    x0, y0, x1, y1 = world.bounds
    return max(1.0, x1 - x0, y1 - y0)


def sweep_tolerance(world: World) -> float:
    """Largest ``eps`` [m] of a turning piece's clearance bound; planners keep this margin."""
    return 1e-4 * world_scale(world)


def path_length(path: NDArray[np.float64]) -> float:
    """Sum of the lengths [m] of the path's straight pieces in the plane."""
    if len(path) < 2:
        return 0.0
    steps = np.diff(path[:, :2], axis=0)
    return float(np.sum(np.hypot(steps[:, 0], steps[:, 1])))


def _pieces(
    path: NDArray[np.float64], robot: Robot, eps: float
) -> tuple[list[BaseGeometry], NDArray[np.int64], NDArray[np.float64]]:
    """Query shapes, the piece each belongs to, and the slack to subtract from its distance."""
    turning = path.shape[1] == 3
    disc = robot.shape in ("point", "circle") and len(path) > 1
    if disc and (not turning or not np.any(np.diff(path[:, 2]))):
        # a disc's sweep is its centre's segment: every piece at once
        pairs = np.ascontiguousarray(np.stack([path[:-1, :2], path[1:, :2]], axis=1))
        lines = shapely.linestrings(pairs)
        count = len(path) - 1
        return list(lines), np.arange(count, dtype=np.int64), np.zeros(count)
    shapes: list[BaseGeometry] = []
    owner: list[int] = []
    slack: list[float] = []
    if len(path) == 1:
        theta = float(path[0, 2]) if turning else None
        return [robot.footprint(path[0, 0], path[0, 1], theta)], np.zeros(1, int), np.zeros(1)
    # turning pieces: their sub-step configurations, footprints built in one call at the end
    sweeps: list[NDArray[np.float64]] = []
    swept_owner: list[int] = []
    swept_slack: list[float] = []
    for k in range(len(path) - 1):
        a, b = path[k], path[k + 1]
        dtheta = float(b[2] - a[2]) if turning else 0.0
        if dtheta == 0.0:
            theta = float(a[2]) if turning else None
            ends = [robot.footprint(a[0], a[1], theta), robot.footprint(b[0], b[1], theta)]
            if robot.shape in ("point", "circle"):
                shape: BaseGeometry = (
                    LineString([a[:2], b[:2]]) if np.any(a[:2] != b[:2]) else Point(a[:2])
                )
            else:
                shape = shapely.union_all(ends).convex_hull
            shapes.append(shape)
            owner.append(k)
            slack.append(0.0)
            continue
        motion = math.hypot(b[0] - a[0], b[1] - a[1]) + robot.reach * abs(dtheta)
        steps = max(1, math.ceil(motion / (2.0 * eps)))
        if len(shapes) + len(swept_owner) + steps > MAX_SWEEP_SAMPLES:
            raise TooLarge(
                f"checking the turning path needs more than {MAX_SWEEP_SAMPLES} sweep samples "
                f"(max_sweep_samples) at sweep tolerance {eps:.3g} m",
                loc=("path",),
                extras={"limit": MAX_SWEEP_SAMPLES},
            )
        s = np.linspace(0.0, 1.0, steps + 1)[:, None]
        sweeps.append(a + s * (b - a))
        swept_owner.extend([k] * (steps + 1))
        swept_slack.extend([motion / (2.0 * steps)] * (steps + 1))
    if sweeps:
        q = np.vstack(sweeps)
        shapes.extend(robot.footprints(q[:, 0], q[:, 1], q[:, 2]).tolist())
    owners = np.asarray(owner + swept_owner, dtype=np.int64)
    return shapes, owners, np.asarray(slack + swept_slack)


#: Pieces the FCL cross-check re-measures (the nearest by shapely), besides any too close.
FCL_PIECES = 4
_TREES: weakref.WeakKeyDictionary[PlanarDistances, shapely.STRtree] = weakref.WeakKeyDictionary()


def _fcl_pieces(gaps: NDArray[np.float64], below: float) -> NDArray[np.int64]:
    """The ``FCL_PIECES`` smallest gaps and every gap under ``below`` (indices, sorted)."""
    count = min(FCL_PIECES, gaps.size)
    nearest = np.argpartition(gaps, count - 1)[:count]
    return np.union1d(nearest, np.flatnonzero(gaps < below)).astype(np.int64)


def _obstacle_tree(world: World) -> shapely.STRtree:
    """An STRtree of every obstacle region of ``world``, built once per world."""
    key = world.distances  # built once per world, hashable by identity
    tree = _TREES.get(key)
    if tree is None:
        tree = shapely.STRtree([o.region for o in world.all_obstacles])
        _TREES[key] = tree
    return tree


def segment_clearances(
    path: NDArray[np.float64], world: World, robot: Robot
) -> NDArray[np.float64]:
    """Proven smallest clearance [m] along each piece of ``path`` (one entry for one point)."""
    path = np.asarray(path, dtype=float)
    cells = grid_clearance(path, world, robot, every_piece=True)
    if cells is not None:
        return cells.per_piece - robot.inflation
    shapes, owner, slack = _pieces(path, robot, sweep_tolerance(world))
    raw, _ = world.distances.nearest(shapes)
    gaps = raw - robot.inflation - slack
    out = np.full(max(1, len(path) - 1), np.inf)
    np.minimum.at(out, owner, gaps)
    return out


def _segment(path: NDArray[np.float64], k: int) -> BaseGeometry:
    """Piece ``k`` of a translating disc's path as a shapely shape (a point if it is one)."""
    a, b = path[k, :2], path[k + 1, :2]
    return LineString([a, b]) if np.any(a != b) else Point(a)


def _boundary_checks(
    path: NDArray[np.float64], start: NDArray[np.float64], goal: NDArray[np.float64]
) -> list[CheckResult]:
    checks = []
    for name, row, target in (("start", path[0], start), ("goal", path[-1], goal)):
        for j, (want, got) in enumerate(zip(target, row, strict=False)):
            residual = abs(float(got) - float(want))
            checks.append(
                CheckResult(
                    "boundary",
                    "position",
                    float(want),
                    float(got),
                    residual,
                    residual == 0.0 and len(row) == len(target),
                    joint=j,
                    segment=0 if name == "start" else len(path) - 1,
                    note=f"path[{0 if name == 'start' else -1}] equals the {name} exactly",
                    tolerance=0.0,
                    scale=max(1.0, abs(float(want))),
                    error=0.0,
                )
            )
    return checks


def verify_path(
    path: NDArray[np.float64],
    world: World,
    robot: Robot,
    clearance: float,
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
) -> PathCertificate:
    """Check a path against the world with the robot's real shape (see the module docstring)."""
    path = np.asarray(path, dtype=float)
    scale = world_scale(world)
    tolerance = CLEARANCE_TOLERANCE * scale
    fcl_tolerance = FCL_TOLERANCE * scale
    checks = _boundary_checks(path, start, goal)
    finite = bool(np.all(np.isfinite(path)))
    checks.append(
        CheckResult(
            "feasibility",
            "finite",
            1.0,
            1.0 if finite else 0.0,
            0.0 if finite else 1.0,
            finite,
            note=f"{len(path)} waypoints, all coordinates finite",
            tolerance=0.0,
            scale=1.0,
            error=0.0,
        )
    )
    if not finite:
        return PathCertificate(False, tolerance, tuple(checks), -math.inf, math.nan)
    eps = sweep_tolerance(world)
    obstacles = world.all_obstacles
    cells = grid_clearance(path, world, robot)
    if cells is not None:
        raw = cells.per_piece
        owner = np.arange(len(raw), dtype=np.int64)
        slack = np.zeros(len(raw))
        shapes: list[BaseGeometry] | None = None
        nearest_label = cells.nearest
        how = (
            f"exact distance to the occupancy's blocked cells over {len(raw)} pieces "
            "(distance transform to choose the cells, segment-square distances in arrays)"
        )
    else:
        shapes, owner, slack = _pieces(path, robot, eps)
        raw, nearest = world.distances.nearest(shapes)
        sampled = bool(np.any(slack > 0.0))
        how = (
            f"shapely: lower bound from {len(shapes)} swept shapes and samples "
            f"(sweep eps <= {eps:.3g} m)"
            if sampled
            else f"shapely: exact planar distance of the swept robot over {len(shapes)} pieces"
        )
    gaps = raw - robot.inflation - slack
    worst = int(np.argmin(gaps))
    min_clearance = float(gaps[worst])
    if shapes is not None:
        nearest_label = obstacles[nearest[worst]].label
    checks.append(
        CheckResult(
            "clearance",
            "distance",
            float(clearance),
            min_clearance,
            max(0.0, float(clearance) - min_clearance),
            min_clearance >= clearance - tolerance,
            segment=int(owner[worst]),
            note=f"{how}; nearest: {nearest_label}",
            tolerance=tolerance,
            scale=scale,
        )
    )
    # FCL cross-check of the nearest pieces on the obstacles near them (farther ones
    # cannot be their minimum): the pieces that the exact check finds nearest, and every
    # piece that it puts below the requested clearance plus FCL's tolerance.
    picked = _fcl_pieces(gaps, float(clearance) + 2.0 * fcl_tolerance)
    chosen = (
        [shapes[i] for i in picked] if shapes is not None else [_segment(path, i) for i in picked]
    )
    cutoff = max(0.0, float(np.min(raw[picked]))) + float(np.max(slack[picked])) + fcl_tolerance
    tree = _obstacle_tree(world)
    near = np.unique(tree.query(np.asarray(chosen, dtype=object), "dwithin", cutoff)[1])
    scene = FclScene([obstacles[i] for i in near], half_height=10.0 * scale)
    if len(near):
        fcl_gaps = (
            np.array([scene.signed_distance(s, robot.inflation) for s in chosen], dtype=float)
            - slack[picked]
        )
        fcl_worst = int(picked[int(np.argmin(fcl_gaps))])
        fcl_clearance = float(np.min(fcl_gaps))
    else:
        fcl_worst, fcl_clearance = worst, min_clearance
    checks.append(
        CheckResult(
            "clearance",
            "distance (fcl)",
            float(clearance),
            fcl_clearance,
            max(0.0, float(clearance) - fcl_clearance),
            fcl_clearance >= clearance - fcl_tolerance,
            segment=int(owner[fcl_worst]),
            note=(
                f"python-fcl on the {len(picked)} of {len(raw)} pieces nearest by the exact check "
                f"(and any below the clearance), {len(near)} obstacle prisms within "
                f"{cutoff:.6g} m of them (tolerance {fcl_tolerance:.3g} m)"
            ),
            tolerance=fcl_tolerance,
            scale=scale,
        )
    )
    ok = all(c.ok for c in checks)
    return PathCertificate(ok, tolerance, tuple(checks), min_clearance, path_length(path))
