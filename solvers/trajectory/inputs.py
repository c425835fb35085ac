"""Validation of motion inputs that the wire schema cannot express (shapes, ordering)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from solvers.errors import InvalidInput

__all__ = ["as_matrix", "resolve_times"]

FloatArray = NDArray[np.float64]


def as_matrix(
    name: str,
    rows: Sequence[Sequence[float | None] | None],
    n_rows: int,
    dof: int,
    allow_nan: bool,
) -> FloatArray:
    """A ``n_rows x dof`` float matrix (NaN for ``None`` entries when allowed)."""
    out = np.full((n_rows, dof), np.nan)
    data = list(rows)
    if len(data) != n_rows:
        raise InvalidInput(
            f"{name} has {len(data)} rows; expected {n_rows} (one per waypoint)", loc=(name,)
        )
    for i, row in enumerate(data):
        if row is None:
            if not allow_nan:
                raise InvalidInput(f"{name}[{i}] is null", loc=(name, i))
            continue
        if len(row) != dof:
            raise InvalidInput(
                f"{name}[{i}] has {len(row)} entries; expected dof = {dof}", loc=(name, i)
            )
        for j, v in enumerate(row):
            if v is None:
                if not allow_nan:
                    raise InvalidInput(f"{name}[{i}][{j}] is null", loc=(name, i, j))
                continue
            out[i, j] = float(v)
    return out


def resolve_times(
    n_points: int, times: ArrayLike | None, durations: ArrayLike | None, start_time: float = 0.0
) -> FloatArray:
    """Absolute waypoint times from ``times`` or ``durations`` (exactly one may be given)."""
    if times is not None and durations is not None:
        raise InvalidInput("give either times or durations, not both", loc=("durations",))
    if times is not None:
        t = np.asarray(times, dtype=float)
        if t.size != n_points:
            raise InvalidInput(
                f"times has {t.size} entries; expected {n_points} (one per waypoint)",
                loc=("times",),
            )
        steps = np.diff(t)
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            i = int(bad[0])
            raise InvalidInput(
                f"times must be strictly increasing: times[{i + 1}] = {t[i + 1]:g} is not after "
                f"times[{i}] = {t[i]:g}",
                loc=("times", i + 1),
            )
        small = np.flatnonzero(steps < 1e-6)
        if small.size:
            i = int(small[0])
            raise InvalidInput(
                f"times[{i + 1}] - times[{i}] = {steps[i]:.3g} s is below the minimum segment "
                "duration 1e-06 s",
                loc=("times", i + 1),
            )
        return t
    if durations is not None:
        d = np.asarray(durations, dtype=float)
        if d.size != n_points - 1:
            raise InvalidInput(
                f"durations has {d.size} entries; expected {n_points - 1} (one per segment)",
                loc=("durations",),
            )
        return np.concatenate([[start_time], start_time + np.cumsum(d)])
    raise InvalidInput("this method needs times or durations", loc=("times",))
