# Two commands on a fresh machine: `make demo` (the main job) and `make test`.
# Both create .venv and install what they need; torch is pinned to the local
# CPU build through constraints.txt (pyproject.toml keeps a range).
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-$(shell cat pyproject.toml setup.py constraints.txt | cksum | cut -d' ' -f1)

.PHONY: demo test test-fast lint bench results clean

$(STAMP): pyproject.toml setup.py constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e ".[train,physics,ray,zoo,video,dev]"
	rm -f $(VENV)/.installed-*
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/creep table
	$(BIN)/creep demo

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

test: lint
	$(BIN)/pytest -m "slow or not slow"

# the default selection on both cores (pytest-xdist: 103 s against 154 s serial, measured
# on this 2-core machine); `make test` (CI) stays serial: its kill, pipe and Ray tests time
# their own processes
test-fast: $(STAMP)
	$(BIN)/pytest -n 2

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

results: $(STAMP)
	sh results/make.sh

clean:
	rm -rf $(VENV) .mypy_cache .ruff_cache .pytest_cache .hypothesis
