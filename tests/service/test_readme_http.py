"""The README's first request answers what the README says it answers."""

from __future__ import annotations

import json
import re
from pathlib import Path

import httpx
import pytest

pytestmark = pytest.mark.http

README = (Path(__file__).resolve().parents[2] / "README.md").read_text()


def test_readme_first_request_and_its_answer(http: httpx.Client) -> None:
    bodies = re.findall(r"-d '(\{.*?\})'", README, flags=re.S)
    assert len(bodies) >= 2
    first, refused = (json.loads(b) for b in bodies[:2])
    answer = http.post("/v1/trajectories", json=first).json()
    assert f'"coefficients": {json.dumps(answer["coefficients"])}' in README
    assert f'"position": {json.dumps(answer["samples"]["position"])}' in README
    assert answer["verification"]["ok"] is True
    problem = http.post("/v1/trajectories", json=refused).json()
    assert problem["detail"] in README
    assert f'"minimum_duration": {problem["minimum_duration"]}' in README
