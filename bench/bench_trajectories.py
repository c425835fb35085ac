"""Joint-space methods side by side with robotics-toolbox-python and ruckig.

Same inputs for both sides in one run: durations, agreement (largest position
difference on common sample times) and the median time per call, each side
including its own sampling at ``RATE`` Hz. The peers are imported here only, so
tests never need them; a peer that is missing is reported in the table.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench._report import target
from bench._timing import alternating, median_time
from solvers.trajectory.lspb import lspb
from solvers.trajectory.multi_lspb import multi_lspb
from solvers.trajectory.polynomial import quintic
from solvers.trajectory.ptp import ptp
from solvers.trajectory.sampling import sample

RATE = 100.0  # Hz
DOF = 6
START = np.array([0.0, -0.5, 1.0, 0.2, -1.2, 0.7])
GOAL = np.array([1.2, 0.4, -0.6, 0.25, 0.3, -0.9])
VMAX = np.array([1.0, 0.8, 1.2, 2.0, 1.5, 1.0])
AMAX = np.array([2.0, 1.5, 3.0, 4.0, 2.5, 2.0])
DURATION = 3.0
VIAS = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.6, -0.4, 0.5, 0.3, -0.2, 0.1],
        [1.0, 0.2, 0.9, -0.3, 0.4, 0.5],
        [0.4, 0.6, 0.2, 0.1, 0.8, -0.2],
    ]
)
SEGMENT = 2.0  # s per via segment
TACC = 0.4  # s, mstraj blend time
_ENDS = np.vstack([START, GOAL])
_TIMES = np.array([0.0, DURATION])


@dataclass
class Row:
    case: str
    ours: str
    peer: str
    our_duration: float
    peer_duration: float | None
    agreement: float | None
    our_time: float
    peer_time: float | None
    remark: str = ""


def _grid(duration: float) -> np.ndarray:
    return np.append(np.arange(0.0, duration - 1e-9, 1.0 / RATE), duration)


def _ours_quintic() -> tuple[np.ndarray, float]:
    """Plan and sample positions, velocities and accelerations (what ``jtraj`` returns)."""
    result = quintic(_ENDS, _TIMES)  # inputs built once, as the peer's are
    samples = sample(result.trajectory, RATE, 1_000_000)
    return samples.position, result.trajectory.duration


def _ours_lspb(acceleration: np.ndarray) -> tuple[np.ndarray, float]:
    result = lspb(np.vstack([START, GOAL]), np.array([0.0, DURATION]), acceleration)
    return result.trajectory.evaluate(_grid(DURATION)), result.trajectory.duration


def _ours_ptp(sync: str) -> tuple[np.ndarray, float]:
    result = ptp(np.vstack([START, GOAL]), VMAX, AMAX, sync)
    traj = result.trajectory
    return traj.evaluate(_grid(traj.duration)), traj.duration


def _ours_multi(acceleration: np.ndarray) -> tuple[np.ndarray, float]:
    times = SEGMENT * np.arange(VIAS.shape[0])
    result = multi_lspb(VIAS, times, acceleration)
    traj = result.trajectory
    return traj.evaluate(_grid(traj.duration)), traj.duration


def _rtb_rows(repeats: int) -> list[Row]:
    try:
        import roboticstoolbox as rtb
    except ImportError as exc:  # pragma: no cover - depends on the machine
        return [Row("robotics-toolbox", "-", f"not installed ({exc})", 0, None, None, 0, None)]
    rows = []
    t = _grid(DURATION)
    ours, our_t = _ours_quintic()
    peer = rtb.jtraj(START, GOAL, t).q
    # q, qd and qdd on both sides, called in alternation
    our_time, peer_time = alternating(
        _ours_quintic, lambda: rtb.jtraj(START, GOAL, t), 10 * repeats, warm=True
    )
    rows.append(
        Row(
            "rest-to-rest quintic, 6 joints, 3 s (q, qd, qdd)",
            "quintic",
            "rtb jtraj",
            our_t,
            float(t[-1]),
            float(np.max(np.abs(ours - peer))),
            our_time,
            peer_time,
        )
    )
    # rtb's trapezoidal default cruise speed V = 1.5 |dq| / T is the blend acceleration
    # a = V^2 / (V T - |dq|) = 4.5 |dq| / T^2 of an LSPB: the same profile on both sides
    acceleration = 4.5 * np.abs(GOAL - START) / DURATION**2
    ours, our_t = _ours_lspb(acceleration)
    peer = rtb.mtraj(rtb.trapezoidal, START, GOAL, t).q
    rows.append(
        Row(
            "LSPB, 6 joints, 3 s, a = 4.5 abs(dq) / T^2",
            "lspb",
            "rtb mtraj(trapezoidal)",
            our_t,
            float(t[-1]),
            float(np.max(np.abs(ours - peer))),
            median_time(lambda: _ours_lspb(acceleration), repeats, warm=True),
            median_time(lambda: rtb.mtraj(rtb.trapezoidal, START, GOAL, t), repeats, warm=True),
        )
    )
    # mstraj blends for a fixed time TACC; Craig's blends follow from accelerations.
    # Give every interior via the acceleration that makes its blend last TACC.
    slopes = np.diff(VIAS, axis=0) / SEGMENT
    acceleration = np.full(VIAS.shape, 1.0)
    acceleration[1:-1] = np.maximum(np.abs(np.diff(slopes, axis=0)) / TACC, 1e-3)
    acceleration[[0, -1]] = np.maximum(np.abs(slopes[[0, -1]]) / (0.5 * TACC), 1e-3)
    ours, our_t = _ours_multi(acceleration)

    def peer_mstraj() -> np.ndarray:
        return np.asarray(
            rtb.mstraj(VIAS[1:], 1.0 / RATE, TACC, tsegment=[SEGMENT] * 3, q0=VIAS[0]).q
        )

    peer = peer_mstraj()
    common = min(ours.shape[0], peer.shape[0])
    rows.append(
        Row(
            "4 via points, 6 joints, 2 s segments",
            "multi_lspb (Craig)",
            "rtb mstraj (tacc = 0.4 s)",
            our_t,
            (peer.shape[0] - 1) / RATE,
            float(np.max(np.abs(ours[:common] - peer[:common]))),
            median_time(lambda: _ours_multi(acceleration), repeats, warm=True),
            median_time(peer_mstraj, repeats, warm=True),
            "different blend schemes: mstraj blends for a fixed time and starts with a "
            "half blend; not expected to agree",
        )
    )
    return rows


def _ruckig_rows(repeats: int) -> list[Row]:
    try:
        import ruckig
    except ImportError as exc:  # pragma: no cover - depends on the machine
        return [Row("ruckig", "-", f"not installed ({exc})", 0, None, None, 0, None)]

    def peer(sync: str) -> tuple[np.ndarray, float]:
        inp = ruckig.InputParameter(DOF)
        inp.current_position = START.tolist()
        inp.target_position = GOAL.tolist()
        inp.max_velocity = VMAX.tolist()
        inp.max_acceleration = AMAX.tolist()
        inp.max_jerk = [1e7] * DOF  # so large that the profile is a trapezoid
        if sync == "none":
            inp.synchronization = ruckig.Synchronization.No
        traj = ruckig.Trajectory(DOF)
        ruckig.Ruckig(DOF).calculate(inp, traj)
        grid = _grid(traj.duration)
        return np.array([traj.at_time(float(t))[0] for t in grid]), float(traj.duration)

    rows = []
    for sync in ("none", "time"):
        ours, our_t = _ours_ptp(sync)
        theirs, their_t = peer(sync)
        common = min(ours.shape[0], theirs.shape[0])
        rows.append(
            Row(
                f"rest-to-rest from limits, 6 joints, sync = {sync}",
                "ptp / lspb from limits",
                "ruckig (jerk 1e7)",
                our_t,
                their_t,
                float(np.max(np.abs(ours[:common] - theirs[:common]))),
                median_time(lambda s=sync: _ours_ptp(s), repeats, warm=True),  # type: ignore[misc]
                median_time(lambda s=sync: peer(s), repeats, warm=True),  # type: ignore[misc]
            )
        )
    return rows


def _fmt(x: float | None, unit: float = 1.0, digits: int = 4) -> str:
    return "-" if x is None else f"{x * unit:.{digits}g}"


def _certificate_rows(repeats: int) -> list[str]:
    """Planner vs its certificate on the same answer (issue 11's target: at most 1x)."""
    from solvers.trajectory import TrajectorySpec, certify_motion, plan_trajectory

    specs = {
        "6-joint double-S time_optimal": TrajectorySpec(
            "time_optimal",
            np.vstack([START, GOAL]),
            max_velocity=VMAX,
            max_acceleration=AMAX,
            max_jerk=10.0 * AMAX,
        ),
        "6-joint rest-to-rest quintic, 3 s": TrajectorySpec(
            "quintic", np.vstack([START, GOAL]), times=np.array([0.0, DURATION])
        ),
        "6-joint quintic through 4 waypoints": TrajectorySpec(
            "quintic", VIAS, times=SEGMENT * np.arange(VIAS.shape[0])
        ),
    }
    lines = [
        "| answer | checks | planner [us] | certificate [us] | certificate / planner |",
        "| --- | ---: | ---: | ---: | ---: |",
    ]
    for name, spec in specs.items():
        motion = plan_trajectory(spec)
        checks = len(certify_motion(motion).certificate.checks)
        planner, certificate = alternating(
            lambda spec=spec: plan_trajectory(spec),  # type: ignore[misc]
            lambda motion=motion: certify_motion(motion),  # type: ignore[misc]
            repeats,
            warm=True,
        )
        target(
            "trajectories",
            f"certificate / planner, {name}",
            value=certificate / planner,
            limit=1.0,
            unit="x",
        )
        lines.append(
            f"| {name} | {checks} | {planner * 1e6:.1f} | {certificate * 1e6:.1f} | "
            f"{certificate / planner:.2f}x |"
        )
    return lines


def main(quick: bool) -> str:
    """Markdown table: ours vs robotics-toolbox-python and ruckig on the same inputs."""
    repeats = 5 if quick else 31
    rows = _rtb_rows(repeats) + _ruckig_rows(repeats)
    lines = [
        f"Samples at {RATE:g} Hz on both sides; times are medians of {repeats} calls "
        "(plan + sample), ratio = peer time / our time.",
        "",
        "| case | ours | peer | duration ours [s] | duration peer [s] | max abs position "
        "difference | ours [us] | peer [us] | ratio | remark |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        ratio = None if r.peer_time is None or r.our_time == 0 else r.peer_time / r.our_time
        if r.ours == "quintic" and r.peer_time is not None:
            target(
                "trajectories",
                "rest-to-rest quintic, 6 joints: ours / rtb jtraj (time per call)",
                value=r.our_time / r.peer_time,
                limit=1.0,
                unit="x",
            )
        lines.append(
            f"| {r.case} | {r.ours} | {r.peer} | {_fmt(r.our_duration, digits=6)} | "
            f"{_fmt(r.peer_duration, digits=6)} | {_fmt(r.agreement, digits=3)} | "
            f"{_fmt(r.our_time, 1e6)} | {_fmt(r.peer_time, 1e6)} | {_fmt(ratio, digits=3)} | "
            f"{r.remark} |"
        )
    lines += ["", "Certificate cost (same answer, medians; target: at most 1x the planner):", ""]
    lines += _certificate_rows(repeats * 10)
    return "\n".join(lines)
