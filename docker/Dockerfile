# waypath service image. Build from the repository root:
#   docker build -f docker/Dockerfile -t waypath .
# or `docker compose -f docker/compose.yaml up --build`.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1

WORKDIR /app

# The same package `make serve` installs (there editable, with the dev extra).
COPY pyproject.toml README.md ./
COPY service ./service
COPY solvers ./solvers
COPY schemas ./schemas
RUN pip install .

# Run as an unprivileged user; the SQLite database lives on a volume it owns.
RUN useradd --create-home --uid 10001 waypath \
    && mkdir -p /data \
    && chown waypath:waypath /data
USER waypath
# Compile the numba kernels into the image (as the user that serves: the cache goes to
# /tmp/waypath-numba-cache, see solvers/_numba.py), so no request waits for a compile.
RUN python -m solvers.kernels
ENV WAYPATH_DATABASE_URL=sqlite:////data/waypath.sqlite3
VOLUME ["/data"]
# Connection limits and timeouts of uvicorn (its UVICORN_* variables; `make serve` sets the same):
# the HTTP protocol that drops a connection whose request head is not complete within
# WAYPATH_HEADER_TIMEOUT (10 s), at most 256 connections and tasks (more get a 503 at once), idle keep-alive connections closed
# after 5 s, and on SIGTERM 15 s for running requests before they are cut (the planner pool
# drains for WAYPATH_DRAIN_TIMEOUT and kills what remains). The service runs its database
# migrations itself at start-up (`python -m service.db upgrade` does it by hand).
ENV UVICORN_HTTP=service.guards_protocol:HeaderTimeoutProtocol \
    UVICORN_LIMIT_CONCURRENCY=256 \
    UVICORN_TIMEOUT_KEEP_ALIVE=5 \
    UVICORN_TIMEOUT_GRACEFUL_SHUTDOWN=15 \
    WAYPATH_DRAIN_TIMEOUT=10

EXPOSE 8000
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=4).status == 200 else 1)"]

# The same command as `make serve`, listening on every interface of the container.
CMD ["python", "-m", "uvicorn", "service.app:app", "--host", "0.0.0.0", "--port", "8000"]
