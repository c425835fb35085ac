"""The certificate catches every kind of broken promise (it can fail)."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.certificate import (
    BoundaryCondition,
    CheckResult,
    FeasibilityCondition,
    Promises,
    ViaPoint,
    certify,
)
from solvers.certificate._checks import Lines

# q(t) = t^2 on [0, 1], then 1 + 2 (t - 1) on [1, 2]: C1, not C2; |v| <= 2, |a| <= 2.
BREAKS = np.array([0.0, 1.0, 2.0])
COEFFS = np.array([[[0.0, 0.0, 1.0]], [[1.0, 2.0, 0.0]]])


def _kinds(promises: Promises) -> dict[str, bool]:
    cert = certify(BREAKS, COEFFS, promises)
    out: dict[str, bool] = {}
    for c in cert.checks:
        out[c.kind] = out.get(c.kind, True) and c.ok
    return out


def test_true_promises_pass() -> None:
    promises = Promises(
        boundary=[
            BoundaryCondition(0.0, 0, 0, 0.0),
            BoundaryCondition(2.0, 0, 0, 3.0),
            BoundaryCondition(0.0, 0, 1, 0.0),
            BoundaryCondition(2.0, 0, 1, 2.0),
        ],
        vias=[ViaPoint(1.0, 0, 1.0)],
        continuity_order=1,
        limits={1: np.array([2.0]), 2: np.array([2.0])},
        feasibility=[FeasibilityCondition("acceleration", 1.5, 2.0, ">=")],
    )
    cert = certify(BREAKS, COEFFS, promises)
    assert cert.ok, cert.failures()
    limit = next(c for c in cert.checks if c.kind == "limit" and c.quantity == "velocity")
    assert limit.actual == 2.0 and limit.t == 1.0


def test_each_false_promise_fails() -> None:
    assert not _kinds(Promises(boundary=[BoundaryCondition(2.0, 0, 0, 3.0 + 1e-6)]))["boundary"]
    assert not _kinds(Promises(vias=[ViaPoint(1.5, 0, 2.1)]))["via"]
    assert not _kinds(Promises(continuity_order=2))["continuity"]
    assert not _kinds(Promises(limits={1: np.array([1.999])}))["limit"]
    assert not _kinds(Promises(limits={2: np.array([1.9])}))["limit"]
    infeasible = FeasibilityCondition("acceleration", 2.5, 2.0, ">=")
    assert not _kinds(Promises(feasibility=[infeasible]))["feasibility"]


def test_limit_between_samples_is_found() -> None:
    # A velocity peak strictly inside a segment, away from both ends.
    coeffs = np.array([[[0.0, 0.0, 3.0, -2.0]]])  # v = 6t - 6t^2, peak 1.5 at t = 0.5
    cert = certify(np.array([0.0, 1.0]), coeffs, Promises(limits={1: np.array([1.49])}))
    assert not cert.ok
    (check,) = [c for c in cert.checks if c.kind == "limit"]
    assert abs(check.actual - 1.5) < 1e-12 and abs(check.t - 0.5) < 1e-9


def test_position_bounds() -> None:
    bounds = (np.array([0.0]), np.array([2.9]))
    cert = certify(BREAKS, COEFFS, Promises(position_bounds=bounds))
    assert not cert.ok


def _oracle_peak(breaks: np.ndarray, coeffs: np.ndarray, joint: int, order: int) -> float:
    """Largest |q^(order)| from numpy's polyroots, one segment at a time (no batching)."""
    from numpy.polynomial import polynomial as npoly

    best = 0.0
    for m in range(coeffs.shape[0]):
        h = breaks[m + 1] - breaks[m]
        poly = npoly.polyder(coeffs[m, joint], order) if order else coeffs[m, joint]
        taus = [0.0, h]
        if poly.size > 1:
            slope = npoly.polyder(poly)
            if np.any(slope != 0.0):
                roots = npoly.polyroots(np.trim_zeros(slope, "b"))
                taus += [r.real for r in roots if abs(r.imag) < 1e-9 and 0.0 < r.real < h]
        best = max(best, float(np.max(np.abs(npoly.polyval(np.array(taus), poly)))))
    return best


@given(
    st.integers(1, 5),
    st.integers(1, 4),
    st.integers(2, 7),
    st.integers(0, 2**31 - 1),
)
def test_exact_limits_equal_a_per_segment_polyroots_oracle(segments, dof, k, seed) -> None:
    rng = np.random.default_rng(seed)
    breaks = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, segments))])
    coeffs = rng.normal(size=(segments, dof, k))
    for m in range(1, segments):  # C^(k-2) at the knots: only the top coefficient is free
        h = breaks[m] - breaks[m - 1]
        for n in range(k - 1):
            powers = np.arange(n, k)
            falling = np.array([math.perm(p, n) for p in powers]) / math.factorial(n)
            coeffs[m, :, n] = coeffs[m - 1, :, n:] @ (falling * h ** (powers - n))
    limits = {d: np.full(dof, 1e9) for d in (1, 2, 3) if d < k}
    cert = certify(breaks, coeffs, Promises(limits=limits))
    compared = 0
    for check in cert.checks:
        if check.kind == "limit":
            d = {"velocity": 1, "acceleration": 2, "jerk": 3}[check.quantity]
            oracle = _oracle_peak(breaks, coeffs, check.joint, d)
            assert check.actual == pytest.approx(oracle, rel=1e-9, abs=1e-12)
            assert check.ok
            compared += 1
    assert compared == dof * len(limits)


def test_value_tolerance_scales_with_the_terms_it_is_computed_from() -> None:
    # v(tau) = 3e6 tau - 3e6 tau^2 on [0, 1]: v(1) = 0 from terms of 6e6, which double
    # precision resolves only to ~1e-9; the tolerance is 1e-9 of the terms (6e-3), no finer,
    # as long as the request itself is on that scale (here: a velocity limit of 1e6)
    breaks = np.array([0.0, 1.0])
    coeffs = np.array([[[0.0, 0.0, 1.5e6, -1e6]]])
    fast = {1: np.array([1e6])}

    def check(velocity: float, limits: dict[int, np.ndarray]) -> CheckResult:
        promise = Promises(boundary=[BoundaryCondition(1.0, 0, 1, velocity)], limits=limits)
        return next(c for c in certify(breaks, coeffs, promise).checks if c.kind == "boundary")

    assert check(0.0, fast).ok and check(1e-3, fast).ok  # within the rounding scale
    assert check(1e-3, fast).tolerance == pytest.approx(6e-3)
    assert not check(1e-1, fast).ok  # a real error on that scale still fails
    # a request whose own velocities are ~1 cannot be certified to 6e-3: held to 1e-6
    capped = check(1e-3, {})
    assert not capped.ok and capped.tolerance == 1e-6 and "ill-conditioned" in str(capped.note)
    assert check(0.0, {}).ok  # the exact value 0 still passes the cap
    # a value from small terms keeps the absolute 1e-9 floor
    small = np.array([[[0.0, 0.0, 1.5, -1.0]]])
    promise = Promises(boundary=[BoundaryCondition(1.0, 0, 1, 1e-6)])
    assert not certify(breaks, small, promise).ok


def test_fast_quintics_are_certified() -> None:
    # 100-unit moves in 0.035 s: accelerations of 1e6, whose end value 0 is computed from
    # terms of that size (these failed the boundary check by 2e-9 before the term scale)
    from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory

    for duration in (0.035, 0.1):
        spec = TrajectorySpec(
            method="quintic",
            waypoints=np.array([[0.0, 50.0], [300.0, -250.0], [-100.0, 400.0]]),
            times=np.array([0.0, duration / 2, duration]),
        )
        assert certify_motion(plan_trajectory(spec), strict=False).certificate.ok


def test_scales_of_promised_times_closer_than_a_power_underflows() -> None:
    """Promised times 1e-120 s apart: dt**3 underflows; the jerk scale is unbounded, no error."""
    from solvers.certificate._scales import scales_from_points

    points = (
        np.array([0.0, 1e-120]),
        np.array([0, 0], dtype=np.int64),
        np.array([0, 0], dtype=np.int64),
        np.array([0.0, 1.0]),
    )
    limits = (np.zeros(0, dtype=np.int64), np.zeros((0, 1)))
    scales = scales_from_points(points, limits, 0.0, 4, 1e-120)
    assert scales[0] == 1.0
    assert scales[1] == pytest.approx(1e120, rel=1e-12)
    assert scales[2] == pytest.approx(1e240, rel=1e-12)
    assert scales[3] == math.inf


def _random_answer(
    rng: np.random.Generator, broken: bool
) -> tuple[np.ndarray, np.ndarray, Promises]:
    """A random C2 cubic spline per joint, its true promises, or a few of them false."""
    segments, dof = int(rng.integers(1, 6)), int(rng.integers(1, 4))
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 1.0, segments))])
    c = rng.normal(size=(segments, dof, 4))
    for m in range(1, segments):  # make value, slope and curvature continuous
        h = t[m] - t[m - 1]
        prev = c[m - 1]
        c[m, :, 0] = prev[:, 0] + prev[:, 1] * h + prev[:, 2] * h**2 + prev[:, 3] * h**3
        c[m, :, 1] = prev[:, 1] + 2 * prev[:, 2] * h + 3 * prev[:, 3] * h**2
        c[m, :, 2] = prev[:, 2] + 3 * prev[:, 3] * h
    if broken and segments > 1 and rng.random() < 0.5:
        c[int(rng.integers(1, segments)), int(rng.integers(dof)), int(rng.integers(3))] += 0.1
    end = t[-1] - t[-2]
    last = c[-1]
    boundary = []
    for j in range(dof):
        boundary += [BoundaryCondition(0.0, j, 0, float(c[0, j, 0]))]
        goal = last[j, 0] + last[j, 1] * end + last[j, 2] * end**2 + last[j, 3] * end**3
        boundary += [BoundaryCondition(float(t[-1]), j, 0, float(goal))]
    if broken and rng.random() < 0.5:
        boundary[int(rng.integers(len(boundary)))] = boundary[0]._replace(value=1e3)
    # limits a little above or (broken) below the true peaks
    fine = np.linspace(0.0, t[-1], 2001)
    seg = np.minimum(np.searchsorted(t, fine, side="right") - 1, segments - 1)
    tau = fine - t[seg]
    peaks = {}
    for d in (1, 2):
        k = np.arange(d, 4)
        factor = np.array([math.perm(int(i), d) for i in k])
        values = np.einsum("sjk,sk->sj", c[seg][:, :, d:] * factor, tau[:, None] ** (k - d))
        peaks[d] = np.abs(values).max(axis=0)
    scale = 0.5 if broken and rng.random() < 0.5 else 1.5
    limits = {d: peaks[d] * scale for d in (1, 2)}
    return t, c, Promises(boundary=boundary, continuity_order=2, limits=limits)


@given(st.integers(0, 2**32 - 1), st.booleans())
def test_deferred_lines_decide_ok_as_the_lines_do(seed: int, broken: bool) -> None:
    # the certificate decides ok before any line object exists; the lines built later agree
    t, c, promises = _random_answer(np.random.default_rng(seed), broken)
    cert = certify(t, c, promises)
    decided = cert.ok
    for group in cert.groups:
        if isinstance(group, Lines):
            assert group.ok == all(line.ok for line in group)
    assert decided == all(line.ok for line in cert.checks)
    again = pickle.loads(pickle.dumps(cert))
    assert again == cert and again.checks == cert.checks and again.ok == decided
