"""A proven lower bound of the clearance along a timed joint motion.

Between two checked times ``t_a < t_b`` no point of a collision shape on
chain frame ``f`` moves more than ``S_f = sum_{i < f} r_i TV_i`` (``r_i``:
:attr:`ArmModel.lever`, ``TV_i``: joint ``i``'s total variation on ``[t_a,
t_b]``), and a shape on frame ``g > f`` moves relative to frame ``f`` by at most
``S_fg = sum_{f <= i < g} r_i TV_i``. Every time at which a joint's velocity
changes sign (the real roots of each segment's velocity polynomial) is a
checked time, so each joint is monotone between checked times and ``TV_i =
|q_i(t_b) - q_i(t_a)|`` exactly. The pairs are grouped into columns (a frame's
shapes against the obstacles: ``S = S_f``; the self pairs of frames ``f < g``:
``S = S_fg``, their distance does not change when both frames move together);
a column's smallest distance is 1-Lipschitz in the motion it sees, so on
``[t_a, t_b]``

    clearance_c(t) >= max(d_a - S(t_a, t), d_b - S(t, t_b)) >= (d_a + d_b - S) / 2

(``S`` is additive). ``d`` is the column's exact smallest distance at a
checked time (:class:`CollisionModel`) less FCL's tolerance. Intervals whose
bound is below the margin are bisected until it holds or a sample cap is
reached. This module evaluates the polynomial
itself (Horner) and shares no arithmetic with the planner.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.arm._collision import CollisionModel, Contact
from solvers.arm._fcl import FCL_TOLERANCE
from solvers.certificate import CheckResult
from solvers.errors import SolverTimeout

__all__ = ["ClearanceProof", "prove_clearance", "velocity_roots"]

FloatArray = NDArray[np.float64]

#: Largest number of checked times of one proof.
MAX_SAMPLES = 20000


@dataclass(frozen=True)
class ClearanceProof:
    """Proven bounds [m] (obstacles; links among themselves), where, and how many times checked."""

    lower_bound: float
    self_lower_bound: float
    t: float
    samples: int
    margin: float
    nearest: Contact | None
    sample_minimum: float

    @property
    def ok(self) -> bool:
        """Tell whether obstacles clear the margin and no two links touch."""
        return bool(self.lower_bound >= self.margin and self.self_lower_bound >= 0.0)

    def checks(self, describe: str) -> list[CheckResult]:
        """The certificate lines: obstacles against the margin, links against zero.

        ``tolerance = 0``: the proven bound already has FCL's tolerance taken
        off, so ``ok`` is exactly ``bound >= required``; ``scale = max(1,
        |required|)``; ``error = FCL_TOLERANCE``, how far each distance the bound
        is built from may be from the exact one (subtracted, so the bound errs
        low only).
        """
        note = (
            f"proven lower bound along the whole motion ({self.samples} checked times: FCL "
            "distance less sum_i r_i |dq_i|)"
        )
        return [
            CheckResult(
                "clearance",
                "min_distance",
                self.margin,
                self.lower_bound,
                max(self.margin - self.lower_bound, 0.0),
                self.lower_bound >= self.margin,
                t=self.t,
                note=f"robot to obstacles: {note}; nearest: {describe}",
                tolerance=0.0,
                scale=max(1.0, abs(self.margin)),
                error=FCL_TOLERANCE,
            ),
            CheckResult(
                "clearance",
                "self_distance",
                0.0,
                self.self_lower_bound,
                max(-self.self_lower_bound, 0.0),
                self.self_lower_bound >= 0.0,
                note=f"non-adjacent links not disabled by the SRDF: {note}",
                tolerance=0.0,
                scale=1.0,
                error=FCL_TOLERANCE,
            ),
        ]


def _evaluate(breakpoints: FloatArray, coefficients: FloatArray, times: FloatArray) -> FloatArray:
    seg = np.clip(np.searchsorted(breakpoints, times, side="right") - 1, 0, len(breakpoints) - 2)
    tau = (times - breakpoints[seg])[:, None]
    c = coefficients[seg]  # (N, dof, K)
    out = c[:, :, -1].copy()
    for k in range(c.shape[2] - 2, -1, -1):
        out = out * tau + c[:, :, k]
    return out


def velocity_roots(breakpoints: FloatArray, coefficients: FloatArray) -> FloatArray:
    """Times inside segments where some joint's velocity is zero (companion-matrix roots)."""
    m, dof, order = coefficients.shape
    if order < 3:
        return np.zeros(0)
    powers = np.arange(1, order)
    vel = (coefficients[:, :, 1:] * powers).reshape(m * dof, order - 1)  # ascending
    h = np.repeat(np.diff(breakpoints), dof)
    start = np.repeat(breakpoints[:-1], dof)
    scale = np.abs(vel).max(axis=1)
    out: list[FloatArray] = []
    significant = np.abs(vel) > 1e-13 * scale[:, None]
    degree = np.where(
        significant.any(axis=1), order - 2 - np.argmax(significant[:, ::-1], axis=1), 0
    )
    for d in range(1, order - 1):
        rows = np.flatnonzero(degree == d)
        if rows.size == 0:
            continue
        lead = vel[rows, d]
        companion = np.zeros((rows.size, d, d))
        companion[:, 1:, :-1] = np.eye(d - 1)
        companion[:, :, -1] = -vel[rows, :d] / lead[:, None]
        roots = np.linalg.eigvals(companion)
        real = np.abs(roots.imag) <= 1e-7 * np.maximum(1.0, np.abs(roots.real))
        tau = roots.real
        inside = real & (tau > 0.0) & (tau < h[rows, None])
        out.append((start[rows, None] + tau)[inside])
    return np.concatenate(out) if out else np.zeros(0)


def prove_clearance(
    model: CollisionModel,
    breakpoints: FloatArray,
    coefficients: FloatArray,
    margin: float,
    *,
    initial_step: float = 0.05,
    max_samples: int = MAX_SAMPLES,
    deadline: float | None = None,
    give_up: bool = False,
) -> ClearanceProof:
    """Prove ``clearance(t) >= lower_bound`` for every ``t`` of the motion.

    ``initial_step`` [m]: the first checked times keep ``S`` below this between
    neighbours; intervals are then bisected where the bound misses ``margin``.
    ``deadline`` (``time.perf_counter()``): a proof still running then stops with
    :class:`SolverTimeout` (checked before each round of distances and between
    FCL measures), never with a bound it has not finished. ``give_up``: stop
    refining once a checked time is closer than ``margin`` (the proof cannot
    hold then; the bound returned is still a lower bound, only a looser one).
    """
    moving = _moving(model)
    env_cols = model.fast.env_columns
    base = np.unique(np.concatenate([breakpoints, velocity_roots(breakpoints, coefficients)]))
    q = _evaluate(breakpoints, coefficients, base)
    sweep = (np.abs(np.diff(q, axis=0)) @ moving.T).max(axis=1, initial=0.0)
    pieces = np.maximum(1, np.ceil(sweep / initial_step)).astype(int)
    times = np.concatenate(
        [
            np.linspace(a, b, n, endpoint=False)
            for a, b, n in zip(base[:-1], base[1:], pieces, strict=True)
        ]
        + [base[-1:]]
    )
    d = np.zeros((times.size, moving.shape[0]))
    done = np.zeros(times.size, dtype=bool)
    while True:
        _in_time(deadline, times.size)
        q = _evaluate(breakpoints, coefficients, times)
        d = _distances(model, q, d, done, env_cols, deadline)
        # per column: its shapes move by at most S_c between neighbouring times
        sweeps = np.abs(np.diff(q, axis=0)) @ moving.T
        column = np.minimum((d[:-1] + d[1:] - sweeps) / 2.0, np.minimum(d[:-1], d[1:]))
        bound_env = column[:, :env_cols].min(axis=1, initial=np.inf)
        bound_self = column[:, env_cols:].min(axis=1, initial=np.inf)
        bound = np.minimum(bound_env, bound_self)
        sample_min = d.min(axis=1, initial=np.inf)
        # refine only where the bound fails but both ends clear the margin
        refine = (bound < margin) & (sample_min[:-1] >= margin) & (sample_min[1:] >= margin)
        if give_up and sample_min.min() < margin:
            break
        if not refine.any() or times.size + int(refine.sum()) > max_samples:
            break
        mids = (times[:-1][refine] + times[1:][refine]) / 2.0
        order = np.argsort(np.concatenate([times, mids]), kind="stable")
        done = np.concatenate([np.ones(times.size, dtype=bool), np.zeros(mids.size, dtype=bool)])[
            order
        ]
        d = np.concatenate([d, np.zeros((mids.size, d.shape[1]))])[order]
        times = np.concatenate([times, mids])[order]
    d_env = d[:, :env_cols].min(axis=1, initial=np.inf)
    d_self = d[:, env_cols:].min(axis=1, initial=np.inf)
    worst = int(np.argmin(bound))
    at = worst if sample_min[worst] <= sample_min[worst + 1] else worst + 1
    # FCL measures the closest pair where the bound is smallest; should it find
    # the pair closer than the closed form, the bounds shift down by the gap
    q_at = _evaluate(breakpoints, coefficients, times[at : at + 1])
    env, own = model.split_nearest(model.arm.shape_poses(q_at)[0])
    gap_env = 0.0 if env is None else max(d_env[at] + FCL_TOLERANCE - env.distance, 0.0)
    gap_self = 0.0 if own is None else max(d_self[at] + FCL_TOLERANCE - own.distance, 0.0)
    nearest = env if own is None or (env is not None and env.distance <= own.distance) else own
    return ClearanceProof(
        float(bound_env.min()) - gap_env,
        float(bound_self.min()) - gap_self - model.self_allowance,
        float(times[at]),
        int(times.size),
        margin,
        nearest,
        float(sample_min.min()),
    )


def _moving(model: CollisionModel) -> FloatArray:
    """``(C, dof)``: joint ``i``'s lever where it moves proof column ``c``, else 0.

    Column ``c``'s shapes (or, for a self column, one frame relative to the
    other) move only with joints ``span[c, 0] <= i < span[c, 1]``; each point
    of them moves at most ``lever_i |dq_i|`` with joint ``i``.
    """
    span = model.fast.span
    joint = np.arange(model.arm.dof)
    inside = (joint[None, :] >= span[:, :1]) & (joint[None, :] < span[:, 1:])
    return np.where(inside, model.arm.lever[None, :], 0.0)


def _distances(
    model: CollisionModel,
    q: FloatArray,
    d: FloatArray,
    done: NDArray[np.bool_],
    env_cols: int,
    deadline: float | None = None,
) -> FloatArray:
    """Per proof column, a lower bound of its distance (less FCL's tolerance) at the new times.

    Pairs whose bound is exact (robot spheres against spheres, boxes, cylinders,
    and each other) give their distance in closed form for the whole batch. Where
    a pair of another kind bounds a column lower than its exact pairs, FCL
    measures the configuration's closest pair (environment or self): its
    distance is a lower bound of every such column, which keeps the larger of it
    and the cheap bound.
    """
    todo = np.flatnonzero(~done)
    minima = model.fast.column_minima(q[todo])  # (n, C, 2): exact, other
    best = minima[:, :, 0].copy()
    for part, index in ((slice(0, env_cols), 0), (slice(env_cols, None), 1)):
        exact, loose = minima[:, part, 0], minima[:, part, 1]
        for j in np.flatnonzero((loose < exact).any(axis=1)):
            _in_time(deadline, q.shape[0])
            poses = model.arm.shape_poses(q[todo[j]])[0]
            found = model.split_nearest(poses)[index]
            floor = np.inf if found is None else found.distance
            best[j, part] = np.minimum(exact[j], np.maximum(loose[j], floor))
    d[todo] = best - FCL_TOLERANCE
    return d


def _in_time(deadline: float | None, checked: int) -> None:
    """Stop the proof with ``solver-timeout`` once ``deadline`` has passed."""
    if deadline is not None and time.perf_counter() > deadline:
        raise SolverTimeout(
            f"the clearance proof did not finish within the time budget ({checked} checked "
            "times so far)",
            loc=("time_budget",),
        )
