"""service.answers: the orjson answer writer against pydantic's own dump of the same answer."""

from __future__ import annotations

import json
import math
import pickle

import numpy as np
import pytest

from schemas.trajectories import TrajectoryRequest, TrajectoryResponse
from service.adapters.trajectories import plan_request
from service.answers import ROWS_A_PIECE, answer_json, answer_numbers, plain_answer
from solvers.errors import TooLarge
from solvers.trajectory.sampling import BYTES_PER_NUMBER, SampleCap, answer_bytes


def _answer(dof: int, sample_rate: float, cap: int = 10**6) -> TrajectoryResponse:
    request = TrajectoryRequest(
        method="cubic",
        waypoints=[[0.0] * dof, [1.0 + 0.1 * j for j in range(dof)]],
        times=[0.0, 2.0],
        sample_rate=sample_rate,
    )
    return plan_request(request, cap)


def _as_lists(answer: TrajectoryResponse) -> TrajectoryResponse:
    """The same answer with its samples as validated lists (the old way)."""
    assert answer.samples is not None
    s = answer.samples
    samples = {
        "t": np.asarray(s.t).tolist(),
        "position": np.asarray(s.position).tolist(),
        "velocity": np.asarray(s.velocity).tolist(),
        "acceleration": np.asarray(s.acceleration).tolist(),
    }
    return TrajectoryResponse.model_validate(
        {**answer.model_dump(exclude={"samples"}), "samples": samples}
    )


@pytest.mark.parametrize("sample_rate", [0.0, 7.0, 3000.0])
def test_the_json_is_pydantics_document(sample_rate: float) -> None:
    answer = _answer(3, sample_rate)
    written = json.loads(answer_json(answer))
    reference = answer if sample_rate == 0 else _as_lists(answer)
    assert written == json.loads(reference.model_dump_json())
    assert TrajectoryResponse.model_validate_json(answer_json(answer)) == reference


def test_pieces_write_the_same_bytes() -> None:
    answer = _answer(4, 5000.0)
    assert answer.samples is not None and len(answer.samples.t) > 2 * ROWS_A_PIECE
    assert answer_json(answer, pieces=True) == answer_json(answer)


def test_samples_stay_arrays_and_cross_a_process_boundary_as_arrays() -> None:
    answer = _answer(2, 100.0)
    assert answer.samples is not None
    assert isinstance(answer.samples.position, np.ndarray)
    again = pickle.loads(pickle.dumps(answer))
    assert np.array_equal(again.samples.position, answer.samples.position)
    assert plain_answer(again) == plain_answer(answer)


def test_numbers_count_the_arrays() -> None:
    answer = _answer(3, 10.0)
    assert answer.samples is not None
    rows = len(answer.samples.t)
    assert answer_numbers(answer.samples) == rows * (1 + 3 * 3)


def test_the_byte_estimate_bounds_the_written_bytes() -> None:
    answer = _answer(16, 500.0)
    assert answer.samples is not None
    rows = len(answer.samples.t)
    estimate = answer_bytes(rows, 16, 16 * 4 + 2)
    written = len(answer_json(answer))
    assert written <= estimate
    assert estimate == (rows * 49 + 66) * BYTES_PER_NUMBER


def test_the_byte_cap_refuses_before_sampling_naming_cap_and_estimate() -> None:
    rows = math.ceil(2.0 * 99999.0) + 1  # the k / rate before the end, and the end
    estimate = (rows * 49 + 16 * 4 + 2) * BYTES_PER_NUMBER
    with pytest.raises(TooLarge) as caught:
        _answer(16, 99999.0, SampleCap(10**6, estimate - 1))
    assert caught.value.extras == {"limit": estimate - 1, "estimate": estimate, "samples": rows}
    assert "max_answer_bytes" in str(caught.value) and str(estimate) in str(caught.value)
    assert _answer(16, 99999.0, SampleCap(10**6, estimate)).samples is not None


def test_a_sample_cap_pickles_with_its_bytes() -> None:
    cap = pickle.loads(pickle.dumps(SampleCap(7, 1000)))
    assert cap == 7 and cap.max_bytes == 1000
