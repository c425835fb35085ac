"""The compiled profile kernel against independent oracles.

- its root finder (a port of scipy's ``brentq``) against scipy itself, on the
  ramp distance written here from the textbook formulas;
- its stacked piecewise cubic against a direct integration of every joint's
  constant-jerk phases (written here with numpy, no shared code);
- its status codes for every refusal;
- whole plans at the edges of double precision (long motions, short phases),
  certified by the independent certificate.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import brentq

from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory
from solvers.trajectory import _profile_families as families
from solvers.trajectory import _profile_kernel as kernel
from solvers.trajectory import _profile_roots as roots


def _ramp_distance(v_from: float, v_to: float, a: float, j: float) -> float:
    """Distance of the fastest velocity change from zero to zero acceleration."""
    dv = abs(v_to - v_from)
    if math.isinf(j):
        time = dv / a
    elif dv >= a * a / j:
        time = dv / a + a / j
    else:
        time = 2.0 * math.sqrt(dv / j)
    return 0.5 * (v_from + v_to) * time  # the acceleration is symmetric in time


limit = st.floats(0.2, 5.0)
#: one joint's limits, boundary velocities (fractions of the limit) and distance
one_joint = {
    "v": limit,
    "a": limit,
    "j": st.one_of(st.just(math.inf), st.floats(0.5, 40.0)),
    "v0": st.floats(-1.0, 1.0),
    "vf": st.floats(-1.0, 1.0),
    "distance": st.floats(-5.0, 5.0),
}


@given(**one_joint)
def test_brent_port_finds_the_root_scipy_finds(v, a, j, v0, vf, distance) -> None:
    v0, vf = v0 * v, vf * v
    par = families.params(v0, 0.0, vf, 0.0, v, a, j, distance, 0.0, 1.0)
    speeds = roots.speed_grid(par, 8)

    def f(vc: float) -> float:
        return _ramp_distance(v0, vc, a, j) + _ramp_distance(vc, vf, a, j) - distance

    values = np.array([f(x) for x in speeds])
    for k in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0):
        lo, hi = float(speeds[k]), float(speeds[k + 1])
        ours = roots.brentq(families.CRUISE, lo, hi, values[k], values[k + 1], par)
        theirs = brentq(f, lo, hi, xtol=1e-15, rtol=1e-15)
        assert ours == pytest.approx(theirs, rel=1e-12, abs=1e-13)
        assert abs(f(ours)) <= 1e-9 * max(1.0, abs(distance))


def _integrate(start: float, v0: float, phases: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Position at local times ``t`` of constant-jerk phases, then a constant-velocity hold."""
    p, v, out = start, v0, np.empty_like(t)
    begin = 0.0
    done = np.zeros(t.shape, dtype=bool)
    for h, acc, jerk in phases:
        inside = ~done & (t <= begin + h)
        s = t[inside] - begin
        out[inside] = p + v * s + acc * s**2 / 2 + jerk * s**3 / 6
        done |= inside
        p, v = p + v * h + acc * h**2 / 2 + jerk * h**3 / 6, v + acc * h + jerk * h**2 / 2
        begin += h
    out[~done] = p + v * (t[~done] - begin)
    return out


moves = st.lists(
    st.tuples(
        st.floats(-3.0, 3.0),  # start
        st.floats(-3.0, 3.0),  # goal
        st.floats(-0.9, 0.9),  # start velocity / limit
        st.floats(-0.9, 0.9),  # goal velocity / limit
        limit,
        limit,
    ),
    min_size=1,
    max_size=6,
)


@given(
    moves=moves,
    jerk=st.one_of(st.just(math.inf), st.floats(1.0, 30.0)),
    mode=st.sampled_from([kernel.NONE, kernel.SLOWEST]),
    t0=st.floats(-2.0, 2.0),
    rest=st.booleans(),
)
def test_stacked_cubic_is_the_integral_of_each_joints_phases(moves, jerk, mode, t0, rest) -> None:
    start, goal, r0, rf, vmax, amax = (
        np.array(col, dtype=float) for col in zip(*moves, strict=True)
    )
    v0, vf = (np.zeros_like(start), np.zeros_like(start)) if rest else (r0 * vmax, rf * vmax)
    jmax = np.full(start.size, jerk)
    status, _, common, minimum, phases, counts = kernel.solve_two_state(
        start, goal, v0, vf, vmax, amax, jmax, mode, 0.0
    )
    if status != kernel.OK or minimum.max() < 1e-9:  # the planner refuses both
        assert status in (kernel.OK, kernel.BLOCKED, kernel.NO_MOTION)
        return
    assert common >= minimum.max() * (1.0 - 1e-12)  # a blocked interval's end, or the slowest
    arrival = minimum if mode == kernel.NONE else np.full(start.size, common)
    breaks, coefficients = kernel.stack_phases(start, goal, v0, vf, phases, counts, arrival, t0)
    assert breaks[0] == t0 and breaks[-1] == pytest.approx(t0 + arrival.max(), abs=1e-12)
    assert np.all(np.diff(breaks) > 0)
    t = np.linspace(breaks[0], breaks[-1], 997)
    seg = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, breaks.size - 2)
    tau = t - breaks[seg]
    for q in range(start.size):
        c = coefficients[seg, q]
        ours = c[:, 0] + tau * (c[:, 1] + tau * (c[:, 2] + tau * c[:, 3]))
        direct = _integrate(start[q], v0[q], phases[q, : counts[q]], t - t0)
        np.testing.assert_allclose(ours, direct, atol=1e-9 * (1.0 + np.abs(direct).max()))
        end = _integrate(start[q], v0[q], phases[q, : counts[q]], np.array([arrival[q]]))[0]
        assert end == pytest.approx(goal[q], abs=1e-9 * max(1.0, abs(goal[q])))
    # plan_two_state is the same two steps in one call
    fused = kernel.plan_two_state(start, goal, v0, vf, vmax, amax, jmax, mode, 0.0, t0)
    np.testing.assert_array_equal(fused[3], breaks)
    np.testing.assert_array_equal(fused[4], coefficients)


def test_status_codes() -> None:
    one, zero = np.ones(2), np.zeros(2)
    inf = np.full(2, math.inf)
    goal = np.array([1.0, 2.0])
    status, joint, _, minimum, *_ = kernel.solve_two_state(
        zero, goal, zero, zero, one, one, inf, kernel.GIVEN, 1.0
    )
    assert (status, joint) == (kernel.TOO_SHORT, 1)
    np.testing.assert_allclose(minimum, [2.0, 3.0])  # triangle 2 sqrt(1); trapezoid 2 + 1
    status, *_ = kernel.solve_two_state(zero, zero, zero, zero, one, one, inf, kernel.SLOWEST, 0.0)
    assert status == kernel.NO_MOTION
    # joint 1 (moving start and goal) cannot take any duration in [2.16, 6.70) s: time sync
    # (and AT_LEAST from inside the gap) answers the gap's end, a given duration in it is refused
    blocked = (
        np.array([0.0, 0.9168169047908936]),
        np.array([1.160279139202693, -1.9271385436617872]),
        np.array([0.0, -1.5123351389245114]),
        np.array([0.0, -2.443880628511562]),
        np.array([1.0, 2.9966269908789243]),
        np.array([1.0, 0.9476526996694408]),
        inf,
    )
    status, _, common, minimum, *_ = kernel.solve_two_state(*blocked, kernel.SLOWEST, 0.0)
    assert status == kernel.OK and 2.16 < minimum.max() < 6.70 < common
    status, joint, *_ = kernel.solve_two_state(*blocked, kernel.GIVEN, 4.0)
    assert (status, joint) == (kernel.BLOCKED, 1)
    status, _, later, *_ = kernel.solve_two_state(*blocked, kernel.AT_LEAST, 4.0)
    assert status == kernel.OK and later == common
    status, *_ = kernel.plan_two_state(
        zero, goal, zero, zero, one, one, inf, kernel.GIVEN, 1.0, 0.0
    )
    assert status == kernel.TOO_SHORT


def _certified(spec: TrajectorySpec) -> None:
    certificate = certify_motion(plan_trajectory(spec), strict=False).certificate
    assert certificate.ok, certificate.failures()[:3]


def _two_state(start, goal, v, a, j=None, **kw) -> TrajectorySpec:
    return TrajectorySpec(
        method="time_optimal",
        waypoints=np.array([start, goal], dtype=float),
        max_velocity=np.asarray(v, dtype=float),
        max_acceleration=np.asarray(a, dtype=float),
        max_jerk=None if j is None else np.asarray(j, dtype=float),
        **kw,
    )


def test_short_jerk_phases_late_in_a_long_motion_keep_every_limit() -> None:
    # 5e-5 s jerk phases at t = 5075 s: a piece's duration is only known to ulp(5075) = 9e-13 s,
    # which used to leave the end acceleration 5e-9 off and the jerk 2e-8 over its limit
    _certified(
        _two_state(
            [3.94727524, -4.11691842],
            [4.28026548, 41.83462402],
            [0.03766812, 0.0090549],
            [0.48551076, 0.12735645],
            [9136.90007136, 114.00424966],
            velocities=np.array([[0.0, 0.00479722], [-0.00476901, 0.0]]),
        )
    )


def test_triangle_ramps_late_in_a_long_motion_keep_the_jerk_limit() -> None:
    # +j, -j ramps of 7.7e-4 s with no constant piece between them, the second pair at
    # t = 15 349 s: rounding there used to put the jerk 2e-9 (relative) over its limit
    spec = _two_state(
        [0.0],
        [14.511978018009167],
        [99.23015805225559],
        [17.776824044780323],
        [1602.4632705304612],
        times=np.array([0.0, 15349.489953902395]),
    )
    _certified(spec)


def test_a_long_resolved_trapezoid_has_no_cancellation() -> None:
    # joint 0 is re-solved for ~1e5 s: its cruise speed is the small root of a quadratic
    # whose textbook form (b - sqrt(b^2 - 4c)) / 2 loses every digit there
    _certified(_two_state([0.0, 0.0], [426.355650, 513.72], [186.06, 0.0054], [39.32, 2.75]))


def test_ramps_below_the_time_grid_are_made_gentle() -> None:
    # 1e-9 of distance in 565 s at a = 8.3: the steepest ramps last 2e-13 s, two ulps at t = 565
    spec = _two_state(
        [0.0, 0.0],
        [8.53163426896026e-10, 1.0],
        [6.36, 1.0],
        [8.2565, 1.0],
        times=np.array([0.0, 565.6278742523493]),
    )
    _certified(spec)
    traj = plan_trajectory(spec).trajectory
    assert traj.evaluate([traj.end_time])[0][0] == pytest.approx(8.53163426896026e-10, abs=1e-18)


wide = st.floats(-3.0, 3.0).map(lambda e: 10.0**e)


@given(
    dof=st.integers(1, 4),
    data=st.data(),
    jerk=st.booleans(),
    sync=st.sampled_from(["time", "none"]),
)
def test_rest_to_rest_over_six_decades_is_always_certified(dof, data, jerk, sync) -> None:
    # limits from 1e-3 to 1e3, jerk to 1e5, distances from 1e-9 to 1e3: durations up to ~1e5 s
    def vector(strategy):
        return np.array([data.draw(strategy) for _ in range(dof)])

    start = vector(st.floats(-1e3, 1e3))
    goal = start + vector(st.floats(-3.0, 3.0).map(lambda e: 10.0**e)) * vector(
        st.sampled_from([-1.0, 1.0])
    ) * vector(st.sampled_from([1.0, 1.0, 1.0, 1e-6, 1e-9]))
    spec = _two_state(
        start,
        goal,
        vector(wide),
        vector(wide),
        vector(st.floats(-2.0, 5.0).map(lambda e: 10.0**e)) if jerk else None,
        sync=sync,
    )
    _certified(spec)


def test_knots_one_ulp_apart_keep_each_joints_own_piece() -> None:
    # joint 0 starts a jerk at 8192 + ulp, joint 1 at 8192 + 2 ulp: the merged piece between
    # the two knots is joint 1's hold (the midpoint of two adjacent floats is one of them, so
    # a midpoint lookup would extrapolate its jerk piece back by an ulp: a 2e-8 jump)
    from solvers.certificate import Promises, certify

    t0 = 8192.0
    ulp = np.spacing(t0)
    jerk, ramp = 1e4, 2.0**-13  # exactly on the time grid: no piece needs lengthening
    phases = np.zeros((2, kernel.MAX_PHASES, 3))
    arrival = np.zeros(2)
    for q, knot in enumerate((ulp, 2 * ulp)):
        phases[q, 0] = (knot, 0.0, 0.0)
        phases[q, 1] = (ramp, 0.0, jerk)
        phases[q, 2] = (ramp, jerk * ramp, -jerk)
        arrival[q] = knot + 2 * ramp
    counts = np.array([3, 3])
    zero = np.zeros(2)
    goal = np.full(2, jerk * ramp**3)  # +j, -j: distance j r^3 from rest
    velocity = np.full(2, jerk * ramp**2)
    breaks, coefficients = kernel.stack_phases(
        zero, goal, zero, velocity, phases, counts, arrival, t0
    )
    assert t0 + ulp in breaks and t0 + 2 * ulp in breaks
    certificate = certify(breaks, coefficients, Promises(continuity_order=2))
    assert certificate.ok, certificate.failures()


def test_a_cruise_below_the_time_grid_does_not_hide_a_short_ramp() -> None:
    # a velocity triangle whose profile carries a 9e-21 s cruise (rounding) at t = 9 526 s:
    # the empty cruise has to go before the ramps are lengthened, or it blocks them and the
    # first ramp's acceleration comes out 4e-9 (relative) over the limit
    from solvers.certificate import Promises, certify

    t0, h, a = 9526.395925563478, 7.502095680798535e-05, 19.559108549316306
    phases = np.zeros((1, kernel.MAX_PHASES, 3))
    phases[0, :3] = [(h, a, 0.0), (9.01962898993637e-21, 0.0, 0.0), (h, -a, 0.0)]
    total = np.array([2 * h + 9.01962898993637e-21])
    one = np.ones(1)
    breaks, coefficients = kernel.stack_phases(
        np.zeros(1), one * a * h * h, np.zeros(1), np.zeros(1), phases, np.array([3]), total, t0
    )
    certificate = certify(breaks, coefficients, Promises(limits={2: one * a}))
    assert certificate.ok, certificate.failures()


@given(
    knots=st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=12),
    count=st.integers(0, 33),
    tiny=st.booleans(),
)
def test_sample_grids_are_numpys_unique_of_the_linspaces(
    knots: list[float], count: int, tiny: bool
) -> None:
    """The grid built in order equals ``np.unique`` of every pair's ``np.linspace``."""
    if tiny:  # knots a few ulps apart: linspace points round onto each other
        knots = [1.0 + k * 1e-16 * i for i, k in enumerate(knots)]
    k = np.array(knots)
    edges = np.unique(np.clip(k, -2.0, 2.0))
    ours = roots._spread(k, -2.0, 2.0, count)
    if edges.size < 2:
        assert np.all(ours == edges[0])
        return
    theirs = np.unique(
        np.concatenate([np.linspace(a, b, count + 2) for a, b in itertools.pairwise(edges)])
    )
    assert np.array_equal(ours, theirs)
    parts = [np.unique(np.array(x)) for x in (knots, [-2.5, 0.0, 1.0], [0.5])]
    expected = np.unique(np.concatenate(parts))
    assert np.array_equal(roots.merged(*parts), expected[expected != 0.0])


@given(**one_joint, a0=st.floats(-1.0, 1.0), stretch=st.floats(1.0, 4.0))
def test_the_fixed_time_walk_takes_the_slowest_valid_root(
    v: float,
    a: float,
    j: float,
    v0: float,
    a0: float,
    vf: float,
    distance: float,
    stretch: float,
) -> None:
    """The walk out from ``vc = 0`` picks what bracketing every root and sorting by |vc| picks."""
    from solvers.trajectory import _profile_phases as phases

    v0, vf, a0 = v0 * v, vf * v, (a0 * a if not math.isinf(j) else 0.0)
    out = np.zeros((kernel.MAX_PHASES, 3))
    n = kernel.minimum_time_phases(out, 0.0, distance, v0, vf, v, a, j)
    if n < 0:
        return
    duration = out[:n, 0].sum() * stretch
    par = families.params(v0, a0, vf, 0.0, v, a, j, distance, duration, 1.0)
    grid = roots.speed_grid(par, 32)
    speeds = grid[grid != 0.0]
    found = roots.roots(families.EXCESS, speeds, par)
    expected = math.nan
    for x in found[np.argsort(np.abs(found))]:
        m = phases._solved(out, x, duration, par)
        if m >= 0 and phases.within_speed(out, 0, m, v0, v):
            expected = x
            break
    got = phases._slowest_root(out, speeds, duration, par)
    assert (math.isnan(got) and math.isnan(expected)) or got == expected


@pytest.mark.parametrize("duration", [*np.linspace(3.74, 4.62, 23).tolist(), 3.8, 4.0, 4.5])
def test_durations_no_cruise_takes_are_met_with_a_free_held_acceleration(duration: float) -> None:
    # 0 -> -3 from rest to -1.5 (vmax 2, amax 1, jmax 0.5): extremal profiles 3.7267, 3.7389 and
    # 4.6297 s; between the last two no cruise profile exists (its cruise would be negative),
    # but every duration is met (Ruckig: an arc, an arc, a hold at a free acceleration, an
    # arc; at 4.0 s the first arc vanishes, the edge of the families' domains)
    from solvers.trajectory._profile_phases import fixed_time_from
    from solvers.trajectory._profile_ramps import integrate

    out = np.zeros((kernel.MAX_PHASES, 3))
    n = fixed_time_from(out, 0.0, -3.0, duration, 0.0, 0.0, -1.5, 0.0, 2.0, 1.0, 0.5)
    assert n > 0
    assert out[:n, 0].sum() == pytest.approx(duration, rel=1e-12)
    assert np.all(out[:n, 0] >= 0.0) and np.all(np.abs(out[:n, 2]) <= 0.5)
    p, v, a = integrate(out, 0, n, 0.0, 0.0, 0.0)
    assert (p, v, a) == pytest.approx((-3.0, -1.5, 0.0), abs=1e-12)
    v, a = 0.0, 0.0
    for h, a_start, jerk in out[:n]:  # the acceleration and the speed sampled in every phase
        assert a_start == pytest.approx(a, abs=1e-12)
        t = np.linspace(0.0, h, 64)
        assert np.all(np.abs(a + jerk * t) <= 1.0 + 1e-12)
        assert np.all(np.abs(v + a * t + 0.5 * jerk * t * t) <= 2.0 + 1e-12)
        v, a = v + a * h + 0.5 * jerk * h * h, a + jerk * h
    assert not np.all(out[:n, 2] != 0.0)  # a hold (of the acceleration or the speed)
