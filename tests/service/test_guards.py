"""The JSON shape guard against a character-by-character reference, on seeded random JSON."""

from __future__ import annotations

import json
import random
from typing import Any

from service.guards import _depth, json_shape_error


def _reference_depth(text: str) -> int:
    depth = deepest = 0
    inside = escape = False
    for char in text:
        if inside:
            if escape:
                escape = False
            elif char == "\\":
                escape = True
            elif char == '"':
                inside = False
        elif char == '"':
            inside = True
        elif char in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif char in "]}":
            depth -= 1
    return deepest


def _random_json(rng: random.Random, levels: int) -> Any:
    if levels == 0:
        return "".join(
            rng.choice(["a", "\\", '"', "[", "}", "\\\\"]) for _ in range(rng.randint(0, 5))
        )
    roll = rng.random()
    if roll < 0.4:
        return [_random_json(rng, levels - 1) for _ in range(rng.randint(0, 3))]
    if roll < 0.7:
        return {
            _random_json(rng, 0): _random_json(rng, levels - 1) for _ in range(rng.randint(0, 3))
        }
    return _random_json(rng, 0)


def test_depth_matches_the_reference_on_random_json() -> None:
    rng = random.Random(12)
    for _ in range(2000):
        text = json.dumps(_random_json(rng, rng.randint(0, 6)))
        assert _depth(text.encode()) == _reference_depth(text), text


def test_shape_errors() -> None:
    assert (
        json_shape_error(b'{"a": 1, "a": 2}', 32)
        == "the JSON body has the key 'a' twice in one object"
    )
    assert json_shape_error(b'{"a": {"b": 1}, "c": {"b": 2}}', 32) is None
    deep = b"[" * 33 + b"]" * 33
    assert json_shape_error(deep, 32) is not None and "33 deep" in str(json_shape_error(deep, 32))
    assert json_shape_error(b"[" * 32 + b"]" * 32, 32) is None
    assert json_shape_error(b"not json", 32) is None  # the route's parser names that error
