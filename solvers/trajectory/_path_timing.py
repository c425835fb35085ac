"""Time-optimal timing of a smooth path through waypoints, with limits that provably hold.

Path: the not-a-knot cubic spline ``q(s)`` through the waypoints over the
cumulative chord length ``s``. Timing: the squared path speed ``b(s) = s_dot^2``
on a grid that contains every waypoint, with a constant path acceleration ``u_k``
on each interval, so ``b`` is linear in ``s`` there and ``s(t)`` is quadratic in
``t`` (toppra's ``ParametrizeConstAccel`` assumption). On interval ``k`` with
``sigma in [0, 1]``:

- joint velocity squared ``q_s^2 b`` is a quintic in ``sigma``, linear in ``(b_k, u_k)``;
- joint acceleration ``q_ss b + q_s u_k`` is a quadratic in ``sigma``, linear in ``(b_k, u_k)``.

Bounding their Bernstein coefficients (convex-hull property) bounds the whole
interval, not just the grid points, so the limits hold for the continuous
motion. The time-optimal ``(b, u)`` for these linear constraints is found by
reachability analysis (TOPP-RA): a backward pass computes the largest
controllable ``b_k`` (a two-variable LP per step: Newton steps on the concave
gap between the tightest upper and lower bound on ``u``, every candidate
verified by its row residuals, all line crossings as a fallback), a forward
pass takes the largest admissible ``u_k``. Each interval
then maps to a degree-6 polynomial in time, ``q(s(t))``.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from solvers._numba import numba
from solvers.certificate import BoundaryCondition, Promises, ViaPoint
from solvers.errors import Infeasible, InvalidInput, SolverFailed
from solvers.trajectory._bernstein import bernstein_matrix
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory._profiles import Limits1D
from solvers.trajectory.result import MotionResult

__all__ = ["geometric_path", "path_grid", "stretched", "time_optimal_path", "warm_up"]

FloatArray = NDArray[np.float64]

#: grid intervals per path segment (between two waypoints)
DEFAULT_INTERVALS = 32

#: relative tightening of the limits against floating-point rounding
ROUNDING_MARGIN = 1e-12


def geometric_path(waypoints: FloatArray) -> tuple[FloatArray, CubicSpline]:
    """Chord-length parameters ``s_i`` and the not-a-knot cubic spline ``q(s)``."""
    steps = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    if np.any(steps == 0.0):
        i = int(np.flatnonzero(steps == 0.0)[0])
        raise InvalidInput(
            f"waypoints[{i + 1}] repeats waypoints[{i}]: a path needs distinct waypoints",
            loc=("waypoints", i + 1),
        )
    ss = np.concatenate([[0.0], np.cumsum(steps)])
    return ss, CubicSpline(ss, waypoints, bc_type="not-a-knot")


def path_grid(ss: FloatArray, intervals: int) -> tuple[FloatArray, NDArray[np.intp]]:
    """Grid over ``[s_0, s_N]`` with ``intervals`` per segment; and the waypoints' grid indices."""
    pieces = [np.linspace(a, b, intervals + 1)[:-1] for a, b in itertools.pairwise(ss)]
    grid = np.concatenate([*pieces, ss[-1:]])
    return grid, np.arange(ss.size) * intervals


def _constraints(
    spline: CubicSpline, ss: FloatArray, grid: FloatArray, limits: list[Limits1D]
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Rows ``alpha b_k + beta u_k <= c`` per interval: shapes (K, R) each."""
    seg = np.clip(np.searchsorted(ss, grid[:-1], side="right") - 1, 0, ss.size - 2)
    x0 = grid[:-1] - ss[seg]
    delta = np.diff(grid)
    c = spline.c[::-1, seg, :]  # (4, K, dof) ascending powers in x = s - s_seg
    c1, c2, c3 = c[1], c[2], c[3]
    x = x0[:, None]
    d = delta[:, None]
    # q_s(sigma) and q_ss(sigma), ascending powers of sigma: (K, dof, n)
    qs = np.stack([c1 + 2 * c2 * x + 3 * c3 * x * x, (2 * c2 + 6 * c3 * x) * d, 3 * c3 * d * d], -1)
    qss = np.stack([2 * c2 + 6 * c3 * x, 6 * c3 * d, np.zeros_like(c3)], -1)
    acc_b = qss
    acc_u = qs.copy()
    acc_u[..., 1:] += 2.0 * d[..., None] * qss[..., :2]
    qs2 = np.zeros((*qs.shape[:2], 5))
    for i in range(3):
        for k in range(3):
            qs2[..., i + k] += qs[..., i] * qs[..., k]
    vel_b = np.concatenate([qs2, np.zeros((*qs2.shape[:2], 1))], -1)
    vel_u = 2.0 * d[..., None] * np.concatenate([np.zeros((*qs2.shape[:2], 1)), qs2], -1)
    b2, b5 = bernstein_matrix(2), bernstein_matrix(5)
    # 1e-12 below the limits, so that rounding in the composition q(s(t)) cannot cross them
    vmax = np.array([lim.velocity for lim in limits]) * (1.0 - ROUNDING_MARGIN)
    amax = np.array([lim.acceleration for lim in limits]) * (1.0 - ROUNDING_MARGIN)
    k = grid.size - 1
    alpha = [
        (vel_b @ b5.T).reshape(k, -1),
        (acc_b @ b2.T).reshape(k, -1),
        -(acc_b @ b2.T).reshape(k, -1),
    ]
    beta = [
        (vel_u @ b5.T).reshape(k, -1),
        (acc_u @ b2.T).reshape(k, -1),
        -(acc_u @ b2.T).reshape(k, -1),
    ]
    bound = [
        np.broadcast_to(np.repeat(vmax**2, 6), (k, 6 * vmax.size)),
        np.broadcast_to(np.repeat(amax, 3), (k, 3 * amax.size)),
        np.broadcast_to(np.repeat(amax, 3), (k, 3 * amax.size)),
    ]
    return _normalized(np.hstack(alpha), np.hstack(beta), np.hstack(bound))


def _normalized(
    alpha: FloatArray, beta: FloatArray, bound: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Rows scaled to unit norm in ``(b, u)``; a ``u`` weight below 1e-12 becomes exactly 0.

    Without this a row whose ``u`` weight is a rounding residue (a joint at a
    turning point) would turn into a huge ratio ``bound / beta`` below.
    """
    norm = np.hypot(alpha, beta)
    empty = norm <= 1e-14 * max(float(norm.max()), 1e-300)  # no (b, u) dependence left
    norm[empty] = 1.0
    alpha, beta, bound = alpha / norm, beta / norm, bound / norm
    beta[np.abs(beta) < 1e-12] = 0.0
    alpha[empty], beta[empty], bound[empty] = 0.0, 0.0, 1.0
    return alpha, beta, bound


_jit = numba.njit(cache=True, error_model="numpy")

#: status of :func:`_reachability`: done, or no admissible path acceleration at a grid point
_DONE, _STUCK = 0, 1


@_jit
def _u_interval(
    alpha: FloatArray, beta: FloatArray, bound: FloatArray, b: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Admissible path accelerations ``u`` at ``b`` from rows ``alpha b + beta u <= bound``."""
    upper = math.inf
    lower = -math.inf
    for r in range(alpha.size):
        if beta[r] > 0.0:
            upper = min(upper, (bound[r] - alpha[r] * b) / beta[r])
        elif beta[r] < 0.0:
            lower = max(lower, (bound[r] - alpha[r] * b) / beta[r])
    return lower, upper


@_jit
def _feasible(a: FloatArray, bt: FloatArray, c: FloatArray, b: float) -> bool:  # pragma: no cover
    """Whether a ``u`` meets every row at ``b`` to 1e-12 (rows have unit norm)."""
    lower, upper = _u_interval(a, bt, c, b)
    u = upper if math.isfinite(upper) else lower
    if not math.isfinite(u):
        return False
    worst = -math.inf
    for r in range(a.size):
        worst = max(worst, a[r] * b + bt[r] * u - c[r])
    return worst <= 1e-12


@_jit
def _descend(
    a: FloatArray, bt: FloatArray, c: FloatArray, start: float
) -> float:  # pragma: no cover
    """Newton steps on the concave gap ``min upper(b) - max lower(b)`` from above (-1: none).

    Each step moves ``b`` to the crossing of the active upper and lower rows;
    the tangent of a concave function lies above it, so the steps decrease
    monotonically to the largest feasible ``b`` (finitely many pieces).
    """
    b = start
    for _ in range(60):
        if b < 0.0:
            return -1.0
        if _feasible(a, bt, c, b):
            return b
        i, j = -1, -1
        upper, lower = math.inf, -math.inf
        for r in range(a.size):
            if bt[r] > 0.0:
                ratio = (c[r] - a[r] * b) / bt[r]
                if i < 0 or ratio < upper:
                    i, upper = r, ratio
            elif bt[r] < 0.0:
                ratio = (c[r] - a[r] * b) / bt[r]
                if j < 0 or ratio > lower:
                    j, lower = r, ratio
        if i < 0 or j < 0:
            return -1.0
        det = a[i] * bt[j] - a[j] * bt[i]
        if det == 0.0:
            return -1.0
        step = (c[i] * bt[j] - c[j] * bt[i]) / det
        if not step < b:
            return -1.0
        b = step
    return -1.0


@_jit
def _enumerate(
    a: FloatArray, bt: FloatArray, c: FloatArray, cap: float
) -> float:  # pragma: no cover
    """Fallback: every crossing of an upper and a lower row, ``cap``, 0; verified by residuals."""
    best = 0.0
    if math.isfinite(cap) and _feasible(a, bt, c, cap):
        best = cap
    for i in range(a.size):
        if not bt[i] > 0.0:
            continue
        for j in range(a.size):
            if not bt[j] < 0.0:
                continue
            cross = (c[i] * bt[j] - c[j] * bt[i]) / (a[i] * bt[j] - a[j] * bt[i])
            fits = math.isfinite(cross) and 0.0 <= cross <= cap and cross > best
            if fits and _feasible(a, bt, c, cross):
                best = cross
    return best


@_jit
def _largest_b(
    alpha: FloatArray, beta: FloatArray, bound: FloatArray, delta: float, reach: float
) -> float:  # pragma: no cover - compiled
    """Largest b s.t. the rows, ``b >= 0`` and ``0 <= b + 2 delta u <= reach`` (a 2-variable LP).

    The optimum is a crossing of an upper and a lower bound on ``u`` (or a row
    without ``u``); every candidate is verified by its row residuals.
    """
    n = alpha.size
    scale = math.hypot(1.0, 2.0 * delta)
    a = np.empty(n + 2)
    bt = np.empty(n + 2)
    c = np.empty(n + 2)
    a[:n], bt[:n], c[:n] = alpha, beta, bound
    a[n], bt[n], c[n] = 1.0 / scale, 2.0 * delta / scale, reach / scale
    a[n + 1], bt[n + 1], c[n + 1] = -1.0 / scale, -2.0 * delta / scale, 0.0
    cap = math.inf
    for r in range(n + 2):
        if bt[r] == 0.0 and a[r] > 0.0:
            cap = min(cap, c[r] / a[r])
    found = _descend(a, bt, c, min(cap, 1e12))
    if found >= 0.0:
        return found
    return _enumerate(a, bt, c, cap)


@_jit
def _reachability(
    alpha: FloatArray, beta: FloatArray, bound: FloatArray, delta: FloatArray
) -> tuple[FloatArray, FloatArray, int, int, float, float]:  # pragma: no cover - compiled
    """TOPP-RA: backward pass (largest controllable ``b``), forward pass (largest ``u``).

    Returns ``b`` at the grid points, ``u`` per interval, a status, and on
    :data:`_STUCK` the grid point and its empty interval ``[lower, upper]``.
    """
    k = delta.size
    reach = np.zeros(k + 1)
    for i in range(k - 1, -1, -1):
        top = _largest_b(alpha[i], beta[i], bound[i], delta[i], reach[i + 1])
        reach[i] = top * (1.0 - 1e-10)
    b = np.zeros(k + 1)
    u = np.zeros(k)
    for i in range(k):
        lower, upper = _u_interval(alpha[i], beta[i], bound[i], b[i])
        lower = max(lower, -b[i] / (2.0 * delta[i]))
        upper = min(upper, (reach[i + 1] - b[i]) / (2.0 * delta[i]))
        if i == k - 1:
            upper = -b[i] / (2.0 * delta[i])
        if upper < lower - 1e-9 * (1.0 + abs(lower)):
            return b, u, _STUCK, i, lower, upper
        u[i] = upper
        b[i + 1] = 0.0 if i == k - 1 else max(0.0, b[i] + 2.0 * delta[i] * u[i])
    return b, u, _DONE, -1, 0.0, 0.0


def warm_up() -> None:
    """Compile (or load from numba's cache) the reachability passes."""
    _reachability(
        np.array([[1.0, -1.0, 0.0]]), np.array([[1.0, -1.0, 0.5]]), np.ones((1, 3)), np.ones(1)
    )


def time_optimal_path(
    waypoints: FloatArray,
    limits: list[Limits1D],
    intervals: int = DEFAULT_INTERVALS,
    given: tuple[float, float] | None = None,
) -> MotionResult:
    """Fastest rest-to-rest timing of the spline through ``waypoints`` (N >= 3) within limits.

    ``given = (t_0, duration)`` [s]: the fastest timing slowed down uniformly to
    that duration (velocity scales by ``1/k``, acceleration by ``1/k^2``); a
    duration below the minimum is refused, naming the binding joint.
    """
    clock = time.perf_counter()
    if any(not math.isinf(lim.jerk) for lim in limits):
        raise InvalidInput(
            "time_optimal through waypoints supports velocity and acceleration limits only; "
            "use method = 'min_jerk' for jerk limits",
            loc=("limits", "jerk"),
        )
    ss, spline = geometric_path(waypoints)
    grid, knots = path_grid(ss, intervals)
    alpha, beta, bound = _constraints(spline, ss, grid, limits)
    delta = np.diff(grid)
    k = delta.size
    b, u, status, stuck, lower, upper = _reachability(
        np.ascontiguousarray(alpha), np.ascontiguousarray(beta), np.ascontiguousarray(bound), delta
    )
    if status == _STUCK:
        raise SolverFailed(
            f"path timing: no admissible path acceleration at grid point {stuck} "
            f"(interval [{lower:.6g}, {upper:.6g}])"
        )
    speed = np.sqrt(b)
    with np.errstate(divide="ignore"):
        dt = 2.0 * delta / (speed[:-1] + speed[1:])
    if not np.all(np.isfinite(dt)):
        i = int(np.flatnonzero(~np.isfinite(dt))[0])
        raise Infeasible(
            f"the path cannot be traversed within the limits near grid point {i} "
            f"(s = {grid[i]:.6g}): the admissible path speed is zero there",
            loc=("waypoints",),
        )
    u = (b[1:] - b[:-1]) / (2.0 * delta)
    traj = _compose(spline, ss, grid, speed, u, dt)
    notes: list[str] = []
    if given is not None:
        traj = _slowed(traj, limits, *given)
        notes.append(f"the fastest timing slowed down uniformly to the given {given[1]:.9g} s")
    times = traj.breakpoints[knots]
    return MotionResult(
        trajectory=traj,
        promises=_promises(waypoints, times, limits),
        formulation=(
            "time-optimal path parameterization: not-a-knot cubic spline over chord length, "
            f"{k} grid intervals, constant path acceleration per interval, Bernstein bounds on "
            "the whole interval, reachability analysis (TOPP-RA)"
        ),
        solver="reachability analysis (2-variable LPs, Newton steps on the bound envelopes)",
        timings={"solve": time.perf_counter() - clock},
        notes=notes,
        extras={"grid_intervals": k},
    )


def _slowed(
    fastest: PiecewisePolynomial, limits: list[Limits1D], start: float, duration: float
) -> PiecewisePolynomial:
    """``fastest`` stretched to ``duration`` from ``start``, or Infeasible when too short."""
    minimum = fastest.duration
    if duration < minimum * (1.0 - 1e-12):
        peaks_v, peaks_a = fastest.max_abs(1)[0], fastest.max_abs(2)[0]
        need = [
            max(pv / lim.velocity, math.sqrt(pa / lim.acceleration))
            for pv, pa, lim in zip(peaks_v, peaks_a, limits, strict=True)
        ]
        joint = int(np.argmax(need))
        raise Infeasible(
            f"duration {duration:.6g} s is too short: along this path joint {joint} reaches "
            f"its limits (limits.velocity[{joint}] = {limits[joint].velocity:g}, "
            f"limits.acceleration[{joint}] = {limits[joint].acceleration:g}) in the fastest "
            f"timing, which takes {minimum:.9g} s",
            loc=("times",),
            extras={"joint": joint, "minimum_duration": minimum},
        )
    slowed = stretched(fastest, duration / minimum, start)
    slowed.breakpoints[-1] = start + duration
    return slowed


def stretched(
    trajectory: PiecewisePolynomial, factor: float, start: float | None = None
) -> PiecewisePolynomial:
    """``q(t / factor)`` from ``start`` (default: its own): derivative k scales by 1/factor^k."""
    begin = trajectory.start_time if start is None else start
    powers = factor ** -np.arange(trajectory.order)
    breakpoints = begin + (trajectory.breakpoints - trajectory.start_time) * factor
    return PiecewisePolynomial(breakpoints, trajectory.coefficients * powers)


def _compose(
    spline: CubicSpline,
    ss: FloatArray,
    grid: FloatArray,
    speed: FloatArray,
    u: FloatArray,
    dt: FloatArray,
) -> PiecewisePolynomial:
    """q(s(t)) per interval: cubic in ``x = s - s_seg`` composed with quadratic ``x(tau)``."""
    seg = np.clip(np.searchsorted(ss, grid[:-1], side="right") - 1, 0, ss.size - 2)
    c = spline.c[::-1, seg, :]  # (4, K, dof)
    k = grid.size - 1
    x = np.stack([grid[:-1] - ss[seg], speed[:-1], 0.5 * u], -1)  # (K, 3)
    powers = np.zeros((4, k, 7))
    powers[0, :, 0] = 1.0
    for p in range(1, 4):
        for i in range(2 * p - 1):
            for m in range(3):
                powers[p, :, i + m] += powers[p - 1, :, i] * x[:, m]
    coefficients = np.einsum("pkj,pkn->kjn", c, powers)
    breakpoints = np.concatenate([[0.0], np.cumsum(dt)])
    return PiecewisePolynomial(breakpoints, coefficients)


def _promises(waypoints: FloatArray, times: FloatArray, limits: list[Limits1D]) -> Promises:
    n, dof = waypoints.shape
    boundary = []
    for j in range(dof):
        for i in (0, n - 1):
            boundary.append(BoundaryCondition(float(times[i]), j, 0, float(waypoints[i, j])))
            boundary.append(BoundaryCondition(float(times[i]), j, 1, 0.0))
    vias = [
        ViaPoint(float(times[i]), j, float(waypoints[i, j]))
        for i in range(1, n - 1)
        for j in range(dof)
    ]
    return Promises(
        boundary=boundary,
        vias=vias,
        continuity_order=1,
        limits={
            1: np.array([lim.velocity for lim in limits]),
            2: np.array([lim.acceleration for lim in limits]),
        },
    )
