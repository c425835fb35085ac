"""The certificate on the wire: a value that is not a finite number is null, never a 500."""

from __future__ import annotations

import math

from service.adapters.motion import verification_model
from solvers.certificate import CheckResult, combine


def test_non_finite_values_are_null_on_the_wire() -> None:
    checks = [
        CheckResult("clearance", "distance", 0.1, math.inf, 0.0, True, note="nothing near"),
        CheckResult("limit", "velocity", 1.0, math.nan, math.nan, False, 0),
        CheckResult("boundary", "position", 1.0, 1.0, 0.0, True, 0, 0.0),
    ]
    wire = verification_model(combine(1e-9, checks))
    assert [c.actual for c in wire.checks] == [None, None, 1.0]
    assert [c.residual for c in wire.checks] == [0.0, None, 0.0]
    assert wire.ok is False and [c.ok for c in wire.checks] == [True, False, True]
    assert '"actual":null' in wire.model_dump_json()
