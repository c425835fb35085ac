"""Certificate lines of navigation answers, recomputed from the cells alone.

* :func:`steps_check`: every step of a walk is a lattice move between free
  cells of a lattice given afresh (the true one in ``simulate``, the known one
  in a session), a diagonal with both side cells free unless corner cutting.
* :func:`length_check`: a plan is as long as the oracle's (A* from scratch,
  or D* Lite for A*'s plans), compared exactly as counts of straight and
  diagonal moves (lengths ``a + b sqrt 2`` with integer ``a, b`` are equal
  only when the counts are).
* :func:`goal_check`: the walk ends at the goal cell.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import CheckResult
from solvers.navigation.dstar_lite import Plan
from solvers.navigation.known_map import move_counts, octile_length

__all__ = ["goal_check", "length_check", "length_excess", "step_ok", "steps_check"]


def step_ok(free: NDArray[np.bool_], a: int, b: int, cols: int, corner_cutting: bool) -> bool:
    """A lattice move from ``a`` to ``b`` on ``free`` (rows x cols), checked afresh."""
    ai, aj, bi, bj = a // cols, a % cols, b // cols, b % cols
    if max(abs(ai - bi), abs(aj - bj)) != 1 or not (free[ai, aj] and free[bi, bj]):
        return False
    if ai != bi and aj != bj and not corner_cutting:
        return bool(free[ai, bj] and free[bi, aj])
    return True


def length_excess(plan: Plan, check: Plan, cols: int, resolution: float) -> float:
    """|length of ``plan`` - length of ``check``| [m], exact in moves (inf if one is missing)."""
    if plan.found != check.found:
        return math.inf
    if not plan.found:
        return 0.0
    a = move_counts(np.column_stack([plan.cells // cols, plan.cells % cols]))
    b = move_counts(np.column_stack([check.cells // cols, check.cells % cols]))
    return 0.0 if a == b else abs(octile_length(a, resolution) - octile_length(b, resolution))


def steps_check(
    free: NDArray[np.bool_],
    travelled: list[int],
    cols: int,
    corner_cutting: bool,
    which: str = "the true map",
) -> CheckResult:
    """Steps of ``travelled`` (flat cells) that are not lattice moves on ``free``, as a check."""
    bad = sum(
        not step_ok(free, a, b, cols, corner_cutting) for a, b in itertools.pairwise(travelled)
    )
    return CheckResult(
        kind="feasibility",
        quantity=f"steps in collision on {which}",
        expected=0.0,
        actual=float(bad),
        residual=float(bad),
        ok=bad == 0,
        note=f"{len(travelled) - 1} steps between free cells of {which} (the robot "
        "grown by its radius), diagonals with both side cells free",
    )


def length_check(
    excess: float, plans: int, planner: str, oracle: str, of: int | None = None
) -> CheckResult:
    """The largest ``length_excess`` of ``plans`` plans (of ``of`` in all) against the oracle's."""
    sample = "" if of is None or of == plans else f" (a sample of the {of} replans)"
    return CheckResult(
        kind="feasibility",
        quantity="plan length over the oracle's",
        expected=0.0,
        actual=excess,
        residual=excess,
        ok=excess == 0.0,
        note=f"{plans} plans by {planner}{sample}, each as long as {oracle} from scratch on "
        "the map known then (counts of straight and diagonal moves)",
    )


def goal_check(travelled: list[int], goal: int, cols: int, resolution: float) -> CheckResult:
    """Distance [m] from the walk's last cell to the goal cell, as a check."""
    end = travelled[-1]
    miss = math.hypot(end // cols - goal // cols, end % cols - goal % cols) * resolution
    return CheckResult(
        kind="boundary", quantity="position", expected=0.0, actual=miss, residual=miss,
        ok=miss == 0.0, note="distance [m] from the last cell to the goal cell",
    )  # fmt: skip
