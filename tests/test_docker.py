"""The image cannot be built here: check that it installs and starts what ``make serve`` does."""

from __future__ import annotations

import json
import re
import shlex
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCKERFILE = ROOT / "docker" / "Dockerfile"
COMPOSE = ROOT / "docker" / "compose.yaml"


def _instructions() -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) of the Dockerfile, continuation lines joined."""
    out: list[tuple[str, str]] = []
    pending = ""
    for raw in DOCKERFILE.read_text().splitlines():
        line = raw.strip()
        if not pending and (not line or line.startswith("#")):
            continue
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        full = (pending + line).strip()
        pending = ""
        keyword, _, args = full.partition(" ")
        out.append((keyword.upper(), args.strip()))
    assert not pending, "the Dockerfile ends in a continuation line"
    return out


def _args(instruction: str) -> list[str]:
    return [args for keyword, args in _instructions() if keyword == instruction]


def _exec_form(args: str) -> list[str]:
    """The argument vector of an exec-form CMD (JSON array)."""
    value = json.loads(args)
    assert isinstance(value, list) and all(isinstance(v, str) for v in value)
    return value


def _make_variables() -> dict[str, str]:
    text = (ROOT / "Makefile").read_text()
    return dict(re.findall(r"^([A-Z_]+)\s*\??:?=\s*(.*?)\s*$", text, flags=re.M))


def _make_recipe(target: str) -> list[str]:
    lines = (ROOT / "Makefile").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if re.match(rf"^{re.escape(target)}\s*:", line))
    recipe = []
    for line in lines[start + 1 :]:
        if not line.startswith("\t"):
            break
        recipe.append(line.strip().lstrip("@"))
    return recipe


def _uvicorn_call(argv: list[str]) -> tuple[str, dict[str, str]]:
    """(``module:app``, options) of a ``python -m uvicorn ...`` command line."""
    assert argv[0].endswith("python"), argv
    assert argv[1:3] == ["-m", "uvicorn"], argv
    app = argv[3]
    options = dict(zip(argv[4::2], argv[5::2], strict=True))
    return app, options


def test_the_image_is_python_311_slim() -> None:
    assert _args("FROM") == ["python:3.11-slim"]


def test_the_image_installs_the_same_package_as_make() -> None:
    workdir = _args("WORKDIR")[-1]
    installs = [a for a in _args("RUN") if "pip install" in a]
    assert len(installs) == 1
    docker_target = shlex.split(installs[0])[-1]
    assert docker_target == "."  # the project in WORKDIR
    # pyproject.toml is copied into WORKDIR, with every package it declares.
    copies = [shlex.split(a) for a in _args("COPY")]
    copied = {Path(src).name: dest for *sources, dest in copies for src in sources}
    assert copied["pyproject.toml"] in ("./", workdir, workdir + "/")
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    for pattern in pyproject["tool"]["setuptools"]["packages"]["find"]["include"]:
        package = pattern.rstrip("*")
        assert package in copied, f"package {package} is not copied into the image"
        assert (ROOT / package / "__init__.py").is_file()
    # make installs the same project (editable, with the dev extra).
    stamp_recipe = " ".join(_make_recipe("$(STAMP)"))
    make_install = re.search(r"pip install (?:--quiet )?-e \"?(\.)(\[[a-z,]+\])?\"?", stamp_recipe)
    assert make_install is not None, stamp_recipe
    assert make_install.group(1) == docker_target


def test_the_image_starts_the_same_command_as_make_serve() -> None:
    cmds = _args("CMD")
    assert len(cmds) == 1
    docker_app, docker_options = _uvicorn_call(_exec_form(cmds[0]))
    serve = [line for line in _make_recipe("serve") if "uvicorn" in line]
    assert len(serve) == 1
    make_app, make_options = _uvicorn_call(shlex.split(serve[0]))
    assert docker_app == make_app == "service.app:app"
    assert set(docker_options) == set(make_options) == {"--host", "--port"}
    assert docker_options["--host"] == "0.0.0.0"
    assert make_options["--port"] == "$(PORT)"
    assert docker_options["--port"] == _make_variables()["PORT"] == "8000"
    assert _args("EXPOSE") == [docker_options["--port"]]
    assert not _args("ENTRYPOINT")


def test_the_image_runs_as_a_non_root_user() -> None:
    users = _args("USER")
    assert users, "no USER instruction"
    assert users[-1].split(":")[0] not in ("root", "0")
    keywords = [k for k, _ in _instructions()]
    assert keywords.index("CMD") > len(keywords) - 1 - keywords[::-1].index("USER")


def test_the_healthcheck_asks_livez_with_the_standard_library() -> None:
    checks = _args("HEALTHCHECK")
    assert len(checks) == 1
    options, _, command = checks[0].partition("CMD ")
    assert "--interval=" in options and "--timeout=" in options
    argv = _exec_form(command)
    assert argv[:2] == ["python", "-c"]
    code = argv[2]
    compile(code, "<healthcheck>", "exec")
    port = _uvicorn_call(_exec_form(_args("CMD")[0]))[1]["--port"]
    assert f"http://127.0.0.1:{port}/readyz" in code  # healthy: the planner workers are warm
    assert "urllib.request" in code and "curl" not in checks[0]


def _database_path() -> str:
    env = " ".join(_args("ENV"))
    match = re.search(r"WAYPATH_DATABASE_URL=sqlite:///(\S+)", env)
    assert match is not None
    return match.group(1)


def test_the_database_lives_on_a_volume() -> None:
    path = Path(_database_path())
    assert path.is_absolute()
    volumes = [v for args in _args("VOLUME") for v in json.loads(args)]
    assert str(path.parent) in volumes


@pytest.mark.parametrize("needle", ["dockerfile: docker/Dockerfile", "context: .."])
def test_compose_builds_this_image(needle: str) -> None:
    assert needle in COMPOSE.read_text()


def test_the_image_and_make_serve_compile_the_kernels_first() -> None:
    runs = _args("RUN")
    assert any(shlex.split(r) == ["python", "-m", "solvers.kernels"] for r in runs)
    recipe = _make_recipe("serve")
    kernels = next(i for i, line in enumerate(recipe) if "-m solvers.kernels" in line)
    serve = next(i for i, line in enumerate(recipe) if "uvicorn" in line)
    assert kernels < serve
