"""The compiled clearance kernels, the proven-edge RRT-Connect and the polyline timing.

Oracles: the numpy bounds (:meth:`CollisionModel.batch_bounds`), FCL's exact
distances, and pinocchio with closed-form sphere-primitive distances
(:mod:`tests.solvers.arm.oracle`, which shares nothing with the planner).
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from schemas.scenes import MoveItScene
from service.adapters.scenes import scene_from_spec
from solvers.arm import CollisionModel, arm_preset, polyline_proof, shortcut
from solvers.arm._plan import _time_polyline
from solvers.arm._tree import tree_connect
from solvers.trajectory import certify_motion
from tests.solvers.arm.mbm import need_data, problem


def _model(family: str, index: int) -> tuple[CollisionModel, dict, np.ndarray, np.ndarray]:
    need_data()
    world, start, goal = problem(family, index)
    arm = arm_preset("panda")
    return (
        CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world))),
        world,
        start,
        goal,
    )


def _random(model: CollisionModel, n: int, seed: int) -> np.ndarray:
    lim = model.arm.robot.limits
    return np.random.default_rng(seed).uniform(lim.lower, lim.upper, (n, model.arm.dof))


@pytest.mark.parametrize(("family", "index"), [("box", 1), ("cage", 2), ("bookshelf_thin", 4)])
def test_minima_equal_the_numpy_bounds_and_fcl(family: str, index: int) -> None:
    model, _, _, _ = _model(family, index)
    q = _random(model, 300, index)
    minima = model.fast.minima(q)
    env, own = model.batch_bounds(model.arm.shape_poses(q))
    exact_env = np.where(model.env_exact, env, np.inf).min(axis=1)
    np.testing.assert_allclose(minima[:, 0], exact_env, atol=1e-12)
    np.testing.assert_allclose(np.minimum(minima[:, 2], minima[:, 3]), own.min(axis=1), atol=1e-12)
    # the proof's columns (per frame, per pair of frames) split the same minima
    columns = model.fast.column_minima(q)
    env_cols = model.fast.env_columns
    np.testing.assert_array_equal(columns[:, :env_cols].min(axis=1), minima[:, :2])
    np.testing.assert_array_equal(columns[:, env_cols:].min(axis=1), minima[:, 2:])
    # every pair here is exact (spheres against boxes and cylinders): FCL agrees
    assert np.isinf(minima[:, 1]).all()
    for k in range(0, 300, 30):
        contact, _ = model.split_nearest(model.arm.shape_poses(q[k])[0])
        assert contact is not None
        assert abs(contact.distance - minima[k, 0]) < 1e-5
    # the pass/fail test agrees with the minima at any threshold
    for threshold in (-0.05, 0.0, 0.03):
        passed = np.array([model.fast(row, threshold) for row in q])
        assert np.array_equal(passed, minima.min(axis=1) >= threshold)


def test_a_proven_segment_is_clear_by_the_oracle_and_a_colliding_one_is_refused() -> None:
    pytest.importorskip("pinocchio")
    from tests.solvers.arm.oracle import Oracle

    model, world, start, goal = _model("bookshelf_small", 2)
    oracle = Oracle(world)
    # the straight line hits the shelf
    line = np.linspace(start, goal, 400)
    assert min(oracle.distance(q) for q in line) < 0.0
    assert not model.fast.segment(start, goal, 0.0)
    # short random segments from the start: those proven are clear at 200 points
    rng = np.random.default_rng(3)
    proven = 0
    for _ in range(30):
        end = start + rng.normal(scale=0.4, size=start.size)
        end = np.clip(end, model.arm.robot.limits.lower, model.arm.robot.limits.upper)
        if model.fast.segment(start, end, 0.01):
            proven += 1
            assert min(oracle.distance(q) for q in np.linspace(start, end, 200)) >= 0.01 - 1e-9
    assert proven > 0


def test_tree_path_shortcut_and_polyline_timing_stay_proven() -> None:
    pytest.importorskip("pinocchio")
    from tests.solvers.arm.oracle import Oracle, dense

    model, world, start, goal = _model("box", 3)
    lim = model.arm.robot.limits
    tree = tree_connect(
        model.fast,
        start,
        goal,
        lim.lower,
        lim.upper,
        1e-5,
        0.002,
        deadline=time.perf_counter() + 30.0,
    )
    assert tree.path is not None
    np.testing.assert_array_equal(tree.path[0], start)
    np.testing.assert_array_equal(tree.path[-1], goal)
    assert all(
        model.fast.segment(a, b, 1e-5) for a, b in zip(tree.path[:-1], tree.path[1:], strict=True)
    )
    short = shortcut(model, tree.path, 0.0, deadline=time.perf_counter() + 30.0)
    length = lambda p: float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))  # noqa: E731
    assert length(short) <= length(tree.path) + 1e-12
    assert polyline_proof(model, short, 0.0).ok
    limits = {"velocity": lim.velocity, "acceleration": lim.acceleration, "jerk": None}
    motion = _time_polyline(short, limits, lim.lower, lim.upper)
    certified = certify_motion(motion)
    assert certified.certificate.ok
    traj = motion.trajectory
    # the timed motion stays on the polyline: every sample lies on one of its pieces
    samples = dense(traj, 2000)
    a, b = short[:-1], short[1:]
    ab = b - a
    u = np.clip(
        np.einsum("npd,pd->np", samples[:, None] - a[None], ab) / np.einsum("pd,pd->p", ab, ab),
        0.0,
        1.0,
    )
    off = np.linalg.norm(samples[:, None] - (a[None] + u[..., None] * ab[None]), axis=2).min(1)
    assert off.max() < 1e-9
    oracle = Oracle(world)
    assert oracle.min_along(traj, 2000) >= 0.0


def test_sco_repair_reduces_the_clearance_violation_of_a_colliding_seed() -> None:
    from solvers.arm._plan import WAYPOINT_SPACING, _resample
    from solvers.arm._sco import _contacts, _violation, optimize_path

    model, _, start, goal = _model("bookshelf_small", 2)
    seed = _resample(np.stack([start, goal]), WAYPOINT_SPACING)
    before = _violation(_contacts(model, seed, 0.04), 0.01)
    assert before > 0.0
    result = optimize_path(model, seed, 0.01, deadline=time.perf_counter() + 60.0)
    np.testing.assert_allclose(result.path[0], start, atol=1e-12)
    np.testing.assert_allclose(result.path[-1], goal, atol=1e-12)
    assert result.violation < before
    assert result.violation == _violation(_contacts(model, result.path, 0.04), 0.01)


def test_a_proven_wrist_motion_keeps_the_links_apart_by_the_oracle() -> None:
    """Self pairs are proven with the sweep of the joints between their frames only.

    Large wrist motions from the start bring the hand against the forearm; a
    segment the kernel proves must keep every self pair (pinocchio's sphere
    placements, distances in closed form) at least the threshold apart at 400
    points; the segments that the oracle sees closer are refused.
    """
    pytest.importorskip("pinocchio")
    from tests.solvers.arm.oracle import Oracle

    model, world, start, _ = _model("box", 1)
    oracle = Oracle(world)
    shapes = model.arm.shapes
    nth = [sum(1 for s in shapes[:k] if s.link == shapes[k].link) for k in range(len(shapes))]
    index = [oracle.sphere_index(s.link, nth[k]) for k, s in enumerate(shapes)]
    pairs = np.array([(index[a], index[b]) for a, b in model.arm.self_pairs])
    lim = model.arm.robot.limits
    rng = np.random.default_rng(11)
    threshold = 0.004
    proven = refused_close = 0
    for _ in range(60):
        end = start.copy()
        end[3:] += rng.uniform(-1.5, 1.5, size=start.size - 3)
        end = np.clip(end, lim.lower, lim.upper)
        line = np.linspace(start, end, 400)
        closest = min(oracle.self_distance(q, pairs) for q in line)
        if model.fast.segment(start, end, threshold):
            proven += 1
            assert closest >= threshold - 1e-9
            assert min(oracle.distance(q) for q in line) >= threshold - 1e-9
        elif closest < threshold:
            refused_close += 1
    assert proven > 20
    assert refused_close > 3
