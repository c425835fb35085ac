"""The A* oracle searching from the goal (D* Lite's direction) checks the same loop."""

from __future__ import annotations

import numpy as np
import pytest

from solvers.navigation.simulate import SimulationProblem, simulate


@pytest.mark.parametrize("seed", [3, 5, 6])
def test_oracle_from_the_goal_sees_the_same_loop(seed: int) -> None:
    rng = np.random.default_rng(seed)
    truth = rng.random((40, 40)) < 0.2
    truth[[1, 38], [1, 38]] = False
    runs = []
    for from_goal in (False, True):
        problem = SimulationProblem(
            truth=truth, resolution=1.0, origin=(0.0, 0.0), reach_cells=0.0, start=(1, 1),
            goal=(38, 38), range_cells=4.0, model="disc", oracle_every=1,
            oracle_from_goal=from_goal,
        )  # fmt: skip
        runs.append(simulate(problem))
    forward, backward = runs
    assert forward.certificate.ok and backward.certificate.ok
    # the driver is D* Lite both times: one and the same loop
    assert np.array_equal(forward.travelled_cells, backward.travelled_cells)
    assert forward.stats[0].expansions_per_plan == backward.stats[0].expansions_per_plan
    # each A* plan is as long whichever end it searched from, and runs robot first
    assert backward.stats[1].plans == forward.stats[1].plans == forward.replans + 1
    assert np.allclose(backward.stats[1].costs, forward.stats[1].costs)
    assert np.allclose(backward.stats[1].costs, forward.stats[0].costs)
    # and it did search the other way: the two directions expand different cells
    assert backward.stats[1].expansions_per_plan != forward.stats[1].expansions_per_plan
