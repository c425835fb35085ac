"""Moving AI benchmark files: ``.map`` grids and ``.map.scen`` scenario lists.

A scenario's ``(x, y)`` is (column, row) with row 0 the map's first line; in
waypath's ``occupancy`` that cell has its centre at ``(x + 0.5, y + 0.5)`` (unit
cells, origin 0), so the grid answer's length is the octile length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

__all__ = ["Scenario", "agrees", "read_map", "read_scenarios"]

#: Relative agreement with the file's optimal length (printed with 8 decimals).
AGREEMENT = 1e-6


@dataclass(frozen=True)
class Scenario:
    """One line of a ``.scen`` file."""

    bucket: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float

    def endpoints(self) -> dict[str, list[float]]:
        """``start`` and ``goal`` at the cell centres, as a paths request has them."""
        return {
            "start": [self.start[0] + 0.5, self.start[1] + 0.5],
            "goal": [self.goal[0] + 0.5, self.goal[1] + 0.5],
        }

    def __str__(self) -> str:
        return f"bucket {self.bucket} {self.start} -> {self.goal}"


def read_map(path: Path) -> list[str]:
    """The rows of a ``.map`` file (its header checked: height, width, ``map``)."""
    lines = path.read_text().splitlines()
    header = dict(line.split(maxsplit=1) for line in lines[:3] if " " in line)
    if lines[3:4] != ["map"] or "height" not in header or "width" not in header:
        raise ValueError(f"{path}: not a Moving AI map (no 'height', 'width', 'map' header)")
    height, width = int(header["height"]), int(header["width"])
    rows = lines[4 : 4 + height]
    if len(rows) != height or any(len(row) != width for row in rows):
        raise ValueError(f"{path}: expected {height} rows of {width} characters")
    return rows


def read_scenarios(path: Path) -> list[Scenario]:
    """Every scenario of a ``.map.scen`` file (version 1)."""
    out = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        fields = line.split("\t")
        if number == 1 and line.startswith("version"):
            continue
        if len(fields) != 9:
            if line.strip():
                raise ValueError(f"{path}:{number}: expected 9 tab-separated fields")
            continue
        bucket, sx, sy, gx, gy = (int(fields[k]) for k in (0, 4, 5, 6, 7))
        out.append(Scenario(bucket, (sx, sy), (gx, gy), float(fields[8])))
    return out


def agrees(length: float, optimal: float) -> bool:
    """The length equals the optimal one to :data:`AGREEMENT` (relative)."""
    return math.isclose(length, optimal, rel_tol=AGREEMENT, abs_tol=AGREEMENT)
