"""time_optimal between two states: Ruckig's published cases, Ruckig as oracle, properties."""

from __future__ import annotations

import importlib.util
import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.budget import Budget
from solvers.errors import Infeasible, InvalidInput, SolverTimeout
from solvers.trajectory import TrajectorySpec, plan_trajectory
from solvers.trajectory._profiles import Limits1D, fixed_time_profile, minimum_time_profile
from solvers.trajectory.time_optimal import JointLimits, State, _Move
from tests.solvers.trajectory._limits_checks import check_limits


def _spec(start, goal, v=None, a=None, j=None, velocities=None, **kw) -> TrajectorySpec:
    dof = len(start)
    return TrajectorySpec(
        method="time_optimal",
        waypoints=np.array([start, goal], dtype=float),
        velocities=None if velocities is None else np.array(velocities, dtype=float),
        max_velocity=np.full(dof, 1.0) if v is None else np.asarray(v, dtype=float),
        max_acceleration=np.full(dof, 1.0) if a is None else np.asarray(a, dtype=float),
        max_jerk=None if j is None else np.asarray(j, dtype=float),
        **kw,
    )


def test_ruckig_published_one_joint_rest_to_rest() -> None:
    result = plan_trajectory(_spec([0.0], [1.0], j=[1.0]))
    assert result.trajectory.duration == pytest.approx(3.1748021039, abs=1e-9)
    check_limits(result, {1: np.ones(1), 2: np.ones(1), 3: np.ones(1)})


def test_ruckig_published_three_joints_goal_velocity() -> None:
    spec = _spec(
        [0.0, -2.0, 0.0],
        [1.0, -3.0, 2.0],
        j=[1.0, 1.0, 1.0],
        velocities=[[0.0, 0.0, 0.0], [0.0, 0.3, 0.0]],
    )
    result = plan_trajectory(spec)
    assert result.trajectory.duration == pytest.approx(4.0, abs=1e-9)
    end = result.trajectory.evaluate([4.0], 1)[0]
    np.testing.assert_allclose(end, [0.0, 0.3, 0.0], atol=1e-9)
    np.testing.assert_allclose(result.trajectory.evaluate([4.0])[0], [1.0, -3.0, 2.0], atol=1e-9)
    check_limits(result, {d: np.ones(3) for d in (1, 2, 3)})


def test_acceleration_limited_closed_forms() -> None:
    # triangle: 2 sqrt(D / a); trapezoid: D / v + v / a
    tri = minimum_time_profile(Limits1D(10.0, 2.0), 0.0, 2.0)
    assert tri.duration == pytest.approx(2.0 * math.sqrt(1.0), rel=1e-14)
    trap = minimum_time_profile(Limits1D(1.0, 2.0), 0.0, 5.0)
    assert trap.duration == pytest.approx(5.0 + 0.5, rel=1e-14)


def test_sync_time_resolves_each_joint_instead_of_slowing_it() -> None:
    result = plan_trajectory(_spec([0.0, 0.0], [4.0, 1.0], v=[1.0, 1.0], a=[1.0, 1.0]))
    traj = result.trajectory
    assert traj.duration == pytest.approx(5.0, rel=1e-12)
    peaks, _ = traj.max_abs(2)
    # joint 1 keeps ramping at its full acceleration (a uniform slow-down would
    # scale it by (2 / 5)^2) and arrives together with joint 0
    assert peaks[1] == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(traj.evaluate([5.0])[0], [4.0, 1.0], atol=1e-12)
    check_limits(result, {1: np.ones(2), 2: np.ones(2)})


def test_sync_none_pads_with_a_hold() -> None:
    result = plan_trajectory(
        _spec([0.0, 0.0], [4.0, 1.0], v=[1.0, 1.0], a=[1.0, 1.0], j=[2.0, 2.0], sync="none")
    )
    traj = result.trajectory
    own = minimum_time_profile(Limits1D(1.0, 1.0, 2.0), 0.0, 1.0).duration
    assert own < traj.duration
    held = traj.evaluate(np.linspace(own, traj.duration, 7))
    np.testing.assert_allclose(held[:, 1], 1.0, atol=1e-12)
    check_limits(result, {1: np.ones(2), 2: np.ones(2), 3: np.full(2, 2.0)})


def test_blocked_synchronization_moves_to_the_next_common_duration() -> None:
    # joint 1 (moving start and goal) cannot take any duration in [2.16, 6.70) s
    start, goal = [0.0, 0.9168169047908936], [1.160279139202693, -1.9271385436617872]
    velocities = [[0.0, -1.5123351389245114], [0.0, -2.443880628511562]]
    v, a = [1.0, 2.9966269908789243], [1.0, 0.9476526996694408]
    result = plan_trajectory(_spec(start, goal, v, a, velocities=velocities))
    traj = result.trajectory
    assert any("blocked interval" in note for note in result.notes), result.notes
    assert traj.duration > 6.7
    np.testing.assert_allclose(traj.evaluate([traj.end_time])[0], goal, atol=1e-8)
    np.testing.assert_allclose(traj.evaluate([traj.end_time], 1)[0], velocities[1], atol=1e-8)
    check_limits(result, {1: np.array(v), 2: np.array(a)})
    if importlib.util.find_spec("ruckig") is not None:
        theirs = _ruckig_duration(start, goal, velocities[0], velocities[1], v, a, None)
        assert traj.duration == pytest.approx(theirs, rel=1e-9)


def test_given_duration_too_short_names_joint_and_minimum() -> None:
    spec = _spec([0.0, 0.0], [0.5, 1.0], j=[1.0, 1.0], durations=np.array([2.0]))
    with pytest.raises(Infeasible) as err:
        plan_trajectory(spec)
    assert err.value.extras["joint"] == 1
    assert err.value.extras["minimum_duration"] == pytest.approx(3.1748021039, abs=1e-9)
    assert "joint 1" in err.value.detail


def test_given_duration_long_enough_is_met_exactly() -> None:
    spec = _spec([0.0, 0.0], [0.5, 1.0], j=[1.0, 1.0], times=np.array([1.0, 6.0]))
    result = plan_trajectory(spec)
    assert result.trajectory.start_time == 1.0
    assert result.trajectory.end_time == pytest.approx(6.0, rel=1e-14)
    check_limits(result, {d: np.ones(2) for d in (1, 2, 3)})


def test_unreachable_goal_velocity_is_refused() -> None:
    spec = _spec([0.0, 0.0], [1.0, 1.0], velocities=[[0.0, 0.0], [0.0, 1.5]])
    with pytest.raises(Infeasible) as err:
        plan_trajectory(spec)
    assert err.value.loc == ("velocities", 1, 1)
    assert "joint 1" in err.value.detail and "1.5" in err.value.detail


def test_missing_limits_are_refused() -> None:
    spec = TrajectorySpec(method="time_optimal", waypoints=np.array([[0.0], [1.0]]))
    with pytest.raises(InvalidInput, match=r"limits\.velocity"):
        plan_trajectory(spec)


finite = st.floats(-5.0, 5.0, allow_nan=False)
positive = st.floats(0.2, 5.0, allow_nan=False)


@st.composite
def two_state_cases(draw: st.DrawFn) -> dict[str, object]:
    dof = draw(st.integers(1, 4))
    v = np.array([draw(positive) for _ in range(dof)])
    a = np.array([draw(positive) for _ in range(dof)])
    jerk = draw(st.booleans())
    j = np.array([draw(positive) for _ in range(dof)]) if jerk else None
    start = [draw(finite) for _ in range(dof)]
    goal = [draw(finite) for _ in range(dof)]
    moving = draw(st.booleans())
    fractions = [[draw(st.floats(-0.95, 0.95)) for _ in range(dof)] for _ in range(2)]
    velocities = (np.array(fractions) * v) if moving else None
    sync = draw(st.sampled_from(["time", "none"]))
    return {"start": start, "goal": goal, "v": v, "a": a, "j": j, "vel": velocities, "sync": sync}


@given(two_state_cases())
def test_random_two_state_answers_hold_limits_and_end_states(case: dict) -> None:
    spec = _spec(case["start"], case["goal"], case["v"], case["a"], case["j"], case["vel"])
    spec = TrajectorySpec(**{**spec.__dict__, "sync": case["sync"]})
    vel = np.zeros((2, len(case["start"]))) if case["vel"] is None else case["vel"]
    jerk = case["j"] if case["j"] is not None else np.full(len(case["start"]), math.inf)
    own = [
        minimum_time_profile(Limits1D(v, a, j), p0, pf, v0, vf).duration
        for v, a, j, p0, pf, v0, vf in zip(
            case["v"], case["a"], jerk, case["start"], case["goal"], *vel, strict=True
        )
    ]
    if max(own) < 1e-9:
        with pytest.raises(InvalidInput, match="no motion"):
            plan_trajectory(spec)
        return
    try:
        result = plan_trajectory(spec)
    except Infeasible as err:  # a blocked synchronization duration: say so, never lie
        assert case["sync"] == "time" and "cannot arrive exactly" in err.detail
        return
    traj = result.trajectory
    dof = len(case["start"])
    velocities = np.zeros((2, dof)) if case["vel"] is None else case["vel"]
    minimum = result.extras["minimum_durations"]
    if any("blocked" in note for note in result.notes):
        assert traj.duration > max(minimum)
    else:
        assert traj.duration == pytest.approx(max(minimum), rel=1e-12)
    for j in range(dof):
        t_end = minimum[j] if case["sync"] == "none" else traj.end_time
        assert traj.evaluate([t_end])[0, j] == pytest.approx(case["goal"][j], abs=1e-8)
        assert traj.evaluate([t_end], 1)[0, j] == pytest.approx(velocities[1, j], abs=1e-8)
        assert traj.evaluate([0.0], 1)[0, j] == pytest.approx(velocities[0, j], abs=1e-12)
    limits = {1: case["v"], 2: case["a"]}
    if case["j"] is not None:
        limits[3] = case["j"]
    check_limits(result, limits)


@given(
    positive,
    positive,
    positive,
    finite,
    st.floats(1.0, 3.0),
)
def test_fixed_time_profile_meets_the_duration(v: float, a: float, j: float, d: float, k: float):
    limits = Limits1D(v, a, j)
    if abs(d) < 1e-6:
        return
    fastest = minimum_time_profile(limits, 0.0, d)
    profile = fixed_time_profile(limits, 0.0, d, fastest.duration * k)
    assert profile is not None
    assert profile.duration == pytest.approx(fastest.duration * k, rel=1e-12)
    breaks, coefficients = profile.pieces()
    h = breaks[-1] - breaks[-2]
    assert np.polyval(coefficients[-1][::-1], h) == pytest.approx(d, abs=1e-8)


def _ruckig_duration(start, goal, v0, vf, v, a, j) -> float:
    rk = pytest.importorskip("ruckig")
    dof = len(start)
    inp = rk.InputParameter(dof)
    inp.current_position, inp.target_position = list(start), list(goal)
    inp.current_velocity, inp.target_velocity = list(v0), list(vf)
    inp.current_acceleration = inp.target_acceleration = [0.0] * dof
    inp.max_velocity, inp.max_acceleration = list(v), list(a)
    inp.max_jerk = list(j) if j is not None else [math.inf] * dof
    otg = rk.Ruckig(dof)
    trajectory = rk.Trajectory(dof)
    otg.calculate(inp, trajectory)
    return float(trajectory.duration)


@pytest.mark.parametrize("jerk", [True, False])
def test_rest_to_rest_durations_equal_ruckig(jerk: bool) -> None:
    pytest.importorskip("ruckig")
    rng = np.random.default_rng(7)
    for _ in range(40):
        start, goal = rng.uniform(-3, 3, (2, 6))
        v, a, j = rng.uniform(0.3, 4.0, (3, 6))
        spec = _spec(start, goal, v, a, j if jerk else None)
        ours = plan_trajectory(spec).trajectory.duration
        theirs = _ruckig_duration(start, goal, [0] * 6, [0] * 6, v, a, j if jerk else None)
        assert ours == pytest.approx(theirs, rel=1e-6)


def test_moving_start_and_goal_minimum_times_equal_ruckig() -> None:
    pytest.importorskip("ruckig")
    rng = np.random.default_rng(11)
    for k in range(60):
        v, a, j = rng.uniform(0.3, 3.0, 3)
        jerk = j if k % 2 else None
        p0, pf = rng.uniform(-3, 3, 2)
        v0, vf = rng.uniform(-v, v, 2)
        ours = minimum_time_profile(
            Limits1D(v, a, jerk if jerk else math.inf), p0, pf, v0, vf
        ).duration
        theirs = _ruckig_duration([p0], [pf], [v0], [vf], [v], [a], None if jerk is None else [j])
        assert ours == pytest.approx(theirs, rel=1e-6)


# --- through waypoints: time-optimal path timing -----------------------------------------


def _path_spec(waypoints, v, a, **kw) -> TrajectorySpec:
    return TrajectorySpec(
        method="time_optimal",
        waypoints=np.asarray(waypoints, dtype=float),
        max_velocity=np.asarray(v, dtype=float),
        max_acceleration=np.asarray(a, dtype=float),
        **kw,
    )


def test_straight_path_matches_the_trapezoid_from_below_never_beats_it() -> None:
    direction = np.array([1.0, -2.0, 0.5])
    waypoints = np.outer([0.0, 0.3, 1.0, 1.7], direction)
    v, a = np.array([1.0, 1.5, 2.0]), np.array([2.0, 1.0, 3.0])
    result = plan_trajectory(_path_spec(waypoints, v, a))
    length = np.linalg.norm(direction) * 1.7
    unit = direction / np.linalg.norm(direction)
    speed = float(np.min(v / np.abs(unit)))
    accel = float(np.min(a / np.abs(unit)))
    optimum = minimum_time_profile(Limits1D(speed, accel), 0.0, length).duration
    assert optimum * (1 - 1e-9) <= result.trajectory.duration <= optimum * 1.005
    check_limits(result, {1: v, 2: a})


@st.composite
def path_cases(draw: st.DrawFn) -> dict:
    dof = draw(st.integers(1, 4))
    n = draw(st.integers(3, 5))
    waypoints = np.array([[draw(st.floats(-2, 2)) for _ in range(dof)] for _ in range(n)])
    v = np.array([draw(st.floats(0.5, 3)) for _ in range(dof)])
    a = np.array([draw(st.floats(0.5, 6)) for _ in range(dof)])
    return {"waypoints": waypoints, "v": v, "a": a}


@settings(max_examples=12)
@given(path_cases())
def test_random_paths_hold_limits_pass_waypoints_and_stop(case: dict) -> None:
    steps = np.linalg.norm(np.diff(case["waypoints"], axis=0), axis=1)
    if steps.min() < 1e-2:
        return
    result = plan_trajectory(_path_spec(case["waypoints"], case["v"], case["a"]))
    check_limits(result, {1: case["v"], 2: case["a"]})
    traj = result.trajectory
    via_times = [v.time for v in result.promises.vias[:: traj.dof]]
    times = [traj.start_time, *via_times, traj.end_time]
    np.testing.assert_allclose(traj.evaluate(times), case["waypoints"], atol=1e-8)
    np.testing.assert_allclose(traj.evaluate([traj.start_time, traj.end_time], 1), 0.0, atol=1e-8)


def test_path_with_jerk_limits_is_refused() -> None:
    spec = _path_spec([[0.0], [1.0], [0.0]], [1.0], [1.0], max_jerk=np.ones(1))
    with pytest.raises(InvalidInput, match="min_jerk"):
        plan_trajectory(spec)


def test_path_duration_within_one_percent_of_toppra_const_accel() -> None:
    ta = pytest.importorskip("toppra")
    from solvers.trajectory._path_timing import geometric_path

    ta.setup_logging("WARNING")
    rng = np.random.default_rng(3)
    for _ in range(5):
        waypoints = rng.uniform(-2, 2, (5, 6))
        ours = plan_trajectory(_path_spec(waypoints, np.full(6, 2.0), np.full(6, 4.0)))
        ss, _ = geometric_path(waypoints)
        path = ta.SplineInterpolator(ss, waypoints, bc_type="not-a-knot")
        constraints = [
            ta.constraint.JointVelocityConstraint(np.tile([-2.0, 2.0], (6, 1))),
            ta.constraint.JointAccelerationConstraint(np.tile([-4.0, 4.0], (6, 1))),
        ]
        instance = ta.algorithm.TOPPRA(
            constraints, path, solver_wrapper="seidel", parametrizer="ParametrizeConstAccel"
        )
        theirs = instance.compute_trajectory().duration
        assert ours.trajectory.duration <= theirs * 1.01
        check_limits(ours, {1: np.full(6, 2.0), 2: np.full(6, 4.0)})


def test_blocked_given_duration_names_the_joint_and_the_next_common_duration() -> None:
    start, goal = [0.0, 0.9168169047908936], [1.160279139202693, -1.9271385436617872]
    velocities = [[0.0, -1.5123351389245114], [0.0, -2.443880628511562]]
    v, a = [1.0, 2.9966269908789243], [1.0, 0.9476526996694408]
    spec = _spec(start, goal, v, a, velocities=velocities, durations=np.array([4.0]))
    with pytest.raises(Infeasible) as err:
        plan_trajectory(spec)
    assert err.value.extras["joint"] == 1 and "joint 1" in err.value.detail
    later = err.value.extras["next_common_duration"]
    assert later > 6.7
    ok = plan_trajectory(
        _spec(start, goal, v, a, velocities=velocities, durations=np.array([later]))
    )
    assert ok.trajectory.duration == pytest.approx(later, rel=1e-12)
    check_limits(ok, {1: np.array(v), 2: np.array(a)})


def test_path_with_a_given_duration_is_slowed_uniformly_or_refused() -> None:
    waypoints = [[0.0, 0.0], [1.0, 0.5], [1.5, -0.5], [2.0, 0.0]]
    v, a = [2.0, 2.0], [4.0, 4.0]
    fastest = plan_trajectory(_path_spec(waypoints, v, a)).trajectory
    total = fastest.duration * 1.5
    slowed = plan_trajectory(_path_spec(waypoints, v, a, times=np.array([1.0, 2, 3, 1 + total])))
    traj = slowed.trajectory
    assert traj.start_time == 1.0 and traj.end_time == pytest.approx(1.0 + total, rel=1e-14)
    peaks = traj.max_abs(2)[0]
    np.testing.assert_allclose(peaks, fastest.max_abs(2)[0] / 1.5**2, rtol=1e-9)
    check_limits(slowed, {1: np.array(v), 2: np.array(a)})
    with pytest.raises(Infeasible) as err:
        plan_trajectory(_path_spec(waypoints, v, a, durations=np.full(3, fastest.duration / 4)))
    assert err.value.extras["minimum_duration"] == pytest.approx(fastest.duration, rel=1e-12)
    assert f"joint {err.value.extras['joint']}" in err.value.detail


class _CountingBudget(Budget):
    """A budget spent after ``calls`` checks (a deterministic clock for the test)."""

    def __init__(self, calls: int) -> None:
        super().__init__(3600.0)
        self.calls = calls
        self.phases: list[str] = []

    def check(self, phase: str) -> None:
        self.phases.append(phase)
        if len(self.phases) > self.calls:
            self.deadline = self.started - 1.0  # spent from now on
        super().check(phase)


def test_time_budget_spent_stops_two_state_with_solver_timeout() -> None:
    spec = _spec([0.0, 0.0], [1.0, -2.0], j=[1.0, 1.0])
    assert plan_trajectory(spec).trajectory.duration > 0.0  # the same request within budget
    budget = Budget(0.0)
    with pytest.raises(SolverTimeout) as caught:
        plan_trajectory(replace(spec, budget=budget))
    assert caught.value.loc == ("time_budget",)
    assert "time_optimal" in str(caught.value)


def test_time_budget_checked_before_each_search_step() -> None:
    ones = np.ones(2)
    start = State(np.zeros(2), np.array([0.5, -0.2]), np.array([0.3, 0.0]))
    goal = State(np.array([1.0, 2.0]), np.zeros(2), np.zeros(2))
    limits = JointLimits(ones, ones, ones)
    budget = _CountingBudget(calls=0)
    move = _Move(limits, start, goal, budget)
    with pytest.raises(SolverTimeout):
        move.next_common_duration(10.0)
    assert budget.phases == ["time_optimal: the search for a common duration"]
    unbounded = _Move(limits, start, goal).next_common_duration(10.0)
    assert unbounded is not None and unbounded[0] >= 10.0


def test_time_budget_spent_stops_path_timing() -> None:
    spec = TrajectorySpec(
        method="time_optimal",
        waypoints=np.array([[0.0], [1.0], [0.5]]),
        max_velocity=np.ones(1),
        max_acceleration=np.ones(1),
        budget=Budget(0.0),
    )
    with pytest.raises(SolverTimeout):
        plan_trajectory(spec)


@pytest.mark.parametrize("distance", [2.9e-50, 1e-45, 1e-40])
def test_tiny_jerk_limited_move_keeps_its_jerk_phases(distance: float) -> None:
    # a ramp peak far below 1e-12 of amax was rounded to no ramp: one piece, jerk 3x its limit
    spec = _spec([0.0, 0.0], [1.0, distance], j=[1.0, 1.0], sync="none")
    result = plan_trajectory(spec)
    minimum = result.extras["minimum_durations"]
    assert minimum[1] == pytest.approx((32.0 * distance) ** (1.0 / 3.0), rel=1e-12)
    check_limits(result, {d: np.ones(2) for d in (1, 2, 3)})
