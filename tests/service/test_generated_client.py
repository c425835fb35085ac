"""A client generated from /openapi.json by openapi-python-client works on every endpoint.

The generator runs on the live server's document (pictures mapped to bytes by
its ``content_type_overrides``, the one setting it needs); the generated
package is imported and every operation of the document is called through it,
with the document's own named examples as bodies. Answers must parse into the
generated models, errors into the generated ``Problem``.
"""

from __future__ import annotations

import enum
import importlib
import inspect
import json
import os
import re
import shutil
import subprocess
import sys
import typing
from pathlib import Path
from types import ModuleType
from typing import Any

import httpx
import pytest

from schemas.examples.retarget import RETARGET_ME, TRACK_ME

pytestmark = pytest.mark.http

GENERATOR = shutil.which("openapi-python-client") or str(
    Path(sys.executable).parent / "openapi-python-client"
)
CONFIG = """content_type_overrides:
  image/svg+xml: application/octet-stream
  image/png: application/octet-stream
"""
OPTIONS = ["--meta", "none", "--output-path", "waypath_generated"]
TRAJECTORY = {"method": "cubic", "waypoints": [[0.0, 0.0], [1.0, 0.5]], "times": [0.0, 1.0]}


@pytest.fixture(scope="module")
def generated(
    live_server: str, tmp_path_factory: pytest.TempPathFactory
) -> tuple[ModuleType, dict[str, Any]]:
    if not Path(GENERATOR).exists():
        if os.environ.get("CI"):
            pytest.fail("CI is set but openapi-python-client is not installed")
        pytest.skip("openapi-python-client is not installed")
    spec = httpx.get(f"{live_server}/openapi.json").json()
    root = tmp_path_factory.mktemp("generated")
    (root / "openapi.json").write_text(json.dumps(spec))
    (root / "config.yaml").write_text(CONFIG)
    result = subprocess.run(
        [GENERATOR, "generate", "--path", "openapi.json", "--config", "config.yaml", *OPTIONS],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Unsupported" not in result.stdout + result.stderr, result.stdout
    sys.path.insert(0, str(root))
    try:
        package = importlib.import_module("waypath_generated")
    finally:
        sys.path.remove(str(root))
    return package, spec


def _module(package: ModuleType, operation_id: str) -> ModuleType:
    name = re.sub("_+", "_", operation_id)
    for tag_dir in (Path(package.__file__).parent / "api").iterdir():
        if (tag_dir / f"{name}.py").exists():
            return importlib.import_module(f"{package.__name__}.api.{tag_dir.name}.{name}")
    raise AssertionError(f"no generated module for {operation_id}")


def _argument(hint: Any, value: Any) -> Any:
    """``value`` as the generated type: a model via ``from_dict``, an enum by value."""
    for option in typing.get_args(hint) or (hint,):
        if inspect.isclass(option) and issubclass(option, enum.Enum):
            return option(value)
        if inspect.isclass(option) and hasattr(option, "from_dict") and isinstance(value, dict):
            return option.from_dict(value)
    return value


def _call(package: ModuleType, operation_id: str, **values: Any) -> Any:
    module = _module(package, operation_id)
    hints = typing.get_type_hints(module.sync_detailed, vars(module))
    kwargs = {k: _argument(hints[k], v) for k, v in values.items()}
    client = package.Client(base_url=_call.base_url, timeout=120.0)  # type: ignore[attr-defined]
    with client:
        return module.sync_detailed(client=client, **kwargs)


def _post(base: str, path: str, spec: dict[str, Any]) -> dict[str, Any]:
    """The answer to the first named example of ``POST path``."""
    answer = httpx.post(f"{base}{path}", json=_first_example(spec["paths"][path]["post"]))
    assert answer.status_code in (200, 201), answer.text
    return dict(answer.json())


def _stored(base: str, endpoint: str, body: dict[str, Any]) -> str:
    """The id of ``body`` planned at ``/v1/trajectories{endpoint}`` and stored."""
    answer = httpx.post(f"{base}/v1/trajectories{endpoint}?store=true", json=body, timeout=60)
    assert answer.status_code == 200, answer.text
    return str(answer.json()["id"])


def _first_example(op: dict[str, Any]) -> Any:
    examples = op["requestBody"]["content"]["application/json"]["examples"]
    return next(iter(examples.values()))["value"]


def test_generated_client_on_every_endpoint(
    generated: tuple[ModuleType, dict[str, Any]], live_server: str
) -> None:
    package, spec = generated
    _call.base_url = live_server  # type: ignore[attr-defined]
    problem = importlib.import_module(f"{package.__name__}.models").Problem
    stored = httpx.post(f"{live_server}/v1/trajectories?store=true", json=TRAJECTORY).json()
    program = httpx.post(f"{live_server}/v1/programs", json={"name": "g", "dof": 2}).json()
    httpx.post(f"{live_server}/v1/programs/{program['id']}/points", json={"positions": [0, 0]})
    httpx.post(f"{live_server}/v1/programs/{program['id']}/points", json={"positions": [1, 1]})
    values = {
        "trajectory_id": stored["id"],
        "program_id": program["id"],
        "session_id": _post(live_server, "/v1/navigation", spec)["id"],
        "rate": 10.0,
        "realtime": False,
        "image_format": "svg",
    }
    # the operations on a trajectory of their own kind: a retarget needs a time-optimal
    # motion that lasts past the examples' `at`, a track observation a stored track answer
    own_trajectory = {
        "/v1/trajectories/{trajectory_id}/retarget": _stored(live_server, "", RETARGET_ME),
        "/v1/trajectories/track/{trajectory_id}/observation": _stored(
            live_server, "/track", TRACK_ME
        ),
    }
    called = set()
    for path, ops in spec["paths"].items():
        for verb, op in ops.items():
            module = _module(package, op["operationId"])
            names = set(inspect.signature(module.sync_detailed).parameters)
            kwargs = {k: v for k, v in values.items() if k in names}
            if path in own_trajectory:
                kwargs["trajectory_id"] = own_trajectory[path]
            if "body" in names:
                kwargs["body"] = _first_example(op)
                if path.endswith("/replay"):
                    kwargs["body"] = {"method": "cubic", "speed": 1.0}
            if verb == "delete":
                continue  # deleted last, below
            response = _call(package, op["operationId"], **kwargs)
            assert 200 <= response.status_code < 300, (path, response.content[:300])
            assert response.parsed is not None or path == "/metrics", path
            assert not isinstance(response.parsed, problem), path
            called.add(op["operationId"])
    table = _call(
        package, _op(spec, "/v1/trajectories/{trajectory_id}/table"), **_table_args(values)
    )
    assert table.parsed.to_dict()["joint_names"] == ["joint_0", "joint_1"]
    csv = _call(
        package, _op(spec, "/v1/trajectories/{trajectory_id}/table.csv"), **_at_4_hz(values)
    )
    assert csv.parsed.startswith("t,q0,q1")
    stream = _call(
        package, _op(spec, "/v1/trajectories/{trajectory_id}/stream"), **_at_4_hz(values)
    )
    assert "event: end" in stream.parsed
    delete = _op(spec, "/v1/programs/{program_id}", "delete")
    assert _call(package, delete, program_id=program["id"]).status_code == 204
    called.add(delete)
    forget = _op(spec, "/v1/navigation/{session_id}", "delete")
    assert _call(package, forget, session_id=values["session_id"]).status_code == 204
    called.add(forget)
    drop = _op(spec, "/v1/trajectories/{trajectory_id}", "delete")
    assert _call(package, drop, trajectory_id=stored["id"]).status_code == 204
    assert httpx.get(f"{live_server}/v1/trajectories/{stored['id']}").status_code == 404
    called.add(drop)
    every = {op["operationId"] for ops in spec["paths"].values() for op in ops.values()}
    assert called == every


def _op(spec: dict[str, Any], path: str, verb: str = "get") -> str:
    return str(spec["paths"][path][verb]["operationId"])


def _table_args(values: dict[str, Any]) -> dict[str, Any]:
    return {"trajectory_id": values["trajectory_id"], "rate": 4.0, "format_": "joint_trajectory"}


def _at_4_hz(values: dict[str, Any]) -> dict[str, Any]:
    return {"trajectory_id": values["trajectory_id"], "rate": 4.0}


def test_generated_client_parses_problems(
    generated: tuple[ModuleType, dict[str, Any]], live_server: str
) -> None:
    package, spec = generated
    _call.base_url = live_server  # type: ignore[attr-defined]
    problem = importlib.import_module(f"{package.__name__}.models").Problem
    bad = dict(TRAJECTORY, times=[1.0, 0.0])
    r = _call(package, _op(spec, "/v1/trajectories", "post"), body=bad)
    assert r.status_code == 422 and isinstance(r.parsed, problem)
    assert r.parsed.type_ == "/problems/validation"
    assert r.parsed.errors and "times" in json.dumps(r.parsed.to_dict()["errors"])
    missing = _call(package, _op(spec, "/v1/trajectories/{trajectory_id}"), trajectory_id="nope")
    assert missing.status_code == 404 and isinstance(missing.parsed, problem)
    assert missing.parsed.type_ == "/problems/not-found"
    rate = _call(
        package, _op(spec, "/v1/trajectories/{trajectory_id}/table"), trajectory_id="x", rate=-1.0
    )
    assert rate.status_code == 422 and isinstance(rate.parsed, problem)
