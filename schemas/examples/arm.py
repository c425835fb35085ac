"""Named examples of ``POST /v1/plans/arm`` and ``POST /v1/scenes/check`` (``openapi_examples``)."""

from __future__ import annotations

from typing import Any

__all__ = ["ARM_PLAN_EXAMPLES", "SCENE_CHECK_EXAMPLES"]

_READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
_TABLE = {
    "objects": [
        {
            "id": "table",
            "type": "box",
            "size": [1.2, 1.6, 0.05],
            "pose": {"position": [0.6, 0.0, -0.1]},
        },
        {
            "id": "bottle",
            "type": "cylinder",
            "radius": 0.04,
            "height": 0.25,
            "pose": {"position": [0.55, -0.35, 0.1]},
        },
    ]
}

ARM_PLAN_EXAMPLES: dict[str, dict[str, Any]] = {
    "panda_over_a_table": {
        "summary": "Panda (spherized preset) over a table with a bottle, 2 cm margin",
        "description": "A joint goal; the answer is the time-optimal motion through the "
        "optimized waypoints, with a proven clearance bound in its certificate.",
        "value": {
            "robot": {"preset": "panda"},
            "scene": _TABLE,
            "start": _READY,
            "goal": [0.9, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785],
            "margin": 0.02,
            "time_budget": 10.0,
            "sample_rate": 20,
        },
    },
    "panda_moveit_scene": {
        "summary": "Panda with a MoveIt PlanningScene world (quaternions x, y, z, w)",
        "value": {
            "robot": {"preset": "panda"},
            "scene": {
                "collision_objects": [
                    {
                        "id": "shelf",
                        "primitives": [{"type": "box", "dimensions": [0.3, 0.8, 0.02]}],
                        "primitive_poses": [
                            {"position": [0.75, 0.0, 0.3], "orientation": [0, 0, 0, 1]}
                        ],
                    }
                ]
            },
            "start": _READY,
            "goal": [-0.6, -0.5, 0.0, -2.4, 0.0, 1.9, 0.785],
            "time_budget": 10.0,
        },
    },
}

SCENE_CHECK_EXAMPLES: dict[str, dict[str, Any]] = {
    "panda_configurations": {
        "summary": "two Panda configurations against a table and a bottle",
        "value": {
            "robot": {"preset": "panda"},
            "scene": _TABLE,
            "configurations": [_READY, [0.0, 0.9, 0.0, -1.0, 0.0, 1.9, 0.785]],
        },
    },
    "ur5e_trajectory": {
        "summary": "a UR5e trajectory body: the proven lower bound of its clearance",
        "value": {
            "robot": {"preset": "ur5e"},
            "scene": {
                "objects": [
                    {
                        "id": "post",
                        "type": "sphere",
                        "radius": 0.1,
                        "pose": {"position": [0.5, 0.5, 0.5]},
                    }
                ]
            },
            "trajectory": {
                "breakpoints": [0.0, 2.0],
                "coefficients": [
                    [[0.0, 0.5], [-1.5, 0.0], [1.5, 0.0], [0.0, 0.0], [1.5, 0.0], [0.0, 0.0]]
                ],
            },
            "margin": 0.01,
        },
    },
}
