"""No module imports an underscore module of another package (docs/architecture.md, Public APIs).

An ``import`` or ``from ... import`` naming ``a.b._c`` (or ``from a.b import
_c`` where ``_c`` is a module) is allowed only in ``a.b`` itself and its own
subpackages; everything else uses the package's public names. Tests are not
scanned: a test may import the private modules of the package it tests.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("service", "solvers", "schemas", "bench")


def _module_of(path: Path, root: Path) -> tuple[str, ...]:
    parts = path.relative_to(root).with_suffix("").parts
    return parts[:-1] if parts[-1] == "__init__" else parts


def _is_module(dotted: tuple[str, ...], root: Path) -> bool:
    base = root.joinpath(*dotted)
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def _imported(node: ast.AST, package: tuple[str, ...], root: Path) -> list[tuple[str, ...]]:
    """The dotted modules one import statement names (relative imports resolved)."""
    if isinstance(node, ast.Import):
        return [tuple(alias.name.split(".")) for alias in node.names]
    if not isinstance(node, ast.ImportFrom):
        return []
    tail = tuple(node.module.split(".")) if node.module else ()
    base = package[: len(package) - node.level + 1] + tail if node.level else tail
    names = [(*base, a.name) for a in node.names if _is_module((*base, a.name), root)]
    return [base, *names]


def private_imports(path: Path, root: Path = ROOT) -> list[str]:
    """Every import in ``path`` (under ``root``) of an underscore module outside its package."""
    module = _module_of(path, root)
    package = module if path.name == "__init__.py" else module[:-1]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        for dotted in _imported(node, package, root):
            for k, part in enumerate(dotted):
                if part.startswith("_") and not part.startswith("__"):
                    owner = dotted[:k]
                    if module[: len(owner)] != owner:
                        line = getattr(node, "lineno", 0)
                        found.append(
                            f"{path.relative_to(root)}:{line}: {'.'.join(module)} imports "
                            f"{'.'.join(dotted)} (private to {'.'.join(owner)})"
                        )
                    break
    return found


def _sources() -> list[Path]:
    return sorted(p for name in PACKAGES for p in (ROOT / name).rglob("*.py"))


def test_the_scan_covers_every_package() -> None:
    """The scan sees the modules of all four packages (an empty scan proves nothing)."""
    seen = {p.relative_to(ROOT).parts[0] for p in _sources()}
    assert seen == set(PACKAGES)


@pytest.mark.parametrize("package", PACKAGES)
def test_no_underscore_module_imported_across_packages(package: str) -> None:
    """Every import of a ``_`` module comes from inside the package that owns it."""
    found = [line for p in sorted((ROOT / package).rglob("*.py")) for line in private_imports(p)]
    assert found == []


def test_the_scan_finds_a_violation(tmp_path: Path) -> None:
    """A planted cross-package import of a private module is reported; one inside is not."""
    for pkg in ("alpha", "alpha/inner", "beta"):
        (tmp_path / pkg).mkdir(parents=True, exist_ok=True)
        (tmp_path / pkg / "__init__.py").write_text("")
    (tmp_path / "alpha" / "_secret.py").write_text("X = 1\n")
    (tmp_path / "alpha" / "inner" / "user.py").write_text(
        "from alpha._secret import X\nfrom .. import _secret\n"
    )
    (tmp_path / "beta" / "user.py").write_text(
        "from alpha._secret import X\nfrom alpha import _secret\nimport alpha._secret\n"
    )
    assert private_imports(tmp_path / "alpha" / "inner" / "user.py", tmp_path) == []
    found = private_imports(tmp_path / "beta" / "user.py", tmp_path)
    assert [line.split(":")[1] for line in found] == ["1", "2", "3"]
