"""MotionBenchMaker problems from ``<repo>/../shared/data/mbm`` (skipped when absent)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

_ROOT = Path(__file__).resolve().parents[3]
#: ``<repo>/../shared/data/mbm``: CI lays ``shared/`` beside its fresh clone (a git
#: worktree one folder deeper finds it one level up).
DATA = (
    next(
        (p for p in (_ROOT.parent / "shared", _ROOT.parent.parent / "shared") if p.is_dir()),
        _ROOT.parent / "shared",
    )
    / "data"
    / "mbm"
)
FAMILIES = (
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
)


def need_data() -> None:
    """Skip, with the reason, when the shared benchmark folder is not there."""
    if not DATA.is_dir():
        pytest.skip(f"MotionBenchMaker data not found at {DATA}")


def _yaml(path: Path) -> Any:
    from ruamel.yaml import YAML

    return YAML(typ="safe").load(path.read_text())


def problem(family: str, index: int) -> tuple[dict[str, Any], np.ndarray, np.ndarray]:
    """The MoveIt ``world`` (``collision_objects``), start and goal joints of one problem."""
    folder = DATA / "problems" / f"{family}_panda"
    scene = _yaml(folder / f"scene{index:04d}.yaml")
    request = _yaml(folder / f"request{index:04d}.yaml")
    start = np.array(request["start_state"]["joint_state"]["position"][:7], dtype=float)
    joints = request["goal_constraints"][0]["joint_constraints"]
    by_name = {c["joint_name"]: c["position"] for c in joints}
    goal = np.array([by_name[f"panda_joint{i}"] for i in range(1, 8)], dtype=float)
    return scene["world"], start, goal
