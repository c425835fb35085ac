# waypath: every target sets up .venv by itself, so a fresh clone needs nothing else.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
HOST   ?= 127.0.0.1
PORT   ?= 8000

# uvicorn reads these (its UVICORN_* variables), here and in the image: the HTTP protocol with
# a header read timeout (WAYPATH_HEADER_TIMEOUT), connection limit, idle keep-alive timeout,
# and the bounded drain on SIGTERM.
export UVICORN_HTTP ?= service.guards_protocol:HeaderTimeoutProtocol
export UVICORN_LIMIT_CONCURRENCY ?= 256
export UVICORN_TIMEOUT_KEEP_ALIVE ?= 5
export UVICORN_TIMEOUT_GRACEFUL_SHUTDOWN ?= 15

.PHONY: serve test lint typecheck unit bench clean db-upgrade schemathesis loadtest

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	@touch $(STAMP)

# serving needs only the runtime dependencies (no pytest, ruff, mypy, ruckig, toppra);
# after `make test` (the dev extras are a superset) there is nothing left to install.
SERVE_STAMP := $(VENV)/.serve-installed
$(SERVE_STAMP): pyproject.toml
	@echo "step 1/3: installing what serving needs into $(VENV) (runtime dependencies only)"
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@if [ -f $(STAMP) ] && [ $(STAMP) -nt pyproject.toml ]; then echo "  already installed by make test"; \
	else $(BIN)/python -m pip install --quiet --upgrade pip && \
	     $(BIN)/python -m pip install --quiet --progress-bar off -e . ; fi
	@touch $@

$(VENV)/.bench-installed: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[dev,bench]"
	@touch $@

serve: $(SERVE_STAMP)
	@echo "step 2/3: compiling the numba kernels (two to three minutes the first time; then loaded from numba's cache in about 1 s)"
	@$(BIN)/python -m solvers.kernels
	@echo "step 3/3: listening on http://$(HOST):$(PORT) (viewer: /viewer, docs: /docs)"
	$(BIN)/python -m uvicorn service.app:app --host $(HOST) --port $(PORT)

lint: $(STAMP)
	$(BIN)/ruff check service solvers schemas tests bench
	$(BIN)/ruff format --check service solvers schemas tests bench

typecheck: $(STAMP)
	$(BIN)/mypy

unit: $(STAMP)
	$(BIN)/python -m solvers.kernels  # compile the numba kernels once, before any test server starts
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
