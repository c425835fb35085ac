"""The load test's baseline: a FastAPI app with one trivial endpoint, served the same way."""

from __future__ import annotations

from fastapi import FastAPI

app = FastAPI()


@app.post("/v1/trajectories")
async def trivial(body: dict[str, object]) -> dict[str, object]:
    return {"ok": True, "keys": len(body)}


@app.get("/livez")
async def livez() -> dict[str, str]:
    return {"status": "ok"}
