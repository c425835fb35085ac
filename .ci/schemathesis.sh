#!/usr/bin/env bash
# Schemathesis over every operation of a real server on loopback: no 5xx, every answer's body
# matches its documented schema. Bounded: a few examples per operation (about a minute).
# Usage: .ci/schemathesis.sh [PYTHON]   (default .venv/bin/python)
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${1:-.venv/bin/python}"
WORK="$(mktemp -d)"
PORT="$("$PY" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
WAYPATH_DATABASE_URL="sqlite:///$WORK/waypath.sqlite3" WAYPATH_SOLVE_TIMEOUT=2 \
  "$PY" -m uvicorn service.app:app --host 127.0.0.1 --port "$PORT" --log-level warning \
  >"$WORK/server.log" 2>&1 &
SERVER=$!
trap 'kill "$SERVER" 2>/dev/null || true; wait "$SERVER" 2>/dev/null || true; rm -rf "$WORK"' EXIT
for _ in $(seq 1 300); do
  if "$PY" -c "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:$PORT/readyz', timeout=2).status == 200 else 1)" 2>/dev/null; then
    break
  fi
  sleep 1
done
# content_type_conformance joins the checks once the OpenAPI document declares problems as
# application/problem+json (the viewer branch's change).
ST="$(dirname "$PY")/schemathesis"
STREAM='/v1/trajectories/{trajectory_id}/stream'
"$ST" run "http://127.0.0.1:$PORT/openapi.json" \
  --checks not_a_server_error,response_schema_conformance --exclude-path "$STREAM" \
  --max-examples "${SCHEMATHESIS_MAX_EXAMPLES:-10}" --generation-deterministic \
  --phases examples,coverage,fuzzing --request-timeout 30 --workers 2
# The stream's documented schema is the whole text/event-stream body (a string, which code
# generators follow); schemathesis would check each event against it, so the stream is run
# for server errors only.
"$ST" run "http://127.0.0.1:$PORT/openapi.json" \
  --checks not_a_server_error --include-path "$STREAM" \
  --max-examples "${SCHEMATHESIS_MAX_EXAMPLES:-10}" --generation-deterministic \
  --phases examples,coverage,fuzzing --request-timeout 30 --workers 2
