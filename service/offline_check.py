"""``waypath check``: the certificate of an answer, recomputed offline from the answer alone.

The promises are read back from the answer's own checks (boundary conditions,
via points, the continuity order, the limits and position bounds, each with
the value the answer claims it was held to) and measured again on the
returned coefficients by :func:`solvers.certificate.certify`, the same
independent code the service runs. What cannot be recomputed from a trajectory
alone is listed as such: ``clearance`` (needs the world) and the methods'
scalar ``feasibility`` conditions (they compare request inputs).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from solvers.certificate import (
    DEFAULT_TOLERANCE,
    BoundaryCondition,
    Certificate,
    Promises,
    ViaPoint,
    certify,
)

__all__ = ["Recheck", "promises_of", "recheck"]

_ORDERS = {"position": 0, "velocity": 1, "acceleration": 2, "jerk": 3, "snap": 4}


@dataclass
class Recheck:
    """The recomputed certificate, what was not recomputed, and a readable report."""

    certificate: Certificate
    claimed_ok: bool | None
    skipped: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Every recomputed check holds."""
        return self.certificate.ok

    @property
    def lines(self) -> list[str]:
        """One line per recomputed check, then the skipped kinds and the verdict."""
        out = []
        for c in self.certificate.checks:
            where = "" if c.joint is None else f" joint {c.joint}"
            when = "" if c.t is None else f" t={c.t:.6g}"
            mark = "ok  " if c.ok else "FAIL"
            out.append(
                f"{mark} {c.kind:<11} {c.quantity:<14}{where}{when}: "
                f"expected {c.expected:.9g}, actual {c.actual:.9g}, residual {c.residual:.3g}"
            )
        out += [f"not recomputed: {item}" for item in self.skipped]
        out.append(f"claimed ok: {self.claimed_ok}; recomputed ok: {self.ok}")
        return out


def _dof(coefficients: np.ndarray) -> int:
    return int(coefficients.shape[1])


def promises_of(checks: list[dict[str, Any]], dof: int) -> tuple[Promises, list[str]]:
    """The promises an answer's checks state, and the checks that cannot be recomputed."""
    boundary: list[BoundaryCondition] = []
    vias: list[ViaPoint] = []
    continuity = -1
    limits: dict[int, np.ndarray] = {}
    lower, upper = np.full(dof, -np.inf), np.full(dof, np.inf)
    skipped: list[str] = []
    for c in checks:
        kind, quantity, joint = c["kind"], c["quantity"], c.get("joint")
        if kind == "boundary" and quantity in _ORDERS and joint is not None:
            order, value = _ORDERS[quantity], float(c["expected"])
            boundary.append(BoundaryCondition(float(c["t"]), int(joint), order, value))
        elif kind == "via" and joint is not None:
            vias.append(ViaPoint(float(c["t"]), int(joint), float(c["expected"])))
        elif kind == "continuity" and quantity in _ORDERS:
            continuity = max(continuity, _ORDERS[quantity])
        elif kind == "limit" and quantity in _ORDERS and joint is not None:
            limits.setdefault(_ORDERS[quantity], np.full(dof, np.inf))[int(joint)] = c["expected"]
        elif kind == "limit" and quantity.startswith("position_") and joint is not None:
            (lower if quantity == "position_lower" else upper)[int(joint)] = c["expected"]
        elif not (kind == "feasibility" and quantity == "finite_and_increasing"):
            skipped.append(f"{kind} {quantity}" + ("" if joint is None else f" joint {joint}"))
    bounded = bool(np.isfinite(lower).any() or np.isfinite(upper).any())
    promises = Promises(
        boundary=boundary,
        vias=vias,
        continuity_order=continuity,
        limits=limits,
        position_bounds=(lower, upper) if bounded else None,
    )
    return promises, skipped


def recheck(answer: dict[str, Any]) -> Recheck:
    """Recompute the certificate of a trajectory answer (or of a plan's trajectory)."""
    trajectory = answer.get("trajectory") or answer
    verification = answer.get("verification") or trajectory.get("verification") or {}
    breakpoints = np.asarray(trajectory["breakpoints"], dtype=float)
    coefficients = np.asarray(trajectory["coefficients"], dtype=float)
    if coefficients.ndim != 3 or coefficients.shape[0] != breakpoints.size - 1:
        raise ValueError("coefficients must be M x dof x (degree+1) for M+1 breakpoints")
    promises, skipped = promises_of(list(verification.get("checks", [])), _dof(coefficients))
    tolerance = float(verification.get("tolerance", DEFAULT_TOLERANCE))
    certificate = certify(breakpoints, coefficients, promises, tolerance)
    return Recheck(certificate, verification.get("ok"), sorted(set(skipped)))
