"""Named examples of ``POST /v1/paths`` (``openapi_examples``), one or more per method."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["PATH_EXAMPLES"]

_ROOM_OBSTACLES: list[dict[str, Any]] = [
    {
        "type": "polygon",
        "vertices": [[2.0, 2.0], [4.5, 2.0], [4.5, 3.0], [3.0, 3.0], [3.0, 5.0], [2.0, 5.0]],
    },
    {"type": "circle", "center": [6.5, 6.5], "radius": 1.0},
    {"type": "box", "center": [7.0, 2.5], "size": [1.0, 2.0], "angle": 0.4},
]

_SLOT_WALLS: list[dict[str, Any]] = [
    {"type": "box", "center": [5.0, 2.2], "size": [0.4, 4.4], "angle": 0.0},
    {"type": "box", "center": [5.0, 7.8], "size": [0.4, 4.4], "angle": 0.0},
]

PATH_EXAMPLES: dict[str, dict[str, Any]] = {
    "grid_occupancy": {
        "summary": "grid: Moving AI characters, point robot, octile length",
        "description": "Start and goal at cell centres: the length is the Moving AI octile length.",
        "value": {
            "method": "grid",
            "occupancy": {
                "rows": [
                    "........",
                    ".@@@@@@.",
                    "......@.",
                    ".@@@@.@.",
                    ".@..@.@.",
                    ".@..@...",
                    ".@@.@@@.",
                    "........",
                ],
                "resolution": 1.0,
                "origin": [0.0, 0.0],
            },
            "start": [0.5, 0.5],
            "goal": [2.5, 4.5],
        },
    },
    "grid_circle_robot": {
        "summary": "grid: disc robot among a polygon, a circle and a rotated box",
        "value": {
            "method": "grid",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _ROOM_OBSTACLES,
            "robot": {"shape": "circle", "radius": 0.3},
            "start": [1.0, 1.0],
            "goal": [9.0, 9.0],
            "resolution": 0.1,
            "clearance": 0.1,
        },
    },
    "grid_turning_rod": {
        "summary": "grid in (x, y, theta): a rod turns to pass a slot narrower than its length",
        "value": {
            "method": "grid",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _SLOT_WALLS,
            "robot": {"shape": "rod", "length": 2.0},
            "start": [2.0, 5.0, math.pi / 2],
            "goal": [8.0, 5.0, math.pi / 2],
            "resolution": 0.2,
            "clearance": 0.05,
            "theta_slices": 16,
        },
    },
    "quadtree_room": {
        "summary": "quadtree: free / mixed / obstacle cells refined down to the resolution",
        "value": {
            "method": "quadtree",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _ROOM_OBSTACLES,
            "robot": {"shape": "circle", "radius": 0.2},
            "start": [1.0, 1.0],
            "goal": [9.0, 9.0],
            "resolution": 0.15,
            "debug": True,
        },
    },
    "visibility_room": {
        "summary": "visibility: shortest path through the grown obstacles' vertices",
        "value": {
            "method": "visibility",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _ROOM_OBSTACLES,
            "robot": {"shape": "circle", "radius": 0.2},
            "start": [1.0, 1.0],
            "goal": [9.0, 9.0],
            "clearance": 0.05,
        },
    },
    "triangulation_room": {
        "summary": "triangulation: through the midpoints of shared free triangle edges",
        "value": {
            "method": "triangulation",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _ROOM_OBSTACLES,
            "robot": {"shape": "circle", "radius": 0.2},
            "start": [1.0, 1.0],
            "goal": [9.0, 9.0],
        },
    },
    "triangulation_shortened": {
        "summary": "triangulation with options.shorten: the midpoint path pulled taut (funnel)",
        "value": {
            "method": "triangulation",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _ROOM_OBSTACLES,
            "robot": {"shape": "circle", "radius": 0.2},
            "start": [1.0, 1.0],
            "goal": [9.0, 9.0],
            "clearance": 0.05,
            "options": {"shorten": True},
        },
    },
    "topological_turning_rod": {
        "summary": "topological: a rod turns through heading-slice regions to pass a slot",
        "value": {
            "method": "topological",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _SLOT_WALLS,
            "robot": {"shape": "rod", "length": 2.0},
            "start": [2.0, 5.0, math.pi / 2],
            "goal": [8.0, 5.0, math.pi / 2],
            "clearance": 0.05,
            "theta_slices": 16,
        },
    },
    "topological_room": {
        "summary": "topological: regions, their connectivity network, then a path in each",
        "value": {
            "method": "topological",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": _ROOM_OBSTACLES,
            "robot": {"shape": "circle", "radius": 0.2},
            "start": [1.0, 1.0],
            "goal": [9.0, 9.0],
            "debug": True,
        },
    },
    "potential_field_open": {
        "summary": "potential field: attraction to the goal, repulsion near one obstacle",
        "value": {
            "method": "potential_field",
            "bounds": [0.0, 0.0, 10.0, 10.0],
            "obstacles": [{"type": "circle", "center": [5.0, 4.0], "radius": 1.0}],
            "robot": {"shape": "circle", "radius": 0.2},
            "start": [1.0, 5.0],
            "goal": [9.0, 5.0],
        },
    },
    "grid_costs": {
        "summary": "grid: per-cell costs, the path goes round an expensive band",
        "description": "Cells of cost 10 in columns 4 and 5 below row 8, the rest 1: weighted "
        "A* crosses the band where it is cheap. `cost` is the total: each move's length times "
        "the mean cost of its two cells.",
        "value": {
            "method": "grid",
            "occupancy": {"rows": ["." * 10] * 10, "resolution": 1.0, "origin": [0.0, 0.0]},
            "costs": [
                [10.0 if i < 8 and j in (4, 5) else 1.0 for j in range(10)] for i in range(10)
            ],
            "start": [0.5, 0.5],
            "goal": [9.5, 0.5],
        },
    },
}
