"""Limits: time-optimal and jerk-limited motion against ruckig, toppra and robotics-toolbox.

- ruckig: random 6-joint rest-to-rest moves, durations (must agree) and time per
  trajectory (ours in-process through the planner vs ruckig's Python call);
- toppra (seidel; ``ParametrizeConstAccel`` and the default spline parametrizer):
  random 6-joint paths through 5 waypoints with v <= 2, a <= 4, the same spline
  path for both; duration, largest limit overshoot (toppra measured densely,
  ours exactly from the polynomial roots), time per path;
- robotics-toolbox ``mtraj(trapezoidal)`` for the ruckig moves: the duration it
  needs to respect the same limits (its peak velocity/acceleration scale with
  1/T and 1/T^2), and its time per call;
- ruckig from any state: random 6-joint moves with start velocities and
  accelerations up to 1.5 times the limits (so many start outside them and are
  braked first) and any goal state within them; per-joint minimum durations
  (sync none), time-sync durations, and time per trajectory.

Medians of several runs; ratios are ours / theirs. Our timings are in-process
calls with prepared inputs, like ruckig's (its ``InputParameter`` is built once).
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable

import numpy as np

from bench._report import target
from bench._timing import alternating, median_time
from solvers.errors import WaypathError
from solvers.trajectory import TrajectorySpec, plan_trajectory
from solvers.trajectory.compiled import geometric_path

V_PATH, A_PATH = 2.0, 4.0


def _moves(count: int, seed: int = 0) -> list[dict[str, np.ndarray]]:
    rng = np.random.default_rng(seed)
    return [
        {
            "start": rng.uniform(-3, 3, 6),
            "goal": rng.uniform(-3, 3, 6),
            "v": rng.uniform(0.5, 3.0, 6),
            "a": rng.uniform(0.5, 5.0, 6),
            "j": rng.uniform(2.0, 20.0, 6),
        }
        for _ in range(count)
    ]


def _ours(move: dict[str, np.ndarray], jerk: bool) -> TrajectorySpec:
    return TrajectorySpec(
        method="time_optimal",
        waypoints=np.vstack([move["start"], move["goal"]]),
        max_velocity=move["v"],
        max_acceleration=move["a"],
        max_jerk=move["j"] if jerk else None,
    )


def _ruckig_call(move: dict[str, np.ndarray], jerk: bool) -> Callable[[], float]:
    import ruckig

    inp = ruckig.InputParameter(6)
    inp.current_position, inp.target_position = list(move["start"]), list(move["goal"])
    inp.current_velocity = inp.target_velocity = [0.0] * 6
    inp.current_acceleration = inp.target_acceleration = [0.0] * 6
    inp.max_velocity, inp.max_acceleration = list(move["v"]), list(move["a"])
    inp.max_jerk = list(move["j"]) if jerk else [math.inf] * 6
    otg = ruckig.Ruckig(6)
    trajectory = ruckig.Trajectory(6)

    def call() -> float:
        otg.calculate(inp, trajectory)
        return float(trajectory.duration)

    return call


def _rtb_duration(move: dict[str, np.ndarray]) -> tuple[float, Callable[[], object]]:
    from roboticstoolbox import mtraj, trapezoidal

    t = np.linspace(0.0, 1.0, 2001)
    run = mtraj(trapezoidal, move["start"], move["goal"], t)
    v_peak = np.abs(run.qd).max(axis=0)
    a_peak = np.abs(run.qdd).max(axis=0)
    needed = float(max(np.max(v_peak / move["v"]), np.max(np.sqrt(a_peak / move["a"]))))
    return needed, lambda: mtraj(trapezoidal, move["start"], move["goal"], t)


def _kernel_call(move: dict[str, np.ndarray], jerk: bool) -> Callable[[], object]:
    """Our compiled two-state kernel: profiles and the synchronized piecewise cubic."""
    from solvers.trajectory import compiled as kernel

    rest = np.zeros(6)
    args = (
        move["start"],
        move["goal"],
        rest,
        rest,
        move["v"],
        move["a"],
        move["j"] if jerk else np.full(6, math.inf),
    )
    return lambda: kernel.plan_two_state(*args, kernel.SLOWEST, 0.0, 0.0)


def _ruckig_table(quick: bool) -> list[str]:
    """Durations and times per 6-joint rest-to-rest trajectory; three levels of ours.

    - trajectory: the compiled kernel call that computes every joint's profile,
      synchronizes them and returns the piecewise cubic (breakpoints and
      coefficients) -- the work of ruckig's ``calculate`` (profiles into its
      ``Trajectory``);
    - planner: ``plan_trajectory`` from a prepared ``TrajectorySpec``: the same
      plus the request checks, the promises for the certificate and the notes;
    - certified: the planner and the certificate (every boundary condition and
      exact limit check).
    """
    from solvers.trajectory import certify_motion

    moves = _moves(10 if quick else 40)
    repeats = 15 if quick else 41
    rows = [
        "| profile | moves | max rel. duration diff vs ruckig | ruckig [us] | "
        "ours: trajectory [us] | ratio | ours: planner [us] | ratio | "
        "ours: planner + certificate [us] | ratio | certificate / planner |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for jerk in (False, True):
        diffs: list[float] = []
        times: dict[str, list[float]] = {
            "ruckig": [],
            "kernel": [],
            "planner": [],
            "cert": [],
            "certificate": [],
        }
        for move in moves:
            spec = _ours(move, jerk)
            call = _ruckig_call(move, jerk)
            kernel_call = _kernel_call(move, jerk)
            ours = plan_trajectory(spec).trajectory.duration
            theirs = call()
            _, _, minimum, breaks, _ = kernel_call()  # type: ignore[misc]
            assert breaks[-1] == ours == minimum.max()
            diffs.append(abs(ours - theirs) / theirs)
            times["ruckig"].append(median_time(call, repeats))
            times["kernel"].append(median_time(kernel_call, repeats))
            motion = plan_trajectory(spec)
            planner, certificate = alternating(
                lambda spec=spec: plan_trajectory(spec),  # type: ignore[misc]
                lambda motion=motion: certify_motion(motion),  # type: ignore[misc]
                repeats,
            )
            times["planner"].append(planner)
            times["cert"].append(planner + certificate)
            times["certificate"].append(certificate)
        us = {k: statistics.median(v) * 1e6 for k, v in times.items()}
        r = us["ruckig"]
        name = "double-S (v, a, j)" if jerk else "trapezoid (v, a)"
        target(
            "limits",
            f"{name}: planner / ruckig calculate",
            value=us["planner"] / r,
            limit=10.0,
            unit="x",
        )
        share = statistics.median(
            c / p for c, p in zip(times["certificate"], times["planner"], strict=True)
        )
        target("limits", f"{name}: certificate / planner", value=share, limit=1.0, unit="x")
        rows.append(
            f"| {name} | {len(moves)} | {max(diffs):.2e} | {r:.2f} | {us['kernel']:.2f} | "
            f"{us['kernel'] / r:.1f}x | {us['planner']:.1f} | {us['planner'] / r:.0f}x | "
            f"{us['cert']:.0f} | {us['cert'] / r:.0f}x | {share:.2f}x |"
        )
    rtb_ratio, rtb_t, ours_t = [], [], []
    for move in moves:
        needed, call = _rtb_duration(move)
        spec = _ours(move, False)
        rtb_ratio.append(needed / plan_trajectory(spec).trajectory.duration)
        rtb_t.append(median_time(call, 3))
        ours_t.append(median_time(lambda spec=spec: plan_trajectory(spec), 3))
    rows += [
        "",
        "| robotics-toolbox `mtraj(trapezoidal)` | value |",
        "| --- | ---: |",
        f"| duration it needs to respect v, a / our time-optimal (median) | "
        f"{statistics.median(rtb_ratio):.3f} |",
        f"| its time per call [ms] (2001 samples) | {statistics.median(rtb_t) * 1e3:.3f} |",
        f"| our time per call [ms] (piecewise polynomial) | "
        f"{statistics.median(ours_t) * 1e3:.3f} |",
    ]
    return rows


def _toppra_run(waypoints: np.ndarray, parametrizer: str) -> tuple[float, float, float, float]:
    import toppra as ta

    def solve() -> object:
        ss, _ = geometric_path(waypoints)
        path = ta.SplineInterpolator(ss, waypoints, bc_type="not-a-knot")
        constraints = [
            ta.constraint.JointVelocityConstraint(np.tile([-V_PATH, V_PATH], (6, 1))),
            ta.constraint.JointAccelerationConstraint(np.tile([-A_PATH, A_PATH], (6, 1))),
        ]
        instance = ta.algorithm.TOPPRA(
            constraints, path, solver_wrapper="seidel", parametrizer=parametrizer
        )
        return instance.compute_trajectory()

    elapsed = median_time(solve, 3)
    trajectory = solve()
    t = np.linspace(0.0, trajectory.duration, 50001)
    v_over = float(np.abs(trajectory(t, 1)).max() / V_PATH - 1.0)
    a_over = float(np.abs(trajectory(t, 2)).max() / A_PATH - 1.0)
    return float(trajectory.duration), max(v_over, 0.0), max(a_over, 0.0), elapsed


def _toppra_table(quick: bool) -> list[str]:
    import toppra as ta

    ta.setup_logging("WARNING")
    rng = np.random.default_rng(5)
    paths = [rng.uniform(-2, 2, (5, 6)) for _ in range(4 if quick else 12)]
    from solvers.trajectory import certify_motion

    ours_d, over_v, over_a, ours_t, cert_t = [], [], [], [], []
    peers: dict[str, list[tuple[float, float, float, float]]] = {
        "ParametrizeConstAccel": [],
        "ParametrizeSpline": [],
    }
    for waypoints in paths:
        spec = TrajectorySpec(
            method="time_optimal",
            waypoints=waypoints,
            max_velocity=np.full(6, V_PATH),
            max_acceleration=np.full(6, A_PATH),
        )
        traj = plan_trajectory(spec).trajectory
        ours_d.append(traj.duration)
        over_v.append(max(traj.max_abs(1)[0].max() / V_PATH - 1.0, 0.0))
        over_a.append(max(traj.max_abs(2)[0].max() / A_PATH - 1.0, 0.0))
        ours_t.append(median_time(lambda spec=spec: plan_trajectory(spec), 3))
        motion = plan_trajectory(spec)
        cert_t.append(median_time(lambda motion=motion: certify_motion(motion), 3))
        for name, runs in peers.items():
            runs.append(_toppra_run(waypoints, name))
    const = [r[0] for r in peers["ParametrizeConstAccel"]]
    rows = [
        f"Paths: {len(paths)} random 6-joint paths through 5 waypoints (not-a-knot cubic spline "
        f"over chord length, the same path for all), |v| <= {V_PATH}, |a| <= {A_PATH}.",
        "",
        "| planner | median duration / toppra ConstAccel | worst duration / ConstAccel | "
        "largest v overshoot | largest a overshoot | time per path [ms] | "
        "+ certificate [ms] |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    ratios = [o / c for o, c in zip(ours_d, const, strict=True)]
    rows.append(
        f"| waypath time_optimal (exact check) | {statistics.median(ratios):.4f} | "
        f"{max(ratios):.4f} | {max(over_v):.1e} | {max(over_a):.1e} | "
        f"{statistics.median(ours_t) * 1e3:.1f} | {statistics.median(cert_t) * 1e3:.1f} |"
    )
    for name, runs in peers.items():
        r = [run[0] / c for run, c in zip(runs, const, strict=True)]
        rows.append(
            f"| toppra seidel + {name} (dense, 50001 samples) | {statistics.median(r):.4f} | "
            f"{max(r):.4f} | {max(run[1] for run in runs):.2e} | "
            f"{max(run[2] for run in runs):.2e} | "
            f"{statistics.median(run[3] for run in runs) * 1e3:.1f} | - |"
        )
    return rows


def _any_state_moves(count: int, seed: int = 1) -> list[dict[str, np.ndarray]]:
    rng = np.random.default_rng(seed)
    moves = []
    for move in _moves(count, seed):
        v, a, j = move["v"], move["a"], move["j"]
        vf = rng.uniform(-1.0, 1.0, 6) * v
        af = rng.uniform(-0.5, 0.5, 6) * a
        af = np.where(np.abs(vf - af * np.abs(af) / (2.0 * j)) <= v, af, 0.0)  # reachable goal
        moves.append(
            dict(
                move,
                v0=rng.uniform(-1.5, 1.5, 6) * v,
                a0=rng.uniform(-1.5, 1.5, 6) * a,
                vf=vf,
                af=af,
            )
        )
    return moves


def _any_state_calls(
    move: dict[str, np.ndarray], mode: str
) -> tuple[Callable[[], object], Callable[[], object]]:
    """Ruckig's ``calculate`` and our kernel's fused plan for one any-state move."""
    import ruckig

    from solvers.trajectory import compiled as kernel

    inp = ruckig.InputParameter(6)
    inp.current_position, inp.target_position = list(move["start"]), list(move["goal"])
    inp.current_velocity, inp.target_velocity = list(move["v0"]), list(move["vf"])
    inp.current_acceleration, inp.target_acceleration = list(move["a0"]), list(move["af"])
    inp.max_velocity, inp.max_acceleration = list(move["v"]), list(move["a"])
    inp.max_jerk = list(move["j"])
    inp.synchronization = (
        ruckig.Synchronization.No if mode == "none" else ruckig.Synchronization.Time
    )
    otg, trajectory = ruckig.Ruckig(6), ruckig.Trajectory(6)

    def theirs() -> object:
        result = otg.calculate(inp, trajectory)
        return None if result not in (ruckig.Result.Working, ruckig.Result.Finished) else trajectory

    args = tuple(move[k] for k in ("start", "goal", "v0", "vf", "a0", "af", "v", "a", "j"))
    code = kernel.NONE if mode == "none" else kernel.SLOWEST
    return theirs, lambda: kernel.plan_states(*args, code, 0.0, 0.0)


def _any_state_spec(move: dict[str, np.ndarray], mode: str) -> TrajectorySpec:
    """The same move as a planner request (what ``/v1/trajectories`` hands the planner)."""
    return TrajectorySpec(
        method="time_optimal",
        waypoints=np.vstack([move["start"], move["goal"]]),
        velocities=np.vstack([move["v0"], move["vf"]]),
        accelerations=np.vstack([move["a0"], move["af"]]),
        max_velocity=move["v"],
        max_acceleration=move["a"],
        max_jerk=move["j"],
        sync=mode,
    )


def _any_state_table(quick: bool) -> list[str]:
    """Our profiles from any state against ruckig's (durations, time per trajectory)."""
    moves = _any_state_moves(20 if quick else 200)
    repeats = 5 if quick else 15
    rows = [
        "| sync | moves ruckig solves | equal to 1e-6 | max rel. diff (equal ones) | ours later "
        "(blocked) | ruckig [us] | ours: trajectory [us] | ratio | ours: planner [us] | ratio |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for mode in ("none", "time"):
        solved = equal = later = refused = 0
        worst = 0.0
        t_theirs: list[float] = []
        t_ours: list[float] = []
        t_planner: list[float] = []
        for move in moves:
            theirs, ours = _any_state_calls(move, mode)
            trajectory = theirs()
            if trajectory is None:
                continue
            solved += 1
            status, _, minimum, breaks, _ = ours()  # type: ignore[misc]
            if mode == "none":
                expected = np.asarray(trajectory.independent_min_durations)  # type: ignore[attr-defined]
                diff = float(np.max(np.abs(minimum - expected) / np.maximum(expected, 1e-9)))
            else:
                got = breaks[-1] - breaks[0] if status == 0 else math.inf
                diff = abs(got - trajectory.duration) / trajectory.duration  # type: ignore[attr-defined]
            if diff <= 1e-6:
                equal += 1
                worst = max(worst, diff)
            else:
                later += 1
            spec = _any_state_spec(move, mode)
            t_theirs.append(median_time(theirs, repeats))
            t_ours.append(median_time(ours, repeats))
            try:
                plan_trajectory(spec)
            except WaypathError:  # refused (e.g. sync none: an early joint's tail too fast)
                refused += 1
                continue
            t_planner.append(median_time(lambda spec=spec: plan_trajectory(spec), repeats))
        r, o = statistics.median(t_theirs) * 1e6, statistics.median(t_ours) * 1e6
        p = statistics.median(t_planner) * 1e6
        target(
            "limits",
            f"any state, sync {mode}: planner / ruckig calculate",
            value=p / r,
            limit=10.0,
            unit="x",
        )
        rows.append(
            f"| {mode} | {solved} | {equal} | {worst:.2e} | {later} | {r:.2f} | {o:.1f} | "
            f"{o / r:.0f}x | {p:.1f} ({refused} refused) | {p / r:.0f}x |"
        )
    return rows


def main(quick: bool = False) -> str:
    """Markdown tables (see the module docstring)."""
    lines = ["### Two states: ruckig and robotics-toolbox", ""]
    lines += _ruckig_table(quick)
    lines += ["", "### Any state to any state: ruckig", ""]
    lines += _any_state_table(quick)
    lines += ["", "### Through waypoints: toppra", ""]
    lines += _toppra_table(quick)
    return "\n".join(lines)
