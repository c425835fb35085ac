"""Distances between an arm and its scene (and between its own links), through FCL.

Every pair first gets a cheap lower bound from bounding spheres,
``|c_a - c_b| - R_a - R_b`` (exact for two spheres, whose witness points and
normal follow in closed form). Pairs are measured by FCL in increasing order
of that bound, and only while it is below what is being looked for (the
smallest distance so far, or a cutoff), so the answer is the exact minimum
over every pair while FCL sees only the few pairs near contact.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from solvers.arm._bounds import PairBounds
from solvers.arm._fcl import PairDistance, fcl_object, pair_distance, set_pose
from solvers.arm._kernel import FastCheck
from solvers.arm._model import ArmModel
from solvers.arm._scene import Scene

__all__ = ["CollisionModel", "Contact"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Contact:
    """A measured pair: robot shape ``shape`` against scene object ``obj`` or shape ``other``."""

    shape: int
    obj: int | None
    other: int | None
    distance: float
    point: FloatArray
    point_other: FloatArray
    normal: FloatArray


class CollisionModel:
    """An arm in a scene: batched bounds, exact minima and near-contact pairs."""

    def __init__(
        self,
        arm: ArmModel,
        scene: Scene,
        *,
        self_collision: bool = True,
        self_allowance: float = 0.0,
    ) -> None:
        """Prepare FCL objects and the pair lists (allowed pairs left out).

        ``self_allowance`` [m] is added to every self-pair distance, so that one
        threshold ``margin`` asks obstacles to clear ``margin`` and the links
        only not to touch (``self_allowance = margin``); :meth:`true_distance`
        takes it back off.
        """
        self.arm = arm
        self.self_allowance = self_allowance
        self.scene = scene
        shapes = [s.shape for s in arm.shapes]
        self._robot = [fcl_object(s, np.eye(4) @ s.pose) for s in shapes]
        self._objects = [fcl_object(o.shape) for o in scene.objects]
        self.robot_radius = np.array([s.bounding_radius() for s in shapes])
        self.robot_sphere = np.array([s.kind == "sphere" for s in shapes])
        pairs = [
            (s, o)
            for s, item in enumerate(arm.shapes)
            for o, obj in enumerate(scene.objects)
            if (item.link, obj.id) not in scene.allowed
        ]
        env = np.array(pairs, dtype=np.int64).reshape(-1, 2)
        self.env_shape, self.env_object = env[:, 0], env[:, 1]
        own = np.array(arm.self_pairs if self_collision else [], dtype=np.int64).reshape(-1, 2)
        self.self_a, self.self_b = own[:, 0], own[:, 1]
        self.pair_bounds = PairBounds(scene, self.env_object)
        self.env_exact = self.robot_sphere[self.env_shape] & self.pair_bounds.exact
        self._env_radius = self.robot_radius[self.env_shape]
        self._self_radius = self.robot_radius[self.self_a] + self.robot_radius[self.self_b]
        self.self_exact = self.robot_sphere[self.self_a] & self.robot_sphere[self.self_b]

    @functools.cached_property
    def fast(self) -> FastCheck:
        """The compiled pass/fail test of the same bounds (for sampling planners)."""
        return FastCheck(self)

    # -- bounds -------------------------------------------------------------------------
    def bounds(self, poses: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Lower bounds of every environment and self pair: ``(P,)``, ``(Q,)`` (one config)."""
        env, own = self.batch_bounds(poses[None])
        return env[0], own[0]

    def batch_bounds(self, poses: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Lower bounds for a batch of shape poses ``(N, S, 4, 4)``: ``(N, P)``, ``(N, Q)``.

        Exact (the signed distance) for a robot sphere against a sphere, box or
        cylinder, and for two robot spheres.
        """
        centres = poses[:, :, :3, 3]
        env = self.pair_bounds.signed(centres[:, self.env_shape]) - self._env_radius
        gap = centres[:, self.self_a] - centres[:, self.self_b]
        own = np.sqrt(np.einsum("npi,npi->np", gap, gap)) - self._self_radius + self.self_allowance
        return env, own

    # -- exact measures -------------------------------------------------------------------
    def _measure_env(self, poses: FloatArray, k: int) -> Contact:
        s, o = int(self.env_shape[k]), int(self.env_object[k])
        set_pose(self._robot[s], poses[s])
        return _contact(s, o, None, pair_distance(self._robot[s], self._objects[o]))

    def _measure_self(self, poses: FloatArray, k: int) -> Contact:
        a, b = int(self.self_a[k]), int(self.self_b[k])
        if self.self_exact[k]:
            ca, cb = poses[a, :3, 3], poses[b, :3, 3]
            ra, rb = self.robot_radius[a], self.robot_radius[b]
            gap = ca - cb
            norm = float(np.linalg.norm(gap))
            normal = gap / norm if norm > 1e-12 else np.array([0.0, 0.0, 1.0])
            d = norm - ra - rb + self.self_allowance
            return Contact(a, None, b, d, ca - ra * normal, cb + rb * normal, normal)
        set_pose(self._robot[a], poses[a])
        set_pose(self._robot[b], poses[b])
        found = _contact(a, None, b, pair_distance(self._robot[a], self._robot[b]))
        return replace(found, distance=found.distance + self.self_allowance)

    def true_distance(self, contact: Contact) -> float:
        """A contact's signed distance without the self allowance [m]."""
        return contact.distance - (self.self_allowance if contact.obj is None else 0.0)

    def nearest(self, poses: FloatArray) -> Contact | None:
        """The exact closest pair (environment or self) of one configuration's shape poses."""
        env, own = self.split_nearest(poses)
        if env is None or (own is not None and own.distance < env.distance):
            return own
        return env

    def split_nearest(
        self, poses: FloatArray, bounds: tuple[FloatArray, FloatArray] | None = None
    ) -> tuple[Contact | None, Contact | None]:
        """The exact closest environment pair and the exact closest self pair.

        ``bounds``: this configuration's row of :meth:`batch_bounds`, if computed already.
        """
        env, own = self.bounds(poses) if bounds is None else bounds
        return (
            self._closest(env, self.env_exact, lambda k: self._measure_env(poses, k)),
            self._closest(own, self.self_exact, lambda k: self._measure_self(poses, k)),
        )

    @staticmethod
    def _closest(
        bounds: FloatArray, exact: NDArray[np.bool_], measure: Callable[[int], Contact]
    ) -> Contact | None:
        """Measure pairs in increasing order of their bound while it is below the best so far.

        An exact pair's bound is its distance: only the smallest one is measured.
        """
        if bounds.size == 0:
            return None
        best: Contact | None = None
        if exact.any():
            best = measure(int(np.flatnonzero(exact)[np.argmin(bounds[exact])]))
        loose = np.flatnonzero(~exact)
        for k in loose[np.argsort(bounds[loose])]:
            if best is not None and bounds[k] >= best.distance:
                break
            found = measure(int(k))
            if best is None or found.distance < best.distance:
                best = found
        return best

    def within(
        self,
        poses: FloatArray,
        cutoff: float,
        bounds: tuple[FloatArray, FloatArray] | None = None,
    ) -> list[Contact]:
        """Every pair of one configuration closer than ``cutoff`` [m], measured exactly."""
        env, own = self.bounds(poses) if bounds is None else bounds
        out = [self._measure_env(poses, int(k)) for k in np.flatnonzero(env < cutoff)]
        out += [self._measure_self(poses, int(k)) for k in np.flatnonzero(own < cutoff)]
        return [c for c in out if c.distance < cutoff]

    def per_link(self, poses: FloatArray) -> dict[str, Contact]:
        """The closest pair of every link that has any pair to check (FCL-measured)."""
        env, own = self.bounds(poses)
        link_of = np.array([s.link for s in self.arm.shapes], dtype=object)
        out: dict[str, Contact] = {}
        groups = [
            (env, self.env_exact, link_of[self.env_shape], None, self._measure_env),
            (own, self.self_exact, link_of[self.self_a], link_of[self.self_b], self._measure_self),
        ]
        for link in self.arm.links:
            for bounds, exact, first, second, measure in groups:
                mask = first == link if second is None else (first == link) | (second == link)
                if not mask.any():
                    continue
                found = self._closest(
                    bounds[mask],
                    exact[mask],
                    functools.partial(_nth, measure, poses, np.flatnonzero(mask)),
                )
                if found is not None and (link not in out or found.distance < out[link].distance):
                    out[link] = found
        return out

    def min_distances(self, q: FloatArray) -> tuple[FloatArray, list[Contact | None]]:
        """The exact smallest distance of each configuration in the batch ``(N, dof)``."""
        poses = self.arm.shape_poses(q)
        nearest = [self.nearest(p) for p in poses]
        values = np.array([np.inf if c is None else c.distance for c in nearest])
        return values, nearest

    def describe(self, contact: Contact | None) -> str:
        """``link 'a' and object 'b'`` (or ``link 'c'``) with the signed distance."""
        if contact is None:
            return "no pair to check"
        link = self.arm.shapes[contact.shape].link
        if contact.obj is not None:
            other = f"object {self.scene.name(contact.obj)!r}"
        else:
            other = f"link {self.arm.shapes[contact.other or 0].link!r}"
        return f"link {link!r} and {other} at {self.true_distance(contact):.6g} m"

    def names(self, contact: Contact) -> tuple[str, str]:
        """The link and the object id (or other link) of a contact."""
        link = self.arm.shapes[contact.shape].link
        if contact.obj is not None:
            return link, self.scene.name(contact.obj)
        return link, self.arm.shapes[contact.other or 0].link


def _contact(shape: int, obj: int | None, other: int | None, d: PairDistance) -> Contact:
    return Contact(shape, obj, other, d.distance, d.point_a, d.point_b, d.normal)


def _nth(
    measure: Callable[[FloatArray, int], Contact],
    poses: FloatArray,
    index: NDArray[np.int64],
    k: int,
) -> Contact:
    return measure(poses, int(index[k]))
