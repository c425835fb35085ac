"""``multi_lspb``: LSPB through via points by Craig's formulas (optionally passing through)."""

from __future__ import annotations

from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory._blends import designed_acceleration_limit
from solvers.trajectory.lspb import blend_acceleration_of, refuse_blend_over_limit
from solvers.trajectory.multi_lspb import multi_lspb
from solvers.trajectory.ptp import refuse_unsupported
from solvers.trajectory.registry import TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_multi_lspb"]


@TRAJECTORY_METHODS.register(
    "multi_lspb",
    fields={
        "times",
        "durations",
        "blend_acceleration",
        "velocities",
        "accelerations",
        "pass_through",
    },
    summary="Craig's LSPB through via points with one blend acceleration per joint or per "
    "waypoint (N x dof); pass_through = true reaches every via point",
)
def plan_multi_lspb(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``multi_lspb`` request."""
    refuse_unsupported(spec)
    if spec.times is None and spec.durations is None:
        raise InvalidInput(
            "method 'multi_lspb' needs times or durations for its segments", loc=("durations",)
        )
    acceleration = blend_acceleration_of(spec)
    refuse_blend_over_limit(acceleration, spec.max_acceleration)
    try:
        result = multi_lspb(
            spec.waypoints,
            spec.absolute_times(),
            acceleration,
            spec.pass_through,
            spec.max_velocity,
        )
    except Infeasible as err:
        raise _in_request_terms(err, spec) from None
    return designed_acceleration_limit(result, spec.max_acceleration)


def _in_request_terms(err: Infeasible, spec: TrajectorySpec) -> Infeasible:
    """Name ``times`` rather than ``durations`` when the request gave times."""
    if spec.times is None or "segment" not in err.extras:
        return err
    k = int(err.extras["segment"])  # type: ignore[call-overload]
    detail = err.detail.replace(f"durations[{k}]", f"times[{k + 1}] - times[{k}]")
    loc = ("times", k + 1) if err.loc[:1] == ("durations",) else err.loc
    return Infeasible(detail, loc=loc, extras=err.extras)
