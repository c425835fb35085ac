"""The compose file and the Kubernetes manifests, parsed and checked against the service.

No container engine runs here: these checks read the files and compare ports,
probes, environment names and references with the settings, the app's routes,
uvicorn's options and each other.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import click
import pytest
import yaml
from uvicorn.main import main as uvicorn_main

from service.app import app
from service.auth import load_keys
from service.settings import Settings

ROOT = Path(__file__).resolve().parents[1]
DOCKER = ROOT / "docker"
K8S = DOCKER / "k8s"
SETTING_NAMES = {f"WAYPATH_{name.upper()}" for name in Settings.model_fields}
ROUTES = set(app.openapi()["paths"])


def _load(path: Path) -> Any:
    return yaml.safe_load(path.read_text())


def _manifests() -> dict[str, dict[str, Any]]:
    out = {}
    for path in sorted(K8S.glob("*.yaml")):
        for doc in yaml.safe_load_all(path.read_text()):
            out[doc["kind"]] = doc
    return out


def _dockerfile_env() -> dict[str, str]:
    text = re.sub(r"\\\n\s*", " ", (DOCKER / "Dockerfile").read_text())
    env: dict[str, str] = {}
    for line in text.splitlines():
        if line.startswith("ENV "):
            env.update(dict(re.findall(r"(\w+)=(\S+)", line)))
    return env


def _exposed_port() -> int:
    match = re.search(r"^EXPOSE (\d+)$", (DOCKER / "Dockerfile").read_text(), flags=re.M)
    assert match is not None
    return int(match.group(1))


def _check_env(names: set[str]) -> None:
    waypath = {n for n in names if n.startswith("WAYPATH_")}
    assert waypath <= SETTING_NAMES, waypath - SETTING_NAMES


def test_dockerfile_variables_are_settings_and_uvicorn_options() -> None:
    env = _dockerfile_env()
    _check_env(set(env))
    options = {
        f"UVICORN_{p.name.upper()}" for p in uvicorn_main.params if isinstance(p, click.Option)
    }
    uvicorn_env = {n for n in env if n.startswith("UVICORN_")}
    assert uvicorn_env and uvicorn_env <= options, uvicorn_env - options


def test_compose_runs_postgres_and_two_keyed_replicas_with_health_checks() -> None:
    compose = _load(DOCKER / "compose.yaml")
    services = compose["services"]
    assert "postgres" in services
    assert "healthcheck" in services["postgres"]
    volume = services["postgres"]["volumes"][0].split(":")[0]
    assert volume in compose["volumes"]
    replicas = [s for name, s in services.items() if name.startswith("waypath")]
    assert len(replicas) == 2
    ports = set()
    for replica in replicas:
        env = replica["environment"]
        _check_env(set(env))
        assert env["WAYPATH_DATABASE_URL"].startswith("postgresql+psycopg://")
        assert "@postgres:5432/" in env["WAYPATH_DATABASE_URL"]
        assert load_keys(Settings(api_keys=env["WAYPATH_API_KEYS"]))  # valid keys, hashed
        assert replica["depends_on"]["postgres"]["condition"] == "service_healthy"
        check = " ".join(replica["healthcheck"]["test"])
        assert f"127.0.0.1:{_exposed_port()}/readyz" in check
        host, container = replica["ports"][0].split(":")
        assert int(container) == _exposed_port()
        ports.add(host)
    assert len(ports) == 2


def test_kubernetes_deployment_probes_ports_and_env() -> None:
    manifests = _manifests()
    assert {"Deployment", "Service", "HorizontalPodAutoscaler", "Secret"} <= set(manifests)
    deployment = manifests["Deployment"]
    pod = deployment["spec"]["template"]
    assert pod["metadata"]["labels"] == deployment["spec"]["selector"]["matchLabels"]
    (container,) = pod["spec"]["containers"]
    (port,) = container["ports"]
    assert port["containerPort"] == _exposed_port()
    readiness, liveness = container["readinessProbe"], container["livenessProbe"]
    assert readiness["httpGet"]["path"] == "/readyz" and "/readyz" in ROUTES
    assert liveness["httpGet"]["path"] == "/livez" and "/livez" in ROUTES
    for probe in (readiness, liveness, container["startupProbe"]):
        assert probe["httpGet"]["port"] in (port["name"], port["containerPort"])
    _check_env({e["name"] for e in container["env"]})
    allowed = next(e["value"] for e in container["env"] if e["name"] == "WAYPATH_ALLOWED_HOSTS")
    assert Settings(allowed_hosts=json.loads(allowed)).allowed_hosts
    secret = manifests["Secret"]
    assert container["envFrom"] == [{"secretRef": {"name": secret["metadata"]["name"]}}]
    _check_env(set(secret["stringData"]))
    assert load_keys(Settings(api_keys=secret["stringData"]["WAYPATH_API_KEYS"]))
    assert secret["stringData"]["WAYPATH_DATABASE_URL"].startswith("postgresql+psycopg://")


def test_kubernetes_service_and_autoscaler_point_at_the_deployment() -> None:
    manifests = _manifests()
    deployment, service, hpa = (
        manifests["Deployment"],
        manifests["Service"],
        manifests["HorizontalPodAutoscaler"],
    )
    labels = deployment["spec"]["template"]["metadata"]["labels"]
    assert service["spec"]["selector"].items() <= labels.items()
    port_names = {
        p["name"] for p in deployment["spec"]["template"]["spec"]["containers"][0]["ports"]
    }
    assert service["spec"]["ports"][0]["targetPort"] in port_names
    target = hpa["spec"]["scaleTargetRef"]
    assert (target["kind"], target["name"]) == ("Deployment", deployment["metadata"]["name"])
    (metric,) = hpa["spec"]["metrics"]
    assert metric["resource"]["name"] == "cpu"
    assert hpa["spec"]["minReplicas"] >= 2


@pytest.mark.parametrize("name", ["WAYPATH_API_KEYS", "WAYPATH_DATABASE_URL"])
def test_secrets_are_not_in_the_deployment(name: str) -> None:
    container = _manifests()["Deployment"]["spec"]["template"]["spec"]["containers"][0]
    assert name not in {e["name"] for e in container["env"]}
