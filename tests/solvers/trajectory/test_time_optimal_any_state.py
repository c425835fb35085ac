"""time_optimal from any state to any state, with Ruckig as the oracle.

Random start states (velocity and acceleration up to 1.5 times the limits, so
many start outside them and are braked first) and goal states within the
limits, one to three joints, jerk-limited. On every case Ruckig solves:

- sync = none: every joint's minimum duration equals Ruckig's
  ``independent_min_durations`` to 1e-6 relative;
- sync = time (and phase, which falls back to time for random states): the
  duration equals Ruckig's to 1e-6 relative on every case, including those
  where the slowest joint's minimum falls in another joint's blocked interval
  of durations (then both answer the interval's end);
- the certificate holds (limits exact from the polynomial, boundary states,
  continuity up to the acceleration) and the final state matches to 1e-9.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory

rk = pytest.importorskip("ruckig")

SYNC = {"none": rk.Synchronization.No, "time": rk.Synchronization.Time}


def _ruckig(case: dict, sync: str):
    dof = len(case["p0"])
    inp = rk.InputParameter(dof)
    inp.current_position, inp.target_position = case["p0"], case["pf"]
    inp.current_velocity, inp.target_velocity = case["v0"], case["vf"]
    inp.current_acceleration, inp.target_acceleration = case["a0"], case["af"]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = case["v"], case["a"], case["j"]
    inp.synchronization = SYNC.get(sync, rk.Synchronization.Phase)
    trajectory = rk.Trajectory(dof)
    try:
        result = rk.Ruckig(dof).calculate(inp, trajectory)
    except (RuntimeError, rk.RuckigError):
        return None
    return trajectory if result in (rk.Result.Working, rk.Result.Finished) else None


def _spec(case: dict, sync: str) -> TrajectorySpec:
    return TrajectorySpec(
        method="time_optimal",
        waypoints=np.array([case["p0"], case["pf"]]),
        velocities=np.array([case["v0"], case["vf"]]),
        accelerations=np.array([case["a0"], case["af"]]),
        max_velocity=np.array(case["v"]),
        max_acceleration=np.array(case["a"]),
        max_jerk=np.array(case["j"]),
        sync=sync,
    )


def _check_answer(case: dict, spec: TrajectorySpec, theirs=None):
    """Plan, certify, check the final state; None for the two documented refusals.

    No motion at all (start equals goal: Ruckig's duration is 0 too), and
    sync = none where an early joint, continuing at its goal acceleration,
    would leave the velocity limit before the last joint arrives.
    """
    try:
        result = plan_trajectory(spec)
    except InvalidInput as error:
        assert "no motion" in str(error)
        assert theirs is None or theirs.duration < 1e-6
        return None
    except Infeasible as error:
        if spec.sync != "none" or error.loc != ("sync",):
            raise
        return None
    certified = certify_motion(result, strict=False)
    assert certified.certificate.ok, certified.certificate.failures()[:3]
    traj = result.trajectory
    end = [traj.end_time]
    for d, name in enumerate(("pf", "vf", "af")):
        reached = traj.evaluate(end, d)[0]
        if spec.sync == "none":  # early joints continue: check each at its own arrival
            arrival = np.asarray(result.extras["minimum_durations"]) + traj.start_time
            reached = np.array([traj.evaluate([t], d)[0][q] for q, t in enumerate(arrival)])
        scale = np.maximum(1.0, np.abs(case[name]))
        assert np.all(np.abs(reached - case[name]) <= 1e-9 * scale), (name, reached, case[name])
    return result


# below 1e-3 of the limits a value is 0: the certificate's absolute tolerance (1e-9) cannot
# tell a 1e-10 velocity from none, so it could not arbitrate such a case
unit = st.floats(-1.0, 1.0).map(lambda x: x if abs(x) >= 1e-3 else 0.0)


@st.composite
def cases(draw, dof: int | None = None, outside: float = 1.5) -> dict:
    n = dof if dof is not None else draw(st.integers(1, 3))

    def vec(strategy):
        return [draw(strategy) for _ in range(n)]

    v, a, j = vec(st.floats(0.3, 3.0)), vec(st.floats(0.3, 3.0)), vec(st.floats(0.3, 6.0))
    zero_or = st.one_of(st.just(0.0), unit)
    return {
        "p0": [3.0 * x for x in vec(unit)],
        "pf": [3.0 * x for x in vec(unit)],
        "v0": [outside * x * lim for x, lim in zip(vec(unit), v, strict=True)],
        "a0": [outside * x * lim for x, lim in zip(vec(zero_or), a, strict=True)],
        "vf": [x * lim for x, lim in zip(vec(unit), v, strict=True)],
        "af": [0.5 * x * lim for x, lim in zip(vec(zero_or), a, strict=True)],
        "v": v,
        "a": a,
        "j": j,
    }


def _reachable(case: dict) -> bool:
    """Goal velocity not beyond the limit once the goal acceleration's last arc is undone."""
    return all(
        abs(vf - af * abs(af) / (2.0 * j)) <= v
        for vf, af, v, j in zip(case["vf"], case["af"], case["v"], case["j"], strict=True)
    )


@settings(max_examples=60, deadline=None)
@given(case=cases())
def test_any_state_minimum_durations_equal_ruckig(case: dict) -> None:
    theirs = _ruckig(case, "none")
    if theirs is None or not _reachable(case):
        return
    result = _check_answer(case, _spec(case, "none"), theirs)
    if result is None:
        return
    ours = np.asarray(result.extras["minimum_durations"])
    expected = np.asarray(theirs.independent_min_durations)
    assert ours == pytest.approx(expected, rel=1e-6, abs=1e-7)


@settings(max_examples=40, deadline=None)
@given(case=cases())
def test_any_state_time_sync_equals_ruckig(case: dict) -> None:
    theirs = _ruckig(case, "time")
    if theirs is None or not _reachable(case):
        return
    result = _check_answer(case, _spec(case, "time"), theirs)
    if result is None:
        return
    assert not any("blocked duration" in note for note in result.notes), result.notes
    assert result.trajectory.duration == pytest.approx(theirs.duration, rel=1e-6)


def _six_joint_cases(count: int, seed: int) -> list[dict]:
    """Seeded six-joint states: starts up to 1.5 times the limits, reachable goals."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        v, a, j = rng.uniform(0.5, 3.0, 6), rng.uniform(0.5, 5.0, 6), rng.uniform(2.0, 20.0, 6)
        vf, af = rng.uniform(-1.0, 1.0, 6) * v, rng.uniform(-0.5, 0.5, 6) * a
        af = np.where(np.abs(vf - af * np.abs(af) / (2.0 * j)) <= v, af, 0.0)
        out.append(
            {
                "p0": rng.uniform(-3.0, 3.0, 6).tolist(),
                "pf": rng.uniform(-3.0, 3.0, 6).tolist(),
                "v0": (rng.uniform(-1.5, 1.5, 6) * v).tolist(),
                "a0": (rng.uniform(-1.5, 1.5, 6) * a).tolist(),
                "vf": vf.tolist(),
                "af": af.tolist(),
                "v": v.tolist(),
                "a": a.tolist(),
                "j": j.tolist(),
            }
        )
    return out


@pytest.mark.parametrize("sync", ["time", "phase"])
def test_six_joint_sync_equals_ruckig_on_every_seeded_case(sync: str) -> None:
    blocked = 0  # cases where the common duration is a blocked interval's end
    for case in _six_joint_cases(120, seed=7):
        theirs = _ruckig(case, sync)
        assert theirs is not None  # goals reachable, limits positive: Ruckig solves them all
        result = _check_answer(case, _spec(case, sync), theirs)
        assert result is not None
        assert not any("blocked duration" in note for note in result.notes), result.notes
        assert result.trajectory.duration == pytest.approx(theirs.duration, rel=1e-6)
        blocked += any("blocked interval" in note for note in result.notes)
    assert blocked > 0  # the suite reaches the case the blocked intervals are for


@settings(max_examples=30, deadline=None)
@given(
    dof=st.integers(2, 3),
    data=st.data(),
    s=st.lists(unit, min_size=5, max_size=5),
)
def test_phase_sync_moves_on_one_line_in_ruckig_time(dof: int, data, s: list[float]) -> None:
    case = data.draw(cases(dof=dof, outside=1.0))
    u = np.array(data.draw(st.lists(unit, min_size=dof, max_size=dof)))
    if np.linalg.norm(u) < 0.1:
        return
    u /= np.linalg.norm(u)
    p0 = np.array(case["p0"])
    small = 0.3 * min(min(case["v"]), min(case["a"]))  # keep every joint's states in its limits
    case.update(
        pf=(p0 + 3.0 * s[0] * u).tolist(),
        v0=(small * s[1] * u).tolist(),
        vf=(small * s[2] * u).tolist(),
        a0=(small * s[3] * u).tolist(),
        af=(0.5 * small * s[4] * u).tolist(),
    )
    theirs = _ruckig(case, "phase")
    try:
        result = _check_answer(case, _spec(case, "phase"), theirs)
    except Infeasible:
        assert theirs is None
        return
    if result is None:
        return
    assert not any("fell back" in note for note in result.notes), result.notes
    traj = result.trajectory
    t = np.linspace(traj.start_time, traj.end_time, 101)
    offsets = traj.evaluate(t) - p0
    along = offsets @ u
    assert np.allclose(offsets, np.outer(along, u), atol=1e-9)  # on the line
    if theirs is not None and _on_line(theirs, p0, u):
        assert traj.duration == pytest.approx(theirs.duration, rel=1e-6)
    elif theirs is not None:  # Ruckig fell back to time sync (off the line): it can be faster
        assert traj.duration >= theirs.duration * (1.0 - 1e-6)


def _on_line(trajectory, p0: np.ndarray, u: np.ndarray) -> bool:
    """Whether Ruckig's answer stays on the line (its phase sync falls back silently)."""
    for t in np.linspace(0.0, trajectory.duration, 51):
        offset = np.asarray(trajectory.at_time(t)[0]) - p0
        if np.linalg.norm(offset - (offset @ u) * u) > 1e-6:
            return False
    return True


def test_phase_sync_falls_back_to_time_when_states_are_not_parallel() -> None:
    case = {
        "p0": [0.0, 0.0],
        "pf": [1.0, 2.0],
        "v0": [0.5, 0.0],
        "a0": [0.0, 0.0],
        "vf": [0.0, 0.0],
        "af": [0.0, 0.0],
        "v": [1.0, 1.0],
        "a": [1.0, 1.0],
        "j": [2.0, 2.0],
    }
    result = _check_answer(case, _spec(case, "phase"))
    assert any("velocities[0] is not parallel" in note for note in result.notes)
    theirs = _ruckig(case, "time")
    assert result.trajectory.duration == pytest.approx(theirs.duration, rel=1e-6)


def test_start_outside_the_limits_is_braked_like_ruckig() -> None:
    case = {
        "p0": [0.0],
        "pf": [1.0],
        "v0": [2.0],  # twice the velocity limit, accelerating further
        "a0": [1.5],
        "vf": [0.0],
        "af": [0.0],
        "v": [1.0],
        "a": [1.0],
        "j": [2.0],
    }
    result = _check_answer(case, _spec(case, "time"))
    assert result.trajectory.duration == pytest.approx(_ruckig(case, "time").duration, rel=1e-6)
    assert any("braked back within them" in note for note in result.notes)


def test_unreachable_goal_acceleration_names_the_field() -> None:
    case = {
        "p0": [0.0],
        "pf": [1.0],
        "v0": [0.0],
        "a0": [0.0],
        "vf": [0.9],
        "af": [-1.0],  # the velocity before the last arc would be 0.9 + 1 / 2 = 1.4 > 1
        "v": [1.0],
        "a": [1.0],
        "j": [1.0],
    }
    with pytest.raises(Infeasible) as raised:
        plan_trajectory(_spec(case, "time"))
    assert raised.value.loc == ("accelerations", 1, 0)


def test_a_blocked_joint_that_is_not_the_slowest_moves_everyone_to_a_common_duration() -> None:
    # joint 0 (own minimum 0.33 s) cannot take joint 1's 3.94 s exactly in our family
    case = {
        "p0": [-0.046616599264404535, 0.1402160206224825],
        "pf": [-0.4378640626069963, 0.7235664505557129],
        "v0": [-1.1488053585616118, 0.08039681378609208],
        "a0": [-0.050245912518279374, -1.7245058344192936],
        "vf": [-1.1896080033126208, -0.14994225133826347],
        "af": [-0.10937731242211689, -0.14382829383240345],
        "v": [2.38961957532551, 2.4398036672007026],
        "a": [1.2294155769898614, 1.7471604900929836],
        "j": [5.100269144672436, 3.1457839949908353],
    }
    result = _check_answer(case, _spec(case, "time"))
    theirs = _ruckig(case, "time")
    assert result.trajectory.duration == pytest.approx(theirs.duration, rel=1e-6)


def test_the_slowest_minimum_inside_a_blocked_interval_moves_all_to_its_end() -> None:
    # joint 0 (own minimum 0.77 s) can take [0.77, 0.853] and [12.23, inf) s but not
    # joint 3's minimum 7.32 s: Ruckig's synchronization answers 12.23 s, the interval's end
    case = {
        "p0": [1.9622569092083157, -0.2914723648490436],
        "pf": [0.11479942590113179, 1.2225855314510534],
        "v0": [-2.2552546922448755, -1.0550394002234278],
        "a0": [-0.13110800706116243, -2.039255919132983],
        "vf": [-2.3006384355473926, -0.5664693356463212],
        "af": [0.251301310640812, 0.5044875955787838],
        "v": [2.510471768798986, 1.144333408429447],
        "a": [0.7085304210577229, 2.4065611752169387],
        "j": [10.302523233581471, 2.7362995551925686],
    }
    result = _check_answer(case, _spec(case, "time"))
    assert result.trajectory.duration == pytest.approx(12.230061340421004, rel=1e-9)
    assert result.trajectory.duration == pytest.approx(_ruckig(case, "time").duration, rel=1e-9)
    assert any("blocked interval" in note for note in result.notes), result.notes


def test_a_goal_at_the_exact_braking_distance_waits_there() -> None:
    # joint 0 cruising at its limit brakes to rest exactly at its goal in 0.9 s; joint 1
    # needs 2.55 s: joint 0 stands still at the goal for the rest (the vc = 0 member)
    case = {
        "p0": [0.55, -0.30534062],
        "pf": [1.0, 1.0],
        "v0": [1.0, -0.43257639],
        "a0": [0.0, 0.0],
        "vf": [0.0, 0.0],
        "af": [0.0, 0.0],
        "v": [1.0, 1.0],
        "a": [2.0, 2.0],
        "j": [5.0, 5.0],
    }
    result = _check_answer(case, _spec(case, "time"))
    assert result.trajectory.duration == pytest.approx(_ruckig(case, "time").duration, rel=1e-9)


def test_retarget_of_the_example_to_a_goal_at_its_braking_distance() -> None:
    """RETARGET_ME retargeted at t = 1 to [1, 1]: was a 422 (no profile of that duration)."""
    from schemas.examples.retarget import RETARGET_ME
    from solvers.trajectory.retarget import retarget, state_at
    from solvers.trajectory.time_optimal import JointLimits, State

    limits = RETARGET_ME["limits"]
    spec = TrajectorySpec(
        method="time_optimal",
        waypoints=np.array(RETARGET_ME["waypoints"], dtype=float),
        max_velocity=np.array(limits["velocity"], dtype=float),
        max_acceleration=np.array(limits["acceleration"], dtype=float),
        max_jerk=np.array(limits["jerk"], dtype=float),
    )
    old = plan_trajectory(spec).trajectory
    joint_limits = JointLimits(spec.max_velocity, spec.max_acceleration, spec.max_jerk)
    new = retarget(old, 1.0, State.at_rest(np.array([1.0, 1.0])), joint_limits)
    assert certify_motion(new, strict=False).certificate.ok
    p, v, a = state_at(old, 1.0)
    case = {
        "p0": p.tolist(),
        "pf": [1.0, 1.0],
        "v0": v.tolist(),
        "a0": a.tolist(),
        "vf": [0.0, 0.0],
        "af": [0.0, 0.0],
        "v": limits["velocity"],
        "a": limits["acceleration"],
        "j": limits["jerk"],
    }
    theirs = _ruckig(case, "time")
    assert new.trajectory.end_time == pytest.approx(1.0 + theirs.duration, rel=1e-9)


HELD = [
    # joint 0 takes 4.5 s (the slowest joint's minimum) only with its acceleration held at a
    # free level below the limit (an arc up, an arc down to -0.494, the hold, an arc to 0:
    # Ruckig's profile too); with the cruise family alone it seemed blocked up to its next
    # extremal profile, 4.6297 s
    (
        {
            "p0": [0.0, 0.0, 0.0],
            "pf": [-3.0, 0.0, 0.0],
            "v0": [0.0, 0.0, 1.5],
            "a0": [0.0, 0.0, 0.0],
            "vf": [-1.5, 0.0, 0.0],
            "af": [0.0, 0.0, 0.0],
            "v": [2.0, 1.0, 1.0],
            "a": [1.0, 1.0, 1.0],
            "j": [0.5, 1.0, 2.0],
        },
        4.5,
    ),
    # joint 0 (braked to a = -amax) takes joint 1's 5.0415 s holding -amax, an arc, a hold at
    # 0.83, an arc: the free hold's family with its extreme clamped at the limit (else 5.3105)
    (
        {
            "p0": [0.0, 0.0],
            "pf": [0.0, 0.0],
            "v0": [0.0, 0.0],
            "a0": [-1.5, 0.0],
            "vf": [1.125, 1.5],
            "af": [-0.5, 0.0],
            "v": [3.0, 3.0],
            "a": [1.0, 2.0],
            "j": [1.25, 1.0],
        },
        5.041468820195036,
    ),
]


@pytest.mark.parametrize(("case", "duration"), HELD)
def test_a_duration_between_extremal_profiles_held_at_a_free_acceleration_equals_ruckig(
    case: dict, duration: float
) -> None:
    theirs = _ruckig(case, "time")
    assert theirs is not None and theirs.duration == pytest.approx(duration, rel=1e-9)
    result = _check_answer(case, _spec(case, "time"), theirs)
    assert result is not None
    assert not any("blocked" in note for note in result.notes), result.notes
    assert result.trajectory.duration == pytest.approx(theirs.duration, rel=1e-9)
