"""Configuration space: shrink the robot to a point, grow the obstacles.

Interface (what every path method builds on)
--------------------------------------------
``cspace = ConfigurationSpace(world, robot, clearance, theta_slices=32, check=None)``

(``check(phase)`` is called now and then while obstacles grow; the dispatcher
passes the request's ``Budget.check``, which raises ``SolverTimeout``.)

* ``cspace.bounds``: ``(xmin, ymin, xmax, ymax)`` of the reference point [m].
* ``cspace.robot``, ``cspace.world``, ``cspace.clearance`` [m].
* ``cspace.turning``: false -> configurations are ``(x, y)`` (the heading stays
  ``robot.heading``); true -> ``(x, y, theta)`` with theta in slices.
* Translating robots (``turning`` false):

  - ``cspace.obstacles``: one shapely polygon per entry of
    ``world.all_obstacles`` (request obstacles or occupancy runs, then the four
    walls), each the Minkowski sum of the obstacle with the robot's shape
    grown by ``clearance``;
  - ``cspace.obstacle_union``: their union (a prepared shapely geometry);
  - ``cspace.free``: ``box(bounds)`` minus ``obstacle_union``;
  - ``cspace.is_free(x, y)``: the point lies outside every C-obstacle.

* Turning robots (``turning`` true): ``cspace.slices`` is a tuple of
  :class:`ThetaSlice`; slice ``k`` has centre ``theta = 2 pi k / n`` and covers
  ``[theta - pi / n, theta + pi / n]``; its ``obstacles`` is the union of the
  C-obstacles of **every** heading in that interval (the robot at the centre
  heading grown by ``2 reach sin(pi / (2 n))`` (plus the certificate's sweep
  tolerance) contains the robot at every
  heading of the slice). Slice ``k`` neighbours ``k - 1`` and ``k + 1`` modulo
  ``n``. ``cspace.slice_of(theta)`` gives the index; ``is_free(x, y, theta)``
  checks the slice of ``theta``.

Conservative by construction: straight edges grow by exactly the disc's
radius, circles and rounded corners become polygons outside the true curve
(:func:`solvers.paths.growth.safe_buffer`), so a point
outside the C-obstacles is a configuration where the real robot keeps at least
``clearance`` from every obstacle. The certificate
(:func:`solvers.paths.collision.verify_path`) checks this again with exact
distances.

Minkowski sum with a segment ``S = [-a, a]`` (the rod's half vector ``a``),
exact for any polygon with holes::

    P + S = (P + a) u (P - a) u  U_{edges e of P} (e + S)

(a segment ``x - t a``, ``|t| <= 1``, meets ``P`` iff an end lies in ``P`` or
it crosses an edge). A rectangle is the sum of two perpendicular segments.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from solvers.paths.verify import sweep_tolerance
from solvers.paths.world import (
    Bounds,
    Obstacle,
    Robot,
    World,
    circumscribed_disc,
    safe_buffer,
)

__all__ = [
    "ConfigurationSpace",
    "ThetaSlice",
    "grow_obstacle",
    "grown_base",
    "minkowski_segment",
    "sweep_base",
]


def _convex_ring(geometry: BaseGeometry) -> NDArray[np.float64] | None:
    """The exterior ring of a convex polygon without holes (every turn left or straight)."""
    if not isinstance(geometry, Polygon) or geometry.interiors:
        return None
    ring = np.asarray(geometry.exterior.coords)[:-1]
    if len(ring) < 3:
        return None
    edges = np.roll(ring, -1, axis=0) - ring
    turns = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    if np.all(turns >= 0.0) or np.all(turns <= 0.0):
        return ring
    return None


def minkowski_segment(geometry: BaseGeometry, half: tuple[float, float]) -> BaseGeometry:
    """Minkowski sum of a polygonal ``geometry`` with the segment ``[-half, half]``.

    A convex polygon's sum is the convex hull of its two translates (one
    GEOS call); any other goes through the union below.
    """
    ax, ay = half
    if (ax == 0.0 and ay == 0.0) or geometry.is_empty:
        return geometry
    convex = _convex_ring(geometry)
    if convex is not None:
        shift = np.array([ax, ay])
        return shapely.convex_hull(shapely.multipoints(np.vstack([convex + shift, convex - shift])))
    rings: list[np.ndarray] = []
    for poly in getattr(geometry, "geoms", [geometry]):
        if not isinstance(poly, Polygon):
            continue
        rings.append(np.asarray(poly.exterior.coords))
        rings.extend(np.asarray(r.coords) for r in poly.interiors)
    parts: list[BaseGeometry] = [
        shapely.affinity.translate(geometry, ax, ay),
        shapely.affinity.translate(geometry, -ax, -ay),
    ]
    shift = np.array([ax, ay])
    for ring in rings:
        p, q = ring[:-1], ring[1:]
        quads = np.stack([p - shift, q - shift, q + shift, p + shift], axis=1)
        polys = shapely.polygons(quads)
        parts.extend(polys[shapely.area(polys) > 0.0])
    return shapely.union_all(parts)


def grown_base(
    obstacle: Obstacle, robot: Robot, clearance: float, extra: float = 0.0
) -> BaseGeometry:
    """``obstacle`` grown by the disc of ``clearance + extra`` (plus a circle robot's radius)."""
    disc = clearance + extra + (robot.radius if robot.shape == "circle" else 0.0)
    if obstacle.kind == "circle":
        assert obstacle.center is not None and obstacle.radius is not None
        return circumscribed_disc(obstacle.center, obstacle.radius + disc)
    return safe_buffer(obstacle.region, disc)


def sweep_base(base: BaseGeometry, robot: Robot, heading: float) -> BaseGeometry:
    """A grown base summed with the rod (and a rectangle's width segment) at ``heading``."""
    if not robot.elongated:
        return base
    c, s = math.cos(heading), math.sin(heading)
    half = robot.length / 2
    grown = minkowski_segment(base, (c * half, s * half))
    if robot.shape == "rectangle":
        hw = robot.width / 2
        grown = minkowski_segment(grown, (-s * hw, c * hw))
    return grown


def grow_obstacle(
    obstacle: Obstacle, robot: Robot, clearance: float, heading: float, extra: float = 0.0
) -> BaseGeometry:
    """C-obstacle of ``obstacle`` for ``robot`` at ``heading`` [rad].

    The obstacle is grown by a disc of ``clearance + extra`` (plus the radius of
    a circular robot, :func:`grown_base`), then summed with the rod (and for a
    rectangle also with its width segment, :func:`sweep_base`). The result
    contains the exact C-obstacle.
    """
    return sweep_base(grown_base(obstacle, robot, clearance, extra), robot, heading)


def _no_check(phase: str) -> None:
    """Default time check: none."""


def _prepared_union(parts: Sequence[BaseGeometry]) -> BaseGeometry:
    union = shapely.union_all(list(parts))
    shapely.prepare(union)
    return union


@dataclass(frozen=True)
class ThetaSlice:
    """One heading interval of a turning robot's C-space.

    ``theta`` [rad] is the centre, ``half_width`` [rad] the half width of the
    interval, ``obstacles`` (prepared) contains the C-obstacles of every heading
    in it, ``free`` is the rest of the bounds, ``parts`` the grown obstacles
    whose union ``obstacles`` is.
    """

    index: int
    theta: float
    half_width: float
    obstacles: BaseGeometry
    free: BaseGeometry
    parts: tuple[BaseGeometry, ...] = ()


class ConfigurationSpace:
    """The C-space of one robot in one world at one clearance (see the module docstring)."""

    def __init__(
        self,
        world: World,
        robot: Robot,
        clearance: float,
        theta_slices: int = 32,
        check: Callable[[str], None] | None = None,
    ) -> None:
        self.check = check or _no_check
        self.world = world
        self.robot = robot
        self.clearance = float(clearance)
        self.theta_slices = int(theta_slices) if robot.turns else 1
        self.bounds: Bounds = world.bounds
        self.turning = bool(robot.turns and robot.elongated)
        self._base_cache: dict[float, list[BaseGeometry]] = {}

    @property
    def slice_width(self) -> float:
        """Angular width of one slice [rad] (``2 pi / n``)."""
        return 2.0 * math.pi / self.theta_slices

    def slice_of(self, theta: float) -> int:
        """Index of the slice whose interval contains ``theta``."""
        return round(theta / self.slice_width) % self.theta_slices

    def slice_theta(self, index: int) -> float:
        """Centre heading [rad] of slice ``index``, in ``[0, 2 pi)``."""
        return (index % self.theta_slices) * self.slice_width

    def _bases(self, extra: float) -> list[BaseGeometry]:
        """Every obstacle grown by the disc (the same for every heading: computed once)."""
        if extra not in self._base_cache:
            out = []
            for count, obstacle in enumerate(self.world.all_obstacles):
                if count % 64 == 63:
                    self.check("growing the obstacles into C-space")
                out.append(grown_base(obstacle, self.robot, self.clearance, extra))
            self._base_cache[extra] = out
        return self._base_cache[extra]

    def _grown(self, heading: float, extra: float) -> list[BaseGeometry]:
        """Every obstacle grown for one heading; calls ``check`` every 64 obstacles."""
        out = []
        for count, base in enumerate(self._bases(extra)):
            if count % 64 == 63:
                self.check("growing the obstacles into C-space")
            out.append(sweep_base(base, self.robot, heading))
        return out

    @cached_property
    def obstacles(self) -> tuple[BaseGeometry, ...]:
        """C-obstacles of a translating robot, one per ``world.all_obstacles`` entry."""
        return tuple(self._grown(self.robot.heading, 0.0))

    @cached_property
    def obstacle_union(self) -> BaseGeometry:
        """Union of :attr:`obstacles` (prepared for fast predicates)."""
        return _prepared_union(self.obstacles)

    @cached_property
    def free(self) -> BaseGeometry:
        """Free configurations of the reference point inside the bounds."""
        return shapely.box(*self.bounds).difference(self.obstacle_union)

    def obstacles_at(self, heading: float, extra: float = 0.0) -> BaseGeometry:
        """Union of the C-obstacles at one exact heading [rad] (grown by ``extra`` [m])."""
        return _prepared_union(self._grown(heading, extra))

    @cached_property
    def slice_margin(self) -> float:
        """Growth [m] that covers every heading of a slice.

        ``2 reach sin(half_width / 2)`` (no point of the robot moves farther
        when it turns by ``half_width``) plus the certificate's sweep tolerance,
        so that a path through the slices passes :func:`verify_path`.
        """
        sweep = sweep_tolerance(self.world)
        return 2.0 * self.robot.reach * math.sin(self.slice_width / 4.0) + sweep

    @cached_property
    def slices(self) -> tuple[ThetaSlice, ...]:
        """Theta slices of a turning robot (empty for a translating one)."""
        if not self.turning:
            return ()
        box = shapely.box(*self.bounds)
        out = []
        for k in range(self.theta_slices):
            theta = self.slice_theta(k)
            parts = tuple(self._grown(theta, self.slice_margin))
            obstacles = _prepared_union(parts)
            out.append(
                ThetaSlice(k, theta, self.slice_width / 2, obstacles, box - obstacles, parts)
            )
        return tuple(out)

    def parts(self, slice_index: int | None = None) -> tuple[BaseGeometry, ...]:
        """The C-obstacles (not their union) of the translating robot, or of one slice."""
        if slice_index is None or not self.turning:
            return self.obstacles
        return self.slices[slice_index].parts

    def region(self, slice_index: int | None = None) -> BaseGeometry:
        """C-obstacle union of the translating robot, or of one slice."""
        if slice_index is None or not self.turning:
            return self.obstacle_union
        return self.slices[slice_index].obstacles

    def is_free(self, x: float, y: float, theta: float | None = None) -> bool:
        """Tell whether the configuration lies outside the (conservative) C-obstacles."""
        index = self.slice_of(theta) if (self.turning and theta is not None) else None
        if self.turning and index is None:
            index = 0
        return not bool(self.region(index).intersects(Point(x, y)))
