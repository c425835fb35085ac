"""Named examples of ``POST /v1/plans`` (``openapi_examples``)."""

from __future__ import annotations

from typing import Any

from schemas.examples.paths import PATH_EXAMPLES

__all__ = ["PLAN_EXAMPLES"]

_LIMITS = {"velocity": [0.5, 0.5], "acceleration": [1.0, 1.0]}


def _plan(path_example: str, **extra: Any) -> dict[str, Any]:
    return {**PATH_EXAMPLES[path_example]["value"], "limits": _LIMITS, **extra}


PLAN_EXAMPLES: dict[str, dict[str, Any]] = {
    "grid_turning_rod": {
        "summary": "a rod that turns: (x, y, theta) grid path timed with a heading limit",
        "value": {
            **PATH_EXAMPLES["grid_turning_rod"]["value"],
            "limits": {"velocity": [0.5, 0.5, 0.5], "acceleration": [1.0, 1.0, 1.0]},
        },
    },
    "grid_disc_robot": {
        "summary": "grid search, QP smoothing, spline timing for a disc robot",
        "value": _plan("grid_circle_robot", sample_rate=5),
    },
    "visibility_point_robot": {
        "summary": "visibility graph (shortest), then timed onto the limits",
        "value": _plan("visibility_room"),
    },
    "quadtree_disc_robot": {
        "summary": "quadtree cells, then smoothed and timed",
        "value": _plan("quadtree_room"),
    },
    "topological_disc_robot": {
        "summary": "topological regions and a path in each, then smoothed and timed",
        "value": _plan("topological_room", debug=False),
    },
    "potential_field_disc_robot": {
        "summary": "potential-field descent, then smoothed and timed",
        "value": _plan("potential_field_open"),
    },
    "triangulation_no_smoothing": {
        "summary": "triangulation midpoints, timed as searched (smooth = false)",
        "value": _plan("triangulation_room", smooth=False),
    },
}
