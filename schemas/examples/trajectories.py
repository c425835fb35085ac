"""Named examples of ``POST /v1/trajectories`` (``openapi_examples``)."""

from __future__ import annotations

from typing import Any

__all__ = ["TRAJECTORY_EXAMPLES"]

TRAJECTORY_EXAMPLES: dict[str, dict[str, Any]] = {
    "cubic_rest_to_rest": {
        "summary": "cubic, rest to rest (course: 15 -> 75 deg in 3 s)",
        "description": "Expected coefficients a = [15, 0, 20, -4.444] (degrees as plain numbers).",
        "value": {
            "method": "cubic",
            "waypoints": [[15.0], [75.0]],
            "times": [0.0, 3.0],
            "sample_rate": 10,
        },
    },
    "cubic_moving_to_rest": {
        "summary": "cubic, moving start (v0 = 10) to rest",
        "value": {
            "method": "cubic",
            "waypoints": [[15.0], [75.0]],
            "times": [0.0, 3.0],
            "velocities": [[10.0], [0.0]],
        },
    },
    "cubic_via_heuristic": {
        "summary": "cubic through via points, heuristic via velocities, 2 joints",
        "value": {
            "method": "cubic",
            "waypoints": [[0.0, 0.0], [0.5, 1.0], [1.2, 0.4], [1.0, 0.0]],
            "durations": [1.0, 1.5, 1.0],
            "via_velocities": "heuristic",
        },
    },
    "cubic_spline_c2": {
        "summary": "cubic spline with continuous acceleration",
        "value": {
            "method": "cubic",
            "waypoints": [[0.0], [0.5], [1.2], [1.0]],
            "times": [0.0, 1.0, 2.5, 3.5],
            "via_velocities": "continuous_acceleration",
        },
    },
    "quintic_rest_to_rest": {
        "summary": "quintic, rest to rest (course: 15 -> 75 deg in 3 s)",
        "value": {"method": "quintic", "waypoints": [[15.0], [75.0]], "times": [0.0, 3.0]},
    },
    "quintic_general": {
        "summary": "quintic with start/goal velocity and acceleration",
        "value": {
            "method": "quintic",
            "waypoints": [[0.0, 1.0], [1.0, -1.0]],
            "times": [0.0, 2.0],
            "velocities": [[0.2, 0.0], [0.0, -0.5]],
            "accelerations": [[0.0, 0.1], [0.0, 0.0]],
        },
    },
}
