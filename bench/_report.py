"""Targets a benchmark module measured, collected for the closing summary and JSON.

A module calls :func:`target` for every ratio or figure that has a target::

    from bench._report import target

    target("grid", "plan_path with certificate vs tcod CustomGraph, arena2",
           value=ours_ms, limit=tcod_ms, unit="ms", better="lower")

``python -m bench`` prints one summary table of every target (met / not met,
and by how much) after the modules' own tables, with each module's wall time
before it (:func:`seconds_table`; a complete run records its total against
:data:`RUN_BUDGET_S` with :func:`run_time_target`), and writes every figure to
``docs/benchmarks.json`` so a later run can show what changed.
"""

from __future__ import annotations

import json
import math
import platform
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Literal

__all__ = [
    "RUN_BUDGET_S",
    "Target",
    "clear",
    "collected",
    "run_time_target",
    "seconds_table",
    "summary_table",
    "target",
    "write_json",
]

#: Wall-time budget [s] of a complete run, by ``quick``: ``make bench`` at most
#: 10 minutes, ``--quick`` at most 2 (imports and warm-ups included).
RUN_BUDGET_S: dict[bool, float] = {False: 600.0, True: 120.0}


@dataclass(frozen=True)
class Target:
    """One measured figure against its target; ``better`` says which side meets it."""

    module: str
    what: str
    value: float
    limit: float
    unit: str
    better: Literal["lower", "higher"]

    @property
    def met(self) -> bool:
        """Whether the figure meets its target (a non-finite figure never does)."""
        if not (math.isfinite(self.value) and math.isfinite(self.limit)):
            return False
        return self.value <= self.limit if self.better == "lower" else self.value >= self.limit

    @property
    def margin(self) -> float:
        """How far from the target: limit / value (lower is better) or value / limit; >= 1 met."""
        if self.value == 0.0 or self.limit == 0.0:
            return math.inf if self.met else 0.0
        ratio = self.limit / self.value if self.better == "lower" else self.value / self.limit
        return ratio


_TARGETS: list[Target] = []


def target(
    module: str,
    what: str,
    *,
    value: float,
    limit: float,
    unit: str,
    better: Literal["lower", "higher"] = "lower",
) -> Target:
    """Record one figure against its target and return it."""
    item = Target(module, what, float(value), float(limit), unit, better)
    _TARGETS.append(item)
    return item


def collected() -> list[Target]:
    """Every target recorded so far in this run."""
    return list(_TARGETS)


def clear() -> None:
    """Forget the recorded targets (tests)."""
    _TARGETS.clear()


def run_time_target(total: float, quick: bool) -> Target:
    """Record a complete run's wall time ``total`` [s] against its budget."""
    return target(
        "bench",
        f"wall time of the whole run{' (--quick)' if quick else ''}, imports and warm-ups included",
        value=total,
        limit=RUN_BUDGET_S[quick],
        unit="s",
    )


def seconds_table(seconds: dict[str, float], total: float) -> str:
    """The Markdown table of each module's wall time [s] and its share of ``total``."""
    lines = ["| module | wall time [s] | share |", "| --- | ---: | ---: |"]
    for name, value in seconds.items():
        share = f"{100.0 * value / total:.0f} %" if total > 0 else "n/a"
        lines.append(f"| {name} | {value:.1f} | {share} |")
    lines.append(f"| **total** | {total:.1f} | |")
    return "\n".join(lines)


def _fmt(x: float) -> str:
    return f"{x:.4g}" if math.isfinite(x) else str(x)


def summary_table(items: list[Target]) -> str:
    """The Markdown summary: every target, met or not and by what factor."""
    if not items:
        return "(no targets recorded)"
    lines = [
        "| module | what | measured | target | unit | met | factor |",
        "| --- | --- | ---: | ---: | --- | --- | ---: |",
    ]
    for t in items:
        sign = "<=" if t.better == "lower" else ">="
        lines.append(
            f"| {t.module} | {t.what} | {_fmt(t.value)} | {sign} {_fmt(t.limit)} | {t.unit} "
            f"| {'met' if t.met else 'NOT met'} | {_fmt(t.margin)}x |"
        )
    met = sum(t.met for t in items)
    lines.append(f"\n{met} of {len(items)} targets met (factor >= 1 meets the target).")
    return "\n".join(lines)


def _json_number(value: object) -> object:
    """A float JSON can hold as itself; ``inf``, ``-inf`` and ``nan`` as those strings.

    A target of 0 met by 0 has an unbounded factor, which strict JSON has no number for.
    """
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def write_json(
    path: Path,
    items: list[Target],
    seconds: dict[str, float],
    quick: bool,
    *,
    total: float,
    complete: bool,
) -> None:
    """Write the run's figures to ``path``: each module's wall time, the total, every target.

    ``complete``: every module ran (the total is then the whole run's, held
    against ``budget_seconds``).
    """
    payload = {
        "generated": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "quick": quick,
        "complete": complete,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "module_seconds": seconds,
        "total_seconds": round(total, 1),
        "budget_seconds": RUN_BUDGET_S[quick],
        "targets": [
            {k: _json_number(v) for k, v in {**asdict(t), "met": t.met, "factor": t.margin}.items()}
            for t in items
        ],
    }
    path.write_text(json.dumps(payload, indent=2, allow_nan=False, default=str) + "\n")
