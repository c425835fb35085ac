"""Sequential convex optimization of a joint path among obstacles (TrajOpt's scheme).

Variables: the interior waypoints ``q_1 .. q_{T-2}`` (the ends are fixed).
Objective: smoothness, ``sum_t |q_{t+1} - q_t|^2``. Bounds: the joint position
limits. Clearance: at every waypoint and at the midpoint of every step, each
pair (robot shape, obstacle or non-adjacent link) closer than ``cutoff`` is
linearized from FCL's signed distance ``d``, its witness point ``p`` and
normal ``n``: ``d + n' J_p(q) dq >= target`` (a midpoint's gradient splits
equally between its two waypoints), relaxed by a slack with an l1 penalty
``mu``. Each convex subproblem (a QP in the step, inside a trust region
``|dq|_inf <= delta``) is solved by OSQP through :func:`solvers.backends.qp.solve_qp`.
A step is kept when the true merit (smoothness + ``mu`` * clearance violation,
measured again by FCL) improves; the trust region grows on success and shrinks
on failure, and ``mu`` grows tenfold when the steps converge with a violation left.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from solvers.arm._collision import CollisionModel, Contact
from solvers.backends.qp import QuadraticProgram, solve_qp

__all__ = ["ScoResult", "optimize_path"]

FloatArray = NDArray[np.float64]


@dataclass
class ScoResult:
    """The optimized waypoints, whether they clear ``target``, and the effort."""

    path: FloatArray
    clear: bool
    violation: float
    iterations: int
    qp_solves: int
    notes: list[str] = field(default_factory=list)


def _points(path: FloatArray) -> FloatArray:
    """Waypoints then step midpoints: ``(2T - 1, dof)``."""
    return np.concatenate([path, 0.5 * (path[:-1] + path[1:])])


def _contacts(model: CollisionModel, path: FloatArray, cutoff: float) -> list[list[Contact]]:
    """Per checked point, the nearest pair of each robot shape closer than ``cutoff``."""
    points = _points(path)
    poses = model.arm.shape_poses(points)
    env, own = model.batch_bounds(poses)
    out = []
    for k, p in enumerate(poses):
        nearest: dict[int, Contact] = {}
        for c in model.within(p, cutoff, (env[k], own[k])):
            if c.shape not in nearest or c.distance < nearest[c.shape].distance:
                nearest[c.shape] = c
        out.append(list(nearest.values()))
    return out


def _violation(contacts: list[list[Contact]], target: float) -> float:
    return float(sum(max(target - c.distance, 0.0) for row in contacts for c in row))


def _smoothness(path: FloatArray) -> float:
    return float(np.sum(np.diff(path, axis=0) ** 2))


def _gradients(model: CollisionModel, frames: FloatArray, row: list[Contact]) -> FloatArray:
    """``d distance / d q`` of each contact of one configuration: ``(C, dof)``.

    A revolute joint ``i`` moves a point ``p`` of a shape beyond it at
    ``a_i x (p - o_i)``, so the distance changes at ``n . (a_i x (p - o_i))``;
    a self pair subtracts the other shape's term.
    """
    arm = model.arm
    chain = arm.chain
    links = frames[1:]
    axes = np.einsum("jab,jb->ja", links[:, :3, :3], chain.axes)
    origins = links[:, :3, 3]
    prismatic = np.array(chain.prismatic)
    frame_of = np.array([s.frame for s in arm.shapes])

    def term(points: FloatArray, normals: FloatArray, frame: NDArray[np.int64]) -> FloatArray:
        moved = np.cross(axes[None], points[:, None] - origins[None])
        moved[:, prismatic] = axes[prismatic][None]
        out = np.einsum("cja,ca->cj", moved, normals)
        return np.where(np.arange(arm.dof)[None] < frame[:, None], out, 0.0)

    pts = np.array([c.point for c in row])
    nrm = np.array([c.normal for c in row])
    grad = term(pts, nrm, frame_of[[c.shape for c in row]])
    own = [k for k, c in enumerate(row) if c.other is not None]
    if own:
        other = np.array([row[k].point_other for k in own])
        frames_b = frame_of[[int(row[k].other or 0) for k in own]]
        grad[own] -= term(other, nrm[own], frames_b)
    return np.asarray(grad, dtype=float)


def _subproblem(
    model: CollisionModel,
    path: FloatArray,
    contacts: list[list[Contact]],
    target: float,
    mu: float,
    delta: float,
    lower: FloatArray,
    upper: FloatArray,
) -> QuadraticProgram:
    n_pts, dof = path.shape
    inner = n_pts - 2
    nx = inner * dof
    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []
    rhs: list[float] = []
    frames = model.arm.frame_transforms(_points(path))
    n_slack = 0
    for k, row in enumerate(contacts):
        owners = [(k, 1.0)] if k < n_pts else [(k - n_pts, 0.5), (k - n_pts + 1, 0.5)]
        owners = [(t, w) for t, w in owners if 0 < t < n_pts - 1]
        if not owners or not row:
            continue
        grads = _gradients(model, frames[k], row)
        for c, g in zip(row, grads, strict=True):
            r = len(rhs)
            for t, w in owners:
                for j in range(dof):
                    rows.append(r)
                    cols.append((t - 1) * dof + j)
                    vals.append(-w * g[j])
            rows.append(r)
            cols.append(nx + n_slack)
            vals.append(-1.0)
            n_slack += 1
            # d + g (x - x_k) >= target - s  ->  -g x - s <= d - target - g x_k
            xk = sum(w * g @ path[t] for t, w in owners)
            rhs.append(c.distance - target - xk)
    # smoothness: sum |q_{t+1} - q_t|^2 over all steps, ends fixed
    diff = sp.diags(
        [np.ones(n_pts - 1), -np.ones(n_pts - 1)], [1, 0], shape=(n_pts - 1, n_pts)
    ).tocsc()
    d_inner = sp.kron(diff[:, 1:-1], sp.eye(dof))
    fixed = np.zeros((n_pts - 1) * dof)
    fixed[:dof] -= path[0]
    fixed[-dof:] += path[-1]
    p_x = 2.0 * (d_inner.T @ d_inner)
    q_x = 2.0 * (d_inner.T @ fixed)
    p = sp.block_diag([p_x, sp.csc_matrix((n_slack, n_slack))], format="csc")
    q = np.concatenate([q_x, np.full(n_slack, mu)])
    g_mat = sp.csc_matrix((vals, (rows, cols)), shape=(len(rhs), nx + n_slack))
    x0 = path[1:-1].reshape(-1)
    lb = np.concatenate([np.maximum(np.tile(lower, inner), x0 - delta), np.zeros(n_slack)])
    ub = np.concatenate([np.minimum(np.tile(upper, inner), x0 + delta), np.full(n_slack, np.inf)])
    return QuadraticProgram(
        p, q, g_mat if rhs else None, np.array(rhs) if rhs else None, lb=lb, ub=ub
    )


def optimize_path(
    model: CollisionModel,
    seed: FloatArray,
    target: float,
    *,
    deadline: float,
    cutoff_extra: float = 0.03,
    max_iterations: int = 40,
) -> ScoResult:
    """Optimize the waypoints ``seed`` (ends fixed) to clear ``target`` [m] everywhere checked."""
    lim = model.arm.robot.limits
    path = np.clip(seed, lim.lower, lim.upper)
    cutoff = target + cutoff_extra
    mu, delta = 10.0, 0.3
    contacts = _contacts(model, path, cutoff)
    violation = _violation(contacts, target)
    merit = _smoothness(path) + mu * violation
    iterations = qp_solves = 0
    notes: list[str] = []
    while iterations < max_iterations and time.perf_counter() < deadline:
        iterations += 1
        problem = _subproblem(model, path, contacts, target, mu, delta, lim.lower, lim.upper)
        result = solve_qp(
            problem,
            eps=1e-5,
            max_iter=4000,
            time_limit=max(deadline - time.perf_counter(), 1e-3),
            feasibility_tolerance=1e-4,
            dual_tolerance=1e-2,
        )
        qp_solves += 1
        if not result.found or result.x is None:
            delta *= 0.5
            notes.append(f"QP {result.raw_status}: trust region {delta:.3g}")
            if delta < 1e-4:
                break
            continue
        trial = path.copy()
        trial[1:-1] = result.x[: (path.shape[0] - 2) * path.shape[1]].reshape(-1, path.shape[1])
        trial_contacts = _contacts(model, trial, cutoff)
        trial_violation = _violation(trial_contacts, target)
        trial_merit = _smoothness(trial) + mu * trial_violation
        if trial_merit < merit - 1e-9:
            previous = merit
            step = float(np.abs(trial - path).max())
            path, contacts, violation, merit = trial, trial_contacts, trial_violation, trial_merit
            delta = min(delta * 1.5, 1.0)
            if violation == 0.0 and (step < 1e-3 or trial_merit > 0.99 * previous):
                break
        else:
            delta *= 0.5
            if delta < 1e-3:
                if violation == 0.0 or mu >= 1e4:
                    break
                mu *= 10.0
                delta = 0.2
                merit = _smoothness(path) + mu * violation
    return ScoResult(path, violation == 0.0, violation, iterations, qp_solves, notes)
