# waypath: every target sets up .venv by itself, so a fresh clone needs nothing else.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
HOST   ?= 127.0.0.1
PORT   ?= 8000

# uvicorn reads these (its UVICORN_* variables), here and in the image: connection limit,
# idle keep-alive timeout, and the bounded drain on SIGTERM.
export UVICORN_LIMIT_CONCURRENCY ?= 256
export UVICORN_TIMEOUT_KEEP_ALIVE ?= 5
export UVICORN_TIMEOUT_GRACEFUL_SHUTDOWN ?= 15

.PHONY: serve test lint typecheck unit bench clean db-upgrade schemathesis loadtest

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	@touch $(STAMP)

$(VENV)/.bench-installed: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[dev,bench]"
	@touch $@

serve: $(STAMP)
	$(BIN)/python -m solvers.kernels  # compile the numba kernels (about 20 s once, then cached)
	$(BIN)/python -m uvicorn service.app:app --host $(HOST) --port $(PORT)

lint: $(STAMP)
	$(BIN)/ruff check service solvers schemas tests bench
	$(BIN)/ruff format --check service solvers schemas tests bench

typecheck: $(STAMP)
	$(BIN)/mypy

unit: $(STAMP)
	$(BIN)/python -m pytest

test: lint typecheck unit

bench: $(VENV)/.bench-installed
	$(BIN)/python -m bench

db-upgrade: $(STAMP)
	$(BIN)/python -m service.db upgrade

schemathesis: $(STAMP)
	bash .ci/schemathesis.sh $(BIN)/python

loadtest: $(VENV)/.bench-installed
	$(BIN)/python -m bench --only loadtest

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
