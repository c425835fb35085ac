"""URDF chains: forward kinematics and Jacobians against the DH machinery and pinocchio."""

from __future__ import annotations

import numpy as np
import pytest

from solvers.arm import arm_preset, load_urdf, preset_text
from solvers.errors import InvalidInput
from solvers.kinematics import hand_transform, jacobian, preset

pin = pytest.importorskip("pinocchio")

RNG = np.random.default_rng(7)


def _pin_hand(urdf: str, frame: str, q: np.ndarray) -> np.ndarray:
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return np.asarray(data.oMf[model.getFrameId(frame)].homogeneous)


def test_ur5e_urdf_matches_its_dh_table() -> None:
    arm = arm_preset("ur5e")
    q = RNG.uniform(-6.0, 6.0, (50, 6))
    dh = preset("ur5e")
    assert np.abs(hand_transform(dh, q) - hand_transform(arm.robot, q)).max() < 1e-12
    assert np.abs(jacobian(dh, q) - jacobian(arm.robot, q)).max() < 1e-12


@pytest.mark.parametrize(("name", "frame"), [("panda", "panda_hand"), ("ur5e", "tool0")])
def test_hand_pose_matches_pinocchio(name: str, frame: str) -> None:
    arm = arm_preset(name)
    lim = arm.robot.limits
    for q in RNG.uniform(lim.lower, lim.upper, (10, arm.dof)):
        ours = hand_transform(arm.robot, q)
        theirs = _pin_hand(preset_text(f"{name}.urdf"), frame, q)
        assert np.abs(ours - theirs).max() < 1e-12


def test_point_jacobian_matches_finite_differences() -> None:
    arm = arm_preset("panda")
    q = RNG.uniform(arm.robot.limits.lower, arm.robot.limits.upper)
    k = 40  # a sphere on a distal link
    item = arm.shapes[k]
    centre = arm.shape_poses(q)[0, k, :3, 3]
    jac = arm.point_jacobian(arm.frame_transforms(q)[0], item.frame, centre)
    h = 1e-6
    numeric = np.zeros_like(jac)
    for i in range(arm.dof):
        dq = np.zeros(arm.dof)
        dq[i] = h
        plus = arm.shape_poses(q + dq)[0, k, :3, 3]
        minus = arm.shape_poses(q - dq)[0, k, :3, 3]
        numeric[:, i] = (plus - minus) / (2 * h)
    assert np.abs(jac - numeric).max() < 1e-8


def test_levers_bound_the_motion_of_every_shape() -> None:
    arm = arm_preset("panda")
    lim = arm.robot.limits
    for q in RNG.uniform(lim.lower, lim.upper, (20, arm.dof)):
        dq = RNG.normal(size=arm.dof) * 1e-4
        moved = arm.shape_poses(np.stack([q, q + dq]))
        radius = np.array([s.shape.bounding_radius() for s in arm.shapes])
        step = np.linalg.norm(moved[1, :, :3, 3] - moved[0, :, :3, 3], axis=1)
        # centres move no more than the lever bound (a point at the shape's edge too)
        assert np.all(step <= np.abs(dq) @ arm.lever + 1e-12)
        assert radius.min() > 0


def test_fingers_ride_on_the_hand() -> None:
    arm = arm_preset("panda")
    fingers = [s for s in arm.shapes if "finger" in s.link]
    assert fingers and all(s.frame == arm.dof for s in fingers)


_TWO_LINKS = """<robot name="r"><link name="a"><collision><geometry><sphere radius="0.1"/>
</geometry></collision></link><link name="b"/>
<joint name="j" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"""


def test_unknown_joint_type_names_the_joint() -> None:
    with pytest.raises(InvalidInput, match="joint 'j' has type 'banana'"):
        load_urdf(_TWO_LINKS.format(kind="banana"))


def test_missing_mesh_names_the_link() -> None:
    text = _TWO_LINKS.format(kind="revolute").replace(
        '<sphere radius="0.1"/>', '<mesh filename="package://x/a.stl"/>'
    )
    with pytest.raises(InvalidInput, match=r"link 'a' collision 0: mesh 'package://x/a\.stl'"):
        load_urdf(text)


def test_branching_chain_needs_a_tip() -> None:
    text = _TWO_LINKS.format(kind="revolute").replace(
        "</robot>",
        '<link name="c"/><joint name="k" type="prismatic"><parent link="a"/><child link="c"/>'
        '<axis xyz="1 0 0"/><limit lower="0" upper="1" velocity="1" effort="1"/></joint></robot>',
    )
    with pytest.raises(InvalidInput, match=r"name robot\.tip_link"):
        load_urdf(text)
    model = load_urdf(text, tip_link="c")
    assert model.joint_names == ("k",) and model.robot.is_prismatic(0)


def test_compiled_check_agrees_with_the_numpy_bounds() -> None:
    from solvers.arm import CollisionModel, Scene, SceneItem, Shape, pose_matrix

    arm = arm_preset("panda")
    scene = Scene(
        (
            SceneItem(
                "table",
                Shape(
                    "box", pose_matrix(np.array([0.5, 0.0, 0.1])), size=np.array([0.6, 0.8, 0.05])
                ),
            ),
            SceneItem(
                "can",
                Shape(
                    "cylinder",
                    pose_matrix(np.array([0.4, 0.3, 0.4]), np.array([0.9, 0.3, 0.0, 0.3])),
                    radius=0.05,
                    height=0.2,
                ),
            ),
            SceneItem("ball", Shape("sphere", pose_matrix(np.array([0.0, 0.5, 0.6])), radius=0.1)),
        )
    )
    model = CollisionModel(arm, scene, self_allowance=0.01)
    lim = arm.robot.limits
    qs = RNG.uniform(lim.lower, lim.upper, (200, arm.dof))
    env, own = model.batch_bounds(arm.shape_poses(qs))
    low = np.minimum(env.min(axis=1), own.min(axis=1))
    for q, value in zip(qs, low, strict=True):
        assert model.fast(q, value - 1e-9) and not model.fast(q, value + 1e-9)


def test_column_sweeps_bound_each_frames_motion_and_relative_motion() -> None:
    """The proof's columns: frame f moves with joints i < f, frame g relative to f with f <= i < g.

    Finite straight joint steps (up to 0.4 rad a joint): each shape centre moves
    no more than its frame's column sweep, and relative to any earlier frame no
    more than the sweep of the joints in between (numpy forward kinematics).
    """
    from solvers.arm import CollisionModel, Scene

    arm = arm_preset("panda")
    fast = CollisionModel(arm, Scene()).fast
    lim = arm.robot.limits
    frame = np.array([s.frame for s in arm.shapes])
    local = np.array([s.shape.pose[:3, 3] for s in arm.shapes])
    for q in RNG.uniform(lim.lower, lim.upper, (20, arm.dof)):
        dq = RNG.uniform(-0.4, 0.4, arm.dof)
        frames = arm.frame_transforms(np.stack([q, q + dq]))
        placed = frames[:, frame]
        world = np.einsum("nsij,sj->nsi", placed[..., :3, :3], local) + placed[..., :3, 3]
        for s in range(len(arm.shapes)):
            f = frame[s]
            assert (
                np.linalg.norm(world[1, s] - world[0, s]) <= np.abs(dq[:f]) @ arm.lever[:f] + 1e-12
            )
            for base in range(f):
                rel = [
                    frames[n, base, :3, :3].T @ (world[n, s] - frames[n, base, :3, 3])
                    for n in (0, 1)
                ]
                sweep = np.abs(dq[base:f]) @ arm.lever[base:f]
                assert np.linalg.norm(rel[1] - rel[0]) <= sweep + 1e-12
    # the kernel's columns use exactly these joint ranges
    gframe = fast.groups[0]
    np.testing.assert_array_equal(fast.span[: fast.env_columns, 1], gframe)
    assert (fast.span[: fast.env_columns, 0] == 0).all()
    for k, (a, b) in enumerate(fast.own_blocks[:, 2:4]):
        lo, hi = sorted((gframe[a], gframe[b]))
        assert tuple(fast.span[fast.env_columns + k]) == (lo, hi)
