"""Every named OpenAPI example of ``/v1/programs`` works when tried."""

from __future__ import annotations

import httpx
import pytest

from schemas.examples.programs import POINT_EXAMPLES, PROGRAM_EXAMPLES, REPLAY_EXAMPLES

pytestmark = pytest.mark.http


@pytest.mark.parametrize("program_example", sorted(PROGRAM_EXAMPLES))
@pytest.mark.parametrize("replay_example", sorted(REPLAY_EXAMPLES))
def test_examples_create_teach_and_replay(
    http: httpx.Client, program_example: str, replay_example: str
) -> None:
    r = http.post("/v1/programs", json=PROGRAM_EXAMPLES[program_example]["value"])
    assert r.status_code == 201, r.text
    program_id = r.json()["id"]
    for name in sorted(POINT_EXAMPLES):
        r = http.post(f"/v1/programs/{program_id}/points", json=POINT_EXAMPLES[name]["value"])
        assert r.status_code == 201, r.text
    r = http.post(
        f"/v1/programs/{program_id}/replay", json=REPLAY_EXAMPLES[replay_example]["value"]
    )
    assert r.status_code == 200, r.text
    assert r.json()["verification"]["ok"] is True


def test_openapi_lists_the_examples(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    create = spec["paths"]["/v1/programs"]["post"]["requestBody"]["content"]["application/json"]
    assert set(create["examples"]) == set(PROGRAM_EXAMPLES)
    replay = spec["paths"]["/v1/programs/{program_id}/replay"]["post"]["requestBody"]
    assert set(replay["content"]["application/json"]["examples"]) == set(REPLAY_EXAMPLES)
