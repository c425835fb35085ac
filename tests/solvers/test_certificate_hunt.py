"""A property suite that hunts false certificates at the extremes every method accepts.

Randomized requests (duration ratios up to the caps, magnitudes from 1e-6 to 1e6,
limits at the feasibility edge) are planned, certified (not strict) and re-checked
by the independent exact oracle of docs/certificate.md. It fails on any ``ok``
check whose exact residual exceeds its stated tolerance and on any ``actual``
further from the exact value than its stated error. Run with ``-s`` for the
summary: answers re-checked and the largest actual-versus-exact error seen.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solvers.errors import WaypathError
from solvers.trajectory import TrajectorySpec
from tests.solvers._certificate_oracle import reverify
from tests.solvers.test_certificate_oracle import wire_answer

STATS = {"answers": 0, "checks": 0, "largest_error": 0.0, "vs_tolerance": 0.0, "refused": 0}
STATS["skipped"] = 0
HUNT = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.fixture(scope="module", autouse=True)
def _summary() -> Iterator[None]:
    yield
    print(
        f"\ncertificate hunt: {STATS['answers']} answers re-checked exactly "
        f"({STATS['checks']} checks, {STATS['refused']} refused as ill-conditioned); "
        f"largest |actual - exact| = {STATS['largest_error']:.3g} (at most "
        f"{STATS['vs_tolerance']:.3g} of its check's tolerance); {STATS['skipped']} requests "
        "refused before planning"
    )


def _hunt(spec: TrajectorySpec) -> None:
    try:
        answer = wire_answer(spec)
    except WaypathError:
        STATS["skipped"] += 1
        return  # a refusal of the request itself (not a certificate) is not hunted here
    report = reverify(answer)
    STATS["answers"] += 1
    STATS["checks"] += report.checks
    STATS["largest_error"] = max(STATS["largest_error"], report.largest_error)
    STATS["vs_tolerance"] = max(STATS["vs_tolerance"], report.largest_vs_tolerance)
    STATS["refused"] += not answer["verification"]["ok"]
    assert not report.problems, report.problems


def _log(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(np.log10(low), np.log10(high)).map(lambda e: float(10.0**e))


@st.composite
def polynomial_requests(draw: st.DrawFn) -> TrajectorySpec:
    method = draw(st.sampled_from(["cubic", "quintic"]))
    n, dof = draw(st.integers(2, 5)), draw(st.integers(1, 2))
    size = draw(_log(1e-6, 1e6))
    points = np.array(draw(st.lists(st.floats(-1, 1), min_size=n * dof, max_size=n * dof)))
    durations = np.array([draw(_log(1e-6, 1e5)) for _ in range(n - 1)])
    velocities = None
    if draw(st.booleans()):
        speed = draw(_log(1e-6, 1e6))
        velocities = np.full((n, dof), np.nan)
        velocities[[0, -1]] = speed * np.array(
            draw(st.lists(st.floats(-1, 1), min_size=2 * dof, max_size=2 * dof))
        ).reshape(2, dof)
    return TrajectorySpec(
        method, size * points.reshape(n, dof), durations=durations, velocities=velocities
    )


@HUNT
@given(polynomial_requests())
def test_polynomials_at_the_extremes(spec: TrajectorySpec) -> None:
    _hunt(spec)


@HUNT
@given(
    st.integers(1, 3),
    _log(1e-6, 1e6),
    _log(1e-8, 1e6),
    _log(1e-8, 1e6),
    st.one_of(st.none(), _log(1e-8, 1e6)),
    st.integers(0, 2**31 - 1),
)
def test_time_optimal_at_the_extremes(
    dof: int, size: float, v: float, a: float, j: float | None, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    spec = TrajectorySpec(
        "time_optimal",
        size * rng.uniform(-1, 1, (2, dof)),
        max_velocity=v * rng.uniform(0.5, 1.0, dof) + 2e-9,
        max_acceleration=a * rng.uniform(0.5, 1.0, dof) + 2e-9,
        max_jerk=None if j is None else j * rng.uniform(0.5, 1.0, dof) + 2e-9,
    )
    _hunt(spec)


@HUNT
@given(_log(1e-6, 1e6), _log(1e-6, 1e5), st.floats(1.0, 1.0 + 1e-6), st.booleans())
def test_lspb_at_the_feasibility_edge(
    size: float, duration: float, margin: float, up: bool
) -> None:
    move = size if up else -size
    edge = 4.0 * size / duration**2  # the smallest blend acceleration that reaches the goal
    spec = TrajectorySpec(
        "lspb",
        np.array([[0.0], [move]]),
        times=np.array([0.0, duration]),
        blend_acceleration=np.array([edge * margin]),
    )
    _hunt(spec)
