"""One answer under certification: its arrays, the tolerances and the exact fallback."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import _kernel as kernel
from solvers.certificate import _tables as tables
from solvers.certificate._checks import UNIT_ROUNDOFF
from solvers.certificate._exact import exact_value, local_time
from solvers.certificate._promises import BoundaryTable, Promises
from solvers.certificate._scales import CAP_FRACTION

__all__ = ["EXACT_BUDGET", "PRECISION", "Answer"]

#: Exact evaluations one certificate may spend on precision (an undecided ``ok`` included).
EXACT_BUDGET = 2000
#: A float value is refined exactly when its error bound exceeds this fraction of its tolerance.
PRECISION = 1e-3


Points = tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]


def _points(promises: Promises) -> Points:
    """(times, joints, orders, values) of the boundary conditions, then the vias."""
    boundary, vias = promises.boundary, promises.vias
    if isinstance(boundary, BoundaryTable) and not vias:
        return boundary.times, boundary.joints, boundary.derivatives, boundary.values
    if isinstance(boundary, BoundaryTable):
        columns = [
            boundary.times.tolist(),
            boundary.joints.tolist(),
            boundary.derivatives.tolist(),
            boundary.values.tolist(),
        ]
    else:
        rows = list(zip(*boundary, strict=True))[:4] or [()] * 4
        if not vias:
            return (
                np.array(rows[0], dtype=float),
                np.array(rows[1], dtype=np.int64),
                np.array(rows[2], dtype=np.int64),
                np.array(rows[3], dtype=float),
            )
        columns = [list(col) for col in rows]
    return (
        np.array(columns[0] + [v.time for v in vias], dtype=float),
        np.array(columns[1] + [v.joint for v in vias], dtype=np.int64),
        np.array(columns[2] + [0] * len(vias), dtype=np.int64),
        np.array(columns[3] + [v.value for v in vias], dtype=float),
    )


class Answer:
    """The returned breakpoints and coefficients, the base tolerance and the request's scales.

    Jumps and extrema are computed once per derivative order and reused by every
    check that needs them.
    """

    def __init__(
        self,
        breakpoints: NDArray[np.float64],
        coefficients: NDArray[np.float64],
        promises: Promises,
        tolerance: float,
    ) -> None:
        self.t = np.ascontiguousarray(breakpoints, dtype=float)
        self.c = np.ascontiguousarray(coefficients, dtype=float)
        self.base = tolerance
        self.k = self.c.shape[2]
        self.factor = kernel.bound_factor(self.k)
        limit_orders = sorted(promises.limits)
        top = max(self.k, limit_orders[-1] + 1) if limit_orders else self.k
        self.budget = EXACT_BUDGET
        self.boundary_count = len(promises.boundary)
        points = _points(promises)
        self.points = points
        jump_orders = max(promises.continuity_order + 1, max(limit_orders, default=0))
        dof = self.c.shape[1]
        bounds = np.empty((len(limit_orders), dof))
        for i, d in enumerate(limit_orders):
            bounds[i] = promises.limits[d]
        positions = 0.0
        if promises.position_bounds is not None:
            both = np.abs(np.concatenate(promises.position_bounds))
            positions = float(np.max(both[np.isfinite(both)], initial=0.0))
        duration = float(self.t[-1] - self.t[0])
        rule = np.array(
            (
                self.base,
                self.factor,
                kernel.bound_factor(self.k, True),
                PRECISION,
                CAP_FRACTION,
                positions,
                top,
                duration,
            )
        )
        self.scales, self.values, planes, summaries, limits, flags, jump_flags = tables.survey(
            self.t,
            self.c,
            *points,
            rule,
            jump_orders,
            np.array(limit_orders, dtype=np.int64),
            bounds,
        )
        self.limit_rows = dict(zip(limit_orders, limits, strict=True))
        self.limit_flags = dict(zip(limit_orders, flags.tolist(), strict=True))
        self._jumps = {d: (planes[d], summaries[d]) for d in range(jump_orders)}
        # orders whose knots need no exact look: refined already (the survey looked at every plane)
        marks = jump_flags.tolist()
        self._refined: set[int] = {d for d in range(jump_orders) if not marks[d][0]}
        #: orders whose continuity lines stand as measured (every knot ok, none capped or marked)
        self.measured_jumps: set[int] = {d for d in range(jump_orders) if marks[d][1]}
        self._continuous: dict[int, bool] = {}
        self._extrema: dict[
            int, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]
        ] = {}

    def scale_of(self, d: int) -> float:
        """The request's scale ``R_d`` of the ``d``-th derivative."""
        return float(self.scales[min(d, self.scales.size - 1)])

    def tolerance(self, d: int, scale: float) -> tuple[float, float, str | None]:
        """Applied tolerance, the scale it came from, and a note when the request's cap applies."""
        cap = CAP_FRACTION * self.scale_of(d)
        if self.base * scale <= cap:
            return self.base * scale, scale, None
        return cap, self.scale_of(d), self.capped_note(d, scale)

    def capped_note(self, d: int, scale: float) -> str:
        """Why a check is held to the request's cap instead of its terms' tolerance."""
        return (
            f"ill-conditioned: the terms of this value ({scale:.3g}) would need a tolerance "
            f"of {self.base * scale:.3g}, more than {CAP_FRACTION:g} of the request's own "
            f"{Promises.quantity(d)} scale {self.scale_of(d):.3g}; held to "
            f"{CAP_FRACTION * self.scale_of(d):.3g}"
        )

    def exact(self, segment: int, joint: int, d: int, time: float) -> Fraction | None:
        """Exact ``q_joint^(d)`` of piece ``segment`` at ``time``; None once the budget is spent."""
        return self.exact_local(segment, joint, d, local_time(self.t, segment, time))

    def exact_local(self, segment: int, joint: int, d: int, tau: Fraction) -> Fraction | None:
        """Exact value at local time ``tau``; None once the budget is spent."""
        if self.budget <= 0:
            return None
        self.budget -= 1
        return exact_value(self.c, segment, joint, d, tau)

    def jumps(self, d: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Planes at the knots and their summary (``tables.jump_table``, ``jump_summary``).

        Planes: gap, error, ok, tolerance, scale, capped, unsure, refine; each (M - 1, dof).

        Every knot is measured in floats with its error bound; the knots whose
        bound cannot decide ``ok``, or is not small against the tolerance, are
        recomputed exactly here (their ``error`` is then the final rounding). A
        knot left undecided by a spent budget counts as failing.
        """
        if d not in self._jumps:
            rule = (self.base, self.factor, PRECISION, CAP_FRACTION * self.scale_of(d))
            planes = tables.jump_table(self.t, self.c, d, rule)
            self._jumps[d] = (planes, tables.jump_summary(planes))
        planes, summary = self._jumps[d]
        if d not in self._refined:
            self._refined.add(d)
            for _ in range(2):  # rivals of a resolved largest jump may be marked once more
                if not planes[7].any():
                    break
                for m, j in zip(*np.nonzero(planes[7]), strict=True):
                    self._exact_jump(d, int(m), int(j), planes)
                planes[7] = 0.0
                summary = tables.jump_summary(planes)
            self._jumps[d] = (planes, summary)
        return planes, summary

    def continuous(self, d: int) -> bool:
        """Whether every knot of the ``d``-th derivative of every joint is within its tolerance."""
        known = self._continuous.get(d)
        if known is None:
            known = self._continuous[d] = bool(self.jumps(d)[1][2].all())
        return known

    def _exact_jump(self, d: int, m: int, j: int, planes: NDArray[np.float64]) -> None:
        tol = float(planes[3, m, j])
        knot = float(self.t[m + 1])
        left = self.exact(m, j, d, knot)
        right = self.exact(m + 1, j, d, knot)
        if left is None or right is None:
            if planes[6, m, j]:
                planes[2, m, j] = 0.0
                planes[0, m, j] = max(planes[0, m, j], float(np.nextafter(tol, np.inf)))
            return
        jump = abs(left - right)
        planes[0, m, j], planes[1, m, j] = float(jump), UNIT_ROUNDOFF * float(jump)
        planes[2, m, j] = float(jump <= Fraction(tol))
        if not planes[2, m, j] and planes[0, m, j] <= tol:
            planes[0, m, j] = float(np.nextafter(tol, np.inf))

    def extrema(
        self, d: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Per joint: max and min of ``q^(d)`` over the motion and their error bound."""
        cached = self._extrema.get(d)
        if cached is None:
            hi, _, _, lo, _, _, size = kernel.extrema(self.t, self.c, d)
            cached = (hi, lo, kernel.bound_factor(self.k, extremum=True) * size)
            self._extrema[d] = cached
        return cached

    def end_tau(self, segment: int, tau: float) -> Fraction:
        """``tau`` as a rational; a segment's end (``tau == h`` in floats) exactly."""
        h = self.t[segment + 1] - self.t[segment]
        if tau == h:
            return local_time(self.t, segment, float(self.t[segment + 1]))
        return Fraction(tau)
