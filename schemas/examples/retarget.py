"""Named examples of ``POST /v1/trajectories/{id}/retarget`` (``openapi_examples``).

They need a stored trajectory: from ``/docs``, first ``POST /v1/trajectories?store=true``
with the ``time_optimal`` example ``retarget_me`` below (two joints, 0 -> 2 and
0 -> -1 in about 2.9 s), copy the answer's ``id`` into the path, then try these.
"""

from __future__ import annotations

from typing import Any

__all__ = ["RETARGET_EXAMPLES", "RETARGET_ME", "TRACK_ME", "TRACK_OBSERVATION_EXAMPLES"]

#: the trajectory the examples retarget (``POST /v1/trajectories?store=true``)
RETARGET_ME: dict[str, Any] = {
    "method": "time_optimal",
    "waypoints": [[0.0, 0.0], [2.0, -1.0]],
    "limits": {"velocity": [1.0, 1.0], "acceleration": [2.0, 2.0], "jerk": [5.0, 5.0]},
}

_FLOW = (
    "First store a trajectory: POST /v1/trajectories?store=true with "
    '{"method": "time_optimal", "waypoints": [[0, 0], [2, -1]], "limits": {"velocity": '
    '[1, 1], "acceleration": [2, 2], "jerk": [5, 5]}}, then put its `id` in the path. '
    "A stream of that id (GET /v1/trajectories/{id}/stream?rate=50) follows the retarget."
)

RETARGET_EXAMPLES: dict[str, dict[str, Any]] = {
    "new_goal_at_rest": {
        "summary": "mid-motion, a new goal at rest (same limits)",
        "description": _FLOW,
        "value": {
            "at": 1.0,
            "target": {"position": [-1.0, 1.0]},
            "limits": RETARGET_ME["limits"],
        },
    },
    "moving_goal": {
        "summary": "mid-motion, a goal passed at speed and acceleration",
        "description": _FLOW + " The new goal is reached moving (velocity 0.5, 0.2; "
        "acceleration 0.5, 0), e.g. to hand over to the next motion.",
        "value": {
            "at": 1.5,
            "target": {
                "position": [3.0, 0.5],
                "velocity": [0.5, 0.2],
                "acceleration": [0.5, 0.0],
            },
            "limits": RETARGET_ME["limits"],
            "sample_rate": 20,
        },
    },
    "slower_limits": {
        "summary": "mid-motion, tighter limits: braked back within them first",
        "description": _FLOW + " The state at `at` is faster than the new velocity limit: "
        "the motion brakes back within it first (as Ruckig does).",
        "value": {
            "at": 1.2,
            "target": {"position": [2.0, -1.0]},
            "limits": {"velocity": [0.5, 0.5], "acceleration": [1.0, 1.0], "jerk": [5.0, 5.0]},
        },
    },
}

#: the track request the observation examples re-observe (stored by ``/v1/trajectories/track``)
TRACK_ME: dict[str, Any] = {
    "robot": {"preset": "planar_2r"},
    "start": [0.0, 1.5],
    "target": {"position": [1.5, -0.8], "velocity": [0.0, 0.1]},
    "tracking_time": 2.0,
}

TRACK_OBSERVATION_EXAMPLES: dict[str, dict[str, Any]] = {
    "part_faster_and_shifted": {
        "summary": "the part seen at t = 1 s, 5 cm further along x and moving at 0.12 m/s",
        "description": "First store a track answer: POST /v1/trajectories/track?store=true with "
        "the planar_2r_conveyor example (the `track` field below), then put its `id` in the "
        "path. The new approach starts from the stored motion's state at t = 1 s.",
        "value": {
            "t": 1.0,
            "position": [1.55, -0.7],
            "velocity": [0.0, 0.12],
            "track": TRACK_ME,
        },
    },
}
