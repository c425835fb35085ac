"""Growing a polygon by a disc: straight edges by exactly the radius, corners outward.

The Minkowski sum of a polygon ``P`` with a disc of radius ``d`` is ``P``, plus
every edge's band of width ``d`` along its outward normal, plus a disc sector at
every convex corner. :func:`safe_buffer` returns a polygon that *contains* it
and equals it everywhere but at the corners:

* straight edges move out by exactly ``d`` (GEOS offsets a segment exactly);
* GEOS rounds a convex corner with vertices *on* the arc, so its chords cut
  inside by up to ``d (1 - cos(pi / (4 q)))``; :func:`circumscribe_arcs` moves
  every chord out onto the arc's tangent (each pair of consecutive arc points
  is replaced by the intersection of their tangents, ``d / cos(alpha / 2)``
  from the corner), keeping the arc's end points, which are the ends of the
  two straight offset edges;
* where GEOS's output is not that simple (an arc cut by another part of the
  buffer), the sum is built from :func:`edge_bands` and :func:`corner_caps`
  (slower, same guarantee).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.spatial import cKDTree
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from solvers.errors import SolverFailed

__all__ = [
    "ARC_SEGMENTS",
    "circumscribe_arcs",
    "corner_caps",
    "edge_bands",
    "grow_convex",
    "safe_buffer",
]

#: Segments per quarter circle when a circle or a rounded corner becomes a polygon.
ARC_SEGMENTS = 8
#: Relative tolerance (of the distance and of the coordinates) of "on the arc".
_ON_ARC = 1e-9


def _rings(geometry: BaseGeometry) -> list[NDArray[np.float64]]:
    """Every ring of ``geometry``'s polygons, oriented with the region on the left, unclosed."""
    out: list[NDArray[np.float64]] = []
    for part in getattr(geometry, "geoms", [geometry]):
        if not isinstance(part, Polygon) or part.is_empty:
            continue
        oriented = orient(part, sign=1.0)  # exterior counter-clockwise, holes clockwise
        for ring in (oriented.exterior, *oriented.interiors):
            coords = np.asarray(ring.coords, dtype=float)[:-1, :2]
            keep = np.any(coords != np.roll(coords, 1, axis=0), axis=1)
            if np.count_nonzero(keep) >= 3:
                out.append(coords[keep])
    return out


def _offset_end(
    vertex: NDArray[np.float64], edge: NDArray[np.float64], distance: float
) -> NDArray[np.float64]:
    """``vertex`` moved by ``distance`` to the right of ``edge``, in GEOS's own arithmetic.

    GEOS offsets a segment by ``(d dy / len, -d dx / len)`` with
    ``len = sqrt(dx dx + dy dy)``; the same operations here give the same
    bits, so a cap meets the buffer's straight edge at its very end point.
    """
    dx, dy = float(edge[0]), float(edge[1])
    length = math.sqrt(dx * dx + dy * dy)
    ux, uy = distance * dx / length, distance * dy / length
    return np.array([vertex[0] + uy, vertex[1] - ux])


def corner_caps(geometry: BaseGeometry, distance: float) -> list[Polygon]:
    """At every convex corner, a polygon circumscribing the true arc of ``distance``.

    At a corner ``v`` the outward normal turns by ``phi`` from ``n0`` (the
    incoming edge's) to ``n1`` (the outgoing edge's). The cap is cut into
    ``m = ceil(phi / (pi / (2 q)))`` steps ``delta = phi / m``; its boundary runs
    along the tangent lines of the circle at ``n0``, every ``delta``, and ``n1``
    (the first and last are the edges' own offset lines), with vertices at the
    tangents' intersections, ``distance / cos(delta / 2)`` from ``v``. It
    contains the disc sector and stays in the wedge between the two offset
    lines, so it never moves a straight edge.
    """
    caps: list[Polygon] = []
    step = math.pi / (2 * ARC_SEGMENTS)
    for ring in _rings(geometry):
        before = ring - np.roll(ring, 1, axis=0)  # edge into each vertex
        after = np.roll(ring, -1, axis=0) - ring  # edge out of each vertex
        turn = np.arctan2(
            before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0],
            before[:, 0] * after[:, 0] + before[:, 1] * after[:, 1],
        )
        start = np.arctan2(-before[:, 0], before[:, 1])  # outward (right-hand) normal
        for k in np.flatnonzero(turn > 0.0):  # left turns: convex corners
            phi = float(turn[k])
            m = max(1, math.ceil(phi / step - 1e-12))
            delta = phi / m
            reach = distance / math.cos(delta / 2.0)
            mids = start[k] + (np.arange(m) + 0.5) * delta
            arc = ring[k] + reach * np.column_stack([np.cos(mids), np.sin(mids)])
            points = np.vstack(
                [
                    ring[k],
                    _offset_end(ring[k], before[k], distance),
                    arc,
                    _offset_end(ring[k], after[k], distance),
                ]
            )
            caps.append(Polygon(points))
    return caps


def edge_bands(geometry: BaseGeometry, distance: float) -> list[Polygon]:
    """Every edge's rectangle ``[p, q, q + d n, p + d n]`` (``n`` its outward normal)."""
    bands: list[Polygon] = []
    for ring in _rings(geometry):
        after = np.roll(ring, -1, axis=0)
        for p, q in zip(ring, after, strict=True):
            edge = q - p
            bands.append(
                Polygon([p, q, _offset_end(q, edge, distance), _offset_end(p, edge, distance)])
            )
    return bands


def _corner_table(
    geometry: BaseGeometry, distance: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Convex corners of ``geometry`` and their mitre points (where the offset lines meet)."""
    vertices, mitres = [], []
    for ring in _rings(geometry):
        before = ring - np.roll(ring, 1, axis=0)
        after = np.roll(ring, -1, axis=0) - ring
        turn = np.arctan2(
            before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0],
            before[:, 0] * after[:, 0] + before[:, 1] * after[:, 1],
        )
        convex = turn > 0.0
        mid = np.arctan2(-before[:, 0], before[:, 1]) + turn / 2.0
        reach = distance / np.cos(turn / 2.0)
        vertices.append(ring[convex])
        mitres.append(
            ring[convex] + (reach[:, None] * np.column_stack([np.cos(mid), np.sin(mid)]))[convex]
        )
    if not vertices:
        return np.zeros((0, 2)), np.zeros((0, 2))
    return np.concatenate(vertices), np.concatenate(mitres)


def _circumscribed_ring(
    coords: NDArray[np.float64],
    tree: cKDTree,
    corners: NDArray[np.float64],
    mitres: NDArray[np.float64],
    distance: float,
    tol: float,
) -> NDArray[np.float64]:
    """One ring of GEOS's buffer with each chord of a corner arc moved onto its tangents.

    Consecutive vertices at ``distance`` from the same convex corner are a
    chord of its arc: the two are kept and the intersection of their tangents
    is put between them (interior arc points are dropped); a corner with a
    single point on the ring (GEOS skips the arc when its ends nearly meet)
    gets its mitre point instead.
    """
    gap, nearest = tree.query(coords)
    owner = np.where(np.abs(gap - distance) <= tol, nearest, -1)
    on = owner >= 0
    same = on & (owner == np.roll(owner, -1))  # vertices j and j + 1 on one arc
    before_same = np.roll(same, 1)
    single = on & ~same & ~before_same
    interior = same & before_same
    nxt = np.roll(coords, -1, axis=0)
    centre = corners[np.maximum(owner, 0)]
    theta = np.arctan2(coords[:, 1] - centre[:, 1], coords[:, 0] - centre[:, 0])
    theta_next = np.arctan2(nxt[:, 1] - centre[:, 1], nxt[:, 0] - centre[:, 0])
    alpha = np.angle(np.exp(1j * (theta_next - theta)))
    knee_reach = distance / np.cos(np.where(same, alpha, 0.0) / 2.0)
    mid = theta + alpha / 2.0
    knees = centre + knee_reach[:, None] * np.column_stack([np.cos(mid), np.sin(mid)])
    first = np.where(single[:, None], mitres[np.maximum(owner, 0)], coords)
    slots = np.stack([first, knees], axis=1).reshape(-1, 2)
    keep = np.stack([~interior, same], axis=1).reshape(-1)
    return slots[keep]


def circumscribe_arcs(
    buffered: BaseGeometry, geometry: BaseGeometry, distance: float
) -> Polygon | None:
    """GEOS's round buffer with every corner arc circumscribed; ``None`` if not proven.

    The result is checked: valid, covering ``geometry``, and every edge of it
    at least ``distance`` from ``geometry`` (to rounding, ``1e-12`` of the
    size), so it contains the exact Minkowski sum; otherwise ``None``.
    """
    if not isinstance(buffered, Polygon) or buffered.is_empty:
        return None
    corners, mitres = _corner_table(geometry, distance)
    if len(corners) == 0:
        return None
    tree = cKDTree(corners)
    scale = max(1.0, float(np.abs(np.asarray(buffered.bounds)).max()))
    tol = _ON_ARC * (distance + scale)
    rings = [
        _circumscribed_ring(
            np.asarray(ring.coords, dtype=float)[:-1, :2], tree, corners, mitres, distance, tol
        )
        for ring in (buffered.exterior, *buffered.interiors)
    ]
    grown = Polygon(rings[0], rings[1:])
    if not grown.is_valid or not grown.covers(geometry):
        return None
    edges = [np.stack([r, np.roll(r, -1, axis=0)], axis=1) for r in rings]
    segments = shapely.linestrings(np.concatenate(edges))
    sides = [np.stack([r, np.roll(r, -1, axis=0)], axis=1) for r in _rings(geometry)]
    tree = shapely.STRtree(shapely.linestrings(np.concatenate(sides)))
    near = tree.query(segments, predicate="dwithin", distance=distance - 1e-12 * (distance + scale))
    return None if near.size else grown


def _shift(values: NDArray[np.float64], by: int) -> NDArray[np.float64]:
    """``np.roll(values, by, axis=0)`` for ``by`` = +-1, without its overhead."""
    if by == 1:
        return np.concatenate([values[-1:], values[:-1]])
    return np.concatenate([values[1:], values[:1]])


def grow_convex(ring: NDArray[np.float64], distance: float) -> Polygon:
    """The grown polygon of a convex ring (counter-clockwise, every turn > 0), directly.

    Vertex ``k`` contributes its incoming edge's offset end, the tangents'
    intersections of its arc (every ``pi / (2 q)`` at most), and its outgoing
    edge's offset start; consecutive offset points are the straight offset
    edges, exactly ``distance`` out. No union, no check needed: the offset
    edges of a convex polygon never cross.
    """
    before = ring - _shift(ring, 1)
    after = _shift(ring, -1) - ring
    turn = np.arctan2(
        before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0],
        before[:, 0] * after[:, 0] + before[:, 1] * after[:, 1],
    )
    steps = np.maximum(1, np.ceil(turn / (math.pi / (2 * ARC_SEGMENTS)) - 1e-12)).astype(int)
    delta = turn / steps
    start = np.arctan2(-before[:, 0], before[:, 1])
    owner = np.repeat(np.arange(len(ring)), steps)
    base = np.cumsum(steps + 2) - (steps + 2)  # where vertex k's points begin
    index = np.arange(owner.size) - np.repeat(np.cumsum(steps) - steps, steps)
    angle = start[owner] + (index + 0.5) * delta[owner]
    reach = distance / np.cos(delta[owner] / 2.0)
    out = np.empty((int(steps.sum()) + 2 * len(ring), 2))
    out[base[owner] + 1 + index] = ring[owner] + reach[:, None] * np.column_stack(
        [np.cos(angle), np.sin(angle)]
    )
    half = np.tan(delta / 2.0)
    for edge, slot, knee, sign in (
        (before, base, base + 1, 1.0),
        (after, base + steps + 1, base + steps, -1.0),
    ):
        length = np.sqrt(edge[:, 0] * edge[:, 0] + edge[:, 1] * edge[:, 1])
        ux, uy = distance * edge[:, 0] / length, distance * edge[:, 1] / length
        out[slot] = ring + np.column_stack([uy, -ux])
        # the knee next to a straight edge lies on that edge's offset line: put it there
        # in the same arithmetic (tangent point plus d tan(delta / 2) along the edge), so
        # that two obstacles exactly 2 d apart share that piece of boundary exactly
        single = steps == 1
        pick = ~single if sign < 0 else np.ones_like(single)
        along = (sign * half)[:, None] * np.column_stack([ux, uy])
        out[knee[pick]] = (ring + np.column_stack([uy, -ux]) + along)[pick]
    return Polygon(out)


def _convex_ring(geometry: BaseGeometry) -> NDArray[np.float64] | None:
    """The ring of a convex polygon without holes (every turn strictly left), else None."""
    if not isinstance(geometry, Polygon) or geometry.interiors:
        return None
    coords = np.asarray(geometry.exterior.coords, dtype=float)[:-1, :2]
    if len(coords) < 3:
        return None
    before = coords - _shift(coords, 1)
    after = _shift(coords, -1) - coords
    cross = before[:, 0] * after[:, 1] - before[:, 1] * after[:, 0]
    if bool(np.all(cross > 0.0)):
        return coords
    if bool(np.all(cross < 0.0)):  # clockwise: the same ring reversed
        return np.ascontiguousarray(coords[::-1])
    return None


def safe_buffer(geometry: BaseGeometry, distance: float) -> BaseGeometry:
    """Polygonal buffer that contains the exact Minkowski sum with a disc of ``distance``.

    Straight edges move out by exactly ``distance``; only convex corners are
    approximated, by polygons circumscribing the true arcs (see the module
    docstring). A distance below ``1e-9`` of the geometry's size is raised to
    that (GEOS returns an *empty* buffer for, say, 1e-177 on a 30 m box; a
    larger obstacle is the safe side).
    """
    if distance <= 0.0:
        return geometry
    x0, y0, x1, y1 = geometry.bounds
    floor = 1e-9 * max(1.0, abs(x0), abs(y0), abs(x1), abs(y1))
    distance = max(distance, floor)
    grown: BaseGeometry | None = None
    convex = _convex_ring(geometry)
    if convex is not None:
        grown = grow_convex(convex, distance)
    elif isinstance(geometry, Polygon):
        buffered = geometry.buffer(distance, quad_segs=ARC_SEGMENTS)
        grown = circumscribe_arcs(buffered, geometry, distance)
    if grown is None:
        parts = [geometry, *edge_bands(geometry, distance), *corner_caps(geometry, distance)]
        grown = shapely.union_all(parts).simplify(0.0)
    if grown.is_empty or grown.area < geometry.area:
        raise SolverFailed(
            f"growing an obstacle by {distance:g} m failed (the grown polygon is "
            f"{'empty' if grown.is_empty else 'smaller than the obstacle'})",
            loc=("clearance",),
        )
    return grown
