"""Cubic and quintic: the course's closed forms as oracles, and randomized properties."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory
from solvers.trajectory.polynomial import cubic, heuristic_velocities, quintic
from solvers.trajectory.sampling import sample

W = np.array([[15.0], [75.0]])
T = np.array([0.0, 3.0])


@pytest.mark.parametrize(
    ("v0", "vf", "expected"),
    [
        (0.0, 0.0, [15.0, 0.0, 20.0, -4.444444]),  # rest - rest
        (0.0, 10.0, [15.0, 0.0, 16.666667, -3.333333]),  # rest - moving
        (10.0, 10.0, [15.0, 10.0, 10.0, -2.222222]),  # moving - moving
        (10.0, 0.0, [15.0, 10.0, 13.333333, -3.333333]),  # moving - rest
    ],
)
def test_cubic_course_cases(v0: float, vf: float, expected: list[float]) -> None:
    result = cubic(W, T, np.array([[v0], [vf]]))
    assert np.allclose(result.trajectory.coefficients[0, 0], expected, atol=5e-7)
    assert certify_motion(result).certificate.ok


def test_cubic_closed_form_at_any_start_time() -> None:
    # Same motion shifted to t1 = 2, t2 = 5: local-time coefficients unchanged.
    result = cubic(W, T + 2.0, np.array([[0.0], [10.0]]))
    assert np.allclose(result.trajectory.coefficients[0, 0], [15, 0, 50 / 3, -10 / 3])
    assert result.trajectory.start_time == 2.0


def test_quintic_course_rest_to_rest() -> None:
    result = quintic(W, T)
    expected = [15.0, 0.0, 0.0, 22.222222, -11.111111, 1.481481]
    assert np.allclose(result.trajectory.coefficients[0, 0], expected, atol=5e-7)


def _quintic_closed_form(q0, qf, v0, vf, a0, af, tf):  # type: ignore[no-untyped-def]
    """Craig's quintic coefficients (an independent oracle)."""
    dq = qf - q0
    return [
        q0,
        v0,
        a0 / 2,
        (20 * dq - (8 * vf + 12 * v0) * tf - (3 * a0 - af) * tf**2) / (2 * tf**3),
        (-30 * dq + (14 * vf + 16 * v0) * tf + (3 * a0 - 2 * af) * tf**2) / (2 * tf**4),
        (12 * dq - 6 * (vf + v0) * tf + (af - a0) * tf**2) / (2 * tf**5),
    ]


finite = st.floats(-5, 5, allow_nan=False)


@given(finite, finite, finite, finite, finite, finite, st.floats(0.2, 10))
def test_quintic_general_matches_closed_form(q0, qf, v0, vf, a0, af, tf) -> None:  # type: ignore[no-untyped-def]
    result = quintic(
        np.array([[q0], [qf]]), np.array([0.0, tf]), np.array([[v0], [vf]]), np.array([[a0], [af]])
    )
    expected = _quintic_closed_form(q0, qf, v0, vf, a0, af, tf)
    assert np.allclose(result.trajectory.coefficients[0, 0], expected, rtol=1e-8, atol=1e-8)
    assert certify_motion(result).certificate.ok


def test_heuristic_rule() -> None:
    q = np.array([[0.0], [1.0], [3.0], [2.0], [2.0]])
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    v = heuristic_velocities(q, t, np.zeros(1), np.zeros(1))
    # slopes 1, 2, -1, 0: mean where the sign is kept, 0 at a sign change or a flat piece
    assert np.allclose(v[:, 0], [0.0, 1.5, 0.0, 0.0, 0.0])


def test_c2_cubic_spline_matches_scipy() -> None:
    from scipy.interpolate import CubicSpline

    q = np.array([[0.0], [0.5], [1.2], [1.0], [-0.3]])
    t = np.array([0.0, 1.0, 2.5, 3.5, 5.0])
    result = cubic(q, t, None, "continuous_acceleration")
    ref = CubicSpline(t, q[:, 0], bc_type="clamped")
    s = np.linspace(0, 5, 501)
    assert np.allclose(result.trajectory.evaluate(s)[:, 0], ref(s), atol=1e-12)


@st.composite
def via_problems(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    n = draw(st.integers(2, 7))
    dof = draw(st.integers(1, 4))
    q = np.array(
        draw(st.lists(st.lists(finite, min_size=dof, max_size=dof), min_size=n, max_size=n))
    )
    steps = np.array(draw(st.lists(st.floats(0.05, 5.0), min_size=n - 1, max_size=n - 1)))
    t0 = draw(st.floats(-10, 10))
    return q, np.concatenate([[t0], t0 + np.cumsum(steps)])


@given(
    via_problems(),
    st.sampled_from(["heuristic", "continuous_acceleration", "given"]),
    st.sampled_from(["cubic", "quintic"]),
    st.floats(1.0, 50.0),
)
def test_every_promise_holds(problem, mode, method, rate) -> None:  # type: ignore[no-untyped-def]
    q, t = problem
    velocities = None
    if mode == "given":
        velocities = np.sin(q)  # any values
    spec = TrajectorySpec(
        method=method, waypoints=q, times=t, velocities=velocities, via_velocities=mode
    )
    certified = certify_motion(plan_trajectory(spec))
    cert = certified.certificate
    assert cert.ok
    traj = certified.motion.trajectory
    kinds = {c.kind for c in cert.checks}
    assert "boundary" in kinds
    if q.shape[0] > 2:
        assert {"via", "continuity"} <= kinds
    promised = 2 if mode != "continuous_acceleration" else 4
    if method == "cubic":
        promised = 2 if mode == "continuous_acceleration" else 1
    orders = {Promised for Promised in (c.quantity for c in cert.checks if c.kind == "continuity")}
    assert len(orders) == (promised + 1 if q.shape[0] > 2 else 0)
    # Samples equal the polynomial and end exactly at t_M.
    samples = sample(traj, rate, 200_000)
    assert samples.t[0] == t[0] and samples.t[-1] == t[-1]
    assert np.all(np.diff(samples.t) > 0)
    assert np.allclose(samples.position[-1], q[-1], atol=1e-9 * (1 + np.abs(q[-1])))
    for arr in (samples.position, samples.velocity, samples.acceleration):
        assert np.all(np.isfinite(arr))


def test_given_needs_every_via_velocity() -> None:
    q = np.array([[0.0], [1.0], [0.0]])
    v = np.array([[0.0], [np.nan], [0.0]])
    with pytest.raises(InvalidInput, match=r"velocities\[1\]\[0\] is null"):
        cubic(q, np.array([0.0, 1.0, 2.0]), v, "given")


def test_limits_broken_by_fixed_times_are_infeasible() -> None:
    spec = TrajectorySpec(method="cubic", waypoints=W, times=T, max_velocity=np.array([20.0]))
    with pytest.raises(Infeasible) as err:
        plan_trajectory(spec)
    # Peak velocity of the rest-rest cubic is 1.5 * 60 / 3 = 30: stretch 1.5 -> 4.5 s.
    assert err.value.extras["minimum_duration"] == pytest.approx(4.5)
    assert err.value.loc == ("limits", "velocity", 0)
    ok = TrajectorySpec(
        method="cubic", waypoints=W, times=np.array([0.0, 4.5]), max_velocity=np.array([20.0])
    )
    cert = certify_motion(plan_trajectory(ok)).certificate
    assert cert.ok and any(c.kind == "limit" for c in cert.checks)


def test_jerk_limit_on_a_c1_cubic_is_refused_not_certified() -> None:
    q = np.array([[0.0], [1.0], [3.0]])
    t = np.array([0.0, 1.0, 2.0])
    spec = TrajectorySpec(method="cubic", waypoints=q, times=t, max_jerk=np.array([100.0]))
    with pytest.raises(Infeasible, match="acceleration of joint 0 jumps"):
        plan_trajectory(spec)
    # and the certificate on its own never calls that limit held
    from solvers.certificate import Promises, certify

    traj = cubic(q, t).trajectory
    cert = certify(traj.breakpoints, traj.coefficients, Promises(limits={3: np.array([100.0])}))
    assert not cert.ok
    # a C2 spline has bounded jerk: the same limit is checked and holds
    spline = TrajectorySpec(
        method="cubic",
        waypoints=q,
        times=t,
        max_jerk=np.array([100.0]),
        via_velocities="continuous_acceleration",
    )
    assert certify_motion(plan_trajectory(spline)).certificate.ok


def test_quintic_with_segment_times_over_seven_decades_is_refused_honestly() -> None:
    # segments of 0.23 s, 6 230 s and 0.0016 s in one square system: the middle piece's
    # terms reach 8.6e7 m for waypoints within 120 m, and its position jumps by 0.013 m at
    # a knot (exactly; far above the 1e-8 rounding of those terms). The term-scaled
    # tolerance (0.086 m) used to accept that; it is more than 1e-6 of the request's own
    # position scale, so the check is held to 1.2e-4 m and fails as ill-conditioned.
    from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory

    spec = TrajectorySpec(
        method="quintic",
        waypoints=np.array([[1.02678738], [46.48911127], [82.70612802], [119.65206475]]),
        times=np.array([0.0, 2.25164732e-01, 6.22994593e03, 6.22994757e03]),
    )
    certificate = certify_motion(plan_trajectory(spec), strict=False).certificate
    failures = certificate.failures()
    assert failures and all("ill-conditioned" in str(c.note) for c in failures)
    for check in certificate.checks:
        assert check.ok == (check.residual <= check.tolerance)
        if check.kind == "continuity" and check.quantity == "position":
            assert check.tolerance <= 1e-6 * 119.65206475 * (1 + 1e-12)
