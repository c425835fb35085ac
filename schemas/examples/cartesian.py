"""Named examples of ``POST /v1/trajectories/cartesian`` and ``/track`` (``openapi_examples``)."""

from __future__ import annotations

from typing import Any

__all__ = ["CARTESIAN_EXAMPLES", "TRACK_EXAMPLES"]

CARTESIAN_EXAMPLES: dict[str, dict[str, Any]] = {
    "planar_2r_segments": {
        "summary": "planar 2R, straight line in K = 5 segments (the course's algorithm)",
        "description": "IK at the 4 via points, T_seg = max_i |dq_i| / w_i,max, 20 Hz commands.",
        "value": {
            "robot": {"preset": "planar_2r"},
            "start": [0.3, 1.2],
            "goal": {"position": [1.2, 0.9]},
            "segments": 5,
            "sample_rate": 20,
        },
    },
    "planar_2r_tolerance": {
        "summary": "planar 2R, via points added until the hand stays within 1 mm of the line",
        "value": {
            "robot": {"links": [1.0, 0.8], "joint_limits": {"velocity": [1.0, 1.5]}},
            "start": [0.2, 1.4],
            "goal": {"position": [1.4, 0.3]},
            "tolerance": 0.001,
        },
    },
    "planar_3r_pose_quintic": {
        "summary": "planar 3R, position and orientation, C4 quintic timing",
        "value": {
            "robot": {"preset": "planar_3r"},
            "start": [0.3, 1.2, -0.5],
            "goal": {"position": [1.2, 0.9], "orientation": 0.5},
            "segments": 8,
            "timing": "quintic",
        },
    },
    "puma560_line": {
        "summary": "PUMA 560, 20 cm line with a new orientation (slerp), cubic timing",
        "value": {
            "robot": {"preset": "puma560"},
            "start": [0.0, 0.7854, -1.5708, 0.0, 0.7854, 0.0],
            "goal": {
                "position": [0.525, 0.05, 0.6963],
                "orientation": [0.9659258, 0.0, 0.258819, 0.0],
            },
            "tolerance": 0.0005,
            "timing": "cubic",
        },
    },
    "ur5e_line": {
        "summary": "UR5e, straight line holding the start orientation, 0.1 mm tolerance",
        "value": {
            "robot": {"preset": "ur5e"},
            "start": [0.0, -1.2, 1.5, -1.9, -1.57, 0.0],
            "goal": {"position": [-0.4313, -0.0334, 0.2461]},
            "tolerance": 0.0001,
            "limits": {"velocity": [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]},
        },
    },
    "dh_chain": {
        "summary": "a 3-joint DH chain (revolute, revolute, prismatic), position only",
        "value": {
            "robot": {
                "dh": [
                    {"a": 0.4, "alpha": 0.0, "d": 0.3},
                    {"a": 0.3, "alpha": 3.141592653589793},
                    {"joint": "prismatic"},
                ],
                "joint_limits": {"position": [[-3.0, 3.0], [-2.5, 2.5], [0.0, 0.25]]},
            },
            "start": [0.2, 0.8, 0.1],
            "goal": {"position": [0.45, 0.3, 0.22]},
            "segments": 6,
        },
    },
}

TRACK_EXAMPLES: dict[str, dict[str, Any]] = {
    "planar_2r_conveyor": {
        "summary": "planar 2R meets a part moving at 0.1 m/s and follows it for 2 s",
        "value": {
            "robot": {"preset": "planar_2r"},
            "start": [0.0, 1.5],
            "target": {"position": [1.5, -0.8], "velocity": [0.0, 0.1]},
            "tracking_time": 2.0,
            "sample_rate": 20,
        },
    },
    "planar_3r_conveyor_oriented": {
        "summary": "planar 3R, hand held at -1 rad while tracking",
        "value": {
            "robot": {"preset": "planar_3r"},
            "start": [0.0, 1.5, -0.5],
            "target": {"position": [1.5, -0.8], "velocity": [0.0, 0.1], "orientation": -1.0},
            "tracking_time": 2.0,
        },
    },
    "ur5e_conveyor": {
        "summary": "UR5e picks from a belt moving at 0.1 m/s along y",
        "value": {
            "robot": {"preset": "ur5e"},
            "start": [0.0, -1.2, 1.5, -1.9, -1.57, 0.0],
            "target": {"position": [-0.5313, -0.3334, 0.2461], "velocity": [0.0, 0.1, 0.0]},
            "tracking_time": 1.0,
        },
    },
}
