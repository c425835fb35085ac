"""Named examples of ``/v1/navigation`` (``openapi_examples``); each works when tried."""

from __future__ import annotations

from typing import Any

__all__ = ["MAZE_ROWS", "NAVIGATION_EXAMPLES", "OBSERVATION_EXAMPLES", "SIMULATE_EXAMPLES"]

#: A 10 x 10 maze (Moving AI characters) for the simulate examples and tests.
MAZE_ROWS = [
    "..........",
    "..@@@@@@..",
    "........@.",
    ".@@@@@@.@.",
    ".@....@.@.",
    ".@.@@.@.@.",
    ".@.@..@...",
    ".@.@@@@@@.",
    ".@........",
    "..........",
]

NAVIGATION_EXAMPLES: dict[str, dict[str, Any]] = {
    "all_unknown": {
        "summary": "A 10 x 10 grid nobody has seen yet: the first path is the straight one",
        "value": {
            "occupancy": {"rows": ["." * 10] * 10, "unknown": True, "resolution": 0.5},
            "start": [0.25, 0.25],
            "goal": [4.75, 4.75],
            "sensor": {"range": 2.0, "model": "rays"},
        },
    },
    "partly_known_disc_robot": {
        "summary": "Some cells known ('?' unknown), a disc robot grown into the grid",
        "value": {
            "occupancy": {
                "rows": [
                    "??????????",
                    "?........?",
                    "?........?",
                    "?..@@@@..?",
                    "?........?",
                    "?........?",
                    "??????????",
                ],
                "resolution": 1.0,
            },
            "robot": {"shape": "circle", "radius": 0.4},
            "start": [1.5, 1.5],
            "goal": [8.5, 5.5],
            "sensor": {"range": 4.0, "model": "disc"},
        },
    },
    "mpgaa_star": {
        "summary": "The same unknown grid planned by MPGAA* (forward, reuses its earlier paths)",
        "value": {
            "occupancy": {"rows": ["." * 10] * 10, "unknown": True, "resolution": 0.5},
            "start": [0.25, 0.25],
            "goal": [4.75, 4.75],
            "sensor": {"range": 2.0, "model": "rays"},
            "planner": "mpgaa_star",
        },
    },
}

OBSERVATION_EXAMPLES: dict[str, dict[str, Any]] = {
    "wall_seen_after_a_step": {
        "summary": "The robot moved one cell and saw three blocked cells",
        "value": {
            "blocked": [[1.25, 1.75], [1.75, 1.75], [2.25, 1.75]],
            "free": [[0.75, 0.75], [1.25, 1.25]],
            "position": [0.75, 0.75],
        },
    },
}

SIMULATE_EXAMPLES: dict[str, dict[str, Any]] = {
    "dstar_lite_rays": {
        "summary": "D* Lite discovers a small maze with a line-of-sight sensor",
        "value": {
            "truth": {"rows": MAZE_ROWS},
            "start": [0.5, 0.5],
            "goal": [4.5, 4.5],
            "sensor": {"range": 3.0, "model": "rays"},
            "planner": "dstar_lite",
        },
    },
    "mpgaa_star_compare": {
        "summary": "MPGAA* drives the loop, A* from scratch beside it at every replan",
        "value": {
            "truth": {"rows": MAZE_ROWS},
            "start": [9.5, 0.5],
            "goal": [2.5, 6.5],
            "sensor": {"range": 5.0, "model": "disc"},
            "planner": "mpgaa_star",
            "compare": True,
        },
    },
    "compare_with_astar": {
        "summary": "The same loop with A* from scratch beside D* Lite",
        "value": {
            "truth": {"rows": MAZE_ROWS},
            "start": [9.5, 0.5],
            "goal": [2.5, 6.5],
            "sensor": {"range": 5.0, "model": "disc"},
            "compare": True,
        },
    },
    "potential_field": {
        "summary": "A potential field reacting to what it senses (it may get stuck: status)",
        "value": {
            "truth": {"rows": ["........", "........", "...@@...", "........", "........"]},
            "start": [0.5, 2.5],
            "goal": [7.5, 2.5],
            "sensor": {"range": 2.0, "model": "disc"},
            "planner": "potential_field",
        },
    },
}
