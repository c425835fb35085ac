"""The clearance proof against an oracle that shares nothing with the planner.

The oracle places the Panda's collision spheres with pinocchio (its own URDF
reader and forward kinematics), samples the returned polynomial with scipy's
``PPoly`` at ten times the proof's checked times, and measures closed-form
sphere-box and sphere-cylinder distances. At every sample the true distance is
at least the proven bound; a motion through an obstacle is never proven clear.
"""

from __future__ import annotations

import numpy as np
import pytest

from schemas.scenes import MoveItScene
from service.adapters.scenes import scene_from_spec
from solvers.arm import CollisionModel, arm_preset, plan_arm, prove_clearance
from solvers.trajectory import PiecewisePolynomial
from tests.solvers.arm.mbm import need_data, problem
from tests.solvers.arm.oracle import Oracle, dense

pytest.importorskip("pinocchio")


@pytest.mark.parametrize(("family", "index"), [("box", 2), ("bookshelf_small", 3)])
def test_planned_motion_is_clear_by_the_oracle(family: str, index: int) -> None:
    need_data()
    world, start, goal = problem(family, index)
    arm = arm_preset("panda")
    model = CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world)))
    lim = arm.robot.limits
    plan = plan_arm(
        model,
        start,
        goal,
        {"velocity": lim.velocity, "acceleration": lim.acceleration},
        margin=0.0,
        time_budget=60.0,
    )
    traj = plan.motion.trajectory
    proof = prove_clearance(model, traj.breakpoints, traj.coefficients, 0.0)
    assert proof.ok and proof.lower_bound >= 0.0
    oracle = Oracle(world)
    distances = np.array([oracle.distance(q) for q in dense(traj, 10 * proof.samples)])
    assert distances.min() >= proof.lower_bound - 1e-9
    assert distances.min() >= 0.0
    if family == "box":
        # the smooth timing through the vertices is proven here, and beats rest to rest
        from solvers.arm._plan import _time_polyline

        assert plan.motion.formulation.startswith("time-optimal through the polyline's vertices")
        rest = _time_polyline(
            plan.path,
            {"velocity": lim.velocity, "acceleration": lim.acceleration},
            lim.lower,
            lim.upper,
        )
        assert traj.duration < rest.trajectory.duration


def test_a_motion_through_an_obstacle_is_not_proven_clear() -> None:
    need_data()
    world, start, goal = problem("bookshelf_small", 2)
    arm = arm_preset("panda")
    model = CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world)))
    # the straight line in joint space hits the shelf (the planner has to go around)
    h = 3.0
    coefficients = np.zeros((1, 7, 2))
    coefficients[0, :, 0] = start
    coefficients[0, :, 1] = (goal - start) / h
    proof = prove_clearance(model, np.array([0.0, h]), coefficients, 0.0)
    oracle = Oracle(world)
    traj = PiecewisePolynomial(np.array([0.0, h]), coefficients)
    distances = np.array([oracle.distance(q) for q in dense(traj, 10 * proof.samples)])
    assert distances.min() < 0.0
    assert not proof.ok
    assert proof.lower_bound <= distances.min() + 1e-9
    # giving up at the first sample inside the margin: fewer times, a looser bound, still a bound
    quick = prove_clearance(model, np.array([0.0, h]), coefficients, 0.0, give_up=True)
    assert not quick.ok and quick.samples <= proof.samples
    assert quick.lower_bound <= proof.lower_bound + 1e-12


def test_a_proof_past_its_deadline_stops_with_solver_timeout() -> None:
    import time

    from solvers.errors import SolverTimeout

    need_data()
    world, start, goal = problem("table_pick", 1)
    arm = arm_preset("panda")
    model = CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world)))
    coefficients = np.zeros((1, 7, 2))
    coefficients[0, :, 0] = start
    coefficients[0, :, 1] = goal - start
    breakpoints = np.array([0.0, 1.0])
    with pytest.raises(SolverTimeout, match="clearance proof did not finish"):
        prove_clearance(model, breakpoints, coefficients, 0.0, deadline=time.perf_counter())
    # with time left the same proof finishes (the straight line is clear here)
    assert prove_clearance(
        model, breakpoints, coefficients, 0.0, deadline=time.perf_counter() + 60.0
    ).ok
    # the planner hands its budget to the proof: the straight line is proven clear
    # piece by piece (no deadline inside), then the timed motion's proof runs out
    lim = arm.robot.limits
    limits: dict[str, np.ndarray | None] = {
        "velocity": lim.velocity,
        "acceleration": lim.acceleration,
    }
    with pytest.raises(SolverTimeout, match="clearance proof did not finish"):
        plan_arm(model, start, goal, limits, margin=0.0, time_budget=1e-6)


@pytest.mark.parametrize(
    ("margin", "bound", "ok"), [(0.02, 0.0123, False), (0.02, 0.02, True), (2.5, 2.75, True)]
)
def test_the_clearance_lines_carry_tolerance_scale_and_error(
    margin: float, bound: float, ok: bool
) -> None:
    from solvers.arm import ClearanceProof
    from solvers.arm._fcl import FCL_TOLERANCE

    proof = ClearanceProof(bound, 0.004, 1.5, 10, margin, None, bound + 0.01)
    env, own = proof.checks("link 'a' and object 'b' at 0.03 m")
    assert (env.kind, env.quantity, own.kind, own.quantity) == (
        "clearance",
        "min_distance",
        "clearance",
        "self_distance",
    )
    # obstacles against the margin: exact comparison of the proven bound (tolerance 0)
    assert (env.expected, env.actual, env.ok, env.t) == (margin, bound, ok, 1.5)
    assert env.residual == max(margin - bound, 0.0)
    assert env.tolerance == 0.0 and env.ok == (env.residual <= env.tolerance)
    assert env.scale == max(1.0, margin)
    assert env.error == FCL_TOLERANCE
    assert "link 'a' and object 'b'" in (env.note or "")
    # links against zero
    assert (own.expected, own.actual, own.residual, own.ok) == (0.0, 0.004, 0.0, True)
    assert (own.tolerance, own.scale, own.error) == (0.0, 1.0, FCL_TOLERANCE)
    touching = ClearanceProof(bound, -1e-7, 1.5, 10, margin, None, bound).checks("x")[1]
    assert not touching.ok and touching.residual == 1e-7
