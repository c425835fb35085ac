"""Named examples of ``POST /v1/robots/fk`` (``openapi_examples``); each works when tried."""

from __future__ import annotations

from typing import Any

__all__ = ["FK_EXAMPLES"]

FK_EXAMPLES: dict[str, dict[str, Any]] = {
    "ur5e_configurations_and_scene": {
        "summary": "UR5e: its collision shapes at two configurations, and a scene's box",
        "value": {
            "robot": {"preset": "ur5e"},
            "scene": {
                "objects": [
                    {
                        "id": "table",
                        "type": "box",
                        "size": [1.0, 1.0, 0.05],
                        "pose": {"position": [0.5, 0.0, -0.05]},
                    }
                ]
            },
            "configurations": [[0, -1.57, 0, -1.57, 0, 0], [0.5, -1.2, 1.0, -1.4, -1.57, 0]],
        },
    },
    "panda_trajectory_samples": {
        "summary": "Panda: a trajectory body sampled at 5 times (shapes per sample)",
        "value": {
            "robot": {"preset": "panda"},
            "trajectory": {
                "breakpoints": [0.0, 1.0],
                "coefficients": [
                    [
                        [0.0, 0.5],
                        [-0.785, 0.0],
                        [0.0, 0.0],
                        [-2.356, 0.3],
                        [0.0, 0.0],
                        [1.571, 0.0],
                        [0.785, 0.0],
                    ]
                ],
            },
            "samples": 5,
        },
    },
    "puma560_joint_frames": {
        "summary": "Puma 560 (DH, no collision model): the joint-frame origins only",
        "value": {"robot": {"preset": "puma560"}, "configurations": [[0, 0.5, -0.5, 0, 0.3, 0]]},
    },
}
