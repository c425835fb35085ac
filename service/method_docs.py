"""OpenAPI text generated from a method registry: which request fields apply to which method.

``schemas/`` may not import ``solvers/``, so the wire models hold the fields
and the registry (:mod:`solvers.registry`) says which method reads which; the
routes join the two here, for every family (trajectories, paths, ...):

* :func:`method_table`: the request body's description, one row per method
  with the fields it reads and its flags;
* :func:`method_examples`: the named examples, each description ending with
  the fields that apply to its method.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, cast

from fastapi.openapi.models import Example

from solvers.registry import MethodInfo

__all__ = ["method_examples", "method_table"]


def _fields(info: MethodInfo[Any]) -> str:
    return ", ".join(f"`{name}`" for name in sorted(info.fields)) or "none"


def method_table(methods: Iterable[MethodInfo[Any]], common: Iterable[str]) -> str:
    """A markdown table: method, the fields it reads beyond ``common``, flags, summary."""
    rows = [
        f"Every method reads {', '.join(f'`{n}`' for n in sorted(common))}. A field a method "
        "does not read (set to anything but null) is refused with a 422 `validation` problem "
        "naming the field and the method.",
        "",
        "| method | also reads | flags | what it does |",
        "| --- | --- | --- | --- |",
    ]
    for info in methods:
        flags = ", ".join(sorted(info.flags)) or ""
        rows.append(f"| `{info.name}` | {_fields(info)} | {flags} | {info.summary} |")
    return "\n".join(rows)


def method_examples(
    examples: Mapping[str, dict[str, Any]], methods: Iterable[MethodInfo[Any]]
) -> dict[str, Example]:
    """``examples`` with the fields of each example's method appended to its description."""
    by_name = {info.name: info for info in methods}
    out: dict[str, Example] = {}
    for key, example in examples.items():
        info = by_name[example["value"]["method"]]
        applies = f"Fields of method `{info.name}` beyond the common ones: {_fields(info)}."
        text = example.get("description")
        described = {**example, "description": f"{text} {applies}" if text else applies}
        out[key] = cast(Example, described)
    return out
