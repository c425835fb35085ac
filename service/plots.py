"""Server-side pictures of answers: the one module that draws (matplotlib, Agg).

- :func:`trajectory_figure`: position, velocity, acceleration and jerk against
  time per coordinate, the certificate's limits as shaded bands beyond them,
  breakpoints as dotted lines (up to 200), each limit check's worst point annotated.
- :func:`path_figure`: the world (obstacles or occupancy), the grown C-space
  obstacles of a disc robot, the method's decomposition (``debug``), the path,
  the smoothed path of a plan, the clearance, a turning robot's outline.
- :func:`arm_figure`: an arm drawn at its breakpoints (projected on x-y for a
  planar arm, on x-z for a spatial one) and the hand's path.

Figures are built with the object API (no pyplot state), so drawing is safe in
worker threads. Nothing in ``solvers/`` imports this module.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import Any, Literal

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib import patches
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from shapely.geometry import Point, Polygon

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


def _draw_world(ax: Axes, request: dict[str, Any], debug: dict[str, Any]) -> None:
    robot = request.get("robot") or {}
    grow = float(robot.get("radius", 0.0)) + float(request.get("clearance", 0.0))
    for obstacle in request.get("obstacles") or []:
        polygon = _obstacle_polygon(obstacle)
        _fill(ax, polygon, color="0.45", zorder=1)
        if robot.get("shape") == "circle" and grow > 0:
            _fill(ax, polygon.buffer(grow), fill=False, ec="0.3", ls="--", lw=0.8, zorder=1)
    occupancy = request.get("occupancy")
    cells = debug.get("cells")
    if isinstance(cells, dict) and "blocked" in cells:
        _draw_occupancy(ax, cells["blocked"], float(cells["resolution"]), cells["origin"])
    elif isinstance(occupancy, dict) and "rows" in occupancy:
        origin = occupancy.get("origin", [0.0, 0.0])
        _draw_occupancy(ax, occupancy["rows"], float(occupancy.get("resolution", 1.0)), origin)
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
    _draw_world(ax, request, debug)
    _draw_debug(ax, debug)
    path = np.asarray(answer["path"], dtype=float)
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


def arm_figure(robot: Robot, breakpoints: Sequence[float], coefficients: Any) -> Figure:
    """The arm at every breakpoint (fading in time) and the hand's path, in projection."""
    motion = PiecewisePolynomial(np.asarray(breakpoints, float), np.asarray(coefficients, float))
    axes_pair = (0, 1) if robot.planar else (0, 2)
    names = "xyz"
    times = _times(motion.breakpoints)
    hand = frames(robot, motion.evaluate(times))[:, -1, :3, 3]
    poses = frames(robot, motion.evaluate(motion.breakpoints))[:, :, :3, 3]
    figure = Figure(figsize=(6, 6), layout="constrained")
    ax = figure.subplots()
    a, b = axes_pair
    ax.plot(hand[:, a], hand[:, b], color="tab:red", lw=1.2, label="hand")
    for k, joints in enumerate(poses):
        shade = 0.25 + 0.75 * k / max(len(poses) - 1, 1)
        ax.plot(joints[:, a], joints[:, b], "-o", color=(0.1, 0.3, 0.8, shade), ms=3, lw=2)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[a]} [m]")
    ax.set_ylabel(f"{names[b]} [m]")
    ax.legend(loc="best", fontsize=7)
    view = "x-y" if robot.planar else "x-z projection"
    ax.set_title(f"{robot.name}: at each breakpoint ({view})")
    return figure
