"""Cost estimates before solving: refuse with 413 what cannot fit its budget.

A planner call that cannot end within its budget only wastes a planner slot
until the pool kills it (and memory on the way: a ``min_jerk`` QP of 300
waypoints x 16 joints swung between 2 and 11.5 GB). Before such a call is
admitted, its work is estimated from the request's size alone
(:func:`solvers.trajectory.min_jerk_work`: joints x (coefficients per joint)^2
with limits, in units of about 1 ms on one unloaded core) and refused with a
413 ``too-large`` problem naming the estimate and the cap when it exceeds
``max_work_per_second`` x the call's budget [s]. The default cap is generous
(about 50 times what a budget can hold on this project's machines): it turns
away only what is hopeless; a request under it that still runs long stops on
its budget with ``solver-timeout``.
"""

from __future__ import annotations

from solvers.errors import TooLarge
from solvers.trajectory import min_jerk_work

__all__ = ["refuse_costly_trajectory"]


def refuse_costly_trajectory(
    method: str,
    waypoints: int,
    joints: int,
    *,
    objective: str,
    limited: bool,
    budget: float,
    work_per_second: float,
) -> None:
    """Raise :class:`TooLarge` when a joint-space request's estimated work exceeds its cap.

    ``budget`` [s]: the call's deadline; ``work_per_second``: the setting
    ``max_work_per_second`` (0: no estimate).
    """
    if method != "min_jerk" or work_per_second <= 0:
        return
    work = min_jerk_work(waypoints, joints, objective, limited)
    cap = work_per_second * budget
    if work <= cap:
        return
    kind = "with limits" if limited else "without limits"
    raise TooLarge(
        f"min_jerk (objective {objective}, {kind}) with {waypoints} waypoints x {joints} "
        f"joints is an estimated {work:,.0f} units of work (joints x coefficients per joint "
        f"squared, about 1 ms each); the cap for a budget of {budget:g} s is {cap:,.0f} "
        f"(max_work_per_second = {work_per_second:g} per second of budget): use fewer "
        "waypoints or joints per request, or split the motion",
        loc=("waypoints",),
        extras={"limit": cap, "estimate": work, "time_budget": budget},
    )
