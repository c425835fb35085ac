"""One entry point for joint-space methods: :func:`plan_trajectory`.

The service's adapter turns a request into a :class:`TrajectorySpec` of plain
numpy arrays; this module picks the method, adds the request's limits to the
promises, and refuses (with the smallest feasible stretch) a fixed-time answer
that breaks a limit the request set.
"""

from __future__ import annotations

import functools
import importlib
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import polynomial
from solvers.trajectory._inputs import resolve_times
from solvers.trajectory._result import MotionResult

__all__ = ["METHODS", "TrajectorySpec", "plan_trajectory", "register_method"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TrajectorySpec:
    """A joint-space request in plain numbers (NaN = not given)."""

    method: str
    waypoints: FloatArray  # (N, dof)
    times: FloatArray | None = None  # (N,) absolute [s]
    durations: FloatArray | None = None  # (N-1,) [s]
    velocities: FloatArray | None = None  # (N, dof), NaN = free
    accelerations: FloatArray | None = None  # (N, dof), NaN = free
    via_velocities: str = "heuristic"
    blend_acceleration: FloatArray | None = None  # (dof,) or (N, dof)
    max_velocity: FloatArray | None = None  # (dof,)
    max_acceleration: FloatArray | None = None  # (dof,)
    max_jerk: FloatArray | None = None  # (dof,)
    sync: str = "time"
    pass_through: bool = False
    sample_rate: float = 0.0
    options: dict[str, object] = field(default_factory=dict)

    @property
    def dof(self) -> int:
        """Degrees of freedom."""
        return int(self.waypoints.shape[1])

    def limit(self, derivative: int) -> FloatArray | None:
        """The request's bound on |d^derivative q / dt^derivative| per joint, if any."""
        return {1: self.max_velocity, 2: self.max_acceleration, 3: self.max_jerk}.get(derivative)

    def absolute_times(self) -> FloatArray:
        """Waypoint times from ``times`` or ``durations``."""
        return resolve_times(self.waypoints.shape[0], self.times, self.durations)


Method = Callable[[TrajectorySpec], MotionResult]
METHODS: dict[str, Method] = {}

#: Modules that register methods with :func:`register_method` (imported on first use).
_METHOD_MODULES: tuple[str, ...] = (
    "solvers.trajectory.ptp",
    "solvers.trajectory.lspb",
    "solvers.trajectory.linear",
    "solvers.trajectory.multi_lspb",
    "solvers.trajectory.time_optimal",
    "solvers.trajectory.min_jerk",
)


@functools.cache
def _load_methods() -> None:
    for module in _METHOD_MODULES:
        importlib.import_module(module)


#: Methods that place the times themselves from the limits (their promises carry them).
LIMIT_DRIVEN = {"ptp", "time_optimal", "min_jerk"}


def register_method(name: str) -> Callable[[Method], Method]:
    """Decorator: make ``fn`` the implementation of ``method = name``."""

    def wrap(fn: Method) -> Method:
        METHODS[name] = fn
        return fn

    return wrap


@register_method("cubic")
def _cubic(spec: TrajectorySpec) -> MotionResult:
    if spec.accelerations is not None and not np.isnan(spec.accelerations).all():
        raise InvalidInput(
            "a cubic cannot also meet accelerations; use method = 'quintic'", loc=("accelerations",)
        )
    return polynomial.cubic(spec.waypoints, spec.absolute_times(), spec.velocities, _via_mode(spec))


@register_method("quintic")
def _quintic(spec: TrajectorySpec) -> MotionResult:
    return polynomial.quintic(
        spec.waypoints, spec.absolute_times(), spec.velocities, spec.accelerations, _via_mode(spec)
    )


def _via_mode(spec: TrajectorySpec) -> polynomial.ViaMode:
    mode = spec.via_velocities
    if mode not in ("heuristic", "continuous_acceleration", "given"):
        raise InvalidInput(
            f"via_velocities = {mode!r} is not supported by method {spec.method!r}",
            loc=("via_velocities",),
        )
    return mode  # type: ignore[return-value]


def _stretch_needed(peak: float, bound: float, derivative: int) -> float:
    return (peak / bound) ** (1.0 / derivative)


def plan_trajectory(spec: TrajectorySpec) -> MotionResult:
    """Plan ``spec`` with its method and attach the request's limits to the promises."""
    _load_methods()
    try:
        method = METHODS[spec.method]
    except KeyError:
        raise InvalidInput(
            f"method = {spec.method!r} is not available; choose one of {sorted(METHODS)}",
            loc=("method",),
        ) from None
    result = method(spec)
    limits = dict(result.promises.limits)
    for d in (1, 2, 3):
        bound = spec.limit(d)
        if bound is not None and d not in limits:
            limits[d] = np.asarray(bound, dtype=float)
    if spec.method not in LIMIT_DRIVEN:
        _refuse_broken_limits(result, limits, spec.method)
    if limits.keys() == result.promises.limits.keys():
        return result
    return replace(result, promises=replace(result.promises, limits=limits))


def _refuse_unbounded_limits(
    result: MotionResult, limits: dict[int, FloatArray], method: str
) -> None:
    """A limit on the d-th derivative needs derivatives below d continuous at every knot."""
    traj = result.trajectory
    if traj.segments < 2:
        return
    knots = traj.breakpoints[1:-1]
    h = np.diff(traj.breakpoints)[:-1]
    powers = h[:, None] ** np.arange(traj.order)[None, :]
    for d in sorted(limits):
        if not np.any(np.isfinite(limits[d])):
            continue
        for lower in range(d):
            coefficients = traj.derivative(lower).coefficients
            left = coefficients[:-1]
            left_values = np.einsum("mjk,mk->mj", left, powers)
            right_values = coefficients[1:, :, 0]
            gaps = np.abs(left_values - right_values)
            scale = np.maximum(1.0, np.maximum(np.abs(left_values), np.abs(right_values)))
            # a jump below 1e-9 of the terms the left value is computed from is rounding
            scale = np.maximum(scale, np.einsum("mjk,mk->mj", np.abs(left), powers))
            bad = np.argwhere(gaps > 1e-9 * scale)
            for m, j in bad:
                if not math.isfinite(float(limits[d][j])):
                    continue
                names = ("position", "velocity", "acceleration", "jerk")
                raise Infeasible(
                    f"limits.{names[d]}[{j}] cannot hold for method {method}: "
                    f"the {names[lower]} of joint {j} jumps by {gaps[m, j]:.6g} at "
                    f"t = {knots[m]:.6g} s, so its {names[d]} is unbounded there; choose a "
                    "method with continuous derivatives up to that order (e.g. quintic with "
                    "continuous_acceleration, or min_jerk)",
                    loc=("limits", names[d], int(j)),
                    extras={"joint": int(j), "quantity": names[d], "time": float(knots[m])},
                )


def _refuse_broken_limits(result: MotionResult, limits: dict[int, FloatArray], method: str) -> None:
    """A fixed-time answer over a requested limit is infeasible: say by how much."""
    traj = result.trajectory
    _refuse_unbounded_limits(result, limits, method)
    worst: tuple[float, int, int, float, float] | None = None
    for d, bound in limits.items():
        peaks, _ = traj.max_abs(d)
        for j in range(traj.dof):
            b = float(bound[j])
            if math.isfinite(b) and peaks[j] > b * (1.0 + 1e-9) + 1e-12:
                stretch = _stretch_needed(float(peaks[j]), b, d)
                if worst is None or stretch > worst[0]:
                    worst = (stretch, d, j, float(peaks[j]), b)
    if worst is None:
        return
    stretch, d, j, peak, limit_value = worst
    name = {1: "velocity", 2: "acceleration", 3: "jerk"}[d]
    detail = (
        f"joint {j} reaches |{name}| = {peak:.6g} > limits.{name}[{j}] = {limit_value:.6g} "
        "with the given times"
    )
    extras: dict[str, object] = {"joint": j, "quantity": name, "peak": peak, "limit": limit_value}
    # Stretching time by s scales the d-th derivative by s^-d only when every
    # boundary derivative the request set is zero (rest); only then is it a bound.
    at_rest = all(bc.value == 0.0 for bc in result.promises.boundary if bc.derivative > 0)
    if at_rest:
        minimum = traj.duration * stretch
        detail += (
            f"; every duration must grow by a factor of at least {stretch:.6g} "
            f"(total duration >= {minimum:.6g} s)"
        )
        extras.update(minimum_duration=minimum, stretch_factor=stretch)
    raise Infeasible(detail, loc=("limits", name, j), extras=extras)
