"""The one "certify or refuse" step and the one wire shape of ``failed_checks``."""

from __future__ import annotations

import numpy as np
import pytest

from solvers.certificate import BoundaryCondition, CheckResult, Promises, combine
from solvers.certificate.refusal import FAILED_CHECK_KEYS, check_record, refuse_unless_ok
from solvers.errors import VerificationFailed
from solvers.trajectory import MotionResult, PiecewisePolynomial, certify_motion


def _line_promising_the_wrong_end() -> MotionResult:
    """q(t) = t on [0, 1], promising q(1) = 2: its certificate must fail."""
    trajectory = PiecewisePolynomial(np.array([0.0, 1.0]), np.array([[[0.0, 1.0]]]))
    promises = Promises(
        boundary=[BoundaryCondition(0.0, 0, 0, 0.0), BoundaryCondition(1.0, 0, 0, 2.0)]
    )
    return MotionResult(trajectory, promises, formulation="test", solver="none")


def test_a_failed_motion_is_refused_with_every_failed_check() -> None:
    with pytest.raises(VerificationFailed) as info:
        certify_motion(_line_promising_the_wrong_end())
    failed = info.value.extras["failed_checks"]
    assert isinstance(failed, list) and len(failed) == 1
    assert tuple(failed[0]) == FAILED_CHECK_KEYS
    assert failed[0]["expected"] == 2.0 and failed[0]["actual"] == pytest.approx(1.0)
    assert info.value.extras["failed_count"] == 1
    assert info.value.detail.startswith("the answer failed 1 of ")


def test_not_strict_returns_the_failed_certificate() -> None:
    certified = certify_motion(_line_promising_the_wrong_end(), strict=False)
    assert not certified.certificate.ok


def test_the_records_list_at_most_twenty_but_count_all() -> None:
    bad = [CheckResult("limit", "velocity", 1.0, 2.0, 1.0, False, joint=j) for j in range(25)]
    certificate = combine(1e-9, bad, [CheckResult("boundary", "position", 0, 0, 0, True)])
    with pytest.raises(VerificationFailed) as info:
        refuse_unless_ok(certificate, what="the plan", loc=("method",))
    assert len(info.value.extras["failed_checks"]) == 20  # type: ignore[arg-type]
    assert info.value.extras["failed_count"] == 25
    assert info.value.loc == ("method",)
    assert info.value.detail.startswith("the plan failed 25 of 26 checks")
    assert check_record(bad[3])["joint"] == 3
    assert refuse_unless_ok(certificate, strict=False) is certificate
