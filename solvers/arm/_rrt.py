"""RRT-Connect seeds from OMPL (the ``ompl`` package), checked by our collision model.

A state is valid when every pair's lower bound (:meth:`CollisionModel.batch_bounds`,
exact for spheres against primitives) is at least ``threshold``; OMPL's
discrete motion validator checks edges at ``resolution`` (a fraction of the
joint space's extent). The path is simplified by OMPL's ``PathSimplifier``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.arm._collision import CollisionModel

__all__ = ["RrtResult", "ompl_available", "rrt_connect"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RrtResult:
    """The path found (``None`` if none), checks made and time spent."""

    path: FloatArray | None
    checks: int
    seconds: float
    simplified: bool


def ompl_available() -> bool:
    """Tell whether OMPL's Python bindings import."""
    try:
        from ompl import base, geometric  # noqa: F401
    except ImportError:
        return False
    return True


def state_ok(model: CollisionModel, q: FloatArray, threshold: float) -> bool:
    """Tell whether configuration ``q`` clears ``threshold`` [m] by the pair bounds (compiled)."""
    return model.fast(q, threshold)


def rrt_connect(
    model: CollisionModel,
    start: FloatArray,
    goal: FloatArray,
    threshold: float,
    *,
    time_limit: float,
    simplify: bool = True,
    resolution: float = 0.004,
    seed: int = 1,
) -> RrtResult:
    """Plan a joint path from ``start`` to ``goal`` with OMPL RRT-Connect (+ simplification)."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed)
    lim = model.arm.robot.limits
    dof = model.arm.dof
    space = ob.RealVectorStateSpace(dof)
    bounds = ob.RealVectorBounds(dof)
    for i in range(dof):
        bounds.setLow(i, float(lim.lower[i]))
        bounds.setHigh(i, float(lim.upper[i]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    checks = [0]

    def valid(state: object) -> bool:
        checks[0] += 1
        q = np.array([state[i] for i in range(dof)])  # type: ignore[index]
        return state_ok(model, q, threshold)

    setup.setStateValidityChecker(valid)
    a, b = space.allocState(), space.allocState()
    for i in range(dof):
        a[i] = float(start[i])
        b[i] = float(goal[i])
    setup.setStartAndGoalStates(a, b)
    info = setup.getSpaceInformation()
    info.setStateValidityCheckingResolution(resolution)
    setup.setPlanner(og.RRTConnect(info))
    began = time.perf_counter()
    solved = setup.solve(max(time_limit, 1e-3))
    path = None
    simplified = False
    if solved and setup.haveExactSolutionPath():
        if simplify:
            remaining = time_limit - (time.perf_counter() - began)
            if remaining > 0:
                setup.simplifySolution(remaining)
                simplified = True
        geometric = setup.getSolutionPath()
        path = np.array(
            [
                [geometric.getState(k)[i] for i in range(dof)]
                for k in range(geometric.getStateCount())
            ]
        )
    return RrtResult(path, checks[0], time.perf_counter() - began, simplified)
