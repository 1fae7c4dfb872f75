# Two commands for a fresh machine: `make study` (the main job) and `make test` (the suite).
# Each makes its own virtual environment in .venv on first use.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
OUT ?= results

.PHONY: study test lint bench clean system-deps

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,dev,report,verify,sweep]"
	touch $@

study: $(BIN)/.installed
	$(BIN)/podsim study --out $(OUT)

# ruff, mypy and the import contracts of pyproject.toml (lint-imports: one-way layers, no cycles).
lint: $(BIN)/.installed
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/mypy
	$(BIN)/lint-imports

# System packages the tests use: OpenFOAM (Debian's `openfoam`) for the CFD tests and Chromium
# (Debian's `chromium`) to open the HTML report in a headless browser. The missing ones are
# installed where we are root with apt-get (one update); elsewhere the tests that need them skip
# and say why. PODSIM_CHROMIUM names a browser of your own.
system-deps:
	@pkgs=""; \
	command -v blockMesh >/dev/null 2>&1 || pkgs="$$pkgs openfoam"; \
	if [ -z "$$PODSIM_CHROMIUM" ] && ! command -v chromium >/dev/null 2>&1 \
		&& ! command -v chromium-browser >/dev/null 2>&1 \
		&& ! command -v google-chrome >/dev/null 2>&1; then pkgs="$$pkgs chromium"; fi; \
	if [ -z "$$pkgs" ]; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
		echo "installing$$pkgs (apt-get)"; \
		apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$pkgs >/dev/null; \
	else echo "note:$$pkgs absent and cannot be installed here; the tests that need them will skip"; fi

# The suite in TEST_JOBS processes (pytest-xdist), each test file whole in one process so its
# module fixtures (a study, an OpenFOAM case) are computed once; TEST_JOBS=0 runs it in one.
TEST_JOBS ?= 2

test: lint system-deps
	$(BIN)/python -m pytest -n $(TEST_JOBS) --dist loadfile
	$(BIN)/python benchmarks/run.py --quick > /dev/null

# The benchmarks (docs/benchmarks.md): benchmarks/results.json and results.md, the tables also
# on the screen. BENCH_ARGS=--suite adds the test suite's time in a fresh clone (minutes).
$(BIN)/.bench-installed: $(BIN)/.installed
	$(BIN)/python -m pip install --quiet -e ".[bench]"
	touch $@

bench: $(BIN)/.bench-installed
	$(BIN)/python benchmarks/run.py $(BENCH_ARGS)

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .mypy_cache .ruff_cache
