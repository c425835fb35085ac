"""Two-waypoint cubic and quintic: the closed form against the general exact solve."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from solvers.certificate import BoundaryCondition, BoundaryTable
from solvers.trajectory import certify_motion
from solvers.trajectory._formulation import PolynomialFormulation, solve_linear_problem
from solvers.trajectory.polynomial import cubic, quintic
from solvers.trajectory.result import MotionResult

W = np.array([[15.0], [75.0]])
T = np.array([0.0, 3.0])


def _general(degree: int, times: np.ndarray, ends: list[np.ndarray]) -> np.ndarray:
    """Coefficients from building and solving the linear system (the path before the shortcut).

    ``ends``: per derivative 0, 1, ..., the (2, dof) values at both ends.
    """
    form = PolynomialFormulation(np.diff(times), degree, ends[0].shape[1])
    for d, values in enumerate(ends):
        form.set_value(0, False, d, values[0])
        form.set_value(0, True, d, values[1])
    traj, _ = solve_linear_problem(form.build(), times)
    return traj.coefficients


def _assert_same(ours: np.ndarray, general: np.ndarray, duration: float) -> None:
    """Equal to 1e-12 relative, in the scaled coefficients c_k T^k (all in position units)."""
    scale = duration ** np.arange(ours.shape[-1])
    a, b = ours * scale, general * scale
    size = max(float(np.max(np.abs(b))), 1e-300)
    assert float(np.max(np.abs(a - b))) <= 1e-12 * size


def _expected_boundary(times: np.ndarray, ends: list[np.ndarray]) -> list[BoundaryCondition]:
    out = []
    for d, values in enumerate(ends):
        for i in (0, 1):
            for j in range(values.shape[1]):
                out.append(BoundaryCondition(float(times[i]), j, d, float(values[i, j])))
    return sorted(out)


def _check_result(result: MotionResult, times: np.ndarray, ends: list[np.ndarray]) -> None:
    assert result.solver == "closed-form"
    assert "closed form" in result.formulation
    assert sorted(result.promises.boundary) == _expected_boundary(times, ends)
    assert result.promises.vias == []
    assert result.promises.continuity_order == len(ends) - 1
    assert certify_motion(result).certificate.ok


@st.composite
def _problems(draw: st.DrawFn, derivatives: int) -> tuple[np.ndarray, list[np.ndarray]]:
    dof = draw(st.integers(1, 7))
    t0 = draw(st.floats(-50, 50))
    duration = draw(st.floats(0.05, 20))
    times = np.array([t0, t0 + duration])
    rest = draw(st.booleans())
    ends = []
    for d in range(derivatives):
        if d > 0 and rest:
            ends.append(np.zeros((2, dof)))
            continue
        bound = 10.0 / max(duration, 1.0) ** d
        values = st.floats(-bound, bound, allow_nan=False, allow_subnormal=False)
        ends.append(draw(hnp.arrays(np.float64, (2, dof), elements=values)))
    return times, ends


@settings(max_examples=60, deadline=None)
@given(_problems(2))
def test_cubic_closed_form_equals_general_solve(problem) -> None:  # type: ignore[no-untyped-def]
    times, ends = problem
    result = cubic(ends[0], times, ends[1])
    _assert_same(result.trajectory.coefficients, _general(3, times, ends), times[1] - times[0])
    _check_result(result, times, ends)


@settings(max_examples=60, deadline=None)
@given(_problems(3))
def test_quintic_closed_form_equals_general_solve(problem) -> None:  # type: ignore[no-untyped-def]
    times, ends = problem
    result = quintic(ends[0], times, ends[1], ends[2])
    _assert_same(result.trajectory.coefficients, _general(5, times, ends), times[1] - times[0])
    _check_result(result, times, ends)


def test_course_cubic_exactly() -> None:
    result = cubic(W, T)
    assert result.trajectory.coefficients.tolist() == [[[15.0, 0.0, 20.0, -4.444444444444445]]]
    assert result.formulation == "cubic, two waypoints, closed form (rest to rest)"
    _check_result(result, T, [W, np.zeros((2, 1))])


def test_course_quintic_exactly() -> None:
    result = quintic(W, T)
    dq = 60.0
    expected = [15.0, 0.0, 0.0, 10 * dq / 3.0**3, -15 * dq / 3.0**4, 6 * dq / 3.0**5]
    assert result.trajectory.coefficients[0, 0].tolist() == expected
    assert np.allclose(expected[3:], [22.222222, -11.111111, 1.481481], atol=5e-7)
    _check_result(result, T, [W, np.zeros((2, 1)), np.zeros((2, 1))])


def test_moving_ends_are_named_hermite() -> None:
    result = quintic(W, T, np.array([[1.0], [0.0]]))
    assert "Hermite" in result.formulation
    _check_result(result, T, [W, np.array([[1.0], [0.0]]), np.zeros((2, 1))])


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 40), st.floats(0.01, 100.0), st.integers(0, 2**32 - 1))
def test_rest_to_rest_is_the_hermite_form_with_zero_ends_bit_for_bit(
    dof: int, duration: float, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    ends = rng.normal(size=(2, dof)) * 10.0 ** rng.integers(-3, 4)
    times = np.array([0.0, duration])
    zeros = np.zeros((2, dof))
    for plan, given_ends in ((cubic, [zeros]), (quintic, [zeros, zeros])):
        at_rest = plan(ends, times)
        hermite = plan(ends, times, *given_ends)
        assert np.array_equal(at_rest.trajectory.coefficients, hermite.trajectory.coefficients)
        assert list(at_rest.promises.boundary) == list(hermite.promises.boundary)
        _check_result(at_rest, times, [ends, *given_ends])


def test_boundary_table_certifies_like_the_list_of_its_rows() -> None:
    """The columns the certificate reads give the same lines as the tuples they stand for."""
    rng = np.random.default_rng(7)
    ends = rng.normal(size=(2, 5))
    result = quintic(ends, np.array([0.5, 2.0]), rng.normal(size=(2, 5)))
    table = result.promises.boundary
    assert isinstance(table, BoundaryTable)
    rows = list(table)
    assert len(table) == len(rows) == 30 and table[3] == rows[3] and table == rows
    as_list = replace(result, promises=replace(result.promises, boundary=rows))
    assert certify_motion(result).certificate == certify_motion(as_list).certificate
    # a promise the answer breaks fails in both forms
    broken = BoundaryTable(
        table.times, table.joints, table.derivatives, table.values + 1e-3, list(table.notes)
    )
    for boundary in (broken, list(broken)):
        motion = replace(result, promises=replace(result.promises, boundary=boundary))
        certificate = certify_motion(motion, strict=False).certificate
        assert not certificate.ok
        assert sum(not c.ok for c in certificate.checks) == 30
