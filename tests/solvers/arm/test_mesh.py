"""A URDF whose collision geometry is an inline mesh, planned and proven end to end.

The robot: two revolute joints about z, each link a box given as an OBJ mesh in
``meshes`` (trimesh reads it; FCL measures it as a BVH model; the compiled
bounds see its bounding sphere, a loose pair, so the proof asks FCL). A block
stands where the straight joint motion would sweep the outer link through it.
The check shares nothing with the planner: the link boxes are placed by
pinocchio (its own URDF reader; no geometry, kinematics only) and their
surfaces sampled; the closed-form point-to-box distance at those points can
only overstate the true distance, so any sample below the proven bound
refutes it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from solvers.arm import CollisionModel, Scene, SceneItem, Shape, load_urdf, plan_arm, pose_matrix
from solvers.arm._fcl import FCL_TOLERANCE

HALF = np.array([0.2, 0.04, 0.04])  # half sizes of each link's box [m]


def box_obj(half: np.ndarray) -> str:
    """An OBJ text of the box ``[-half, half]`` (8 vertices, 12 triangles)."""
    corners = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    lines = [f"v {x * half[0]} {y * half[1]} {z * half[2]}" for x, y, z in corners]
    quads = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    for a, b, c, d in quads:
        lines += [f"f {a} {b} {c}", f"f {a} {c} {d}"]
    return "\n".join(lines) + "\n"


URDF = """<robot name="mesh_arm">
<link name="base"/>
<link name="l1"><collision><origin xyz="0.25 0 0"/><geometry>
<mesh filename="package://mesh_arm/link.obj"/></geometry></collision></link>
<link name="l2"><collision><origin xyz="0.25 0 0"/><geometry>
<mesh filename="package://mesh_arm/link.obj"/></geometry></collision></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
<origin xyz="0 0 0"/><axis xyz="0 0 1"/>
<limit lower="-3.2" upper="3.2" velocity="1" effort="1"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
<origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
<limit lower="-2.8" upper="2.8" velocity="1" effort="1"/></joint>
</robot>"""

MESHES = {"package://mesh_arm/link.obj": box_obj(HALF)}

#: the block: where the outer link passes at j1 = pi/2 with the arm stretched
BLOCK_CENTRE = np.array([0.0, 0.8, 0.0])
BLOCK_SIZE = np.array([0.16, 0.16, 0.4])


def _model() -> CollisionModel:
    arm = load_urdf(URDF, mesh_files=MESHES)
    block = SceneItem("block", Shape("box", pose_matrix(BLOCK_CENTRE), size=BLOCK_SIZE))
    return CollisionModel(arm, Scene((block,)))


def _surface(half: np.ndarray, step: float) -> np.ndarray:
    """Points on the surface of the box ``[-half, half]`` at most ``step`` apart."""
    axes = [np.linspace(-h, h, max(2, math.ceil(2 * h / step) + 1)) for h in half]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    on_face = np.any(np.isclose(np.abs(grid), half), axis=1)
    return grid[on_face]


class MeshOracle:
    """Pinocchio's link frames, sampled box surfaces, closed-form distance to the block."""

    def __init__(self) -> None:
        """Kinematics from the URDF text (pinocchio; no collision geometry needed)."""
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromXML(URDF)
        self.data = self.model.createData()
        self.frames = [self.model.getFrameId(name) for name in ("l1", "l2")]
        self.step = 0.004
        self.points = _surface(HALF, self.step) + np.array([0.25, 0.0, 0.0])

    def distance(self, q: np.ndarray) -> float:
        """Smallest point-to-block distance over both links' sampled surfaces [m]."""
        self.pin.framesForwardKinematics(self.model, self.data, q)
        best = math.inf
        for f in self.frames:
            pose = self.data.oMf[f]
            world = self.points @ np.asarray(pose.rotation).T + np.asarray(pose.translation)
            excess = np.abs(world - BLOCK_CENTRE) - BLOCK_SIZE / 2
            outside = np.linalg.norm(np.clip(excess, 0.0, None), axis=1)
            inside = np.minimum(excess.max(axis=1), 0.0)
            best = min(best, float((outside + inside).min()))
        return best


def test_the_inline_mesh_is_read_and_measured_by_fcl() -> None:
    model = _model()
    shapes = model.arm.shapes
    assert [s.shape.kind for s in shapes] == ["mesh", "mesh"]
    np.testing.assert_allclose(np.abs(shapes[0].shape.vertices).max(axis=0), HALF)
    # stretched along x: the outer box's far face is 1 m out; the block is 0.72 m from the base
    contact = model.nearest(model.arm.shape_poses(np.array([math.pi / 2, 0.0]))[0])
    assert contact is not None and contact.distance < 0.0
    contact = model.nearest(model.arm.shape_poses(np.zeros(2))[0])
    assert contact is not None
    # at q = 0 the inner box spans x in [0.05, 0.45], y in [-0.04, 0.04], under the
    # block's x range [-0.08, 0.08] where it starts at y = 0.72: 0.68 m apart
    assert contact.shape == 0 and abs(contact.distance - 0.68) < 1e-5


def test_a_mesh_arm_is_planned_around_the_block_and_proven() -> None:
    pytest.importorskip("pinocchio")
    model = _model()
    start, goal = np.array([0.0, 0.0]), np.array([math.pi, 0.0])
    # the straight joint motion sweeps the outer link through the block
    oracle = MeshOracle()
    assert min(oracle.distance(q) for q in np.linspace(start, goal, 200)) < 0.0
    assert not model.fast.segment(start, goal, 0.0)
    limits: dict[str, np.ndarray | None] = {
        "velocity": np.ones(2),
        "acceleration": np.full(2, 2.0),
    }
    plan = plan_arm(model, start, goal, limits, margin=0.01, time_budget=30.0)
    assert plan.proof.ok and plan.proof.lower_bound >= 0.01
    checks = {c.quantity: c for c in plan.proof.checks(model.describe(plan.proof.nearest))}
    assert checks["min_distance"].ok and checks["min_distance"].error == FCL_TOLERANCE
    traj = plan.motion.trajectory
    np.testing.assert_allclose(traj.evaluate(np.array([traj.duration]))[0], goal, atol=1e-9)
    # every sampled surface point stays at least the proven bound from the block
    times = np.linspace(traj.breakpoints[0], traj.breakpoints[-1], 10 * plan.proof.samples)
    sampled = min(oracle.distance(q) for q in traj.evaluate(times))
    assert sampled >= plan.proof.lower_bound - 1e-9
