"""The certificate: every promise recomputed from the returned coefficients alone.

:func:`certify` runs one function per kind of promise on one shared
:class:`~solvers.certificate._answer.Answer`: :func:`finite_check`,
``boundary_checks`` and ``via_checks`` (``_values``), ``continuity_checks``
(``_continuity``), ``limit_checks`` and ``position_bound_checks`` (``_limits``)
and :func:`feasibility_checks`. It shares no arithmetic with the solvers; every
rule is specified in ``docs/certificate.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import _tables as tables
from solvers.certificate._answer import Answer
from solvers.certificate._checks import (
    DEFAULT_TOLERANCE,
    Certificate,
    CheckResult,
    combine,
    finite_or_nan,
)
from solvers.certificate._continuity import continuity_checks
from solvers.certificate._limits import limit_checks, position_bound_checks
from solvers.certificate._promises import (
    BoundaryCondition,
    FeasibilityCondition,
    Promises,
    ViaPoint,
)
from solvers.certificate._values import boundary_checks, via_checks

__all__ = ["certify", "feasibility_checks", "finite_check", "warm_up"]


def finite_check(
    breakpoints: NDArray[np.float64], coefficients: NDArray[np.float64]
) -> CheckResult:
    """Every coefficient finite and the breakpoints strictly increasing."""
    good = bool(tables.finite_and_increasing(breakpoints, coefficients))
    return CheckResult(
        "feasibility",
        "finite_and_increasing",
        1.0,
        float(good),
        0.0 if good else 1.0,
        good,
        note="every coefficient finite, breakpoints strictly increasing",
        tolerance=0.0,
        scale=1.0,
        error=0.0,
    )


def feasibility_checks(
    conditions: list[FeasibilityCondition], tolerance: float
) -> list[CheckResult]:
    """A method's scalar conditions (``actual`` is the method's number, not re-measured)."""
    checks = []
    for f in conditions:
        scale = max(1.0, abs(f.required))
        if f.relation == ">=":
            residual = max(0.0, f.required - f.actual)
        elif f.relation == "<=":
            residual = max(0.0, f.actual - f.required)
        else:
            residual = abs(f.actual - f.required)
        residual = finite_or_nan(residual)
        checks.append(
            CheckResult(
                "feasibility",
                f.quantity,
                f.required,
                f.actual,
                residual,
                residual <= tolerance * scale,
                f.joint,
                segment=f.segment,
                note=f.note,
                tolerance=tolerance * scale,
                scale=scale,
            )
        )
    return checks


def certify(
    breakpoints: NDArray[np.float64],
    coefficients: NDArray[np.float64],
    promises: Promises,
    tolerance: float = DEFAULT_TOLERANCE,
) -> Certificate:
    """Check every promise on the returned ``breakpoints`` and ``coefficients``."""
    breakpoints = np.ascontiguousarray(breakpoints, dtype=float)
    coefficients = np.ascontiguousarray(coefficients, dtype=float)
    first = finite_check(breakpoints, coefficients)
    if not first.ok:
        return combine(tolerance, [first])
    answer = Answer(breakpoints, coefficients, promises, tolerance)
    groups = [
        [first],
        boundary_checks(answer, promises.boundary),
        via_checks(answer, promises.vias),
        continuity_checks(answer, promises.continuity_order),
    ]
    groups += [limit_checks(answer, d, limit) for d, limit in sorted(promises.limits.items())]
    if promises.position_bounds is not None:
        groups.append(position_bound_checks(answer, promises.position_bounds))
    groups.append(feasibility_checks(promises.feasibility, tolerance))
    return combine(tolerance, *groups)


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernels the checks call, with the types they use.

    :func:`certify` of a two-piece cubic with every kind of promise (the survey;
    the extrema of the position bounds, which arms and Cartesian motions
    promise), and the jump summary that a knot refined exactly recomputes
    (:meth:`Answer.jumps`). Without it the first certified answer of a
    process compiles them itself (about 30 s on a loaded core, cold).
    """
    breakpoints = np.array([0.0, 1.0, 2.0])
    # q = t^2 on [0, 1], then 1 + 2 (t - 1): continuous with its first derivative
    coefficients = np.array([[[0.0, 0.0, 1.0, 0.0]], [[1.0, 2.0, 0.0, 0.0]]])
    promises = Promises(
        boundary=[BoundaryCondition(0.0, 0, 0, 0.0), BoundaryCondition(2.0, 0, 1, 2.0)],
        vias=[ViaPoint(1.0, 0, 1.0)],
        continuity_order=1,
        limits={1: np.array([3.0]), 2: np.array([3.0])},
        feasibility=[FeasibilityCondition("acceleration", 1.0, 2.0, ">=")],
        position_bounds=(np.array([-1.0]), np.array([4.0])),
    )
    if not certify(breakpoints, coefficients, promises).ok:  # pragma: no cover - a bug
        raise AssertionError("the certificate's warm-up motion failed its own promises")
    tables.jump_summary(np.zeros((8, 1, 1)))
