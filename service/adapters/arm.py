"""``/v1/plans/arm``, ``/v1/scenes/check`` and ``/v1/robots``: requests -> solvers -> answers."""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Sequence

import numpy as np

from schemas.arm import (
    ArmPlanRequest,
    ArmPlanResponse,
    CollisionModelInfo,
    ConfigurationReport,
    RobotInfo,
    RobotLimits,
    RobotsResponse,
    SceneCheckRequest,
    SceneCheckResponse,
    TrajectoryClearance,
)
from schemas.cartesian import CartesianLimits
from schemas.robots import PresetRobot, RobotSpec, TargetPose
from schemas.scenes import LinkDistance, PairReport, SceneSpec
from service.adapters.motion import body_fields
from service.adapters.robots import arm_from_spec, robot_from_spec, target_pose
from service.adapters.scenes import scene_from_spec
from solvers.arm import ARM_PRESETS, ArmModel, CollisionModel, Contact, plan_arm, prove_clearance
from solvers.certificate import CheckResult
from solvers.errors import GoalInCollision, Infeasible, InvalidInput, WaypathError
from solvers.kinematics import PRESETS, inverse_kinematics
from solvers.trajectory import PiecewisePolynomial, certify_motion

__all__ = ["check_scene_request", "plan_arm_request", "robots_listing", "scene_clearance_checks"]


def _joints(arm: ArmModel, values: list[float], name: str) -> np.ndarray:
    q = np.asarray(values, dtype=float)
    if q.size != arm.dof:
        raise InvalidInput(
            f"{name} has {q.size} entries; {arm.robot.name} has {arm.dof} joints "
            f"({', '.join(arm.joint_names)})",
            loc=(name,),
        )
    bad = arm.robot.limits.violation(q, slack=1e-9)
    if bad is not None:
        i, value, lo, hi = bad
        raise InvalidInput(
            f"{name}[{i}] = {value:.6g} is outside joint {arm.joint_names[i]!r}'s limits "
            f"[{lo:.6g}, {hi:.6g}]",
            loc=(name, i),
        )
    return q


def _pair(model: CollisionModel, contact: Contact) -> PairReport:
    link, other = model.names(contact)
    return PairReport(link=link, object=other, distance=model.true_distance(contact))


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def _other(model: CollisionModel, contact: Contact, link: str) -> str:
    """What ``link`` is closest to in ``contact``: the object, or the pair's other link."""
    first, second = model.names(contact)
    return first if contact.obj is None and second == link else second


def _goal_from_pose(
    model: CollisionModel, start: np.ndarray, goal: TargetPose, margin: float
) -> np.ndarray:
    """An IK solution of the tip pose that clears ``margin``, nearest the start."""
    robot = model.arm.robot
    pose = target_pose(robot, goal.position, goal.orientation, "goal")
    rng = np.random.default_rng(20261217)
    lim = robot.limits
    seeds = [start] + [rng.uniform(lim.lower, lim.upper) for _ in range(11)]
    found: list[np.ndarray] = []
    first_error: WaypathError | None = None
    nearest_hit: Contact | None = None
    for seed in seeds:
        try:
            q = inverse_kinematics(robot, pose, seed, restarts=0).q
        except WaypathError as exc:
            first_error = first_error or exc
            continue
        hit = model.nearest(model.arm.shape_poses(q)[0])
        if hit is None or hit.distance >= margin:
            found.append(q)
        elif nearest_hit is None or hit.distance > nearest_hit.distance:
            nearest_hit = hit
    if found:
        return min(found, key=lambda q: float(np.abs(q - start).sum()))
    if nearest_hit is not None:
        link, other = model.names(nearest_hit)
        raise GoalInCollision(
            f"goal: every IK solution of the pose found touches something; the best leaves "
            f"link {link!r} at {nearest_hit.distance:.6g} m from {other!r} (margin {margin:g} m)",
            loc=("goal",),
            extras={"link": link, "object": other, "distance": nearest_hit.distance},
        )
    assert first_error is not None
    raise first_error


def _limits(arm: ArmModel, request: ArmPlanRequest) -> dict[str, np.ndarray | None]:
    jerk = None
    if request.limits is not None and request.limits.jerk is not None:
        jerk = np.asarray(request.limits.jerk, dtype=float)
        if jerk.size != arm.dof:
            raise InvalidInput(
                f"limits.jerk has {jerk.size} entries; the robot has {arm.dof} joints",
                loc=("limits", "jerk"),
            )
    return {
        "velocity": arm.robot.limits.velocity,
        "acceleration": arm.robot.limits.acceleration,
        "jerk": jerk,
    }


def plan_arm_request(
    request: ArmPlanRequest, max_samples: int, solve_timeout: float | None = None
) -> ArmPlanResponse:
    """Plan, certify and sample one arm request (runs in a planner worker).

    The planner gets the request's ``time_budget``, capped by ``solve_timeout``
    (the pool's deadline for the call), so it stops itself before the kill.
    """
    began = time.perf_counter()
    overrides = None
    if request.limits is not None:
        overrides = CartesianLimits(
            velocity=request.limits.velocity, acceleration=request.limits.acceleration
        )
    arm = arm_from_spec(request.robot, overrides)
    model = CollisionModel(arm, scene_from_spec(request.scene), self_allowance=request.margin)
    start = _joints(arm, request.start, "start")
    if isinstance(request.goal, TargetPose):
        goal = _goal_from_pose(model, start, request.goal, request.margin)
    else:
        goal = _joints(arm, request.goal, "goal")
    plan = plan_arm(
        model,
        start,
        goal,
        _limits(arm, request),
        margin=request.margin,
        time_budget=(
            request.time_budget
            if solve_timeout is None
            else min(request.time_budget, solve_timeout)
        ),
    )
    planned = time.perf_counter()
    checks = plan.proof.checks(model.describe(plan.proof.nearest))
    certified = certify_motion(plan.motion, strict=request.strict, extra_checks=checks)
    body = body_fields(certified, "arm_sco", request.sample_rate, max_samples)
    diagnostics = body["diagnostics"]
    if plan.seed.endswith("(optimized)"):
        diagnostics.formulation = (
            "sequential convex optimization (TrajOpt-style: linearized FCL clearance, trust "
            "region, l1 penalty), then time_optimal through the waypoints"
        )
    else:
        diagnostics.formulation = (
            "a polyline proven clear piece by piece (the straight line, or RRT-Connect with "
            f"proven edges and shortcuts), then {plan.motion.formulation}"
        )
    diagnostics.solver = "compiled sphere bounds + python-fcl + osqp (SCO) + ompl (RRT-Connect)"
    diagnostics.iterations = plan.iterations
    diagnostics.timings.update(plan.timings)
    diagnostics.timings.update(
        setup_and_plan=planned - began, certify=time.perf_counter() - planned
    )
    diagnostics.notes.extend([f"seeds: {'; '.join(plan.tried)}", f"certified seed: {plan.seed}"])
    return ArmPlanResponse(
        **body,
        path=plan.path.tolist(),
        goal_joints=goal.tolist(),
        min_clearance=_finite(plan.proof.lower_bound),
        seed=plan.seed,
    )


def check_scene_request(
    request: SceneCheckRequest, time_budget: float | None = None
) -> SceneCheckResponse:
    """Check configurations and/or a trajectory against a scene.

    ``time_budget`` [s, from the call's start]: a trajectory's clearance proof still
    running then stops with ``solver-timeout``.
    """
    deadline = None if time_budget is None else time.perf_counter() + time_budget
    if request.configurations is None and request.trajectory is None:
        raise InvalidInput("give configurations or a trajectory to check", loc=("configurations",))
    arm = arm_from_spec(request.robot)
    model = CollisionModel(arm, scene_from_spec(request.scene))
    reports = None
    if request.configurations is not None:
        reports = []
        q = np.array(
            [_joints(arm, row, "configurations").tolist() for row in request.configurations]
        )
        for k, poses in enumerate(arm.shape_poses(q)):
            links = model.per_link(poses)
            colliding = [_pair(model, c) for c in model.within(poses, 0.0)]
            nearest = min((c.distance for c in links.values()), default=None)
            reports.append(
                ConfigurationReport(
                    index=k,
                    colliding=colliding,
                    links=[
                        LinkDistance(link=name, object=_other(model, c, name), distance=c.distance)
                        for name, c in links.items()
                    ],
                    min_distance=nearest,
                )
            )
    clearance = None
    if request.trajectory is not None:
        traj = _trajectory_of(request.trajectory.breakpoints, request.trajectory.coefficients)
        if traj.dof != arm.dof:
            raise InvalidInput(
                f"trajectory has {traj.dof} coordinates; the robot has {arm.dof} joints",
                loc=("trajectory", "coefficients"),
            )
        proof = prove_clearance(
            model, traj.breakpoints, traj.coefficients, request.margin, deadline=deadline
        )
        clearance = TrajectoryClearance(
            lower_bound=_finite(proof.lower_bound),
            self_lower_bound=_finite(proof.self_lower_bound),
            t=proof.t,
            samples=proof.samples,
            margin=request.margin,
            ok=proof.ok,
            nearest=None if proof.nearest is None else _pair(model, proof.nearest),
        )
    return SceneCheckResponse(configurations=reports, trajectory=clearance)


def robots_listing() -> RobotsResponse:
    """Every preset, with its collision model where it has one."""
    out = []
    for name in PRESETS:
        if name in ARM_PRESETS:
            continue
        robot = robot_from_spec(PresetRobot(preset=name))  # type: ignore[arg-type]
        lim = robot.limits
        out.append(
            RobotInfo(
                name=name,
                dof=robot.dof,
                joint_names=[f"joint_{i + 1}" for i in range(robot.dof)],
                limits=RobotLimits(
                    position=np.stack([lim.lower, lim.upper], axis=1).tolist(),
                    velocity=lim.velocity.tolist(),
                    acceleration=lim.acceleration.tolist(),
                ),
            )
        )
    for name in ARM_PRESETS:
        arm = arm_preset_model(name)
        lim = arm.robot.limits
        out.append(
            RobotInfo(
                name=name,
                dof=arm.dof,
                joint_names=list(arm.joint_names),
                limits=RobotLimits(
                    position=np.stack([lim.lower, lim.upper], axis=1).tolist(),
                    velocity=lim.velocity.tolist(),
                    acceleration=lim.acceleration.tolist(),
                ),
                collision_model=CollisionModelInfo(
                    shapes=len(arm.shapes),
                    kinds=dict(Counter(s.shape.kind for s in arm.shapes)),
                    links=list(arm.links),
                    self_pairs=len(arm.self_pairs),
                ),
            )
        )
    return RobotsResponse(robots=out)


def arm_preset_model(name: str) -> ArmModel:
    """The preset's collision model (the solver's cached one)."""
    return arm_from_spec(PresetRobot(preset=name))  # type: ignore[arg-type]


def scene_clearance_checks(
    robot: RobotSpec,
    scene: SceneSpec | None,
    margin: float,
    trajectory: PiecewisePolynomial,
    line_s: np.ndarray | None = None,
    deadline: float | None = None,
) -> list[CheckResult]:
    """The clearance proof of a Cartesian or tracking motion against ``scene`` (none: no lines).

    A motion that touches the scene is a 422 naming the first colliding time, its
    line parameter ``s`` (``line_s``: ``s`` at each breakpoint) and the pair.
    ``deadline`` (``time.perf_counter()``): the proof still running then is a
    ``solver-timeout``.
    """
    if scene is None:
        return []
    arm = arm_from_spec(robot)
    model = CollisionModel(arm, scene_from_spec(scene), self_allowance=margin)
    b, c = trajectory.breakpoints, trajectory.coefficients
    proof = prove_clearance(model, b, c, margin, deadline=deadline)
    if not proof.ok:
        times = np.linspace(b[0], b[-1], max(400, proof.samples))
        values, contacts = model.min_distances(trajectory.evaluate(times))
        hits = np.flatnonzero(values < margin)
        if hits.size:
            k = int(hits[0])
            hit = contacts[k]
            assert hit is not None
            link, other = model.names(hit)
            t = float(times[k])
            s = None if line_s is None or line_s.size != b.size else float(np.interp(t, b, line_s))
            where = f"s = {s:.6g}, " if s is not None else ""
            distance = model.true_distance(hit)
            raise Infeasible(
                f"the motion hits the scene at {where}t = {t:.6g} s: link {link!r} and "
                f"{other!r} at signed distance {distance:.6g} m (margin {margin:g} m)",
                loc=("scene",),
                extras={"s": s, "t": t, "link": link, "object": other, "distance": distance},
            )
    return proof.checks(model.describe(proof.nearest))


def _trajectory_of(
    breakpoints: Sequence[float], coefficients: Sequence[Sequence[Sequence[float]]]
) -> PiecewisePolynomial:
    """The posted trajectory body's motion; a 422 naming the field when its shape is off."""
    pieces = len(breakpoints) - 1
    if len(coefficients) != pieces:
        raise InvalidInput(
            f"trajectory.coefficients has {len(coefficients)} pieces; breakpoints give "
            f"{pieces} (M = len(breakpoints) - 1)",
            loc=("trajectory", "coefficients"),
        )
    shapes = {(len(piece), len(row)) for piece in coefficients for row in piece}
    if len(shapes) != 1 or min(next(iter(shapes))) < 1:
        raise InvalidInput(
            "trajectory.coefficients must be M x dof x (degree + 1) with the same dof and "
            "degree in every piece",
            loc=("trajectory", "coefficients"),
        )
    times = np.asarray(breakpoints, dtype=float)
    if pieces < 1 or np.any(np.diff(times) <= 0.0):
        raise InvalidInput(
            "trajectory.breakpoints must be at least two strictly increasing times",
            loc=("trajectory", "breakpoints"),
        )
    return PiecewisePolynomial(times, np.asarray(coefficients, dtype=float))
