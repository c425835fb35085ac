"""Cubic and quintic polynomial interpolation (立方 / 五次多項式補間法).

Both methods place one polynomial per segment between consecutive waypoints at
their given times and fix its coefficients by linear conditions (positions at
both ends, velocities, accelerations, continuity), solved exactly:

* cubic, two points: ``q(t) = a0 + a1 tau + a2 tau^2 + a3 tau^3`` with
  ``a0 = q0, a1 = v0, a2 = 3 dq / T^2 - (2 v0 + vf) / T, a3 = -2 dq / T^3 + (v0 + vf) / T^2``;
* cubic through via points with via velocities ``given``, by the ``heuristic``
  (slope sign change -> 0, else the mean of the two slopes) or for
  ``continuous_acceleration`` (C2 cubic spline);
* quintic with position, velocity and acceleration at both ends of every segment
  (given, heuristic) or a C4 quintic spline (``continuous_acceleration``).

Two waypoints (one segment, any number of joints, at rest or with given end
values) take the closed form of :mod:`solvers.trajectory._closed_form` instead
of building and solving the system; the promises are the same either way.
"""

from __future__ import annotations

import functools
import time
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryTable, Promises, ViaPoint
from solvers.errors import InvalidInput
from solvers.trajectory._closed_form import (
    cubic_coefficients,
    quintic_coefficients,
    rest_to_rest_coefficients,
)
from solvers.trajectory._formulation import PolynomialFormulation, solve_linear_problem
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory.result import MotionResult

__all__ = ["ViaMode", "cubic", "heuristic_accelerations", "heuristic_velocities", "quintic"]

FloatArray = NDArray[np.float64]
ViaMode = Literal["heuristic", "continuous_acceleration", "given"]
#: (derivative, values N x dof, mask N x dof of the entries promised, note)
Fixed = tuple[int, FloatArray, NDArray[np.bool_], str | None]


def heuristic_velocities(
    waypoints: FloatArray, times: FloatArray, start: FloatArray, end: FloatArray
) -> FloatArray:
    """Via velocities by the course's rule: 0 where the slope changes sign, else the mean slope.

    ``start``/``end`` are the (given) end velocities.
    """
    slopes = np.diff(waypoints, axis=0) / np.diff(times)[:, None]  # (N-1, dof)
    v = np.zeros_like(waypoints)
    v[0], v[-1] = start, end
    left, right = slopes[:-1], slopes[1:]
    same_sign = np.sign(left) * np.sign(right) > 0
    v[1:-1] = np.where(same_sign, 0.5 * (left + right), 0.0)
    return v


def heuristic_accelerations(
    velocities: FloatArray, times: FloatArray, start: FloatArray, end: FloatArray
) -> FloatArray:
    """Via accelerations: the mean of the velocity slopes on both sides (ends given)."""
    slopes = np.diff(velocities, axis=0) / np.diff(times)[:, None]
    a = np.zeros_like(velocities)
    a[0], a[-1] = start, end
    a[1:-1] = 0.5 * (slopes[:-1] + slopes[1:])
    return a


def _ends_default_to_rest(values: FloatArray, given: bool = True) -> FloatArray:
    """``values`` with NaN at the two ends replaced by 0 (``given = False``: all NaN, known)."""
    if not given:  # rest at the ends, interior left free (NaN), without scanning for NaN
        out = np.zeros_like(values)
        out[1:-1] = np.nan
        return out
    out = values.copy()
    ends = out[[0, -1]]
    out[[0, -1]] = np.where(np.isnan(ends), 0.0, ends)
    return out


def _check_interior(name: str, values: FloatArray, mode: ViaMode, required: bool) -> None:
    if values.shape[0] <= 2:  # no interior waypoint
        return
    interior = values[1:-1]
    if required and np.isnan(interior).any():
        i, j = np.argwhere(np.isnan(interior))[0]
        raise InvalidInput(
            f"{name}[{i + 1}][{j}] is null, but via_velocities = 'given' needs every via value",
            loc=(name, int(i) + 1, int(j)),
        )
    if mode == "continuous_acceleration" and not np.isnan(interior).all():
        i, j = np.argwhere(~np.isnan(interior))[0]
        raise InvalidInput(
            f"{name}[{i + 1}][{j}] is set, but via_velocities = 'continuous_acceleration' "
            "computes the via values itself; leave interior entries null",
            loc=(name, int(i) + 1, int(j)),
        )


def _promises(
    waypoints: FloatArray,
    times: FloatArray,
    fixed: list[Fixed],
    continuity: int,
) -> Promises:
    """Boundary and via promises from the request's values (not the solution)."""
    n, dof = waypoints.shape
    # the columns (time, joint, derivative, value, note) of every condition in one
    # table: end positions joint by joint, then each group row-major
    ends = np.array([0, n - 1] * dof)
    joints = np.repeat(np.arange(dof), 2)
    columns: list[tuple[FloatArray, NDArray[np.intp], int, FloatArray, str | None]] = [
        (times[ends], joints, 0, waypoints[ends, joints], None)
    ]
    for derivative, values, mask, note in fixed:
        rows, cols = np.nonzero(mask)  # row-major: waypoint by waypoint, joints in order
        columns.append((times[rows], cols, derivative, values[rows, cols], note))
    count = [col[1].size for col in columns]
    boundary = BoundaryTable(
        np.concatenate([col[0] for col in columns]),
        np.concatenate([col[1] for col in columns]),
        np.repeat([col[2] for col in columns], count),
        np.concatenate([col[3] for col in columns]),
        [col[4] for col, size in zip(columns, count, strict=True) for _ in range(size)],
    )
    t = times.tolist()
    inner = waypoints.tolist()
    vias = [ViaPoint(t[i], j, inner[i][j]) for i in range(1, n - 1) for j in range(dof)]
    return Promises(boundary=boundary, vias=vias, continuity_order=continuity)


def _ends_mask(shape: tuple[int, ...]) -> NDArray[np.bool_]:
    """Mask (N x dof) of the two end waypoints."""
    mask = np.zeros(shape, dtype=bool)
    mask[[0, -1]] = True
    return mask


def _positions(form: PolynomialFormulation, waypoints: FloatArray) -> NDArray[np.bool_]:
    """Fix every segment's positions at both ends; return the mask of the two end waypoints."""
    for m in range(waypoints.shape[0] - 1):
        form.set_value(m, False, 0, waypoints[m], f"position at waypoint {m}")
        form.set_value(m, True, 0, waypoints[m + 1], f"position at waypoint {m + 1}")
    return _ends_mask(waypoints.shape)


@functools.lru_cache(maxsize=32)
def _end_pattern(dof: int, orders: int) -> tuple[NDArray[np.intp], ...]:
    """Waypoint (0 or 1), joint and derivative of each promise of a two-waypoint answer.

    The order of :func:`_promises`: both end positions joint by joint, then each
    derivative 1 .. orders at waypoint 0 (joints in order), then at waypoint 1.
    """
    ends = np.repeat([[0, 1]], dof, axis=0).ravel()
    joints = np.repeat(np.arange(dof), 2)
    rows = np.repeat([0, 1], dof)
    cols = np.tile(np.arange(dof), 2)
    pattern = (
        np.concatenate([ends, np.tile(rows, orders)]),
        np.concatenate([joints, np.tile(cols, orders)]),
        np.repeat(np.arange(orders + 1), [2 * dof] * (orders + 1)),
    )
    for column in pattern:
        column.flags.writeable = False  # shared: every answer takes a copy
    return pattern


def _two_waypoints(
    kind: Literal["cubic", "quintic"],
    waypoints: FloatArray,
    times: FloatArray,
    given: list[FloatArray | None],
    started: float,
) -> MotionResult:
    """One segment, any number of joints: the closed form, promises straight from the request.

    ``given``: the end velocities (and accelerations), (2, dof) with NaN for
    rest, or None for rest everywhere; no system is built or solved.
    """
    duration = float(times[1] - times[0])
    index, joints, orders = _end_pattern(waypoints.shape[1], len(given))
    k = 2 * waypoints.shape[1]  # the end positions come first, then the end values
    values = np.zeros(joints.size)
    values[:k] = waypoints[index[:k], joints[:k]]
    at_rest = all(g is None for g in given)
    if at_rest:
        coefficients = rest_to_rest_coefficients(waypoints, duration, 2 * len(given) + 2)
    else:
        ends = [
            np.zeros_like(waypoints) if g is None else np.where(np.isnan(g), 0.0, g) for g in given
        ]
        at_rest = not any(e.any() for e in ends)
        if kind == "cubic":
            coefficients = cubic_coefficients(waypoints, ends[0], duration)
        else:
            coefficients = quintic_coefficients(waypoints, ends[0], ends[1], duration)
        values[k:] = np.concatenate([e.ravel() for e in ends])
    boundary = BoundaryTable(
        times[index], joints.copy(), orders.copy(), values, [None] * joints.size
    )
    return MotionResult(
        trajectory=PiecewisePolynomial(times, coefficients),
        promises=Promises(boundary=boundary, continuity_order=len(given)),
        formulation=f"{kind}, two waypoints, closed form "
        f"({'rest to rest' if at_rest else 'Hermite, given end values'})",
        solver="closed-form",
        status="solved",
        timings={"solve": time.perf_counter() - started},
    )


def _solve(
    form: PolynomialFormulation,
    waypoints: FloatArray,
    times: FloatArray,
    fixed: list[Fixed],
    continuity: int,
    formulation: str,
    started: float,
) -> MotionResult:
    """Solve ``form`` exactly and state its promises (from the request's values)."""
    traj, solve = solve_linear_problem(form.build(), times)
    solver, status = solve.solver, solve.status.value
    return MotionResult(
        trajectory=traj,
        promises=_promises(waypoints, times, fixed, continuity),
        formulation=formulation,
        solver=solver,
        status=status,
        timings={"solve": time.perf_counter() - started},
    )


def cubic(
    waypoints: FloatArray,
    times: FloatArray,
    velocities: FloatArray | None = None,
    via_velocities: ViaMode = "heuristic",
) -> MotionResult:
    """Cubic segments through ``waypoints`` (N x dof) at absolute ``times`` (N,).

    ``velocities`` (N x dof, NaN = free): end velocities default to rest; interior
    ones are used with ``via_velocities = 'given'``.
    """
    start = time.perf_counter()
    n, dof = waypoints.shape
    if n == 2:
        return _two_waypoints("cubic", waypoints, times, [velocities], start)
    v_in = np.full((n, dof), np.nan) if velocities is None else velocities
    _check_interior("velocities", v_in, via_velocities, via_velocities == "given" and n > 2)
    v = _ends_default_to_rest(v_in, velocities is not None)
    h = np.diff(times)
    form = PolynomialFormulation(h, 3, dof)
    ends_mask = _positions(form, waypoints)
    if via_velocities == "continuous_acceleration" and n > 2:
        form.set_value(0, False, 1, v[0], "start velocity")
        form.set_value(n - 2, True, 1, v[-1], "end velocity")
        for k in range(1, n - 1):
            form.continuity(k, 1, f"velocity continuity at waypoint {k}")
            form.continuity(k, 2, f"acceleration continuity at waypoint {k}")
        fixed: list[Fixed] = [(1, v, ends_mask, None)]
        continuity = 2
        formulation = "cubic spline, C2 (square linear system)"
    else:
        if n > 2 and via_velocities == "heuristic":
            v = heuristic_velocities(waypoints, times, v[0], v[-1])
        for m in range(n - 1):
            form.set_value(m, False, 1, v[m], f"velocity at waypoint {m}")
            form.set_value(m, True, 1, v[m + 1], f"velocity at waypoint {m + 1}")
        via_mask = np.zeros((n, dof), dtype=bool)
        via_mask[1:-1] = True
        note = "heuristic via velocity" if via_velocities == "heuristic" else None
        fixed = [(1, v, ends_mask, None)] + ([(1, v, via_mask, note)] if n > 2 else [])
        continuity = 1
        formulation = f"cubic per segment, via velocities {via_velocities} (square linear system)"
    return _solve(form, waypoints, times, fixed, continuity, formulation, start)


def quintic(
    waypoints: FloatArray,
    times: FloatArray,
    velocities: FloatArray | None = None,
    accelerations: FloatArray | None = None,
    via_velocities: ViaMode = "heuristic",
) -> MotionResult:
    """Quintic segments with position, velocity and acceleration conditions.

    End velocities and accelerations default to rest. With ``given``, interior
    velocities must be given; interior accelerations left null use the
    heuristic (mean of the neighbouring velocity slopes).
    """
    start = time.perf_counter()
    n, dof = waypoints.shape
    if n == 2:
        return _two_waypoints("quintic", waypoints, times, [velocities, accelerations], start)
    v_in = np.full((n, dof), np.nan) if velocities is None else velocities
    a_in = np.full((n, dof), np.nan) if accelerations is None else accelerations
    _check_interior("velocities", v_in, via_velocities, via_velocities == "given" and n > 2)
    _check_interior("accelerations", a_in, via_velocities, False)
    v = _ends_default_to_rest(v_in, velocities is not None)
    a = _ends_default_to_rest(a_in, accelerations is not None)
    h = np.diff(times)
    form = PolynomialFormulation(h, 5, dof)
    ends_mask = _positions(form, waypoints)
    if via_velocities == "continuous_acceleration" and n > 2:
        form.set_value(0, False, 1, v[0], "start velocity")
        form.set_value(0, False, 2, a[0], "start acceleration")
        form.set_value(n - 2, True, 1, v[-1], "end velocity")
        form.set_value(n - 2, True, 2, a[-1], "end acceleration")
        for k in range(1, n - 1):
            for d in (1, 2, 3, 4):
                form.continuity(k, d, f"derivative {d} continuity at waypoint {k}")
        fixed: list[Fixed] = [(1, v, ends_mask, None), (2, a, ends_mask, None)]
        continuity = 4
        formulation = "quintic spline, C4 (square linear system)"
    else:
        given_acc = ~np.isnan(a_in)
        if n > 2 and via_velocities == "heuristic":
            v = heuristic_velocities(waypoints, times, v[0], v[-1])
        if n > 2:
            a_h = heuristic_accelerations(v, times, a[0], a[-1])
            a = np.where(given_acc, a_in, a_h)
            a[0], a[-1] = _ends_default_to_rest(a_in)[[0, -1]]
        for m in range(n - 1):
            for d, values in ((1, v), (2, a)):
                form.set_value(m, False, d, values[m], f"derivative {d} at waypoint {m}")
                form.set_value(m, True, d, values[m + 1], f"derivative {d} at waypoint {m + 1}")
        via_mask = np.zeros((n, dof), dtype=bool)
        via_mask[1:-1] = True
        fixed = [(1, v, ends_mask, None), (2, a, ends_mask, None)]
        if n > 2:
            v_note = "heuristic via velocity" if via_velocities == "heuristic" else None
            fixed += [
                (1, v, via_mask, v_note),
                (2, a, via_mask & given_acc, None),
                (2, a, via_mask & ~given_acc, "heuristic via acceleration"),
            ]
        continuity = 2
        formulation = f"quintic per segment, via velocities {via_velocities} (square linear system)"
    return _solve(form, waypoints, times, fixed, continuity, formulation, start)
