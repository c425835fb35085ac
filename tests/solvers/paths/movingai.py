"""Reading the Moving AI benchmark files (maps and scenarios) beside the repository."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

#: ``<repo>/../shared/data/movingai``: CI lays ``shared/`` beside its fresh clone.
DATA = Path(__file__).resolve().parents[3].parent / "shared" / "data" / "movingai"


@dataclass(frozen=True)
class Scenario:
    """One ``.scen`` line: start and goal as (column x, row y), and the optimal length."""

    line: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float


def map_names() -> list[str]:
    """The ``.map`` files present (empty if the folder is absent)."""
    return sorted(p.name for p in DATA.glob("*.map")) if DATA.is_dir() else []


def require_data() -> None:
    """Skip, with the reason, when the shared benchmark folder is not there."""
    if not DATA.is_dir():
        pytest.skip(f"Moving AI data folder {DATA} is absent (shared/ not beside the repo)")


def read_map(name: str) -> list[str]:
    """The map's rows as written (``\\r`` kept, as a client would send a CRLF file)."""
    lines = (DATA / name).read_bytes().decode("ascii").split("\n")
    height = int(lines[1].split()[1])
    assert lines[3].strip() == "map"
    return lines[4 : 4 + height]


def read_scenarios(name: str) -> list[Scenario]:
    """All scenarios of ``<name>.scen``."""
    text = (DATA / f"{name}.scen").read_text()
    out = []
    for number, line in enumerate(text.splitlines()[1:], start=2):
        fields = line.split("\t")
        if len(fields) < 9:
            continue
        sx, sy, gx, gy = (int(v) for v in fields[4:8])
        out.append(Scenario(number, (sx, sy), (gx, gy), float(fields[8])))
    return out
