"""The wire names of ``/v1/paths`` follow the path method registry (schemas import no solvers)."""

from __future__ import annotations

from typing import get_args

from schemas.paths import FIELD_METHODS, PATH_METHODS, PathMethodName, PathRequest
from solvers.paths.registry import METHOD_FIELDS
from solvers.paths.registry import PATH_METHODS as REGISTRY


def builtin_methods() -> list[str]:
    """The methods of the modules under ``solvers.paths.methods`` (not test plug-ins)."""
    return [m.name for m in REGISTRY if m.plan.__module__.startswith("solvers.paths.methods.")]


def test_the_method_literal_is_the_registry() -> None:
    assert sorted(get_args(PathMethodName)) == builtin_methods()
    assert get_args(PathMethodName) == PATH_METHODS


def test_the_field_table_is_the_registry() -> None:
    assert set(FIELD_METHODS) == set(METHOD_FIELDS)
    for field in METHOD_FIELDS:
        readers = sorted(
            m
            for m in builtin_methods()
            if field in REGISTRY.info(m).fields
            or (
                field == "options"
                and any(f.startswith("options.") for f in REGISTRY.info(m).fields)
            )
        )
        assert sorted(FIELD_METHODS[field]) == readers, field


def test_every_method_specific_field_says_who_reads_it() -> None:
    properties = PathRequest.model_json_schema()["properties"]
    for field, methods in FIELD_METHODS.items():
        description = properties[field]["description"]
        assert f"Read by: {', '.join(methods)};" in description, field
