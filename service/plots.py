"""Server-side pictures of answers: the one module that draws (matplotlib, Agg).

- :func:`trajectory_figure`: position, velocity, acceleration and jerk against
  time per coordinate, the certificate's limits as shaded bands beyond them,
  breakpoints as dotted lines (up to 200), each limit check's worst point annotated.
- :func:`path_figure`: the world (obstacles or occupancy), the grown C-space
  obstacles of the robot (a disc, a rod or a rectangle at its heading; for a
  turning rod or rectangle, slices at four headings), the method's
  decomposition (``debug``), the path, the smoothed path of a plan, the
  clearance, a turning robot's outline.
- :func:`arm_figure`: an arm at its via poses and the hand's path: a planar arm
  in its x-y plane; a spatial one in a 3-D projection, with its collision
  shapes at the first and last pose and the scene's objects when it has them.

Figures are built with the object API (no pyplot state), so drawing is safe in
worker threads. Nothing in ``solvers/`` imports this module.
"""

from __future__ import annotations

import io
import itertools
from collections.abc import Sequence
from typing import Any, Literal

import matplotlib

matplotlib.use("Agg")

import numpy as np
import shapely
from matplotlib import patches
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from shapely import affinity
from shapely.geometry import MultiPoint, Point, Polygon, box
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from solvers.arm import ArmModel, Scene, Shape
from solvers.kinematics import Robot, frames
from solvers.trajectory import PiecewisePolynomial

__all__ = ["ImageFormat", "arm_figure", "path_figure", "render", "trajectory_figure"]

ImageFormat = Literal["svg", "png"]
QUANTITIES = ("position", "velocity", "acceleration", "jerk")
#: time samples per plotted curve (plus every breakpoint)
CURVE_SAMPLES = 400
#: breakpoints drawn as dotted lines (more would hide the curves)
MAX_BREAKPOINT_LINES = 200
#: robot outlines drawn along a turning robot's path
OUTLINES = 12
#: headings at which a turning rod's or rectangle's C-space obstacles are sliced [rad]
SLICES = (0.0, np.pi / 4, np.pi / 2, 3 * np.pi / 4)
#: most blocked cells whose grown obstacle is drawn (more: the grid alone)
MAX_GROWN_CELLS = 20_000
#: most mesh faces drawn per shape
MAX_MESH_FACES = 5_000
_RC: dict[str, Any] = {"svg.fonttype": "none", "svg.hashsalt": "waypath", "font.size": 8}


def render(figure: Figure, image_format: ImageFormat) -> bytes:
    """The figure as SVG text or PNG bytes."""
    out = io.BytesIO()
    with matplotlib.rc_context(_RC):  # type: ignore[arg-type]
        figure.savefig(out, format=image_format, dpi=100, metadata=_metadata(image_format))
    return out.getvalue()


def _metadata(image_format: ImageFormat) -> dict[str, Any]:
    return {"Date": None} if image_format == "svg" else {}


def _times(breakpoints: np.ndarray) -> np.ndarray:
    grid = np.linspace(breakpoints[0], breakpoints[-1], CURVE_SAMPLES)
    return np.unique(np.concatenate([grid, breakpoints]))


def _limit_checks(verification: dict[str, Any] | None) -> list[dict[str, Any]]:
    if not verification:
        return []
    return [c for c in verification.get("checks", []) if c.get("kind") == "limit"]


def _draw_limits(ax: Axes, quantity: str, checks: list[dict[str, Any]], colors: list[str]) -> None:
    for check in checks:
        if check.get("quantity") != quantity or check.get("joint") is None:
            continue
        limit, color = float(check["expected"]), colors[int(check["joint"]) % len(colors)]
        ax.axhspan(limit, limit * 1.1 + 1e-9, color=color, alpha=0.15, lw=0)
        ax.axhspan(-limit * 1.1 - 1e-9, -limit, color=color, alpha=0.15, lw=0)
        if check.get("t") is not None and check.get("actual") is not None:
            t, actual = float(check["t"]), float(check["actual"])
            marker = "o" if check.get("ok") else "X"
            ax.plot([t], [actual], marker=marker, color=color, ms=5, ls="none")
            ax.annotate(
                f"|{actual:.4g}| / {limit:.4g}",
                (t, actual),
                textcoords="offset points",
                xytext=(4, 4),
                color="black" if check.get("ok") else "red",
            )


def trajectory_figure(
    breakpoints: Sequence[float],
    coefficients: Sequence[Sequence[Sequence[float]]],
    verification: dict[str, Any] | None = None,
    names: Sequence[str] | None = None,
    title: str = "trajectory",
) -> Figure:
    """Four stacked axes (position .. jerk) of every coordinate of a piecewise polynomial."""
    motion = PiecewisePolynomial(np.asarray(breakpoints, float), np.asarray(coefficients, float))
    times = _times(motion.breakpoints)
    labels = list(names or [f"q{j}" for j in range(motion.dof)])
    checks = _limit_checks(verification)
    figure = Figure(figsize=(8, 8), layout="constrained")
    axes = figure.subplots(len(QUANTITIES), 1, sharex=True)
    colors = [f"C{j % 10}" for j in range(motion.dof)]
    for order, (ax, quantity) in enumerate(zip(axes, QUANTITIES, strict=True)):
        values = motion.evaluate(times, derivative=order)
        for j in range(motion.dof):
            ax.plot(times, values[:, j], color=colors[j], lw=1.2, label=labels[j])
        if motion.breakpoints.size <= MAX_BREAKPOINT_LINES:
            for t in motion.breakpoints:
                ax.axvline(t, color="0.6", lw=0.5, ls=":")
        _draw_limits(ax, quantity, checks, colors)
        ax.set_ylabel(quantity)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=7, ncols=min(motion.dof, 6))
    axes[-1].set_xlabel("t [s]")
    ok = None if verification is None else verification.get("ok")
    figure.suptitle(f"{title} (certificate ok: {ok})")
    return figure


def _obstacle_polygon(obstacle: dict[str, Any]) -> Polygon:
    kind = obstacle.get("type")
    if kind == "polygon":
        return Polygon(obstacle["vertices"])
    if kind == "circle":
        return Point(obstacle["center"]).buffer(float(obstacle["radius"]), quad_segs=32)
    width, height = obstacle["size"]
    cx, cy = obstacle["center"]
    angle = float(obstacle.get("angle", 0.0))
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [width / 2, height / 2]
    rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    return Polygon(corners @ rot.T + [cx, cy])


def _fill(ax: Axes, polygon: Polygon, **style: Any) -> None:
    ax.add_patch(patches.Polygon(np.asarray(polygon.exterior.coords), closed=True, **style))


def _draw_occupancy(
    ax: Axes, blocked: list[str], resolution: float, origin: Sequence[float]
) -> None:
    grid = np.array([[ch not in ".GS" for ch in row] for row in blocked], dtype=float)
    x0, y0 = float(origin[0]), float(origin[1])
    extent = (x0, x0 + grid.shape[1] * resolution, y0, y0 + grid.shape[0] * resolution)
    ax.imshow(grid, origin="lower", extent=extent, cmap="Greys", vmin=0, vmax=1.4, zorder=0)


def _robot_body(robot: dict[str, Any], heading: float) -> BaseGeometry | None:
    """A rod's (its two ends) or rectangle's corners at ``heading`` around its centre."""
    length = float(robot.get("length", 0.0))
    if robot.get("shape") not in ("rod", "rectangle") or length <= 0:
        return None
    width = float(robot.get("width", 0.0)) if robot.get("shape") == "rectangle" else 0.0
    half = np.array([length, width]) / 2
    corners = MultiPoint(half * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]))
    return affinity.rotate(corners, heading, origin=(0, 0), use_radians=True)


def minkowski(obstacle: BaseGeometry, body: BaseGeometry) -> BaseGeometry:
    """``obstacle + body`` for a convex, centrally symmetric ``body`` (so ``-body = body``).

    The obstacle swept along its own boundary: ``A + B = A u U_e hull(e + B)`` over
    the edges ``e`` of every ring of ``A`` (a connected ``B`` leaves no gap).
    """
    corners = shapely.get_coordinates(body)
    polygons = getattr(obstacle, "geoms", [obstacle])
    pieces: list[BaseGeometry] = [obstacle]
    for polygon in polygons:
        for ring in [polygon.exterior, *polygon.interiors]:
            coords = np.asarray(ring.coords)
            for a, b in itertools.pairwise(coords):
                swept = np.concatenate([corners + a, corners + b])
                pieces.append(MultiPoint(swept).convex_hull)
    return unary_union([p for p in pieces if p.geom_type in ("Polygon", "MultiPolygon")])


def _grown(
    world: BaseGeometry, robot: dict[str, Any], heading: float, clearance: float
) -> BaseGeometry | None:
    """The C-space obstacle of ``world`` for the robot at ``heading`` (None: nothing to grow)."""
    disc = (float(robot.get("radius", 0.0)) if robot.get("shape") == "circle" else 0.0) + clearance
    body = _robot_body(robot, heading)
    if body is None and disc <= 0:
        return None
    grown = world if body is None else minkowski(world, body)
    return grown.buffer(disc, quad_segs=16) if disc > 0 else grown


def _draw_rings(ax: Axes, geometry: BaseGeometry, **style: Any) -> None:
    for polygon in getattr(geometry, "geoms", [geometry]):
        if polygon.geom_type != "Polygon" or polygon.is_empty:
            continue
        for ring in [polygon.exterior, *polygon.interiors]:
            xy = np.asarray(ring.coords)
            ax.plot(xy[:, 0], xy[:, 1], **style)


def _draw_grown(ax: Axes, request: dict[str, Any], world: BaseGeometry, turning: bool) -> None:
    robot = request.get("robot") or {}
    clearance = float(request.get("clearance", 0.0))
    turns = turning and _robot_body(robot, 0.0) is not None
    headings = SLICES if turns else (float(robot.get("heading", 0.0)),)
    for k, heading in enumerate(headings):
        grown = _grown(world, robot, heading, clearance)
        if grown is None:
            return
        label = f"C-obstacle at θ = {heading:.3g}" if turns else "C-space obstacle"
        style: dict[str, Any] = {
            "color": f"C{(k + 1) % 10}" if turns else "0.3",
            "lw": 0.8,
            "ls": "--",
        }
        _draw_rings(ax, grown, zorder=1, **style)
        ax.plot([], [], label=label, **style)


def _blocked_cells(rows: list[str], resolution: float, origin: Sequence[float]) -> BaseGeometry:
    x0, y0 = float(origin[0]), float(origin[1])
    cells = [
        box(
            x0 + j * resolution,
            y0 + i * resolution,
            x0 + (j + 1) * resolution,
            y0 + (i + 1) * resolution,
        )
        for i, row in enumerate(rows)
        for j, ch in enumerate(row)
        if ch not in ".GS"
    ]
    return unary_union(cells) if len(cells) <= MAX_GROWN_CELLS else Polygon()


def _draw_world(ax: Axes, request: dict[str, Any], debug: dict[str, Any], turning: bool) -> None:
    solids = []
    for obstacle in request.get("obstacles") or []:
        polygon = _obstacle_polygon(obstacle)
        _fill(ax, polygon, color="0.45", zorder=1)
        solids.append(polygon)
    occupancy = request.get("occupancy")
    cells = debug.get("cells")
    grid: tuple[list[str], float, Any] | None = None
    if isinstance(cells, dict) and "blocked" in cells:
        grid = (cells["blocked"], float(cells["resolution"]), cells["origin"])
    elif isinstance(occupancy, dict) and "rows" in occupancy:
        resolution = float(occupancy.get("resolution", 1.0))
        grid = (occupancy["rows"], resolution, occupancy.get("origin", [0.0, 0.0]))
    if grid is not None:
        _draw_occupancy(ax, *grid)
        if isinstance(occupancy, dict) and "rows" in occupancy:  # the world, not a dilated grid
            solids.append(_blocked_cells(occupancy["rows"], grid[1], grid[2]))
    if solids:
        _draw_grown(ax, request, unary_union(solids), turning)
    if request.get("bounds"):
        xmin, ymin, xmax, ymax = request["bounds"]
        ax.add_patch(patches.Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=1))


def _segments(nodes: np.ndarray, edges: Sequence[Sequence[int]]) -> np.ndarray:
    index = np.asarray(edges, dtype=int).reshape(-1, 2)
    return np.stack([nodes[index[:, 0]], nodes[index[:, 1]]], axis=1)


def _draw_debug(ax: Axes, debug: dict[str, Any]) -> None:
    """The decomposition: quadtree leaves, triangles, graph edges, regions, raw paths."""
    style: dict[str, Any] = {"color": "tab:blue", "lw": 0.4, "alpha": 0.5, "zorder": 2}
    cells = debug.get("cells")
    if isinstance(cells, list):  # quadtree leaves: lower-left corner and side
        leaves = [
            patches.Rectangle((float(c["x"]), float(c["y"])), float(c["size"]), float(c["size"]))
            for c in cells
        ]
        colors = ["0.55" if c.get("state") == "blocked" else "tab:blue" for c in cells]
        ax.add_collection(PatchCollection(leaves, facecolor="none", edgecolor=colors, lw=0.3))
    if "vertices" in debug and "triangles" in debug:
        vertices = np.asarray(debug["vertices"], dtype=float)
        ax.triplot(vertices[:, 0], vertices[:, 1], debug["triangles"], **style)
    elif "nodes" in debug and "edges" in debug:
        nodes = np.asarray(debug["nodes"], dtype=float)
        ax.add_collection(LineCollection(list(_segments(nodes, debug["edges"])), **style))
        ax.plot(nodes[:, 0], nodes[:, 1], ".", ms=2, color="tab:blue", zorder=2)
    elif isinstance(debug.get("edges"), list) and debug["edges"]:  # polylines
        ax.add_collection(LineCollection([np.asarray(e, float) for e in debug["edges"]], **style))
    for region in debug.get("regions") or []:
        if isinstance(region, dict) and region.get("polygon"):
            polygon = np.asarray(region["polygon"], dtype=float)
            ax.add_patch(patches.Polygon(polygon, closed=True, fill=False, **style))
    for key in ("raw_path", "midpoint_path"):
        if debug.get(key):
            raw = np.asarray(debug[key], dtype=float)
            ax.plot(raw[:, 0], raw[:, 1], color="tab:purple", lw=0.8, ls="--", label=key)


def _outline(robot: dict[str, Any], pose: Sequence[float]) -> np.ndarray | None:
    shape, length = robot.get("shape"), float(robot.get("length", 0.0))
    if shape not in ("rod", "rectangle") or length <= 0:
        return None
    width = float(robot.get("width", 0.0)) if shape == "rectangle" else 0.0
    theta = float(pose[2]) if len(pose) > 2 else float(robot.get("heading", 0.0))
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]]) * [length / 2, width / 2]
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    return np.asarray(corners @ rot.T + [pose[0], pose[1]])


def _draw_robot(ax: Axes, robot: dict[str, Any], path: np.ndarray) -> None:
    picks = np.unique(np.linspace(0, len(path) - 1, min(OUTLINES, len(path))).round().astype(int))
    for k in picks:
        outline = _outline(robot, path[k])
        if outline is not None:
            ax.plot(outline[:, 0], outline[:, 1], color="tab:orange", lw=0.8, zorder=4)
        elif robot.get("shape") == "circle":
            circle = patches.Circle(tuple(path[k, :2]), float(robot["radius"]), fill=False)
            circle.set(ec="tab:orange", lw=0.8, zorder=4)
            ax.add_patch(circle)


def path_figure(answer: dict[str, Any], request: dict[str, Any] | None = None) -> Figure:
    """A path (or plan) answer over its world; the world comes from ``request`` when given."""
    request = request or {}
    debug = answer.get("debug") or {}
    figure = Figure(figsize=(7, 7), layout="constrained")
    ax = figure.subplots()
    path = np.asarray(answer["path"], dtype=float)
    _draw_world(ax, request, debug, turning=path.shape[1] > 2)
    _draw_debug(ax, debug)
    ax.plot(path[:, 0], path[:, 1], "-o", color="tab:red", ms=2, lw=1.5, label="path", zorder=5)
    if answer.get("smoothed_path"):
        smooth = np.asarray(answer["smoothed_path"], dtype=float)
        ax.plot(smooth[:, 0], smooth[:, 1], color="tab:green", lw=1.5, label="smoothed", zorder=5)
    _draw_robot(ax, request.get("robot") or {}, path)
    ax.plot(*path[0, :2], "s", color="black", zorder=6)
    ax.plot(*path[-1, :2], "*", color="black", ms=10, zorder=6)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.legend(loc="best", fontsize=7)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ok = (answer.get("verification") or {}).get("ok")
    clearance = answer.get("min_clearance")
    ax.set_title(
        f"{answer.get('method', 'path')}: length {answer.get('length', 0.0):.4g} m, "
        f"min clearance {clearance if clearance is None else f'{clearance:.4g} m'}, ok: {ok}"
    )
    return figure


def _unit_surface(kind: str, shape: Shape) -> list[np.ndarray]:
    """Quads (4 x 3 corners, in the shape's frame) approximating its surface."""
    if kind == "box":
        half = np.asarray(shape.size, dtype=float) / 2
        signs = np.array(list(itertools.product((-1, 1), repeat=3)), dtype=float)
        corners = signs * half
        faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
        return [corners[f] for f in faces]
    if kind == "mesh":
        vertices = np.asarray(shape.vertices, dtype=float)
        return [vertices[f] for f in np.asarray(shape.faces)[:MAX_MESH_FACES]]
    around = np.linspace(0, 2 * np.pi, 9)
    if kind == "sphere":
        polar = np.linspace(0, np.pi, 6)
        u, v = np.meshgrid(around, polar)
        grid = shape.radius * np.stack(
            [np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1
        )
    else:  # cylinder or capsule: the cylinder part (a capsule's caps as its end discs)
        z = np.array([-shape.height / 2, shape.height / 2])
        u, zz = np.meshgrid(around, z)
        grid = np.stack([shape.radius * np.cos(u), shape.radius * np.sin(u), zz], -1)
    return [
        np.array([grid[i, j], grid[i, j + 1], grid[i + 1, j + 1], grid[i + 1, j]])
        for i in range(grid.shape[0] - 1)
        for j in range(grid.shape[1] - 1)
    ]


def _draw_shapes(
    ax: Any, shapes: Sequence[Shape], poses: np.ndarray, color: Any, label: str
) -> np.ndarray:
    """Draw the shapes at their poses; their surface points (for the axes' extent)."""
    quads = []
    for shape, pose in zip(shapes, poses, strict=True):
        for quad in _unit_surface(shape.kind, shape):
            quads.append(quad @ pose[:3, :3].T + pose[:3, 3])
    if quads:
        ax.add_collection3d(
            Poly3DCollection(quads, facecolor=color, edgecolor=(0, 0, 0, 0.15), lw=0.2)
        )
        ax.plot([], [], [], color=color, lw=4, label=label)
    return np.concatenate(quads) if quads else np.zeros((0, 3))


def _equal_3d(ax: Any, points: np.ndarray) -> None:
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 0.1)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def arm_figure(
    robot: Robot,
    breakpoints: Sequence[float],
    coefficients: Any,
    via: Sequence[Sequence[float]] | None = None,
    arm: ArmModel | None = None,
    scene: Scene | None = None,
) -> Figure:
    """The arm at its via poses (fading in time) and the hand's path.

    ``via``: the joint waypoints (an arm plan's ``path``; default: the positions
    at the breakpoints). A planar arm is drawn in its x-y plane; a spatial arm
    in a 3-D projection, with ``arm``'s collision shapes at the first and the
    last via pose and ``scene``'s objects.
    """
    motion = PiecewisePolynomial(np.asarray(breakpoints, float), np.asarray(coefficients, float))
    times = _times(motion.breakpoints)
    poses_q = np.asarray(via, float) if via else motion.evaluate(motion.breakpoints)
    hand = frames(robot, motion.evaluate(times))[:, -1, :3, 3]
    joints = frames(robot, poses_q)[:, :, :3, 3]
    figure = Figure(figsize=(6, 6), layout="constrained")
    shade = [0.25 + 0.75 * k / max(len(joints) - 1, 1) for k in range(len(joints))]
    if robot.planar:
        ax = figure.subplots()
        ax.plot(hand[:, 0], hand[:, 1], color="tab:red", lw=1.2, label="hand")
        for k, points in enumerate(joints):
            ax.plot(points[:, 0], points[:, 1], "-o", color=(0.1, 0.3, 0.8, shade[k]), ms=3, lw=2)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(loc="best", fontsize=7)
        ax.set_title(f"{robot.name}: at each via pose (x-y)")
        return figure
    ax3: Any = figure.add_subplot(projection="3d")
    ax3.plot(hand[:, 0], hand[:, 1], hand[:, 2], color="tab:red", lw=1.5, label="hand")
    for k, points in enumerate(joints):
        color = (0.1, 0.3, 0.8, shade[k])
        ax3.plot(points[:, 0], points[:, 1], points[:, 2], "-o", color=color, ms=2, lw=1.5)
    extent = [hand, joints.reshape(-1, 3)]
    if arm is not None:
        shapes = [s.shape for s in arm.shapes]
        ends = arm.shape_poses(poses_q[[0, -1]])
        extent.append(_draw_shapes(ax3, shapes, ends[0], (0.3, 0.6, 0.9, 0.25), "links at start"))
        extent.append(_draw_shapes(ax3, shapes, ends[1], (0.1, 0.3, 0.8, 0.45), "links at goal"))
    if scene is not None and scene.objects:
        objects = [o.shape for o in scene.objects]
        placed = np.stack([o.pose for o in objects])
        extent.append(_draw_shapes(ax3, objects, placed, (0.6, 0.45, 0.3, 0.5), "scene"))
    _equal_3d(ax3, np.concatenate(extent))
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.view_init(elev=25, azim=-60)
    ax3.legend(loc="upper left", fontsize=7)
    ax3.set_title(f"{robot.name}: at each via pose (3-D projection)")
    return figure
