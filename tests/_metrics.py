"""Read one sample of ``GET /metrics`` (Prometheus text) by name and labels."""

from __future__ import annotations

import httpx
from prometheus_client.parser import text_string_to_metric_families

__all__ = ["metric", "series"]


def series(http: httpx.Client) -> list[tuple[str, dict[str, str], float]]:
    """Every sample: (name, labels, value)."""
    r = http.get("/metrics")
    assert r.status_code == 200
    return [
        (s.name, dict(s.labels), float(s.value))
        for family in text_string_to_metric_families(r.text)
        for s in family.samples
    ]


def metric(http: httpx.Client, name: str, **labels: str) -> float:
    """The value of the sample ``name`` whose labels include ``labels`` (0 when absent)."""
    values = [v for n, lab, v in series(http) if n == name and labels.items() <= lab.items()]
    assert len(values) <= 1, f"{name} {labels} matches {len(values)} series"
    return values[0] if values else 0.0
