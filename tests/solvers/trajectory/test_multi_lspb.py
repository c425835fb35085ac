"""Multi-segment LSPB by Craig's formulas: course oracle, near/through via points, refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import Infeasible
from solvers.trajectory import TrajectorySpec, plan_trajectory
from solvers.trajectory.multi_lspb import craig_blends, multi_lspb
from tests.solvers.trajectory._motion_checks import check_motion, close, peak, value


def craig(q: list[float], td: list[float], a: list[float]) -> tuple[list[float], list[float]]:
    """Craig's formulas written out by hand (blend times, linear velocities), N >= 3."""
    n = len(q)
    a1 = math.copysign(a[0], q[1] - q[0])
    t1 = td[0] - math.sqrt(td[0] ** 2 - 2 * (q[1] - q[0]) / a1)
    an = math.copysign(a[-1], q[-2] - q[-1])
    tn = td[-1] - math.sqrt(td[-1] ** 2 + 2 * (q[-1] - q[-2]) / an)
    v = [(q[k + 1] - q[k]) / td[k] for k in range(n - 1)]
    v[0] = (q[1] - q[0]) / (td[0] - t1 / 2)
    v[-1] = (q[-1] - q[-2]) / (td[-1] - tn / 2)
    t = [t1] + [abs(v[k] - v[k - 1]) / a[k] for k in range(1, n - 1)] + [tn]
    return t, v


def test_course_three_points_5_15_40_deg() -> None:
    blends = craig_blends(np.array([5.0, 15.0, 40.0]), np.array([1.0, 1.0]), np.full(3, 80.0))
    assert blends.velocities == pytest.approx([10.717968, 31.010205], abs=1e-6)
    assert blends.blend_times == pytest.approx([0.133975, 0.253653, 0.387628], abs=1e-6)
    assert blends.linear_times == pytest.approx(
        [1 - 0.133975 - 0.253653 / 2, 1 - 0.387628 - 0.253653 / 2], abs=1e-6
    )
    result = multi_lspb(
        np.array([[5.0], [15.0], [40.0]]), np.array([0.0, 1.0, 2.0]), np.array([80.0])
    )
    check_motion(result, continuity=1)
    b = result.trajectory.breakpoints
    assert b == pytest.approx(
        [0.0, 0.133975, 1 - 0.253653 / 2, 1 + 0.253653 / 2, 2 - 0.387628, 2.0], abs=1e-6
    )
    assert value(result, 0.5, 0, 1) == pytest.approx(10.717968, abs=1e-6)
    assert value(result, 1.4, 0, 1) == pytest.approx(31.010205, abs=1e-6)
    # near the via: 15 + a t^2 / 8 at t = 1, not 15
    assert value(result, 1.0, 0) == pytest.approx(15.0 + 80.0 * 0.253653**2 / 8.0, abs=1e-5)
    assert peak(result, 0, 2) == pytest.approx(80.0)


def test_certificate_does_not_claim_the_via_it_misses() -> None:
    result = multi_lspb(
        np.array([[5.0], [15.0], [40.0]]), np.array([0.0, 1.0, 2.0]), np.array([80.0])
    )
    certificate = check_motion(result, continuity=1)
    assert not [c for c in certificate.checks if c.kind == "via"]
    near = [c for c in certificate.checks if c.kind == "boundary" and c.t == 1.0]
    assert len(near) == 1 and near[0].expected != 15.0 and near[0].ok
    assert "near via 1" in (near[0].note or "")


def test_pass_through_reaches_every_via() -> None:
    waypoints = np.array([[5.0, 0.0], [15.0, 1.0], [40.0, -1.0], [10.0, 0.0]])
    times = np.array([0.0, 1.0, 2.0, 3.0])
    result = multi_lspb(waypoints, times, np.array([400.0, 80.0]), pass_through=True)
    certificate = check_motion(result, continuity=1)
    vias = [c for c in certificate.checks if c.kind == "via"]
    assert len(vias) == 4 and all(c.ok for c in vias)
    for i, t in enumerate(times):
        for j in range(2):
            assert value(result, float(t), j) == pytest.approx(waypoints[i, j], abs=1e-9)


def test_short_first_segment_is_refused_with_a_fitting_minimum() -> None:
    q = np.array([[5.0], [15.0], [40.0]])
    times = np.array([0.0, 1.0, 2.0])
    with pytest.raises(Infeasible) as info:
        multi_lspb(q, times, np.array([[10.0], [80.0], [80.0]]))
    err = info.value
    assert err.extras["segment"] == 0
    assert err.loc == ("blend_acceleration", 0, 0)
    assert "segment 0" in err.detail
    minimum = np.array(err.extras["minimum_acceleration"])
    multi_lspb(q, times, minimum[:, None])  # fits
    with pytest.raises(Infeasible):
        multi_lspb(q, times, 0.999 * minimum[:, None])


def test_negative_linear_time_names_the_segment() -> None:
    q = np.array([[0.0], [10.0], [-10.0], [10.0], [0.0]])
    times = np.array([0.0, 1.0, 1.5, 2.0, 3.0])
    with pytest.raises(Infeasible) as info:
        multi_lspb(q, times, np.array([100.0]))
    err = info.value
    assert err.extras["condition"] == "linear time"
    assert err.loc == ("durations", err.extras["segment"])
    assert "segment" in err.detail and "joint 0" in err.detail
    k = int(err.extras["segment"])  # type: ignore[call-overload]
    longer = np.diff(times)
    longer[k] = float(err.extras["minimum_duration"]) * (1 + 1e-9)  # type: ignore[arg-type]
    multi_lspb(q, np.concatenate([[0.0], np.cumsum(longer)]), np.array([100.0]))  # fits


def test_refusal_names_times_when_the_request_gave_times() -> None:
    spec = TrajectorySpec(
        "multi_lspb",
        np.array([[0.0], [10.0], [-10.0], [10.0], [0.0]]),
        times=np.array([0.0, 1.0, 1.5, 2.0, 3.0]),
        blend_acceleration=np.array([100.0]),
    )
    with pytest.raises(Infeasible) as info:
        plan_trajectory(spec)
    assert info.value.loc == ("times", 2)
    assert "times[2] - times[1] = 2.11803 s" in info.value.detail


def test_line_over_the_velocity_limit_names_the_segment() -> None:
    spec = TrajectorySpec(
        "multi_lspb",
        np.array([[5.0], [15.0], [40.0]]),
        durations=np.array([1.0, 1.0]),
        blend_acceleration=np.array([80.0]),
        max_velocity=np.array([30.0]),
    )
    with pytest.raises(Infeasible) as info:
        plan_trajectory(spec)
    assert info.value.loc == ("limits", "velocity", 0)
    assert info.value.extras["segment"] == 1
    assert info.value.extras["peak"] == pytest.approx(31.010205, abs=1e-6)


def test_two_points_reduce_to_lspb() -> None:
    spec = TrajectorySpec(
        "multi_lspb",
        np.array([[15.0], [75.0]]),
        times=np.array([0.0, 3.0]),
        blend_acceleration=np.array([40.0]),
    )
    result = plan_trajectory(spec)
    assert result.trajectory.breakpoints[1] == pytest.approx(0.633975, abs=1e-6)
    with pytest.raises(Infeasible) as info:
        multi_lspb(spec.waypoints, np.array([0.0, 3.0]), np.array([[40.0], [20.0]]))
    assert info.value.loc == ("blend_acceleration", 1, 0)
    assert info.value.detail.startswith("blend_acceleration[1][0] = 20 is below the minimum")


@st.composite
def via_requests(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    dof = draw(st.integers(1, 3))
    n = draw(st.integers(3, 6))
    coord = st.floats(-10.0, 10.0)
    waypoints = np.array([[draw(coord) for _ in range(dof)] for _ in range(n)])
    durations = np.array([draw(st.floats(0.2, 5.0)) for _ in range(n - 1)])
    times = np.concatenate([[0.0], np.cumsum(durations)])
    slopes = np.abs(np.diff(waypoints, axis=0)) / durations[:, None]
    # comfortably above what any blend needs: the largest speed change over the shortest time
    scale = draw(st.sampled_from([20.0, 100.0, 1000.0]))
    magnitudes = scale * (slopes.max(axis=0) + 1.0) / durations.min()
    per_point = draw(st.booleans())
    if per_point:
        factors = np.array([[draw(st.floats(1.0, 3.0)) for _ in range(dof)] for _ in range(n)])
        return waypoints, times, factors * magnitudes[None, :]
    return waypoints, times, magnitudes


@given(via_requests())
def test_random_craig_matches_the_hand_formulas(request: tuple[np.ndarray, ...]) -> None:
    waypoints, times, accel = request
    result = multi_lspb(waypoints, times, accel)
    check_motion(result, continuity=1, sample_rate=9.0)
    n, dof = waypoints.shape
    magnitudes = accel if accel.ndim == 2 else np.tile(accel, (n, 1))
    td = np.diff(times).tolist()
    for j in range(dof):
        q = waypoints[:, j].tolist()
        t, v = craig(q, td, magnitudes[:, j].tolist())
        assert close(value(result, times[0], j), q[0]) and close(value(result, times[-1], j), q[-1])
        for k in range(1, n - 1):
            acc = math.copysign(magnitudes[k, j], v[k] - v[k - 1])
            assert value(result, times[k], j) == pytest.approx(q[k] + acc * t[k] ** 2 / 8, abs=1e-8)
        mid = 0.5 * (times[0] + t[0] + times[1] - t[1] / 2)  # middle of the first linear piece
        assert value(result, mid, j, 1) == pytest.approx(v[0], rel=1e-9, abs=1e-9)
        assert peak(result, j, 2) <= magnitudes[:, j].max() * (1 + 1e-9)


@given(via_requests())
def test_random_pass_through_reaches_every_via(request: tuple[np.ndarray, ...]) -> None:
    waypoints, times, accel = request
    result = multi_lspb(waypoints, times, accel, pass_through=True)
    certificate = check_motion(result, continuity=1, sample_rate=9.0)
    assert (
        sum(c.kind == "via" for c in certificate.checks)
        == (waypoints.shape[0] - 2) * waypoints.shape[1]
    )
    for i, t in enumerate(times):
        for j in range(waypoints.shape[1]):
            assert close(value(result, float(t), j), float(waypoints[i, j]))


@given(via_requests(), st.floats(0.001, 0.05))
def test_random_weak_blends_are_refused_and_the_minimum_fits(
    request: tuple[np.ndarray, ...], shrink: float
) -> None:
    waypoints, times, accel = request
    waypoints[1, 0] = waypoints[0, 0] + 1.0  # needs |a_1| >= 2 / t_d^2 >= 0.08
    weak = np.full_like(accel, 1e-3 * shrink)
    try:
        multi_lspb(waypoints, times, weak)
    except Infeasible as err:
        joint = int(err.extras["joint"])  # type: ignore[call-overload]
        minimum = np.array(err.extras["minimum_acceleration"])
        assert float(err.extras["acceleration_scale"]) > 1.0  # type: ignore[arg-type]
        fixed = (weak if weak.ndim == 2 else np.tile(weak, (waypoints.shape[0], 1))).copy()
        fixed[:, joint] = minimum * (1 + 1e-9)
        one = waypoints[:, [joint]]
        multi_lspb(one, times, fixed[:, [joint]])  # the reported minimum fits
    else:
        pytest.fail("blends far too weak were accepted")


def test_blends_of_a_few_picoseconds_keep_the_velocity_continuous() -> None:
    # joint 1 barely moves while the common blend acceleration is 9e4: its via blend lasts
    # 3e-12 s at t = 105 s (200 ulps); with the nominal acceleration over the rounded blend
    # its velocity jumped by 1e-9 there and the request was refused as unbounded
    from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory

    waypoints = np.array(
        [
            [-2.70297560e02, -2.97254640e-05, -3.78411774e01, -1.01933539e-03, -1.32153234e-02],
            [-3.80093140e02, -5.69555149e-05, -1.02479388e02, -9.09172366e-06, -1.32867424e-02],
            [-1.56650625e02, -5.69555149e-05, -7.19523722e01, 3.26682868e-04, -1.33954915e-02],
        ]
    )
    spec = TrajectorySpec(
        method="multi_lspb",
        waypoints=waypoints,
        times=np.array([0.0, 104.93311271, 105.12987414]),
        blend_acceleration=np.full(5, 90769.51084835),
    )
    certificate = certify_motion(plan_trajectory(spec), strict=False).certificate
    assert certificate.ok, certificate.failures()
