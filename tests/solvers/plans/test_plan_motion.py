"""plan_motion end to end on a small world: certified, clearance kept, bad limits refused."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import LineString, box

from solvers.errors import InvalidInput
from solvers.paths import PathProblem, Robot, World, box_obstacle
from solvers.plans import plan_motion

WORLD = World.build((0.0, 0.0, 10.0, 10.0), [box_obstacle((5.0, 5.0), (2.0, 6.0), 0.0, 0)])
BLOCK = box(4.0, 2.0, 6.0, 8.0)


def _problem(method: str = "visibility") -> PathProblem:
    return PathProblem(
        method,
        WORLD,
        Robot("circle", radius=0.3),
        np.array([1.0, 5.0]),
        np.array([9.0, 5.0]),
        clearance=0.2,
    )


@pytest.mark.parametrize("method", ["visibility", "grid"])
def test_plan_motion_is_certified_and_keeps_the_clearance(method: str) -> None:
    result = plan_motion(_problem(method), np.array([0.5, 0.5]), np.array([1.0, 1.0]))
    assert result.certificate.ok and result.min_clearance >= 0.2 - 1e-9
    traj = result.motion.trajectory
    dense = traj.evaluate(np.linspace(traj.start_time, traj.end_time, 20001))
    # independent: the disc's centre keeps radius + clearance from the block (the chords of
    # 20001 samples cut corners by at most max|q''| dt^2 / 8 < 1e-6 m)
    sampled = LineString(dense).distance(BLOCK)
    assert sampled >= 0.5 - 1e-6
    assert sampled - 0.3 >= result.min_clearance - 1e-6  # the proven bound is below the truth


@pytest.mark.parametrize("bad", [0.0, -1.0, np.inf, np.nan])
def test_plan_motion_refuses_a_limit_that_is_not_finite_and_positive(bad: float) -> None:
    with pytest.raises(InvalidInput) as caught:
        plan_motion(_problem(), np.array([0.5, bad]), np.array([1.0, 1.0]))
    assert caught.value.loc == ("limits", "velocity", 1)
