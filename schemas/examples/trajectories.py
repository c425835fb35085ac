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
    "cubic_tool_velocities": {
        "summary": "cubic through via points, via velocities from tool velocities (planar 2R)",
        "description": "Each via joint velocity is J(q)^+ v_tool (the course's first rule).",
        "value": {
            "method": "cubic",
            "waypoints": [[0.3, 1.2], [0.5, 1.0], [0.8, 0.7]],
            "times": [0.0, 1.0, 2.0],
            "via_velocities": "cartesian",
            "robot": {"preset": "planar_2r"},
            "tool_velocities": [None, [0.1, -0.25], None],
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
    "ptp_two_joints_sync": {
        "summary": "ptp: trapezoids from the limits, 2 joints ending together",
        "description": "Joint 0 sets the time (2 / 1 + 1 / 1 = 3 s); joint 1 is stretched to it.",
        "value": {
            "method": "ptp",
            "waypoints": [[0.0, 0.0], [2.0, -0.5]],
            "limits": {"velocity": [1.0, 1.0], "acceleration": [1.0, 4.0]},
            "sync": "time",
            "sample_rate": 10,
        },
    },
    "ptp_stops": {
        "summary": "ptp through 3 points, stopping at each, joints not synchronised",
        "value": {
            "method": "ptp",
            "waypoints": [[0.0, 0.0], [1.0, 0.5], [0.0, 1.0]],
            "limits": {"velocity": [1.0, 0.5], "acceleration": [2.0, 2.0]},
            "sync": "none",
        },
    },
    "linear_commands": {
        "summary": "linear (直線補間): m = ceil(T_seg * sample_rate) commands per segment",
        "description": "T_seg = max(1 / 1, 3 / 2) = 1.5 s, 15 steps at 10 Hz; the samples are "
        "the commands q_start + n dq / m.",
        "value": {
            "method": "linear",
            "waypoints": [[0.0, 0.0], [1.0, 3.0], [0.5, 3.0]],
            "limits": {"velocity": [1.0, 2.0]},
            "sample_rate": 10,
        },
    },
    "lspb_course": {
        "summary": "lspb (拋物線與直線混合補間法), course: 15 -> 75 deg in 3 s, a = 40",
        "description": "Blend time t_b = 0.633975 s; the minimum acceleration is 26.667.",
        "value": {
            "method": "lspb",
            "waypoints": [[15.0], [75.0]],
            "times": [0.0, 3.0],
            "blend_acceleration": [40.0],
            "sample_rate": 10,
        },
    },
    "lspb_from_limits": {
        "summary": "lspb without a time: time-optimal trapezoid / triangle from the limits",
        "value": {
            "method": "lspb",
            "waypoints": [[0.0, 0.0], [3.0, 0.5]],
            "limits": {"velocity": [1.0, 2.0], "acceleration": [2.0, 2.0]},
            "sync": "none",
        },
    },
    "multi_lspb_course": {
        "summary": "multi_lspb (Craig), course: 5 -> 15 -> 40 deg, durations 1, 1, |a| = 80",
        "description": "Linear speeds 10.718, 31.010; blend times 0.134, 0.254, 0.388. Passes "
        "near the via point (certificate states where), not through it.",
        "value": {
            "method": "multi_lspb",
            "waypoints": [[5.0], [15.0], [40.0]],
            "durations": [1.0, 1.0],
            "blend_acceleration": [80.0],
        },
    },
    "multi_lspb_pass_through": {
        "summary": "multi_lspb through every via point (pseudo via points), 2 joints",
        "value": {
            "method": "multi_lspb",
            "waypoints": [[5.0, 0.0], [15.0, 1.0], [40.0, -1.0], [10.0, 0.0]],
            "durations": [1.0, 1.0, 1.0],
            "blend_acceleration": [[400.0, 80.0], [400.0, 80.0], [400.0, 80.0], [400.0, 80.0]],
            "pass_through": True,
        },
    },
    "time_optimal_jerk_limited": {
        "summary": "time_optimal, jerk-limited rest to rest (Ruckig: T = 3.1748021039 s)",
        "description": "One joint 0 -> 1 with velocity = acceleration = jerk = 1: the "
        "seven-phase double-S profile.",
        "value": {
            "method": "time_optimal",
            "waypoints": [[0.0], [1.0]],
            "limits": {"velocity": [1.0], "acceleration": [1.0], "jerk": [1.0]},
            "sample_rate": 20,
        },
    },
    "time_optimal_goal_velocity": {
        "summary": "time_optimal, three joints to a moving goal, synchronized (Ruckig: T = 4 s)",
        "value": {
            "method": "time_optimal",
            "waypoints": [[0.0, -2.0, 0.0], [1.0, -3.0, 2.0]],
            "velocities": [[0.0, 0.0, 0.0], [0.0, 0.3, 0.0]],
            "limits": {
                "velocity": [1.0, 1.0, 1.0],
                "acceleration": [1.0, 1.0, 1.0],
                "jerk": [1.0, 1.0, 1.0],
            },
            "sync": "time",
        },
    },
    "time_optimal_trapezoid_unsynchronized": {
        "summary": "time_optimal, trapezoid/triangle per joint, each at its own minimum time",
        "description": "sync = none: a joint that arrives early holds its goal.",
        "value": {
            "method": "time_optimal",
            "waypoints": [[0.0, 0.0], [2.0, -0.5]],
            "limits": {"velocity": [1.0, 2.0], "acceleration": [2.0, 2.0]},
            "sync": "none",
        },
    },
    "time_optimal_through_waypoints": {
        "summary": "time_optimal through waypoints: fastest timing of a smooth path",
        "description": "Cubic spline through the waypoints, timed by reachability analysis; "
        "the certificate bounds velocity and acceleration exactly.",
        "value": {
            "method": "time_optimal",
            "waypoints": [[0.0, 0.0], [1.0, 0.5], [1.5, -0.5], [2.0, 0.0]],
            "limits": {"velocity": [2.0, 2.0], "acceleration": [4.0, 4.0]},
        },
    },
    "min_jerk_free_times": {
        "summary": "min_jerk through waypoints, shortest duration within the limits",
        "value": {
            "method": "min_jerk",
            "waypoints": [[0.0, 0.0], [1.0, 0.5], [2.0, -1.0], [1.5, 0.0]],
            "limits": {
                "velocity": [1.0, 1.0],
                "acceleration": [1.0, 1.0],
                "jerk": [1.0, 1.0],
            },
        },
    },
    "min_snap_given_times": {
        "summary": "min_jerk with objective = snap, given times, limits checked exactly",
        "value": {
            "method": "min_jerk",
            "objective": "snap",
            "waypoints": [[0.0, 0.0], [1.0, 0.5], [2.0, -1.0], [1.5, 0.0]],
            "durations": [4.0, 4.0, 4.0],
            "limits": {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0]},
        },
    },
}
