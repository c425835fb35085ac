"""``/v1/plans`` examples in process: every named OpenAPI example, planned and certified.

Each example body (``schemas/examples/plans.py``) goes through the service's
request model and adapter (``PlanRequest``, ``plan_request``: ``to_problem``,
:func:`solvers.plans.plan_motion` and the answer's model with its sampled
trajectory), as a request would, without HTTP. One
warm-up run per example (numba kernels, caches of the process), then the
median of several runs; the target is at most 300 ms per example with the
certificate ok and the proven clearance at least the requested one.
"""

from __future__ import annotations

import math
import statistics
import time

from bench._report import target
from schemas.examples.plans import PLAN_EXAMPLES
from schemas.plans import PlanRequest, PlanResponse
from service.adapters.plans import plan_request
from service.settings import Settings

#: Target [ms] per example, in process.
TARGET_MS = 300.0


def _plan(body: dict[str, object], settings: Settings) -> tuple[float, PlanResponse]:
    request = PlanRequest.model_validate(body)
    began = time.perf_counter()
    answer = plan_request(request, settings)
    return time.perf_counter() - began, answer


def main(quick: bool) -> str:
    """Time every example; return the Markdown table."""
    settings = Settings()
    runs = 3 if quick else 7
    rows = [
        "| example | median [ms] | best [ms] | timed as | proven clearance [m] "
        "| requested [m] | certificate |",
        "| --- | ---: | ---: | --- | ---: | ---: | --- |",
    ]
    for name, example in PLAN_EXAMPLES.items():
        body = example["value"]
        _plan(body, settings)  # warm-up: compiled kernels, the process's caches
        seconds, results = [], []
        for _ in range(runs):
            elapsed, result = _plan(body, settings)
            seconds.append(elapsed)
            results.append(result)
        result = results[-1]
        required = float(PlanRequest.model_validate(body).clearance)
        ok = all(r.verification.ok and r.min_clearance >= required - 1e-9 for r in results)
        median = statistics.median(seconds) * 1e3
        timed_as = (result.diagnostics.notes or ["?"])[-1].removeprefix("timed: ")
        rows.append(
            f"| {name} | {median:.0f} | {min(seconds) * 1e3:.0f} | {timed_as} "
            f"| {result.min_clearance:.6g} | {required:g} | {'ok' if ok else 'FAILED'} |"
        )
        target(
            "plans",
            f"/v1/plans example {name}, in process, certified",
            value=median if ok else math.inf,
            limit=TARGET_MS,
            unit="ms",
        )
    return "\n".join(rows)
