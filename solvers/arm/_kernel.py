"""Compiled (numba) clearance bounds: a pass/fail test and batched minima.

The same lower bounds as :meth:`CollisionModel.batch_bounds` (bounding sphere of
each robot shape against the closed-form signed distance of its centre to each
obstacle, and sphere-sphere between links), with forward kinematics of the
joint chain. :func:`_clears` stops at the first pair below a threshold (the
sampling planner's state test); :func:`_minima` gives, per configuration of a
batch, the smallest bound over the exact pairs (a robot sphere against a
sphere, box or cylinder, and sphere against sphere: the signed distance) and
over the others (the proof measures those with FCL when they come closer).
Tests compare both with the numpy bounds and with FCL on random configurations.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

if TYPE_CHECKING:
    from solvers.arm._collision import CollisionModel

__all__ = ["FastCheck", "clears", "warm_up"]

FloatArray = NDArray[np.float64]


@numba.njit(cache=True)
def _frames(
    q: FloatArray, origins: FloatArray, axes: FloatArray, prismatic: NDArray[np.bool_]
) -> FloatArray:
    """Every chain frame ``(dof + 1, 4, 4)`` of configuration ``q``."""
    dof = q.size
    frames = np.zeros((dof + 1, 4, 4))
    for i in range(4):
        frames[0, i, i] = 1.0
    motion = np.eye(4)
    tmp = np.empty((4, 4))
    for i in range(dof):
        x, y, z = axes[i, 0], axes[i, 1], axes[i, 2]
        motion[:, :] = 0.0
        motion[3, 3] = 1.0
        if prismatic[i]:
            for r in range(3):
                motion[r, r] = 1.0
            motion[0, 3] = q[i] * x
            motion[1, 3] = q[i] * y
            motion[2, 3] = q[i] * z
        else:
            s, c = np.sin(q[i]), np.cos(q[i])
            t = 1.0 - c
            motion[0, 0] = c + x * x * t
            motion[0, 1] = x * y * t - z * s
            motion[0, 2] = x * z * t + y * s
            motion[1, 0] = y * x * t + z * s
            motion[1, 1] = c + y * y * t
            motion[1, 2] = y * z * t - x * s
            motion[2, 0] = z * x * t - y * s
            motion[2, 1] = z * y * t + x * s
            motion[2, 2] = c + z * z * t
        # frames[i + 1] = frames[i] @ origins[i] @ motion, without temporaries
        for r in range(4):
            for c2 in range(4):
                acc = 0.0
                for m in range(4):
                    acc += frames[i, r, m] * origins[i, m, c2]
                tmp[r, c2] = acc
        for r in range(4):
            for c2 in range(4):
                acc = 0.0
                for m in range(4):
                    acc += tmp[r, m] * motion[m, c2]
                frames[i + 1, r, c2] = acc
    return frames


@numba.njit(cache=True)
def _points(frames: FloatArray, frame: NDArray[np.int64], local: FloatArray) -> FloatArray:
    """Points ``local[k]`` fixed to chain frame ``frame[k]``, in the base frame ``(K, 3)``."""
    out = np.empty((frame.size, 3))
    for k in range(frame.size):
        f = frames[frame[k]]
        for r in range(3):
            out[k, r] = (
                f[r, 0] * local[k, 0] + f[r, 1] * local[k, 1] + f[r, 2] * local[k, 2] + f[r, 3]
            )
    return out


@numba.njit(cache=True)
def _env_bound(
    k: int,
    centre: FloatArray,
    env_kind: NDArray[np.int64],
    env_rot_t: FloatArray,
    env_origin: FloatArray,
    env_dims: FloatArray,
) -> float:
    """Signed distance (box, cylinder, sphere) or lower bound of a point to pair k's obstacle."""
    g0 = centre[0] - env_origin[k, 0]
    g1 = centre[1] - env_origin[k, 1]
    g2 = centre[2] - env_origin[k, 2]
    p0 = env_rot_t[k, 0, 0] * g0 + env_rot_t[k, 0, 1] * g1 + env_rot_t[k, 0, 2] * g2
    p1 = env_rot_t[k, 1, 0] * g0 + env_rot_t[k, 1, 1] * g1 + env_rot_t[k, 1, 2] * g2
    p2 = env_rot_t[k, 2, 0] * g0 + env_rot_t[k, 2, 1] * g1 + env_rot_t[k, 2, 2] * g2
    kind = env_kind[k]
    if kind == 0:  # box, half sizes
        e0 = abs(p0) - env_dims[k, 0]
        e1 = abs(p1) - env_dims[k, 1]
        e2 = abs(p2) - env_dims[k, 2]
        outside = max(e0, 0.0) ** 2 + max(e1, 0.0) ** 2 + max(e2, 0.0) ** 2
        return float(np.sqrt(outside) + min(max(e0, max(e1, e2)), 0.0))
    if kind == 1:  # cylinder: radius, half height
        radial = np.sqrt(p0 * p0 + p1 * p1) - env_dims[k, 0]
        axial = abs(p2) - env_dims[k, 1]
        return float(
            np.sqrt(max(radial, 0.0) ** 2 + max(axial, 0.0) ** 2) + min(max(radial, axial), 0.0)
        )
    # sphere (2) or bounding sphere (3): radius
    return float(np.sqrt(p0 * p0 + p1 * p1 + p2 * p2) - env_dims[k, 0])


@numba.njit(cache=True)
def _gap(a: FloatArray, b: FloatArray) -> float:
    g0 = a[0] - b[0]
    g1 = a[1] - b[1]
    g2 = a[2] - b[2]
    return float(np.sqrt(g0 * g0 + g1 * g1 + g2 * g2))


@numba.njit(cache=True)
def _scan(
    q: FloatArray,
    chain: tuple[FloatArray, FloatArray, NDArray[np.bool_]],
    shapes: tuple[NDArray[np.int64], FloatArray, FloatArray],
    groups: tuple[NDArray[np.int64], FloatArray, FloatArray],
    env: tuple[
        NDArray[np.int64], NDArray[np.int64], FloatArray, FloatArray, FloatArray, NDArray[np.bool_]
    ],
    env_blocks: NDArray[np.int64],
    own: tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.bool_]],
    own_blocks: NDArray[np.int64],
    self_allowance: float,
    layout: tuple[NDArray[np.int64], NDArray[np.int64], int, int],
    cap: FloatArray,
    stop: float,
) -> FloatArray:
    """Smallest bounds of one configuration, one value per column of ``layout``.

    ``layout = (env_col, self_col, loose, columns)``: block ``k`` of the
    environment (one group against one obstacle) feeds column ``env_col[k]``
    with its exact pairs and ``env_col[k] + loose`` with the others; self
    blocks (two groups) likewise through ``self_col``. Shapes on one chain
    frame form a group inside one bounding sphere; a block whose group bound is
    at least its columns' ``cap``, or at least what its columns hold already,
    is skipped (a bound at least ``cap`` joins the block's columns: each value
    returned is a lower bound of its column's minimum, exact when below
    ``cap``). ``stop``: return as soon as a value falls below it.
    """
    origins, axes, prismatic = chain
    frame, local, radius = shapes
    gframe, glocal, gradius = groups
    env_shape, env_kind, env_rot_t, env_origin, env_dims, env_exact = env
    self_a, self_b, self_exact = own
    env_col, self_col, loose, columns = layout
    frames = _frames(q, origins, axes, prismatic)
    centres = _points(frames, frame, local)
    gcentres = _points(frames, gframe, glocal)
    out = np.full(columns, np.inf)
    for blk in range(env_blocks.shape[0]):
        k0, k1, g = env_blocks[blk, 0], env_blocks[blk, 1], env_blocks[blk, 2]
        c0 = env_col[blk]
        c1 = c0 + loose
        gb = _env_bound(k0, gcentres[g], env_kind, env_rot_t, env_origin, env_dims) - gradius[g]
        if gb >= cap[c0] and gb >= cap[c1]:
            out[c0] = min(out[c0], gb)
            out[c1] = min(out[c1], gb)
            continue
        mix = env_blocks[blk, 3]
        if (mix == 1 or gb >= out[c0]) and (mix == 0 or gb >= out[c1]):
            continue
        for k in range(k0, k1):
            s = env_shape[k]
            d = _env_bound(k, centres[s], env_kind, env_rot_t, env_origin, env_dims) - radius[s]
            col = c0 if env_exact[k] else c1
            if d < out[col]:
                out[col] = d
                if d < stop:
                    return out
    for blk in range(own_blocks.shape[0]):
        k0, k1 = own_blocks[blk, 0], own_blocks[blk, 1]
        ga, gb_ = own_blocks[blk, 2], own_blocks[blk, 3]
        c0 = self_col[blk]
        c1 = c0 + loose
        gb = _gap(gcentres[ga], gcentres[gb_]) - gradius[ga] - gradius[gb_] + self_allowance
        if gb >= cap[c0] and gb >= cap[c1]:
            out[c0] = min(out[c0], gb)
            out[c1] = min(out[c1], gb)
            continue
        mix = own_blocks[blk, 4]
        if (mix == 1 or gb >= out[c0]) and (mix == 0 or gb >= out[c1]):
            continue
        for k in range(k0, k1):
            a, b = self_a[k], self_b[k]
            d = _gap(centres[a], centres[b]) - radius[a] - radius[b] + self_allowance
            col = c0 if self_exact[k] else c1
            if d < out[col]:
                out[col] = d
                if d < stop:
                    return out
    return out


@numba.njit(cache=True)
def _minima(
    qs: FloatArray,
    chain: tuple[FloatArray, FloatArray, NDArray[np.bool_]],
    shapes: tuple[NDArray[np.int64], FloatArray, FloatArray],
    groups: tuple[NDArray[np.int64], FloatArray, FloatArray],
    env: tuple[
        NDArray[np.int64], NDArray[np.int64], FloatArray, FloatArray, FloatArray, NDArray[np.bool_]
    ],
    env_blocks: NDArray[np.int64],
    own: tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.bool_]],
    own_blocks: NDArray[np.int64],
    self_allowance: float,
    layout: tuple[NDArray[np.int64], NDArray[np.int64], int, int],
) -> FloatArray:
    """:func:`_scan` without cap or stop (exact minima) for every row of ``qs``."""
    columns = layout[3]
    cap = np.full(columns, np.inf)
    out = np.empty((qs.shape[0], columns))
    for n in range(qs.shape[0]):
        out[n] = _scan(
            qs[n],
            chain,
            shapes,
            groups,
            env,
            env_blocks,
            own,
            own_blocks,
            self_allowance,
            layout,
            cap,
            -np.inf,
        )
    return out


#: Most intervals one refinement level of :func:`_segment_clear` may hold.
MAX_INTERVALS = 4096
#: Most configurations one call of :func:`_segment_clear` may check before it gives up.
MAX_CHECKS = 20000


@numba.njit(cache=True)
def _segment_clear(
    a: FloatArray,
    b: FloatArray,
    threshold: float,
    sample_threshold: float,
    chain: tuple[FloatArray, FloatArray, NDArray[np.bool_]],
    shapes: tuple[NDArray[np.int64], FloatArray, FloatArray],
    groups: tuple[NDArray[np.int64], FloatArray, FloatArray],
    env: tuple[
        NDArray[np.int64], NDArray[np.int64], FloatArray, FloatArray, FloatArray, NDArray[np.bool_]
    ],
    env_blocks: NDArray[np.int64],
    own: tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.bool_]],
    own_blocks: NDArray[np.int64],
    self_allowance: float,
    layout: tuple[NDArray[np.int64], NDArray[np.int64], int, int],
    moving: FloatArray,
) -> bool:
    """Prove the straight joint motion ``a -> b`` clears ``threshold``, or say it may not.

    One bound per column of ``layout`` (:attr:`FastCheck.proof_layout`: the
    environment per chain frame, self pairs per pair of frames), each with its
    own sweep ``S_c = sum_i moving[c, i] |b_i - a_i| (v - u)`` (``moving[c, i]``:
    joint ``i``'s lever when joint ``i`` moves column ``c``'s shapes, relative
    to the other frame for a self pair, else 0); ``[u, v]`` holds when
    ``(d_u + d_v - S_c) / 2 >= threshold`` for every column (the distances
    are 1-Lipschitz in the shapes' motion). Coarse to fine: the ends, then level
    by level the midpoint of every interval not yet proven (so a collision shows
    at the first level whose spacing is finer than it, as with bit-reversed
    points, and stretches far from everything are proven by a few long
    intervals). A checked point below ``sample_threshold >= threshold`` (a
    sampling planner asks a little more of its points, so that few bisections
    prove the pieces between them), an interval shorter than ``1e-7`` that
    still fails, more than ``MAX_INTERVALS`` open intervals or ``MAX_CHECKS``
    points: not proven. The ``d`` are lower bounds (:func:`_scan`), so ``True``
    is a proof.
    """
    dof = a.size
    columns = layout[3]
    sweep = np.zeros(columns)
    for c in range(columns):
        for i in range(dof):
            sweep[c] += moving[c, i] * abs(b[i] - a[i])
    # a distance of at least threshold + S_c proves any interval whose other end clears
    cap = threshold + sweep + 1e-9
    q = np.empty(dof)
    values = np.empty((64, columns))
    for k in range(2):
        values[k] = _scan(
            a if k == 0 else b,
            chain,
            shapes,
            groups,
            env,
            env_blocks,
            own,
            own_blocks,
            self_allowance,
            layout,
            cap,
            sample_threshold,
        )
        if values[k].min() < sample_threshold:
            return False
    checks = 2
    # open intervals of one level: start u and the rows of values at u and at v
    level_u = np.empty(MAX_INTERVALS)
    level_i = np.empty((MAX_INTERVALS, 2), np.int64)
    next_u = np.empty(MAX_INTERVALS)
    next_i = np.empty((MAX_INTERVALS, 2), np.int64)
    level_u[0] = 0.0
    level_i[0, 0], level_i[0, 1] = 0, 1
    count = 1
    width = 1.0
    while count > 0:
        half = 0.5 * width
        # a midpoint only ends intervals of width `half`: beyond this its value is enough
        for c in range(columns):
            cap[c] = threshold + sweep[c] * half + 1e-9
        out = 0
        for j in range(count):
            u = level_u[j]
            iu, iv = level_i[j, 0], level_i[j, 1]
            holds = True
            for c in range(columns):
                if values[iu, c] + values[iv, c] - sweep[c] * width < 2.0 * threshold:
                    holds = False
                    break
            if holds:
                continue
            if width < 1e-7 or out + 2 > MAX_INTERVALS or checks >= MAX_CHECKS:
                return False
            if checks == values.shape[0]:
                grown = np.empty((2 * checks, columns))
                grown[:checks] = values
                values = grown
            m = u + half
            for i in range(dof):
                q[i] = a[i] + m * (b[i] - a[i])
            values[checks] = _scan(
                q,
                chain,
                shapes,
                groups,
                env,
                env_blocks,
                own,
                own_blocks,
                self_allowance,
                layout,
                cap,
                sample_threshold,
            )
            if values[checks].min() < sample_threshold:
                return False
            next_u[out], next_i[out, 0], next_i[out, 1] = u, iu, checks
            next_u[out + 1], next_i[out + 1, 0], next_i[out + 1, 1] = m, checks, iv
            out += 2
            checks += 1
        level_u, next_u = next_u, level_u
        level_i, next_i = next_i, level_i
        count = out
        width = half
    return True


class FastCheck:
    """The compiled tests bound to one collision model's arrays."""

    def __init__(self, model: CollisionModel) -> None:
        """Gather the chain, shapes, groups and pair blocks of ``model``."""
        arm = model.arm
        chain = arm.chain
        self.chain = (
            np.ascontiguousarray(chain.origins, dtype=np.float64),
            np.ascontiguousarray(chain.axes, dtype=np.float64),
            np.array(chain.prismatic, dtype=np.bool_).reshape(-1),
        )
        frame = np.array([s.frame for s in arm.shapes], dtype=np.int64).reshape(-1)
        local = np.array([s.shape.pose[:3, 3] for s in arm.shapes], dtype=np.float64)
        radius = np.asarray(model.robot_radius, dtype=np.float64).reshape(-1)
        self.shapes = (frame, local.reshape(-1, 3), radius)
        # one group per chain frame: the bounding sphere of its shapes' bounding spheres
        gframe = np.unique(frame)
        group_of = np.searchsorted(gframe, frame)
        glocal = np.zeros((gframe.size, 3))
        gradius = np.zeros(gframe.size)
        for g in range(gframe.size):
            members = np.flatnonzero(group_of == g)
            lo, hi = local[members].min(axis=0), local[members].max(axis=0)
            glocal[g] = 0.5 * (lo + hi)
            gradius[g] = float(
                np.max(np.linalg.norm(local[members] - glocal[g], axis=1) + radius[members])
            )
            gradius[g] += 1e-12 * max(1.0, gradius[g])
        self.groups = (gframe.astype(np.int64), glocal, gradius)
        pb = model.pair_bounds
        n = pb.count
        kind = np.full(n, 3, dtype=np.int64)
        dims = np.zeros((n, 3))
        dims[:, 0] = pb.bounding
        kind[pb.box] = 0
        dims[pb.box] = pb.half
        kind[pb.cylinder] = 1
        dims[pb.cylinder, 0] = pb.cyl_radius
        dims[pb.cylinder, 1] = pb.cyl_half
        kind[pb.sphere] = 2
        dims[pb.sphere, 0] = pb.sph_radius
        env_shape = np.asarray(model.env_shape, dtype=np.int64).reshape(-1)
        env_object = np.asarray(model.env_object, dtype=np.int64).reshape(-1)
        order = np.lexsort((env_object, group_of[env_shape])) if n else np.zeros(0, np.int64)
        self.env = (
            env_shape[order],
            kind[order],
            np.ascontiguousarray(pb.rotation_t.reshape(-1, 3, 3)[order]),
            np.ascontiguousarray(pb.origin.reshape(-1, 3)[order]),
            np.ascontiguousarray(dims[order]),
            np.asarray(model.env_exact, dtype=np.bool_).reshape(-1)[order],
        )
        self.env_blocks = _blocks(group_of[env_shape[order]], env_object[order], None, self.env[5])
        self_a = np.asarray(model.self_a, dtype=np.int64).reshape(-1)
        self_b = np.asarray(model.self_b, dtype=np.int64).reshape(-1)
        ga, gb = group_of[self_a], group_of[self_b]
        order = np.lexsort((gb, ga)) if self_a.size else np.zeros(0, np.int64)
        self.own = (
            self_a[order],
            self_b[order],
            np.asarray(model.self_exact, dtype=np.bool_).reshape(-1)[order],
        )
        self.own_blocks = _blocks(ga[order], gb[order], gb[order], self.own[2])
        self.self_allowance = float(model.self_allowance)
        self.lever = np.ascontiguousarray(arm.lever, dtype=np.float64)
        self._layouts(arm.dof)

    def _layouts(self, dof: int) -> None:
        """Column layouts of :func:`_scan`: the four minima, and the proof's per-frame columns.

        Proof columns: one per group (chain frame ``f``) against the obstacles,
        moved by joints ``i < f``; one per self block (frames ``f < g``), whose
        distances only change with the motion of frame ``g`` relative to frame
        ``f``, i.e. by joints ``f <= i < g``. ``moving[c, i]`` is joint ``i``'s
        lever for column ``c`` (0 when joint ``i`` does not move it).
        """
        gframe = self.groups[0]
        n_env, n_self = self.env_blocks.shape[0], self.own_blocks.shape[0]
        self.minima_layout = (
            np.zeros(n_env, np.int64),
            np.full(n_self, 2, np.int64),
            1,
            4,
        )
        groups = gframe.size
        self.proof_layout = (
            np.ascontiguousarray(self.env_blocks[:, 2], dtype=np.int64),
            np.arange(groups, groups + n_self, dtype=np.int64),
            0,
            groups + n_self,
        )
        # column c is moved by joints span[c, 0] <= i < span[c, 1]
        span = np.zeros((groups + n_self, 2), np.int64)
        span[:groups, 1] = gframe
        for k in range(n_self):
            pair = gframe[self.own_blocks[k, 2:4]]
            span[groups + k] = (pair.min(), pair.max())
        self.span = span
        self.env_columns = groups
        self.certificate_layout = (
            2 * self.proof_layout[0],
            2 * self.proof_layout[1],
            1,
            2 * (groups + n_self),
        )
        joint = np.arange(dof)
        moving = np.where((joint >= span[:, :1]) & (joint < span[:, 1:]), self.lever[None, :], 0.0)
        self.moving = moving

    def __call__(self, q: FloatArray, threshold: float) -> bool:
        """Tell whether every pair's lower bound at ``q`` is at least ``threshold`` [m]."""
        t = float(threshold)
        m = _scan(
            np.ascontiguousarray(q, dtype=np.float64),
            self.chain,
            self.shapes,
            self.groups,
            self.env,
            self.env_blocks,
            self.own,
            self.own_blocks,
            self.self_allowance,
            self.minima_layout,
            np.full(4, t),
            t,
        )
        return bool(m.min() >= t)

    def minima(self, qs: FloatArray) -> FloatArray:
        """Smallest pair bounds of each configuration of ``qs`` ``(N, dof)``: ``(N, 4)`` [m].

        Columns: exact environment pairs (signed distance), other environment
        pairs (a lower bound), exact self pairs, other self pairs (self pairs
        with the self allowance added, as :meth:`CollisionModel.batch_bounds`).
        """
        return self._minima(qs, self.minima_layout)

    def _minima(
        self, qs: FloatArray, layout: tuple[NDArray[np.int64], NDArray[np.int64], int, int]
    ) -> FloatArray:
        qs = np.ascontiguousarray(np.atleast_2d(qs), dtype=np.float64)
        return np.asarray(
            _minima(
                qs,
                self.chain,
                self.shapes,
                self.groups,
                self.env,
                self.env_blocks,
                self.own,
                self.own_blocks,
                self.self_allowance,
                layout,
            )
        )

    def column_minima(self, qs: FloatArray) -> FloatArray:
        """Per configuration and proof column: the smallest exact and other bounds ``(N, C, 2)``.

        Column ``c`` holds the environment pairs of chain frame ``c`` for ``c <
        env_columns``, else the self pairs of one pair of frames; it moves with
        joints ``span[c, 0] <= i < span[c, 1]`` only. Self values carry the self allowance.
        """
        out = self._minima(qs, self.certificate_layout)
        return out.reshape(out.shape[0], -1, 2)

    def segment(
        self, a: FloatArray, b: FloatArray, threshold: float, sample_threshold: float | None = None
    ) -> bool:
        """Tell whether the straight motion ``a -> b`` is proven to clear ``threshold`` [m].

        Uses the lower bounds only (exact for spheres against primitives), so a
        ``True`` is a proof; a ``False`` may be a pessimist's (loose pairs).
        ``sample_threshold`` (default ``threshold``): what every checked point clears.
        """
        return bool(
            _segment_clear(
                np.ascontiguousarray(a, dtype=np.float64),
                np.ascontiguousarray(b, dtype=np.float64),
                float(threshold),
                float(threshold if sample_threshold is None else sample_threshold),
                self.chain,
                self.shapes,
                self.groups,
                self.env,
                self.env_blocks,
                self.own,
                self.own_blocks,
                self.self_allowance,
                self.proof_layout,
                self.moving,
            )
        )


def _blocks(
    first: NDArray[np.int64],
    second: NDArray[np.int64],
    group_b: NDArray[np.int64] | None,
    exact: NDArray[np.bool_],
) -> NDArray[np.int64]:
    """Runs of equal ``(first, second)`` in sorted pair lists.

    Rows ``[start, end, group(, group_b), mix]``; ``mix``: 0 every pair exact,
    1 none, 2 some.
    """
    width = 4 if group_b is None else 5
    if first.size == 0:
        return np.zeros((0, width), dtype=np.int64)
    change = np.flatnonzero((np.diff(first) != 0) | (np.diff(second) != 0)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [first.size]])
    counts = np.add.reduceat(exact.astype(np.int64), starts)
    mix = np.where(counts == ends - starts, 0, np.where(counts == 0, 1, 2))
    rows = [starts, ends, first[starts]] + ([] if group_b is None else [group_b[starts]]) + [mix]
    return np.ascontiguousarray(np.stack(rows, axis=1), dtype=np.int64)


def clears(model: CollisionModel, q: FloatArray, threshold: float) -> bool:
    """One-off :class:`FastCheck` call (planners keep their own instance)."""
    return FastCheck(model)(q, threshold)


def _warm_check() -> FastCheck:
    """A :class:`FastCheck` of a one-joint chain with one box and one self pair."""
    check = FastCheck.__new__(FastCheck)
    check.chain = (np.eye(4)[None].copy(), np.array([[0.0, 0.0, 1.0]]), np.zeros(1, np.bool_))
    check.shapes = (np.array([1, 1], np.int64), np.zeros((2, 3)), np.full(2, 0.1))
    check.groups = (np.array([1], np.int64), np.zeros((1, 3)), np.full(1, 0.1))
    check.env = (
        np.array([0], np.int64),
        np.array([0], np.int64),
        np.eye(3)[None].copy(),
        np.zeros((1, 3)),
        np.ones((1, 3)),
        np.ones(1, np.bool_),
    )
    check.env_blocks = np.array([[0, 1, 0, 0]], np.int64)
    check.own = (np.array([0], np.int64), np.array([1], np.int64), np.ones(1, np.bool_))
    check.own_blocks = np.array([[0, 1, 0, 0, 0]], np.int64)
    check.self_allowance = 0.0
    check.lever = np.ones(1)
    check._layouts(1)
    return check


def warm_up() -> None:
    """Compile (or load) the kernels on a one-joint chain with one box and one self pair."""
    check = _warm_check()
    check(np.zeros(1), 0.0)
    check.minima(np.zeros((1, 1)))
    check.segment(np.zeros(1), np.full(1, 0.1), 0.0, 0.0)
    from solvers.arm._tree import warm_up as warm_up_tree

    warm_up_tree()
