"""The clearance proof against an oracle that shares nothing with the planner.

The oracle places the Panda's collision spheres with pinocchio (its own URDF
reader and forward kinematics), samples the returned polynomial with scipy's
``PPoly`` at ten times the proof's checked times, and measures closed-form
sphere-box and sphere-cylinder distances. At every sample the true distance is
at least the proven bound; a motion through an obstacle is never proven clear.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PPoly

from schemas.scenes import MoveItScene
from service.adapters.scenes import scene_from_spec
from solvers.arm import CollisionModel, arm_preset, plan_arm, preset_text, prove_clearance
from solvers.trajectory import PiecewisePolynomial
from tests.solvers.arm.mbm import need_data, problem

pin = pytest.importorskip("pinocchio")


def _sphere_box(c: np.ndarray, r: float, pose: np.ndarray, size: np.ndarray) -> np.ndarray:
    local = (c - pose[:3, 3]) @ pose[:3, :3]
    excess = np.abs(local) - size / 2
    outside = np.linalg.norm(np.clip(excess, 0, None), axis=-1)
    inside = np.minimum(excess.max(axis=-1), 0)
    return outside + inside - r


def _sphere_cylinder(
    c: np.ndarray, r: float, pose: np.ndarray, radius: float, height: float
) -> np.ndarray:
    local = (c - pose[:3, 3]) @ pose[:3, :3]
    radial = np.hypot(local[..., 0], local[..., 1]) - radius
    axial = np.abs(local[..., 2]) - height / 2
    outside = np.hypot(np.clip(radial, 0, None), np.clip(axial, 0, None))
    return outside + np.minimum(np.maximum(radial, axial), 0) - r


class Oracle:
    """Pinocchio's sphere placements and closed-form distances to every obstacle."""

    def __init__(self, world: dict) -> None:
        import tempfile
        from pathlib import Path

        folder = Path(tempfile.mkdtemp())
        (folder / "panda.urdf").write_text(preset_text("panda.urdf"))
        self.model = pin.buildModelFromUrdf(str(folder / "panda.urdf"))
        self.geom = pin.buildGeomFromUrdf(
            self.model,
            str(folder / "panda.urdf"),
            pin.GeometryType.COLLISION,
            package_dirs=[str(folder)],
        )
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(self.geom)
        self.radius = np.array([g.geometry.radius for g in self.geom.geometryObjects])
        self.obstacles = []
        for obj in world["collision_objects"]:
            for prim, p in zip(obj["primitives"], obj["primitive_poses"], strict=True):
                x, y, z, w = p["orientation"]
                pose = np.eye(4)
                pose[:3, :3] = pin.Quaternion(w, x, y, z).toRotationMatrix()
                pose[:3, 3] = p["position"]
                self.obstacles.append(
                    (prim["type"], pose, np.array(prim["dimensions"], dtype=float))
                )

    def distance(self, q: np.ndarray) -> float:
        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata, q)
        centres = np.array([m.translation for m in self.gdata.oMg])
        best = np.inf
        for kind, pose, dims in self.obstacles:
            if kind == "box":
                d = _sphere_box(centres, 0.0, pose, dims) - self.radius
            else:
                d = _sphere_cylinder(centres, 0.0, pose, dims[1], dims[0]) - self.radius
            best = min(best, float(d.min()))
        return best


def _dense(traj: PiecewisePolynomial, count: int) -> np.ndarray:
    poly = PPoly(traj.coefficients[:, :, ::-1].transpose(2, 0, 1), traj.breakpoints)
    return np.asarray(poly(np.linspace(traj.breakpoints[0], traj.breakpoints[-1], count)))


@pytest.mark.parametrize(("family", "index"), [("box", 2), ("bookshelf_small", 3)])
def test_planned_motion_is_clear_by_the_oracle(family: str, index: int) -> None:
    need_data()
    world, start, goal = problem(family, index)
    arm = arm_preset("panda")
    model = CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world)))
    lim = arm.robot.limits
    plan = plan_arm(
        model,
        start,
        goal,
        {"velocity": lim.velocity, "acceleration": lim.acceleration},
        margin=0.0,
        time_budget=60.0,
    )
    traj = plan.motion.trajectory
    proof = prove_clearance(model, traj.breakpoints, traj.coefficients, 0.0)
    assert proof.ok and proof.lower_bound >= 0.0
    oracle = Oracle(world)
    distances = np.array([oracle.distance(q) for q in _dense(traj, 10 * proof.samples)])
    assert distances.min() >= proof.lower_bound - 1e-9
    assert distances.min() >= 0.0


def test_a_motion_through_an_obstacle_is_not_proven_clear() -> None:
    need_data()
    world, start, goal = problem("bookshelf_small", 2)
    arm = arm_preset("panda")
    model = CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world)))
    # the straight line in joint space hits the shelf (the planner has to go around)
    h = 3.0
    coefficients = np.zeros((1, 7, 2))
    coefficients[0, :, 0] = start
    coefficients[0, :, 1] = (goal - start) / h
    proof = prove_clearance(model, np.array([0.0, h]), coefficients, 0.0)
    oracle = Oracle(world)
    traj = PiecewisePolynomial(np.array([0.0, h]), coefficients)
    distances = np.array([oracle.distance(q) for q in _dense(traj, 10 * proof.samples)])
    assert distances.min() < 0.0
    assert not proof.ok
    assert proof.lower_bound <= distances.min() + 1e-9
