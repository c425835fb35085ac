"""``POST /v1/robots/fk`` over HTTP: joint-frame origins and shape poses against oracles.

Oracles: the published standard DH parameters of the UR5e and the Puma 560
multiplied out here (not the service's kinematics), the planar arm's closed
form, a base rotation that must rotate every collision shape about z, and
scipy's quaternion for a MoveIt object (its ``x, y, z, w`` order).
"""

from __future__ import annotations

import math

import httpx
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from schemas.examples.poses import FK_EXAMPLES
from schemas.poses import MAX_SHAPE_POSES

pytestmark = pytest.mark.http

HALF = math.pi / 2
#: (a, alpha, d) per joint, standard DH
UR5E = [
    (0, HALF, 0.1625),
    (-0.425, 0, 0),
    (-0.3922, 0, 0),
    (0, HALF, 0.1333),
    (0, -HALF, 0.0997),
    (0, 0, 0.0996),
]
PUMA560 = [
    (0, HALF, 0),
    (0.4318, 0, 0),
    (0.0203, -HALF, 0.15005),
    (0, HALF, 0.4318),
    (0, -HALF, 0),
    (0, 0, 0),
]


def _dh_origins(rows: list[tuple[float, float, float]], q: list[float]) -> np.ndarray:
    current, out = np.eye(4), [np.zeros(3)]
    for (a, alpha, d), theta in zip(rows, q, strict=True):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        step = np.array(
            [
                [ct, -st * ca, st * sa, a * ct],
                [st, ct * ca, -ct * sa, a * st],
                [0, sa, ca, d],
                [0, 0, 0, 1],
            ]
        )
        current = current @ step
        out.append(current[:3, 3].copy())
    return np.array(out)


def _matrix(row: list[float]) -> np.ndarray:
    return np.vstack([np.reshape(row, (3, 4)), [0, 0, 0, 1]])


@pytest.mark.parametrize(("preset", "rows"), [("ur5e", UR5E), ("puma560", PUMA560)])
def test_joint_frames_match_the_published_dh(http: httpx.Client, preset: str, rows: list) -> None:
    q = [[0.3, -1.2, 1.0, -1.4, -1.57, 0.4], [-0.7, 0.2, -0.4, 0.9, 0.5, -2.0]]
    r = http.post("/v1/robots/fk", json={"robot": {"preset": preset}, "configurations": q})
    assert r.status_code == 200, r.text[:300]
    answer = r.json()
    assert answer["dof"] == 6 and answer["t"] is None and answer["planar"] is False
    for k, row in enumerate(q):
        assert np.allclose(answer["frames"][k], _dh_origins(rows, row), atol=1e-9)
    if preset == "puma560":
        assert answer["shapes"] == [] and answer["poses"] == [[], []]
    else:
        assert len(answer["shapes"]) >= 6 and len(answer["poses"][0]) == len(answer["shapes"])


def test_planar_arm_frames_in_closed_form(http: httpx.Client) -> None:
    q = [0.4, -1.1, 0.7]
    body = {"robot": {"links": [1.0, 0.6, 0.3]}, "configurations": [q]}
    answer = http.post("/v1/robots/fk", json=body).json()
    angles = np.cumsum(q)
    expected = np.cumsum(
        [[0, 0]]
        + [
            [n * math.cos(a), n * math.sin(a)] for n, a in zip([1.0, 0.6, 0.3], angles, strict=True)
        ],
        axis=0,
    )
    frames = np.array(answer["frames"][0])
    assert answer["planar"] is True
    assert np.allclose(frames[:, :2], expected, atol=1e-12) and np.allclose(frames[:, 2], 0)


def test_a_base_rotation_rotates_every_shape_about_z(http: httpx.Client) -> None:
    ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
    turned = [0.9, *ready[1:]]
    body = {"robot": {"preset": "panda"}, "configurations": [ready, turned]}
    answer = http.post("/v1/robots/fk", json=body).json()
    assert len(answer["shapes"]) == 59
    assert {s["kind"] for s in answer["shapes"]} == {"sphere"}
    assert all(s["radius"] > 0 for s in answer["shapes"])
    rz = Rotation.from_euler("z", 0.9).as_matrix()
    moved = 0
    for shape, before, after in zip(answer["shapes"], *answer["poses"], strict=True):
        a, b = _matrix(before), _matrix(after)
        turn = np.eye(3) if shape["id"] == "panda_link0" else rz  # the base does not turn
        moved += shape["id"] != "panda_link0"
        assert np.allclose(turn @ a[:3, 3], b[:3, 3], atol=1e-9)
        assert np.allclose(turn @ a[:3, :3], b[:3, :3], atol=1e-9)
    assert moved > 50


def test_trajectory_samples_and_a_moveit_scene(http: httpx.Client) -> None:
    example = FK_EXAMPLES["panda_trajectory_samples"]["value"]
    quaternion_xyzw = [0.0, 0.0, math.sin(0.3), math.cos(0.3)]
    scene = {
        "collision_objects": [
            {
                "id": "shelf",
                "primitives": [{"type": "box", "dimensions": [0.3, 0.8, 0.02]}],
                "primitive_poses": [{"position": [0.7, 0.1, 0.3], "orientation": quaternion_xyzw}],
            }
        ]
    }
    answer = http.post("/v1/robots/fk", json=dict(example, scene=scene)).json()
    assert answer["t"] == pytest.approx([0.0, 0.25, 0.5, 0.75, 1.0], abs=1e-15)
    coefficients = np.array(example["trajectory"]["coefficients"][0])
    for t, q in zip(answer["t"], answer["configurations"], strict=True):
        assert np.allclose(q, coefficients[:, 0] + coefficients[:, 1] * t, atol=1e-12)
    (shelf,) = answer["objects"]
    assert shelf["id"] == "shelf" and shelf["kind"] == "box" and shelf["size"] == [0.3, 0.8, 0.02]
    pose = _matrix(shelf["pose"])
    assert np.allclose(pose[:3, :3], Rotation.from_quat(quaternion_xyzw).as_matrix(), atol=1e-12)
    assert np.allclose(pose[:3, 3], [0.7, 0.1, 0.3])


def test_refusals_name_the_field(http: httpx.Client) -> None:
    ur5e = {"robot": {"preset": "ur5e"}}
    r = http.post("/v1/robots/fk", json=dict(ur5e, configurations=[[0.0] * 6, [0.0] * 5]))
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["body", "configurations", 1]
    assert "5 entries" in r.json()["detail"] and "6 joints" in r.json()["detail"]
    r = http.post("/v1/robots/fk", json=ur5e)
    assert r.status_code == 422 and "exactly one" in r.json()["detail"]
    trajectory = {"breakpoints": [0.0, 1.0], "coefficients": [[[0.0, 1.0]] * 7]}
    r = http.post(
        "/v1/robots/fk",
        json={"robot": {"preset": "panda"}, "trajectory": trajectory, "samples": 1000},
    )
    assert r.status_code == 413, r.text[:300]
    assert r.json()["limit"] == MAX_SHAPE_POSES and r.json()["errors"][0]["loc"] == [
        "body",
        "samples",
    ]


URDF = """<robot name="swing">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="arm">
    <collision>
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
    </collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/>
  </joint>
</robot>"""


def test_a_urdf_robot_s_shapes_by_hand(http: httpx.Client) -> None:
    q = 0.8
    body = {"robot": {"urdf": URDF}, "configurations": [[q]]}
    r = http.post("/v1/robots/fk", json=body)
    assert r.status_code == 200, r.text[:300]
    answer = r.json()
    kinds = {s["id"]: s for s in answer["shapes"]}
    assert kinds["base"]["kind"] == "box" and kinds["base"]["size"] == [0.2, 0.2, 0.1]
    assert kinds["arm"]["kind"] == "cylinder"
    assert kinds["arm"]["radius"] == 0.03 and kinds["arm"]["height"] == 0.5
    poses = {s["id"]: _matrix(p) for s, p in zip(answer["shapes"], answer["poses"][0], strict=True)}
    assert np.allclose(poses["base"], np.eye(4))
    # the cylinder's centre: 0.25 m along the turned x axis, 0.3 m up; its axis along it
    centre = [0.25 * math.cos(q), 0.25 * math.sin(q), 0.3]
    assert np.allclose(poses["arm"][:3, 3], centre, atol=1e-12)
    assert np.allclose(poses["arm"][:3, 2], [math.cos(q), math.sin(q), 0.0], atol=1e-12)
