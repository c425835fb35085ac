"""Distances between an arm and its scene (and between its own links), through FCL.

Every pair first gets a cheap lower bound from bounding spheres,
``|c_a - c_b| - R_a - R_b`` (exact for two spheres, whose witness points and
normal follow in closed form). Pairs are measured by FCL in increasing order
of that bound, and only while it is below what is being looked for (the
smallest distance so far, or a cutoff), so the answer is the exact minimum
over every pair while FCL sees only the few pairs near contact.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.arm._bounds import PairBounds
from solvers.arm._fcl import PairDistance, fcl_object, pair_distance, set_pose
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

    def __init__(self, arm: ArmModel, scene: Scene, *, self_collision: bool = True) -> None:
        """Prepare FCL objects and the pair lists (allowed pairs left out)."""
        self.arm = arm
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
        own = np.sqrt(np.einsum("npi,npi->np", gap, gap)) - self._self_radius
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
            return Contact(a, None, b, norm - ra - rb, ca - ra * normal, cb + rb * normal, normal)
        set_pose(self._robot[a], poses[a])
        set_pose(self._robot[b], poses[b])
        return _contact(a, None, b, pair_distance(self._robot[a], self._robot[b]))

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
        """The closest pair of every link that has any pair to check."""
        env, own = self.bounds(poses)
        links = [s.link for s in self.arm.shapes]
        out: dict[str, Contact] = {}
        candidates = [(float(v), 0, i) for i, v in enumerate(env)]
        candidates += [(float(v), 1, i) for i, v in enumerate(own)]
        for bound, kind, k in sorted(candidates):
            names = (
                [links[self.env_shape[k]]]
                if kind == 0
                else [links[self.self_a[k]], links[self.self_b[k]]]
            )
            if all(n in out and bound >= out[n].distance for n in names):
                continue
            found = self._measure_env(poses, k) if kind == 0 else self._measure_self(poses, k)
            for n in names:
                if n not in out or found.distance < out[n].distance:
                    out[n] = found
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
        return f"link {link!r} and {other} at {contact.distance:.6g} m"

    def names(self, contact: Contact) -> tuple[str, str]:
        """The link and the object id (or other link) of a contact."""
        link = self.arm.shapes[contact.shape].link
        if contact.obj is not None:
            return link, self.scene.name(contact.obj)
        return link, self.arm.shapes[contact.other or 0].link


def _contact(shape: int, obj: int | None, other: int | None, d: PairDistance) -> Contact:
    return Contact(shape, obj, other, d.distance, d.point_a, d.point_b, d.normal)
