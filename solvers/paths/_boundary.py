"""The boundary of a polygonal free region, and vectorized segment-in-region tests.

A free region ``F`` (a shapely polygon or multipolygon, possibly with holes) is
*closed*: a path may run along its boundary and touch its vertices (there the
real robot keeps exactly the requested clearance). Its rings are oriented so
that ``F`` lies on the **left** of every edge (exterior counter-clockwise,
holes clockwise); vertex ``k`` has ring neighbours ``prev[k]`` and ``next[k]``
and the edge ``k -> next[k]``.

Segment test (:meth:`Boundary.segments_free`): a segment ``p -> q`` whose ends
lie in ``F`` stays in ``F`` iff it enters the open obstacle set nowhere. It can
enter only at a boundary contact, so it suffices to check every contact:

* a *proper crossing* with an edge (both ends of each strictly on opposite
  sides of the other's line) enters the obstacle: blocked;
* at a *vertex* ``w`` on the segment, the directions ``+d`` (if ``w != q``) and
  ``-d`` (if ``w != p``) must not point strictly into the obstacle's angular
  sector at ``w``; a point where several rings touch appears once per ring, so
  each of its sectors is checked;
* at an end lying inside an edge (a start on an obstacle edge), the segment
  must leave on the free (left) side or along the edge.

Between consecutive contacts the segment is wholly inside or wholly outside
``F``; with the ends in ``F`` and no entry at any contact, it is in ``F``.
Orientation signs use a relative tolerance ``EPS`` of the region's size: a
contact closer than ``EPS * scale`` counts as touching.

Candidate edges come from a shapely ``STRtree`` over the edges (bounding-box
query in C), the predicates run in numpy over all (segment, edge) pairs.
Before that, for large batches, a quick and sound rejection: a raster of
cells that do not meet the closed region (256 along the longer side); a
segment with a sample point in such a cell (samples one cell apart) is
blocked.
"""

from __future__ import annotations

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

__all__ = ["EPS", "Boundary", "polygons_of"]

#: Relative tolerance of the orientation tests (times the region's size).
EPS = 1.0e-12
#: Pairs (segment, edge) processed per numpy batch (bounds memory).
_BATCH = 400_000
#: Cells along the longer side of the quick-rejection raster.
_SOLID_SIDE = 256
#: Fewest segments in one call for which the quick-rejection raster pays off.
_RASTER_FROM = 5_000
#: Sample points per numpy batch in the quick rejection.
_SAMPLES_PER_BATCH = 2_000_000


def polygons_of(geometry: BaseGeometry) -> list[Polygon]:
    """List the non-empty polygons of a polygon, multipolygon or collection."""
    if geometry.is_empty:
        return []
    if isinstance(geometry, Polygon):
        return [geometry]
    if isinstance(geometry, MultiPolygon):
        return [g for g in geometry.geoms if not g.is_empty]
    return [g for part in getattr(geometry, "geoms", []) for g in polygons_of(part)]


def _sign(value: NDArray[np.float64], tol: NDArray[np.float64] | float) -> NDArray[np.int8]:
    out = np.zeros(value.shape, dtype=np.int8)
    out[value > tol] = 1
    out[value < -tol] = -1
    return out


def _cross(ax: NDArray[np.float64], ay: NDArray[np.float64], bx: NDArray[np.float64],
           by: NDArray[np.float64]) -> NDArray[np.float64]:  # fmt: skip
    return ax * by - ay * bx


class Boundary:
    """The rings of a free region as flat arrays, with an edge index for segment tests.

    Attributes: ``points`` (``n x 2``) ring vertices without the closing repeat;
    ``prev``, ``next`` (``n``) ring neighbours; ``ring`` (``n``) ring number;
    ``scale`` [m] the size of the region's bounding box; ``tol`` [m] the length
    below which two points coincide (``EPS * scale``).
    """

    def __init__(self, free: BaseGeometry) -> None:
        points: list[NDArray[np.float64]] = []
        prev: list[NDArray[np.int64]] = []
        nxt: list[NDArray[np.int64]] = []
        ring_ids: list[NDArray[np.int64]] = []
        offset = 0
        ring_no = 0
        for poly in polygons_of(free):
            poly = shapely.geometry.polygon.orient(poly, 1.0)
            for ring in [poly.exterior, *poly.interiors]:
                coords = np.asarray(ring.coords, dtype=float)[:-1]
                keep = np.any(coords != np.roll(coords, 1, axis=0), axis=1)
                coords = coords[keep]
                m = coords.shape[0]
                if m < 3:
                    continue
                idx = np.arange(m, dtype=np.int64) + offset
                points.append(coords)
                prev.append(np.roll(idx, 1))
                nxt.append(np.roll(idx, -1))
                ring_ids.append(np.full(m, ring_no, dtype=np.int64))
                offset += m
                ring_no += 1
        if points:
            self.points = np.concatenate(points)
            self.prev = np.concatenate(prev)
            self.next = np.concatenate(nxt)
            self.ring = np.concatenate(ring_ids)
        else:
            self.points = np.zeros((0, 2))
            self.prev = self.next = self.ring = np.zeros(0, dtype=np.int64)
        if self.points.shape[0]:
            span = self.points.max(axis=0) - self.points.min(axis=0)
            self.scale = float(max(span.max(), np.abs(self.points).max(), 1.0e-300))
        else:
            self.scale = 1.0
        self.tol = EPS * self.scale
        self._siblings = self._group_coincident()
        self._edges = shapely.linestrings(np.stack([self.points, self.points[self.next]], axis=1))
        self._tree = shapely.STRtree(self._edges)
        self._free = free
        self._raster: tuple[NDArray[np.float64], float, NDArray[np.bool_]] | None = None

    def _group_coincident(self) -> NDArray[np.int64]:
        """Row ``k``: every vertex at the same coordinates as ``k`` (``-1`` padded)."""
        n = self.size
        if n == 0:
            return np.zeros((0, 1), dtype=np.int64)
        _, inverse, counts = np.unique(self.points, axis=0, return_inverse=True, return_counts=True)
        inverse = inverse.reshape(-1)
        width = int(counts.max())
        out = np.full((n, width), -1, dtype=np.int64)
        out[:, 0] = np.arange(n)
        if width > 1:
            shared = np.nonzero(counts[inverse] > 1)[0]
            order = shared[np.argsort(inverse[shared], kind="stable")]
            groups = np.split(order, np.nonzero(np.diff(inverse[order]))[0] + 1)
            for group in groups:
                for k in group:
                    out[k, : group.size] = group
        return out

    @property
    def size(self) -> int:
        """Number of ring vertices."""
        return int(self.points.shape[0])

    def reflex(self) -> NDArray[np.bool_]:
        """Vertices where the free region's interior angle exceeds pi (convex obstacle corners).

        Only these can be interior vertices of a shortest path.
        """
        p = self.points
        a = p - p[self.prev]
        b = p[self.next] - p
        turn = _cross(a[:, 0], a[:, 1], b[:, 0], b[:, 1])
        scale = np.hypot(a[:, 0], a[:, 1]) * np.hypot(b[:, 0], b[:, 1])
        return turn < -EPS * scale

    def pinches(self) -> NDArray[np.bool_]:
        """Vertices shared by two or more ring occurrences (regions touching at a point).

        The closed free region passes through such a point from one sector to
        another, so a shortest path may bend there whatever the angles.
        """
        if self._siblings.shape[1] < 2:
            return np.zeros(self.size, dtype=bool)
        return np.asarray(self._siblings[:, 1] >= 0)

    def tangent(self, vertex: NDArray[np.int64], other: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Tell whether the line from ``vertex`` to ``other`` supports the obstacle at ``vertex``.

        Both ring neighbours of the vertex lie on one side of the line (or on it).

        A shortest path that bends at a vertex leaves it along a line that
        supports the obstacle there; every other direction can be shortcut.
        """
        p = self.points[vertex]
        d = other - p
        a = self.points[self.prev[vertex]] - p
        b = self.points[self.next[vertex]] - p
        dn = np.hypot(d[:, 0], d[:, 1])
        sa = _sign(
            _cross(d[:, 0], d[:, 1], a[:, 0], a[:, 1]), EPS * dn * np.hypot(a[:, 0], a[:, 1])
        )
        sb = _sign(
            _cross(d[:, 0], d[:, 1], b[:, 0], b[:, 1]), EPS * dn * np.hypot(b[:, 0], b[:, 1])
        )
        return (sa * sb) >= 0

    @staticmethod
    def _solid_cells(
        free: BaseGeometry,
    ) -> tuple[NDArray[np.float64], float, NDArray[np.bool_]]:
        """A raster of cells that do not meet the closed free region (origin, side, mask).

        Such a cell lies at a positive distance from the region, so a segment with
        a point in it is certainly blocked: a quick, sound rejection before the
        exact predicates.
        """
        if free.is_empty:
            return np.zeros(2), 1.0, np.zeros((0, 0), dtype=bool)
        x0, y0, x1, y1 = free.bounds
        side = max(x1 - x0, y1 - y0) / _SOLID_SIDE
        if not side > 0.0:
            return np.array([x0, y0]), 1.0, np.zeros((0, 0), dtype=bool)
        nx, ny = int(np.ceil((x1 - x0) / side)), int(np.ceil((y1 - y0) / side))
        gx, gy = np.meshgrid(x0 + side * np.arange(nx), y0 + side * np.arange(ny))
        cells = shapely.box(gx, gy, gx + side, gy + side)
        shapely.prepare(free)
        solid = ~shapely.intersects(free, cells)
        return np.array([x0, y0]), float(side), np.asarray(solid, dtype=bool)

    def _surely_blocked(
        self, start: NDArray[np.float64], end: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Segments with a sample point in a solid cell.

        Coarse to fine: a few evenly spaced samples first, then more on the
        segments not yet rejected, down to one cell apart.
        """
        count = start.shape[0]
        blocked = np.zeros(count, dtype=bool)
        if count < _RASTER_FROM:
            return blocked
        if self._raster is None:
            self._raster = self._solid_cells(self._free)
        if self._raster[2].size == 0 or not self._raster[2].any():
            return blocked
        length = np.hypot(end[:, 0] - start[:, 0], end[:, 1] - start[:, 1])
        finest = np.maximum(1, np.ceil(length / self._raster[1]).astype(np.int64))
        todo = np.arange(count)
        for cap in (8, 64, None):
            samples = finest[todo] if cap is None else np.minimum(finest[todo], cap)
            hit = self._sample_hits(start[todo], end[todo], samples)
            blocked[todo[hit]] = True
            todo = todo[~hit & (samples < finest[todo])]
            if todo.size == 0:
                break
        return blocked

    def _sample_hits(
        self, start: NDArray[np.float64], end: NDArray[np.float64], samples: NDArray[np.int64]
    ) -> NDArray[np.bool_]:
        """Whether one of ``samples[i]`` evenly spaced interior points lies in a solid cell."""
        assert self._raster is not None
        origin, side, solid = self._raster
        count = start.shape[0]
        out = np.zeros(count, dtype=bool)
        ny, nx = solid.shape
        bounds = np.concatenate([[0], np.cumsum(samples)])
        lo = 0
        while lo < count:
            hi = int(np.searchsorted(bounds, bounds[lo] + _SAMPLES_PER_BATCH, side="right"))
            hi = min(count, max(hi - 1, lo + 1))
            reps = samples[lo:hi]
            owner = np.repeat(np.arange(lo, hi), reps)
            k = np.arange(owner.shape[0]) - np.repeat(bounds[lo:hi] - bounds[lo], reps)
            t = (k + 0.5) / samples[owner]
            px = start[owner, 0] + t * (end[owner, 0] - start[owner, 0])
            py = start[owner, 1] + t * (end[owner, 1] - start[owner, 1])
            ix = np.floor((px - origin[0]) / side).astype(np.int64)
            iy = np.floor((py - origin[1]) / side).astype(np.int64)
            inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
            hit = np.zeros(owner.shape[0], dtype=bool)
            hit[inside] = solid[iy[inside], ix[inside]]
            out[np.unique(owner[hit])] = True
            lo = hi
        return out

    def segments_free(
        self, start: NDArray[np.float64], end: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Tell for each segment ``start[i] -> end[i]`` (ends in the region) if it stays in it."""
        count = start.shape[0]
        if count == 0 or self.size == 0:
            return np.ones(count, dtype=bool)
        start = np.ascontiguousarray(start, dtype=float)
        end = np.ascontiguousarray(end, dtype=float)
        free = ~self._surely_blocked(start, end)
        keep = np.nonzero(free)[0]
        if keep.size:
            free[keep] = self._exact_free(start[keep], end[keep])
        return free

    def _exact_free(
        self, start: NDArray[np.float64], end: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """The exact contact predicates (module docstring) for every segment."""
        count = start.shape[0]
        free = np.ones(count, dtype=bool)
        lines = shapely.linestrings(np.stack([start, end], axis=1))
        seg, edge = self._tree.query(lines)
        dx = end[:, 0] - start[:, 0]
        dy = end[:, 1] - start[:, 1]
        offset = dx * start[:, 1] - dy * start[:, 0]
        tol_d = self.tol * np.hypot(dx, dy)
        wx, wy = self.points[:, 0], self.points[:, 1]
        vx, vy = wx[self.next], wy[self.next]
        for lo in range(0, seg.shape[0], _BATCH):
            s, e = seg[lo : lo + _BATCH], edge[lo : lo + _BATCH]
            # Stage 1: an edge with both ends strictly on one side of the segment's
            # line cannot touch it (most bounding-box candidates).
            sdx, sdy, soff, tol = dx[s], dy[s], offset[s], tol_d[s]
            o0 = sdx * wy[e] - sdy * wx[e] - soff
            o1 = sdx * vy[e] - sdy * vx[e] - soff
            near = ~(((o0 > tol) & (o1 > tol)) | ((o0 < -tol) & (o1 < -tol)))
            s, e = s[near], e[near]
            blocked = self._blocked(start[s], end[s], e, _sign(o0[near], tol[near]),
                                    _sign(o1[near], tol[near]))  # fmt: skip
            free[s[blocked]] = False
        return free

    def _blocked(
        self,
        p: NDArray[np.float64],
        q: NDArray[np.float64],
        edge: NDArray[np.int64],
        s0: NDArray[np.int8],
        s1: NDArray[np.int8],
    ) -> NDArray[np.bool_]:
        """Whether the segment ``p -> q`` enters the obstacle at a contact with ``edge``.

        ``s0``, ``s1`` are the sides of the edge's ends with respect to the
        segment's line. Checks the proper crossing with the edge, the edge's
        first vertex lying on the segment (each vertex starts exactly one edge,
        so every vertex is seen once), and an end of the segment inside the edge.
        """
        tol = self.tol
        w0 = self.points[edge]
        w1 = self.points[self.next[edge]]
        dx, dy = q[:, 0] - p[:, 0], q[:, 1] - p[:, 1]
        ex, ey = w1[:, 0] - w0[:, 0], w1[:, 1] - w0[:, 1]
        dn = np.hypot(dx, dy)
        en = np.hypot(ex, ey)
        # p, q against the edge's line.
        s2 = _sign(_cross(ex, ey, p[:, 0] - w0[:, 0], p[:, 1] - w0[:, 1]), tol * en)
        s3 = _sign(_cross(ex, ey, q[:, 0] - w0[:, 0], q[:, 1] - w0[:, 1]), tol * en)
        blocked = (s0 * s1 < 0) & (s2 * s3 < 0)

        # The edge's first vertex w0 on the closed segment.
        t0 = (w0[:, 0] - p[:, 0]) * dx + (w0[:, 1] - p[:, 1]) * dy
        at_p = np.hypot(w0[:, 0] - p[:, 0], w0[:, 1] - p[:, 1]) <= tol
        at_q = np.hypot(w0[:, 0] - q[:, 0], w0[:, 1] - q[:, 1]) <= tol
        on = (s0 == 0) & (((t0 >= 0.0) & (t0 <= dn * dn)) | at_p | at_q) & (dn > 0.0)
        if np.any(on):
            idx = np.nonzero(on)[0]
            k = edge[idx]
            ux, uy = dx[idx] / dn[idx], dy[idx] / dn[idx]
            forward = ~at_q[idx]
            backward = ~at_p[idx]
            into = np.zeros(idx.shape[0], dtype=bool)
            into |= forward & self._into_obstacle(k, ux, uy)
            into |= backward & self._into_obstacle(k, -ux, -uy)
            blocked[idx[into]] = True

        # An end of the segment inside the edge (not at its vertices).
        for end_sign, other_sign, end in ((s2, s3, p), (s3, s2, q)):
            u = (end[:, 0] - w0[:, 0]) * ex + (end[:, 1] - w0[:, 1]) * ey
            inside = (
                (end_sign == 0)
                & (u > 0.0)
                & (u < en * en)
                & (np.hypot(end[:, 0] - w0[:, 0], end[:, 1] - w0[:, 1]) > tol)
                & (np.hypot(end[:, 0] - w1[:, 0], end[:, 1] - w1[:, 1]) > tol)
            )
            blocked |= inside & (other_sign < 0)
        return blocked

    def _into_obstacle(
        self, vertex: NDArray[np.int64], ux: NDArray[np.float64], uy: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Whether the unit direction ``u`` at ``vertex`` points strictly into the obstacle.

        Where several rings meet at the vertex's point, the free side is the union
        of their free sectors: ``u`` enters the obstacle only if it enters every
        occurrence's obstacle sector.
        """
        into = self._into_sector(vertex, ux, uy)
        siblings = self._siblings[vertex]
        for column in range(siblings.shape[1]):
            member = siblings[:, column]
            has = member >= 0
            if np.any(has):
                into[has] &= self._into_sector(member[has], ux[has], uy[has])
        return into

    def _into_sector(
        self, vertex: NDArray[np.int64], ux: NDArray[np.float64], uy: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Whether ``u`` points strictly into the obstacle sector of one ring occurrence.

        With the free side on the left of ``prev -> vertex -> next``, the obstacle's
        open sector at the vertex runs counter-clockwise from ``a = prev - vertex``
        to ``b = next - vertex``.
        """
        p = self.points[vertex]
        a = self.points[self.prev[vertex]] - p
        b = self.points[self.next[vertex]] - p
        a /= np.hypot(a[:, 0], a[:, 1])[:, None]
        b /= np.hypot(b[:, 0], b[:, 1])[:, None]
        c_ab = _cross(a[:, 0], a[:, 1], b[:, 0], b[:, 1])
        c_ae = _sign(_cross(a[:, 0], a[:, 1], ux, uy), EPS)
        c_eb = _sign(_cross(ux, uy, b[:, 0], b[:, 1]), EPS)
        narrow = (c_ae > 0) & (c_eb > 0)
        wide = (c_ae > 0) | (c_eb > 0)
        dot_ab = a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]
        straight = c_ae > 0
        spike = c_ae != 0
        return np.where(
            c_ab > EPS,
            narrow,
            np.where(c_ab < -EPS, wide, np.where(dot_ab < 0.0, straight, spike)),
        )
