"""The start-up warm-up compiles the kernels that requests call from Python.

Numba compiles a kernel for each new argument type on its first call; a kernel
the warm-up misses is compiled inside the first request that needs it (the
certificate's took about 30 s, cold). Each test runs a fresh process:
:func:`solvers.kernels.warm_up`, then a request's work; no kernel of the
modules named may gain a signature.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

HEAD = r"""
import importlib
import json
import sys
import numpy as np
from solvers.kernels import warm_up

MODULES = [importlib.import_module(name) for name in sys.argv[1:]]


def signatures():
    out = {}
    for module in MODULES:
        for name, value in vars(module).items():
            if hasattr(value, "signatures") and value.__module__ == module.__name__:
                out[f"{module.__name__}.{name}"] = len(value.signatures)
    return out


warm_up()
before = signatures()
"""

TAIL = r"""
after = signatures()
print(json.dumps({name: [before[name], count] for name, count in after.items()
                  if count != before[name]}))
"""

CERTIFY = r"""
from dataclasses import replace
from solvers.certificate import Promises, certify
from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory

two = np.array([[0.0, 1.0], [0.5, 2.0], [1.0, 0.0]])
specs = [
    TrajectorySpec("linear", two, max_velocity=np.ones(2), sample_rate=10.0),
    TrajectorySpec("cubic", two, times=np.array([0.0, 1.0, 2.0])),
    TrajectorySpec("cubic", two, times=np.array([0.0, 1.0, 2.0]),
                   via_velocities="continuous_acceleration"),
    TrajectorySpec("quintic", two[[0, 2]], times=np.array([0.0, 2.0])),
    TrajectorySpec("lspb", two[[0, 2]], times=np.array([0.0, 2.0]),
                   blend_acceleration=np.full(2, 4.0)),
    TrajectorySpec("multi_lspb", two, times=np.array([0.0, 1.0, 2.0]),
                   blend_acceleration=np.full(2, 8.0)),
    TrajectorySpec("time_optimal", two[[0, 2]], max_velocity=np.ones(2),
                   max_acceleration=np.ones(2)),
    TrajectorySpec("time_optimal", two[[0, 2]], velocities=np.array([[1.5, 0.0], [0.0, 0.0]]),
                   max_velocity=np.ones(2), max_acceleration=np.ones(2),
                   max_jerk=np.full(2, 4.0)),
]
for spec in specs:
    motion = plan_trajectory(spec)
    assert certify_motion(motion).certificate.ok, spec.method
    # the arms and the Cartesian planners add position bounds to the same promises
    bounded = replace(motion.promises, position_bounds=(np.full(2, -10.0), np.full(2, 10.0)))
    traj = motion.trajectory
    assert certify(traj.breakpoints, traj.coefficients, bounded).ok, spec.method
"""

TIME_OPTIMAL = r"""
from solvers.errors import WaypathError
from solvers.trajectory import TrajectorySpec, plan_trajectory

# moves from moving starts, every sync: the time sync's search for a common duration and
# the phase sync's line call the profile kernels from Python
rng = np.random.default_rng(7)
answered = 0
for sync in ("phase", "time", "none"):
    for _ in range(20):
        for jerk in (None, np.full(3, 5.0)):
            velocities, accelerations = np.zeros((2, 3)), np.zeros((2, 3))
            velocities[0], accelerations[0] = rng.uniform(-1.4, 1.4, (2, 3))
            spec = TrajectorySpec(
                "time_optimal", rng.uniform(-1.0, 1.0, (2, 3)), velocities=velocities,
                accelerations=accelerations, max_velocity=np.ones(3),
                max_acceleration=np.ones(3), max_jerk=jerk, sync=sync,
            )
            try:
                plan_trajectory(spec)
                answered += 1
            except WaypathError:
                pass  # a refusal (e.g. sync none with a goal the early joints overrun)
line = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])  # rest to rest: phase sync on the line
plan_trajectory(TrajectorySpec("time_optimal", line, max_velocity=np.ones(3),
                               max_acceleration=np.ones(3), sync="phase"))
assert answered >= 40, answered
"""

OBSERVE = r"""
from solvers.navigation.known_map import UNKNOWN, KnownMap

# a session's observations (POST /v1/navigation/{id}/observations), disc robot
known = KnownMap(np.full((20, 20), UNKNOWN, dtype=np.uint8), 0.5, (0.0, 0.0), 1.2)
known.observe(np.array([45, 46, 47]), np.arange(10))
"""


def _compiled_after_warm_up(work: str, modules: list[str]) -> dict[str, list[int]]:
    """Kernels of ``modules`` that gained a signature in ``work``, after the warm-up."""
    run = subprocess.run(
        [sys.executable, "-c", HEAD + work + TAIL, *modules],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-3000:]
    return dict(json.loads(run.stdout.strip().splitlines()[-1]))


def test_no_certificate_kernel_compiles_after_the_warm_up() -> None:
    """Motions of every trajectory method, and the position bounds of arms and Cartesian ones."""
    modules = ["solvers.certificate._kernel", "solvers.certificate._scales"]
    assert _compiled_after_warm_up(CERTIFY, [*modules, "solvers.certificate._tables"]) == {}


def test_no_navigation_kernel_compiles_for_a_sessions_observations() -> None:
    modules = ["solvers.navigation._step", "solvers.navigation.sensor"]
    assert _compiled_after_warm_up(OBSERVE, [*modules, "solvers.navigation._dstar"]) == {}


def test_no_profile_kernel_compiles_for_time_optimal_moves() -> None:
    """From moving starts, with every sync mode, with and without a jerk limit."""
    modules = [
        f"solvers.trajectory._profile_{name}"
        for name in ("kernel", "sync", "stack", "phases", "roots", "ramps", "families")
    ]
    assert _compiled_after_warm_up(TIME_OPTIMAL, modules) == {}
