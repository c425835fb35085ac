"""Run every benchmark module ``bench/bench_*.py`` and print its table.

Each module offers ``main(quick: bool) -> str`` returning a Markdown table
(medians of several runs, ratios against the peers) and records its targets
with :func:`bench._report.target`. ``--quick`` runs a smaller sample; ``--only
NAME`` runs one module. The run ends with one summary table of every target
(met / not met), each module's wall time (its import included) and, for a
complete run, the total against its budget (10 minutes, ``--quick`` 2), and
writes the figures to ``docs/benchmarks.json`` (``--json PATH`` elsewhere,
``--no-json`` not at all).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
import time
from pathlib import Path

import bench
from bench._report import (
    RUN_BUDGET_S,
    collected,
    run_time_target,
    seconds_table,
    summary_table,
    write_json,
)

DEFAULT_JSON = Path(__file__).resolve().parents[1] / "docs" / "benchmarks.json"


def _modules() -> list[str]:
    return sorted(
        m.name for m in pkgutil.iter_modules(bench.__path__) if m.name.startswith("bench_")
    )


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m bench``."""
    parser = argparse.ArgumentParser(prog="python -m bench")
    parser.add_argument("--quick", action="store_true", help="smaller samples")
    parser.add_argument("--only", action="append", default=[], help="module name (repeatable)")
    parser.add_argument("--json", type=Path, default=DEFAULT_JSON, help="where to write figures")
    parser.add_argument("--no-json", action="store_true", help="do not write the JSON figures")
    args = parser.parse_args(argv)
    began = time.perf_counter()
    every = _modules()
    names = [n for n in every if not args.only or n in args.only or n[6:] in args.only]
    seconds: dict[str, float] = {}
    for name in names:
        start = time.perf_counter()
        print(f"## {name[6:]}\n", flush=True)
        module = importlib.import_module(f"bench.{name}")  # its imports count as its time
        print(module.main(quick=args.quick), flush=True)
        seconds[name[6:]] = round(time.perf_counter() - start, 1)
        print(f"\n({seconds[name[6:]]:.1f} s)\n", flush=True)
    total = time.perf_counter() - began
    complete = names == every
    print("## summary: every target\n", flush=True)
    print(seconds_table(seconds, total), flush=True)
    if complete:
        run_time_target(total, args.quick)
    else:
        print(
            f"\n(partial run, {len(names)} of {len(every)} modules: the "
            f"{RUN_BUDGET_S[args.quick]:.0f} s budget holds for the whole run)",
            flush=True,
        )
    items = collected()
    print("", flush=True)
    print(summary_table(items), flush=True)
    if not args.no_json:
        write_json(args.json, items, seconds, args.quick, total=total, complete=complete)
        print(f"figures written to {args.json}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
