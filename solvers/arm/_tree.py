"""Compiled RRT-Connect whose every edge is proven clear (the planner's first sampling seed).

Kuffner and LaValle's RRT-Connect: two trees, one rooted at the start and one
at the goal; each round samples a configuration uniformly within the joint
limits, extends one tree one step (at most ``step`` rad, Euclidean in joint
space) toward it, then greedily connects the other tree to the new node; the
trees swap roles every round. An edge enters a tree only when the compiled
segment test (:meth:`FastCheck.segment`, the sweep bound of the clearance
proof) proves it clears ``threshold``, so the path found is a proven-clear
polyline, not one checked at a discrete resolution. The search runs in chunks
of rounds so that the caller can stop it at a deadline; it keeps its trees
between chunks.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.arm._kernel import FastCheck, _segment_clear

__all__ = ["TreeResult", "tree_connect"]

FloatArray = NDArray[np.float64]


@numba.njit(cache=True)
def _nearest(nodes: FloatArray, count: int, q: FloatArray) -> int:
    best, index = np.inf, 0
    for k in range(count):
        d = 0.0
        for i in range(q.size):
            e = nodes[k, i] - q[i]
            d += e * e
        if d < best:
            best, index = d, k
    return index


@numba.njit(cache=True)
def _steer(near: FloatArray, target: FloatArray, step: float) -> tuple[FloatArray, bool]:
    gap = target - near
    length = np.sqrt(np.sum(gap * gap))
    if length <= step:
        return target.copy(), True
    return near + gap * (step / length), False


@numba.njit(cache=True)
def _rounds(
    nodes: FloatArray,
    parents: NDArray[np.int64],
    counts: NDArray[np.int64],
    lower: FloatArray,
    upper: FloatArray,
    step: float,
    threshold: float,
    sample_threshold: float,
    rounds: int,
    seed: int,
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
) -> tuple[int, int, int]:
    """Up to ``rounds`` rounds; ``(status, node of tree 0, node of tree 1)``, status 1 = met.

    ``nodes[t]``, ``parents[t]``, ``counts[t]``: tree ``t`` (0: start, 1: goal);
    ``counts[2]``: which tree extends next. Stops early when a tree is full.
    """
    np.random.seed(seed)
    capacity = nodes.shape[1]
    dof = lower.size
    for _ in range(rounds):
        a = counts[2]
        b = 1 - a
        counts[2] = b
        if counts[0] >= capacity or counts[1] >= capacity:
            return -1, 0, 0
        sample = lower + np.random.random(dof) * (upper - lower)
        near = _nearest(nodes[a], counts[a], sample)
        new, _ = _steer(nodes[a, near], sample, step)
        if not _segment_clear(
            nodes[a, near],
            new,
            threshold,
            sample_threshold,
            chain,
            shapes,
            groups,
            env,
            env_blocks,
            own,
            own_blocks,
            self_allowance,
            layout,
            moving,
        ):
            continue
        added = counts[a]
        nodes[a, added] = new
        parents[a, added] = near
        counts[a] += 1
        # connect tree b toward the new node
        other = _nearest(nodes[b], counts[b], new)
        while counts[b] < capacity:
            nxt, reached = _steer(nodes[b, other], new, step)
            if not _segment_clear(
                nodes[b, other],
                nxt,
                threshold,
                sample_threshold,
                chain,
                shapes,
                groups,
                env,
                env_blocks,
                own,
                own_blocks,
                self_allowance,
                layout,
                moving,
            ):
                break
            nodes[b, counts[b]] = nxt
            parents[b, counts[b]] = other
            other = counts[b]
            counts[b] += 1
            if reached:
                if a == 0:
                    return 1, added, other
                return 1, other, added
    return 0, 0, 0


@dataclass(frozen=True)
class TreeResult:
    """The path found (``None`` if none), nodes grown and time spent [s]."""

    path: FloatArray | None
    nodes: int
    seconds: float


def _branch(nodes: FloatArray, parents: NDArray[np.int64], node: int) -> list[FloatArray]:
    out = [nodes[node]]
    while node != 0:
        node = int(parents[node])
        out.append(nodes[node])
    return out


def tree_connect(
    check: FastCheck,
    start: FloatArray,
    goal: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    threshold: float,
    sample_threshold: float,
    *,
    deadline: float,
    step: float = 0.3,
    capacity: int = 20000,
    chunk: int = 200,
    seed: int = 1,
    max_chunks: int | None = None,
) -> TreeResult:
    """Grow the two trees until they meet, a tree is full, or the time or chunks run out.

    Stops at ``deadline`` (perf_counter) or after ``max_chunks`` chunks of ``chunk`` rounds.
    """
    began = time.perf_counter()
    dof = start.size
    nodes = np.zeros((2, capacity, dof))
    parents = np.zeros((2, capacity), dtype=np.int64)
    nodes[0, 0], nodes[1, 0] = start, goal
    counts = np.array([1, 1, 0], dtype=np.int64)
    lo = np.ascontiguousarray(lower, dtype=np.float64)
    hi = np.ascontiguousarray(upper, dtype=np.float64)
    k = 0
    while time.perf_counter() < deadline and (max_chunks is None or k < max_chunks):
        status, i, j = _rounds(
            nodes,
            parents,
            counts,
            lo,
            hi,
            step,
            threshold,
            sample_threshold,
            chunk,
            seed * 100003 + k,
            check.chain,
            check.shapes,
            check.groups,
            check.env,
            check.env_blocks,
            check.own,
            check.own_blocks,
            check.self_allowance,
            check.proof_layout,
            check.moving,
        )
        k += 1
        if status == 1:
            first = _branch(nodes[0], parents[0], i)[::-1]
            second = _branch(nodes[1], parents[1], j)
            path = np.array(
                first + second[1:] if np.allclose(first[-1], second[0]) else first + second
            )
            return TreeResult(path, int(counts[0] + counts[1]), time.perf_counter() - began)
        if status == -1:
            break
    return TreeResult(None, int(counts[0] + counts[1]), time.perf_counter() - began)


def warm_up() -> None:
    """Compile (or load) the search on a one-joint chain."""
    from solvers.arm._kernel import _warm_check

    check = _warm_check()
    tree_connect(
        check,
        np.zeros(1),
        np.full(1, 0.2),
        np.full(1, -1.0),
        np.ones(1),
        -1.0,
        -1.0,
        deadline=time.perf_counter() + 60.0,
        chunk=1,
        max_chunks=1,  # one round compiles (or loads) the search; its ends collide, so no more
    )
