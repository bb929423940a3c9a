# passo: the two set-up commands are `make demo` and `make test`.
PY ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
DEMO_DIR ?= passo-demo

.PHONY: demo test venv install install-test lint bench clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

venv: $(BIN)/python

install: venv
	$(BIN)/python -m pip install --quiet -e .
	$(BIN)/python -m passo.kernels

install-test: venv
	$(BIN)/python -m pip install --quiet -e ".[test,dev]"
	bash tools/ensure_system_deps.sh

demo: install
	$(BIN)/passo demo -o $(DEMO_DIR)

test: install-test
	MPLBACKEND=Agg MUJOCO_GL=osmesa PASSO_FUZZ=full $(BIN)/python -m pytest -q

lint: install-test
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/mypy

# placo (the anchor of several benchmarks) pins an older pinocchio, so it lives in its own
# environment and the benchmarks call it there, on the same targets, in the same run.
PLACO_VENV ?= .venv-placo

$(PLACO_VENV)/bin/python:
	$(PY) -m venv $(PLACO_VENV)
	$(PLACO_VENV)/bin/python -m pip install --quiet placo

bench: install $(PLACO_VENV)/bin/python
	for f in benchmarks/bench_*.py; do echo "== $$f"; PASSO_PLACO_PYTHON=$(PLACO_VENV)/bin/python $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) $(PLACO_VENV) $(DEMO_DIR) build dist src/*.egg-info
