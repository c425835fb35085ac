"""Wire models of pictures and of the list of stored trajectories."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from schemas._base import ResponseModel
from schemas.examples.paths import PATH_EXAMPLES

__all__ = [
    "MAX_TRAJECTORY_PAGE",
    "PLOT_EXAMPLES",
    "PlotView",
    "TrajectoryList",
    "TrajectorySummary",
]

#: Most stored trajectories in one page of ``GET /v1/trajectories``.
MAX_TRAJECTORY_PAGE = 200

#: What ``POST /v1/plots`` draws: ``auto`` picks from the answer's shape.
PlotView = Literal["auto", "trajectory", "path", "arm"]


class TrajectorySummary(ResponseModel):
    """A stored trajectory in a list."""

    id: str
    method: str
    dof: int
    duration: float = Field(description="t_M - t_0 [s]")
    created_at: float = Field(description="Unix time [s]")


class TrajectoryList(ResponseModel):
    """One page of stored trajectories, newest first."""

    total: int
    trajectories: list[TrajectorySummary]


def _plot_examples() -> dict[str, Any]:
    stored = json.loads((Path(__file__).parent / "examples/responses.json").read_text())
    trajectory = stored["/v1/trajectories"]["cubic_via_heuristic"]
    path = stored["/v1/paths"]["grid_occupancy"]
    return {
        "trajectory_answer": {
            "summary": "A trajectory answer: position .. jerk per joint",
            "value": trajectory,
        },
        "path_answer_with_request": {
            "summary": "A path answer and, under `request`, the request that made it (the world)",
            "value": dict(path, request=PATH_EXAMPLES["grid_occupancy"]["value"]),
        },
    }


#: Named examples of ``POST /v1/plots``: real answers (``schemas/examples/responses.json``).
PLOT_EXAMPLES: dict[str, Any] = _plot_examples()
