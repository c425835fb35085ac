"""``method = "min_jerk"``: smoothest polynomial segments through the waypoints within limits.

``objective = "jerk"``: degree 5, minimize ``int jerk^2 dt``, C2 at via points;
``objective = "snap"``: degree 7, minimize ``int snap^2 dt``, C3 at via points
(and zero jerk at the ends). Ends default to rest; interior velocities and
accelerations are free unless given. With ``limits`` the bounds
``|velocity|, |acceleration|, |jerk| <= limits`` hold for the whole continuous
trajectory (Bernstein bounds, :mod:`solvers.trajectory._limited_qp`), solved per
joint by OSQP.

Segment times: given (``times``/``durations``), or free: the segment-time
ratios come from a per-segment estimate (the slowest joint's distance over
its limits) and the smallest common time scale for which every joint's QP is
feasible is found by bisection (feasibility is monotone in the scale for
motions from and to rest: a feasible motion slowed down stays feasible).
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.certificate import BoundaryCondition, Promises, ViaPoint
from solvers.errors import Infeasible, InvalidInput, SolverFailed
from solvers.trajectory._formulation import (
    LinearProblem,
    PolynomialFormulation,
    solve_linear_problem,
    unscale_coefficients,
)
from solvers.trajectory._limited_qp import (
    DerivativeBounds,
    build_limited_qp,
    limits_feasible,
    solve_limited_qp,
)
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory._time_scale import smallest_scale
from solvers.trajectory.result import MotionResult

__all__ = ["min_jerk", "min_jerk_work"]

FloatArray = NDArray[np.float64]

_OBJECTIVES = {"jerk": (5, 3, 2), "snap": (7, 4, 3)}  # degree, minimized order, continuity
_NAMES = {1: "velocity", 2: "acceleration", 3: "jerk"}

#: relative tightening of the limits inside the QP (OSQP meets rows to ~1e-5);
#: a joint whose exact extrema still exceed a limit is re-solved with the next
MARGINS = (1e-4, 1e-3, 1e-2)

#: time-scale factors above the feasibility edge tried in turn when OSQP does not converge
_STRETCHES = (1.0, 1.002, 1.005, 1.01, 1.02, 1.05, 1.1, 1.2, 1.5, 2.0)


def _formulation(
    waypoints: FloatArray, durations: FloatArray, v: FloatArray, a: FloatArray, objective: str
) -> LinearProblem:
    degree, order, continuity = _OBJECTIVES[objective]
    n, dof = waypoints.shape
    form = PolynomialFormulation(durations, degree, dof)
    for m in range(n - 1):
        form.set_value(m, False, 0, waypoints[m], f"position at waypoint {m}")
        form.set_value(m, True, 0, waypoints[m + 1], f"position at waypoint {m + 1}")
    form.set_value(0, False, 1, v[0], "start velocity")
    form.set_value(0, False, 2, a[0], "start acceleration")
    form.set_value(n - 2, True, 1, v[-1], "end velocity")
    form.set_value(n - 2, True, 2, a[-1], "end acceleration")
    if objective == "snap":
        form.set_value(0, False, 3, np.zeros(dof), "start jerk")
        form.set_value(n - 2, True, 3, np.zeros(dof), "end jerk")
    for k in range(1, n - 1):
        for d in range(1, continuity + 1):
            form.continuity(k, d, f"derivative {d} continuity at waypoint {k}")
        if not np.isnan(v[k]).all():
            form.set_value(k - 1, True, 1, v[k], f"velocity at waypoint {k}")
        if not np.isnan(a[k]).all():
            form.set_value(k - 1, True, 2, a[k], f"acceleration at waypoint {k}")
    form.minimize_derivative(order)
    return form.build()


class _Planner:
    """One request: boundary values, limits and the QP per joint for given durations."""

    def __init__(
        self,
        waypoints: FloatArray,
        v: FloatArray,
        a: FloatArray,
        limits: dict[int, FloatArray],
        objective: str,
        budget: Budget | None = None,
    ) -> None:
        self.waypoints, self.v, self.a = waypoints, v, a
        self.limits, self.objective = limits, objective
        self.budget = budget
        self.solves = 0
        self.iterations = 0
        self.notes: list[str] = []

    def bounds(self, joint: int, margin: float = MARGINS[0]) -> DerivativeBounds:
        return DerivativeBounds({d: float(b[joint]) for d, b in self.limits.items()}, margin=margin)

    def problem(self, durations: FloatArray) -> LinearProblem:
        return _formulation(self.waypoints, durations, self.v, self.a, self.objective)

    def solve(
        self,
        durations: FloatArray,
        joint: int,
        margin: float = MARGINS[0],
    ) -> FloatArray | None:
        """Scaled coefficients of ``joint`` (M (degree+1),), or None when not solved."""
        phase = f"the minimum-{self.objective} QP of joint {joint}"
        limit = self.time_left(phase)
        qp = build_limited_qp(self.problem(durations), joint, self.bounds(joint, margin))
        result, x = solve_limited_qp(qp, time_limit=limit)
        self.time_left(phase)  # a QP stopped by its time limit is a timeout, not a failure
        self.solves += 1
        self.iterations += result.iterations or 0
        return x

    def feasible(self, durations: FloatArray, joint: int) -> bool:
        """Whether ``joint`` can meet its bounds with these durations (an LP, no objective)."""
        phase = f"the time-scale search of joint {joint}"
        limit = self.time_left(phase)
        self.solves += 1
        qp = build_limited_qp(self.problem(durations), joint, self.bounds(joint))
        feasible = limits_feasible(qp, time_limit=limit)
        self.time_left(phase)  # an LP stopped by its time limit is a timeout, not "infeasible"
        return feasible

    def time_left(self, phase: str) -> float:
        """Seconds the next solve may take: the budget's rest (raises once it is spent)."""
        if self.budget is None:
            return 10.0
        self.budget.check(phase)
        return max(self.budget.remaining, 1e-3)

    def stationary(self, joint: int) -> bool:
        """The joint stays at one position at rest: any time scale suits it."""
        column = self.waypoints[:, joint]
        still = [self.v[:, joint], self.a[:, joint]]
        return bool(np.all(column == column[0])) and all(
            np.all(np.nan_to_num(x, nan=0.0) == 0.0) for x in still
        )

    def scale_guesses(self, durations: FloatArray) -> FloatArray:
        """Per joint: the time scale at which the unconstrained optimum just meets its limits.

        Exact for motions from and to rest (the optimum scales with time); 1 where
        a joint has no limit or does not move.
        """
        traj, _ = solve_linear_problem(self.problem(durations), _breakpoints(0.0, durations))
        guess = np.zeros(traj.dof)
        for d, bound in self.limits.items():
            guess = np.maximum(guess, (traj.max_abs(d)[0] / bound) ** (1.0 / d))
        return np.where(guess > 0.0, guess, 1.0)


def _joint_scale(
    planner: _Planner, durations: FloatArray, joint: int, guess: float, infeasible: float
) -> float:
    """Smallest factor on ``durations`` for which ``joint``'s QP is feasible (bisection)."""

    def test(scale: float) -> bool:
        return planner.feasible(durations * scale, joint)

    return smallest_scale(test, guess, infeasible)


def _common_scale(planner: _Planner, durations: FloatArray) -> float:
    """Smallest factor on ``durations`` for which every joint's QP is feasible.

    Joints in order of their unconstrained guess; a joint already feasible at
    the scale so far costs one LP (monotone feasibility), the others raise it.
    """
    guesses = planner.scale_guesses(durations)
    scale = 0.0
    for j in np.argsort(-guesses):
        joint = int(j)
        if planner.stationary(joint):
            continue
        if scale > 0.0 and planner.feasible(durations * scale, joint):
            continue
        guess = max(float(guesses[joint]) * 1.05, 1e-2)
        scale = _joint_scale(planner, durations, joint, guess, scale)
    if scale == 0.0:
        raise InvalidInput(
            "the waypoints do not move: there is no motion to time", loc=("waypoints",)
        )
    return scale


def _segment_estimate(waypoints: FloatArray, limits: dict[int, FloatArray]) -> FloatArray:
    """Segment-time ratios: the slowest joint's distance over its limits, per segment."""
    steps = np.abs(np.diff(waypoints, axis=0))
    estimate = np.zeros(steps.shape[0])
    for d, bound in limits.items():
        estimate = np.maximum(estimate, np.max((steps / bound) ** (1.0 / d), axis=1))
    if not np.any(estimate > 0.0):
        raise InvalidInput(
            "the waypoints do not move: there is no motion to time", loc=("waypoints",)
        )
    return np.maximum(estimate, 0.1 * float(np.max(estimate)))  # no near-empty segment


def _breakpoints(start: float, durations: FloatArray) -> FloatArray:
    return np.concatenate([[start], start + np.cumsum(durations)])


def _ends(values: FloatArray | None, n: int, dof: int) -> FloatArray:
    out = np.full((n, dof), np.nan) if values is None else values.copy()
    out[0] = np.nan_to_num(out[0], nan=0.0)
    out[-1] = np.nan_to_num(out[-1], nan=0.0)
    return out


def min_jerk(
    waypoints: FloatArray,
    times: FloatArray | None,
    velocities: FloatArray | None,
    accelerations: FloatArray | None,
    limits: dict[int, FloatArray],
    objective: str = "jerk",
    budget: Budget | None = None,
) -> MotionResult:
    """Minimum-jerk (``objective = "snap"``: minimum-snap) segments within ``limits``.

    ``times`` (N,) absolute [s] or None (free: the smallest time scale that
    meets the limits). ``limits[d]`` (dof,): bound on ``|d^d q / dt^d|``.
    ``budget``: checked before every QP and LP, whose own time limit is its rest.
    """
    clock = time.perf_counter()
    if objective not in _OBJECTIVES:
        raise InvalidInput(f"objective = {objective!r} is not 'jerk' or 'snap'", loc=("objective",))
    n, dof = waypoints.shape
    v, a = _ends(velocities, n, dof), _ends(accelerations, n, dof)
    planner = _Planner(waypoints, v, a, limits, objective, budget)
    if times is None:
        if not limits:
            raise InvalidInput(
                "min_jerk without times or durations needs limits to choose the times",
                loc=("limits",),
            )
        base = _segment_estimate(waypoints, limits)
        durations = base * _common_scale(planner, base)
        start = 0.0
    else:
        durations = np.diff(times)
        start = float(times[0])
    if not limits:
        breakpoints = _breakpoints(start, durations)
        traj, _ = solve_linear_problem(planner.problem(durations), breakpoints)
        solver = "exact KKT solve (no limits)"
    else:
        edge = durations
        for stretch in _STRETCHES:  # free times: OSQP may not settle at the very edge
            durations = edge * stretch
            breakpoints = _breakpoints(start, durations)
            answer = _limited(
                planner, planner.problem(durations), durations, breakpoints, times is None
            )
            if isinstance(answer, PiecewisePolynomial):
                break
            if times is not None:
                if planner.feasible(durations, answer):
                    raise SolverFailed(
                        f"joint {answer}: the limits can hold with the given times, but OSQP did "
                        "not converge on the minimum-jerk QP",
                        extras={"joint": answer},
                    )
                _refuse(planner, durations, answer)
        else:
            raise SolverFailed("OSQP did not settle even 2x above the smallest feasible time scale")
        if stretch > 1.0:
            planner.notes.append(
                f"durations stretched by {stretch:g} above the feasibility edge "
                "for OSQP to converge"
            )
        traj = answer
        solver = "osqp (per joint)"
    degree, _order, continuity = _OBJECTIVES[objective]
    return MotionResult(
        trajectory=traj,
        promises=_promises(waypoints, breakpoints, v, a, objective, continuity, limits),
        formulation=(
            f"minimum {objective}: degree {degree}, C{continuity} at via points, "
            f"Bernstein bounds on {DerivativeBounds({}).subintervals} pieces per segment, "
            + ("given times" if times is not None else "free times: bisection over a time scale")
        ),
        solver=solver,
        iterations=planner.iterations or None,
        timings={"solve": time.perf_counter() - clock},
        notes=([f"{planner.solves} QP/LP solves"] if planner.solves else []) + planner.notes,
    )


def min_jerk_work(waypoints: int, joints: int, objective: str, limited: bool) -> float:
    """Estimated work of a request [units, about 1 ms each on one unloaded core].

    With limits every joint solves QPs and LPs over its ``u = (N - 1)(degree + 1)``
    coefficients, dense in ``u`` (about ``u^2`` per joint, measured from 3 to 20
    waypoints of 16 joints: 5 s to 220 s); without limits one dense linear solve
    (about ``u^3 / 1.4e6``).
    """
    degree = _OBJECTIVES[objective][0] if objective in _OBJECTIVES else 7
    unknowns = float(max(waypoints - 1, 1) * (degree + 1))
    if limited:
        return joints * unknowns**2
    return unknowns**3 / 1.4e6


def _limited(
    planner: _Planner,
    problem: LinearProblem,
    durations: FloatArray,
    breakpoints: FloatArray,
    stretchable: bool,
) -> PiecewisePolynomial | int:
    """Per-joint QPs (a joint unsolved or over its exact limits: re-solved, tighter margin).

    Returns the trajectory, or the index of the first joint OSQP could not solve.
    ``stretchable`` (free times): a joint OSQP does not solve is returned at
    once, since the caller's next, slightly longer time scale is the better
    retry (near the feasibility edge a tighter margin rarely helps and costs a
    full OSQP run each).
    """
    dof = planner.waypoints.shape[1]
    scaled = np.zeros((problem.unknowns, dof))
    powers = durations[:, None] ** np.arange(problem.degree + 1)[None, :]
    for j in range(dof):
        solved = False
        for margin in MARGINS:
            x = planner.solve(durations, j, margin=margin)
            if x is None:
                if stretchable:  # a longer time scale is the better retry than a tighter margin
                    return j
                continue
            solved = True
            single = PiecewisePolynomial(breakpoints, (x.reshape(powers.shape) / powers)[:, None])
            if all(
                single.max_abs(d)[0][0] <= float(bound[j]) * (1.0 + 1e-10)
                for d, bound in planner.limits.items()
            ):
                break
        else:
            if not solved:
                return j
            raise SolverFailed(f"joint {j}: the QP solution exceeds its limits after tightening")
        scaled[:, j] = x
    return PiecewisePolynomial(breakpoints, unscale_coefficients(problem, scaled))


def _refuse(planner: _Planner, durations: FloatArray, first: int) -> None:
    """Raise :class:`Infeasible` naming the joint that needs the longest time scale."""
    dof = planner.waypoints.shape[1]
    infeasible = [first] + [j for j in range(first + 1, dof) if not planner.feasible(durations, j)]
    guesses = planner.scale_guesses(durations)
    scales = {
        j: _joint_scale(planner, durations, j, max(float(guesses[j]), 1.0), 1.0) for j in infeasible
    }
    worst = max(scales, key=lambda j: scales[j])
    total = float(np.sum(durations))
    minimum = total * scales[worst]
    quantities = ", ".join(
        f"limits.{_NAMES[d]}[{worst}] = {float(b[worst]):g}"
        for d, b in sorted(planner.limits.items())
    )
    raise Infeasible(
        f"joint {worst} cannot meet {quantities} in the given duration {total:.6g} s;"
        f" the same segment-time ratios need a total duration of at least {minimum:.6g} s",
        loc=("times",),
        extras={"joint": worst, "minimum_duration": minimum, "stretch_factor": scales[worst]},
    )


def _promises(
    waypoints: FloatArray,
    breakpoints: FloatArray,
    v: FloatArray,
    a: FloatArray,
    objective: str,
    continuity: int,
    limits: dict[int, FloatArray],
) -> Promises:
    n, dof = waypoints.shape
    boundary: list[BoundaryCondition] = []
    for i in (0, n - 1):
        t = float(breakpoints[i])
        for j in range(dof):
            boundary.append(BoundaryCondition(t, j, 0, float(waypoints[i, j])))
            boundary.append(BoundaryCondition(t, j, 1, float(v[i, j])))
            boundary.append(BoundaryCondition(t, j, 2, float(a[i, j])))
            if objective == "snap":
                boundary.append(BoundaryCondition(t, j, 3, 0.0))
    for i in range(1, n - 1):
        for derivative, values in ((1, v), (2, a)):
            for j in range(dof):
                if not math.isnan(values[i, j]):
                    value = float(values[i, j])
                    boundary.append(BoundaryCondition(float(breakpoints[i]), j, derivative, value))
    vias = [
        ViaPoint(float(breakpoints[i]), j, float(waypoints[i, j]))
        for i in range(1, n - 1)
        for j in range(dof)
    ]
    return Promises(boundary=boundary, vias=vias, continuity_order=continuity, limits=dict(limits))
