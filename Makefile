# Socratic Workbench — one command to run, one to test (each sets itself up on a fresh machine).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo serve test check lint format bench clean browser-deps

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

## demo: set up, then plan and execute an instruction headless on the offline reasoner
demo: $(STAMP)
	$(BIN)/workbench run --scene kitchen-v1 --instruction "Put a chilled apple slice on the dining table"

## test: set up (incl. Chromium for the browser tests where possible), then run the tests
test: $(STAMP) browser-deps
	$(BIN)/python -m pytest -q

browser-deps:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium fonts-noto-color-emoji >/dev/null) \
	      || echo "could not install chromium: browser tests will be skipped"; \
	  else echo "chromium not found (install Debian's chromium): browser tests will be skipped"; fi; }

## check: lint and format check
check: $(STAMP)
	$(BIN)/ruff check workbench tests benchmarks examples
	$(BIN)/ruff format --check workbench tests benchmarks examples

format: $(STAMP)
	$(BIN)/ruff format workbench tests benchmarks examples
	$(BIN)/ruff check --fix workbench tests benchmarks examples

bench: $(STAMP)
	for b in benchmarks/bench_*.py; do $(BIN)/python $$b; done

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
