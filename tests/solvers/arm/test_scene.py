"""Scenes: MoveIt's quaternion order, allowed pairs, FCL's signed distance against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from schemas.scenes import MoveItScene, WaypathScene
from service.adapters.scenes import scene_from_spec
from solvers.arm import CollisionModel, Shape, arm_preset, pose_matrix
from solvers.arm._fcl import fcl_object, pair_distance
from solvers.errors import InvalidInput

_READY = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


def test_moveit_and_waypath_quaternions_describe_the_same_box() -> None:
    s, c = math.sin(math.pi / 8), math.cos(math.pi / 8)  # 45 deg about z
    moveit = MoveItScene.model_validate(
        {
            "collision_objects": [
                {
                    "id": "b",
                    "primitives": [{"type": "box", "dimensions": [0.4, 0.1, 0.1]}],
                    "primitive_poses": [{"position": [0.5, 0.0, 0.3], "orientation": [0, 0, s, c]}],
                }
            ]
        }
    )
    ours = WaypathScene.model_validate(
        {
            "objects": [
                {
                    "id": "b",
                    "type": "box",
                    "size": [0.4, 0.1, 0.1],
                    "pose": {"position": [0.5, 0.0, 0.3], "orientation": [c, 0, 0, s]},
                }
            ]
        }
    )
    a, b = scene_from_spec(moveit).objects[0].shape, scene_from_spec(ours).objects[0].shape
    assert np.allclose(a.pose, b.pose) and np.allclose(a.pose[:3, 0], [c * c - s * s, 2 * s * c, 0])


def test_allowed_pairs_are_not_checked() -> None:
    arm = arm_preset("panda")
    body = {
        "objects": [
            {"id": "post", "type": "sphere", "radius": 0.1, "pose": {"position": [0, 0, 0.3]}}
        ]
    }
    hit = CollisionModel(arm, scene_from_spec(WaypathScene.model_validate(body)))
    touching = {hit.names(c)[0] for c in hit.within(arm.shape_poses(_READY)[0], 0.0)}
    assert touching
    allowed = {**body, "allowed": [[link, "post"] for link in sorted(touching)]}
    free = CollisionModel(arm, scene_from_spec(WaypathScene.model_validate(allowed)))
    assert not [c for c in free.within(arm.shape_poses(_READY)[0], 0.0) if c.obj is not None]
    with pytest.raises(InvalidInput, match="names object 'nothing'"):
        scene_from_spec(
            WaypathScene.model_validate({**body, "allowed": [["panda_link0", "nothing"]]})
        )


@pytest.mark.parametrize("depth", [0.2, 0.05, -0.03])
def test_fcl_signed_distance_of_a_sphere_and_a_box(depth: float) -> None:
    # a sphere of radius 0.1 whose centre is 0.1 - depth above the top of a 1 x 1 x 0.2 box
    box = Shape("box", pose_matrix(np.zeros(3)), size=np.array([1.0, 1.0, 0.2]))
    ball = Shape("sphere", pose_matrix(np.array([0.1, -0.2, 0.1 + 0.1 - depth])), radius=0.1)
    d = pair_distance(fcl_object(ball), fcl_object(box))
    assert d.distance == pytest.approx(-depth, abs=1e-6)
    assert np.allclose(d.normal, [0.0, 0.0, 1.0], atol=1e-3)  # moving the ball up separates it
