"""Run every benchmark module ``bench/bench_*.py`` and print its table.

Each module offers ``main(quick: bool) -> str`` returning a Markdown table
(medians of several runs, ratios against the peers). ``--quick`` runs a smaller
sample; ``--only NAME`` runs one module.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
import time

import bench


def _modules() -> list[str]:
    return sorted(
        m.name for m in pkgutil.iter_modules(bench.__path__) if m.name.startswith("bench_")
    )


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m bench``."""
    parser = argparse.ArgumentParser(prog="python -m bench")
    parser.add_argument("--quick", action="store_true", help="smaller samples")
    parser.add_argument("--only", action="append", default=[], help="module name (repeatable)")
    args = parser.parse_args(argv)
    names = [n for n in _modules() if not args.only or n in args.only or n[6:] in args.only]
    for name in names:
        module = importlib.import_module(f"bench.{name}")
        start = time.perf_counter()
        print(f"## {name[6:]}\n", flush=True)
        print(module.main(quick=args.quick), flush=True)
        print(f"\n({time.perf_counter() - start:.1f} s)\n", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
