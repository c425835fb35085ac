"""The load test's baseline: a FastAPI app with trivial endpoints, served the same way.

``POST /v1/answer`` answers the bytes of the file ``WAYPATH_BENCH_ANSWER``
names (a service answer saved by :mod:`bench.bench_http`): the same bytes as
the service, with none of its work.
"""

from __future__ import annotations

import os
from pathlib import Path

from fastapi import FastAPI, Response

app = FastAPI()

_ANSWER_FILE = os.environ.get("WAYPATH_BENCH_ANSWER")
ANSWER = Path(_ANSWER_FILE).read_bytes() if _ANSWER_FILE else b"{}"


@app.post("/v1/trajectories")
async def trivial(body: dict[str, object]) -> dict[str, object]:
    return {"ok": True, "keys": len(body)}


@app.post("/v1/answer")
async def same_bytes(body: dict[str, object]) -> Response:
    return Response(ANSWER, media_type="application/json")


@app.get("/livez")
async def livez() -> dict[str, str]:
    return {"status": "ok"}
