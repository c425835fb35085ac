"""Writing answers: JSON by orjson from the planner's own arrays, large ones off the event loop.

A motion answer's samples are numpy arrays from the sampler to the wire: the
planner process builds ``Samples`` with :meth:`~pydantic.BaseModel.model_construct`
around them (no ``tolist``, no per-number validation), they cross back to
this process as arrays (pickling a float array is a copy of its bytes; a list
of floats is one object a number), and :func:`answer_json` writes them with
orjson, which reads the array memory directly. The response models stay the
routes' ``response_model`` for the OpenAPI document, and the shape of every
array is the schema's by construction (``len(t) x dof`` from the sampler).

An answer with more than :data:`OFF_LOOP_NUMBERS` numbers is written in a
worker thread, in pieces of :data:`ROWS_A_PIECE` rows, so that the event
loop gets the interpreter between pieces and ``/livez`` (and every other
request) keeps answering while a large answer is written. The size of an
answer is capped before its samples are made: :func:`sample_cap` is the
``max_samples`` every motion route hands its planner (a
:class:`~solvers.trajectory.sampling.SampleCap` carrying ``max_answer_bytes``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson
from pydantic import BaseModel
from starlette.concurrency import run_in_threadpool
from starlette.responses import Response

from service.settings import Settings
from service.timing import phase, record
from solvers.trajectory.sampling import SampleCap

if TYPE_CHECKING:
    from service.pool import PlannerPool

__all__ = [
    "OFF_LOOP_NUMBERS",
    "ROWS_A_PIECE",
    "PreparedAnswer",
    "answer_json",
    "answer_numbers",
    "answer_response",
    "plain_answer",
    "prepared_json",
    "prepared_response",
    "sample_cap",
]

#: Answers with more numbers than this are written in a worker thread.
OFF_LOOP_NUMBERS = 50_000
#: Rows of a large array written by one orjson call (the loop may run between two).
ROWS_A_PIECE = 2048

_OPTIONS = orjson.OPT_SERIALIZE_NUMPY


def sample_cap(settings: Settings) -> SampleCap:
    """The ``max_samples`` of a planner call: ``max_samples``, and ``max_answer_bytes``."""
    return SampleCap(settings.max_samples, settings.max_answer_bytes)


#: Values orjson writes as they are (checked by exact class first: most values are these).
_PLAIN = frozenset({str, int, float, bool, type(None)})


def _jsonable(value: Any, pieces: bool) -> Any:
    """``value`` as orjson writes it: models as dicts of their fields, arrays as they are.

    Lists of numbers are left alone (orjson writes them natively); only a
    list whose innermost first item is a model or a dict is walked. With
    ``pieces``, a large array becomes an :class:`orjson.Fragment` written a
    piece of rows at a time. A model's fields are read from its ``__dict__``
    (pydantic keeps exactly the fields there, in their order).
    """
    if value.__class__ in _PLAIN:
        return value
    if isinstance(value, BaseModel):
        return {name: _jsonable(item, pieces) for name, item in value.__dict__.items()}
    if isinstance(value, np.ndarray):
        return _array_fragment(value) if pieces and len(value) > ROWS_A_PIECE else value
    if isinstance(value, dict):
        return {key: _jsonable(item, pieces) for key, item in value.items()}
    if isinstance(value, list | tuple) and value and _holds_objects(value):
        return [_jsonable(item, pieces) for item in value]
    return value


def _holds_objects(items: list[Any] | tuple[Any, ...]) -> bool:
    first: Any = items
    while isinstance(first, list | tuple) and first:
        first = first[0]
    return isinstance(first, BaseModel | dict | np.ndarray)


def _array_fragment(array: np.ndarray) -> orjson.Fragment:
    """The JSON of ``array`` made ``ROWS_A_PIECE`` rows at a time, as one fragment."""
    parts = [
        orjson.dumps(np.ascontiguousarray(array[start : start + ROWS_A_PIECE]), option=_OPTIONS)[
            1:-1
        ]
        for start in range(0, len(array), ROWS_A_PIECE)
    ]
    return orjson.Fragment(b"[" + b",".join(parts) + b"]")


def _default(value: Any) -> Any:
    """What orjson does not write itself: a model, a non-contiguous array, a numpy scalar.

    A model is its fields (``__dict__``), which orjson then writes in C: no walk
    in Python of a whole answer (as :func:`_jsonable` does, for ``pieces``).
    """
    if isinstance(value, BaseModel):
        return value.__dict__
    if isinstance(value, np.ndarray):
        return np.ascontiguousarray(value)
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON")


def answer_json(answer: BaseModel, pieces: bool = False) -> bytes:
    """The JSON bytes of ``answer`` (``pieces``: large arrays a piece of rows at a time)."""
    if not pieces:
        return orjson.dumps(answer, default=_default, option=_OPTIONS)
    return orjson.dumps(_jsonable(answer, pieces), default=_default, option=_OPTIONS)


def answer_numbers(value: Any) -> int:
    """About how many numbers ``value`` writes (arrays and nested lists by their shape)."""
    if value.__class__ in _PLAIN:
        return 1
    if isinstance(value, BaseModel):
        return sum(answer_numbers(item) for item in value.__dict__.values())
    if isinstance(value, np.ndarray):
        return int(value.size)
    if isinstance(value, list | tuple):
        return len(value) * answer_numbers(value[0]) if value else 0
    if isinstance(value, dict):
        return sum(answer_numbers(item) for item in value.values())
    return 1


def plain_answer(answer: BaseModel) -> dict[str, Any]:
    """``answer`` as plain JSON values (dicts, lists, numbers): what storage keeps."""
    document: dict[str, Any] = orjson.loads(answer_json(answer))
    return document


async def answer_response(answer: BaseModel, status_code: int = 200) -> Response:
    """``answer`` as an ``application/json`` response, timed as the ``serialize`` phase.

    Past :data:`OFF_LOOP_NUMBERS` numbers it is written in a worker thread, in pieces.
    """
    with phase("serialize"):
        if answer_numbers(answer) > OFF_LOOP_NUMBERS:
            body = await run_in_threadpool(answer_json, answer, True)
        else:
            body = answer_json(answer)
    return Response(body, status_code=status_code, media_type="application/json")


@dataclass(frozen=True)
class PreparedAnswer:
    """An answer's JSON, written in the planner process, and how long writing it took [s]."""

    body: bytes
    seconds: float


def prepared_json(fn: Callable[..., BaseModel], *args: Any) -> PreparedAnswer:
    """Run the planner ``fn(*args)`` and write its answer's JSON here (in the planner process).

    What crosses back is one ``bytes`` object instead of a pickled model (whose
    nested certificate checks cost the planner process pickling and this
    process unpickling and walking, a few hundred microseconds a small answer).
    """
    answer = fn(*args)
    started = time.perf_counter()
    body = answer_json(answer)
    return PreparedAnswer(body, time.perf_counter() - started)


async def prepared_response(
    pool: PlannerPool, fn: Callable[..., BaseModel], *args: Any, status_code: int = 200
) -> Response:
    """``fn(*args)`` in the pool, its answer written there: an ``application/json`` response.

    The planner process's writing time is the request's ``serialize`` phase
    (moved out of ``plan``, which is the call's wall time).
    """
    prepared: PreparedAnswer = await pool.run(prepared_json, fn, *args)
    record("plan", -prepared.seconds)
    record("serialize", prepared.seconds)
    return Response(prepared.body, status_code=status_code, media_type="application/json")
