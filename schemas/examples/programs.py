"""Named examples of ``/v1/programs`` (``openapi_examples``)."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["POINT_EXAMPLES", "PROGRAM_EXAMPLES", "RECORDING_EXAMPLES", "REPLAY_EXAMPLES"]

PROGRAM_EXAMPLES: dict[str, dict[str, Any]] = {
    "two_joint_pick": {
        "summary": "a 2-joint program moving at 0.5 rad/s unless a point says otherwise",
        "value": {"name": "pick", "dof": 2, "speed": 0.5},
    },
    "with_limits": {
        "summary": "a program whose replays must respect joint limits",
        "value": {
            "name": "place",
            "dof": 2,
            "speed": 0.5,
            "limits": {"velocity": [2.0, 2.0], "acceleration": [8.0, 8.0]},
        },
    },
}

POINT_EXAMPLES: dict[str, dict[str, Any]] = {
    "point": {"summary": "a taught point", "value": {"positions": [0.0, 0.5]}},
    "point_with_speed": {
        "summary": "a taught point reached at 1 rad/s",
        "value": {"positions": [1.0, -0.5], "speed": 1.0},
    },
}

REPLAY_EXAMPLES: dict[str, dict[str, Any]] = {
    "cubic": {
        "summary": "cubic through the taught points, times from the taught speeds",
        "value": {"method": "cubic", "sample_rate": 10},
    },
    "quintic_fixed_speed": {
        "summary": "quintic, every move at 0.25 rad/s",
        "value": {"method": "quintic", "speed": 0.25},
    },
}

_READING_TIMES = [round(0.05 * k, 2) for k in range(41)]

RECORDING_EXAMPLES: dict[str, dict[str, Any]] = {
    "two_joint_demonstration": {
        "summary": "41 readings of a 2-joint demonstration, kept within 1 mrad",
        "value": {
            "times": _READING_TIMES,
            "positions": [
                [round(0.5 * math.sin(2.0 * t), 6), round(0.2 * t * t, 6)] for t in _READING_TIMES
            ],
            "tolerance": 0.001,
        },
    },
}
