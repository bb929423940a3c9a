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

install-test: venv
	$(BIN)/python -m pip install --quiet -e ".[test,dev]"
	bash tools/ensure_system_deps.sh

demo: install
	$(BIN)/passo demo -o $(DEMO_DIR)

test: install-test
	MPLBACKEND=Agg MUJOCO_GL=osmesa $(BIN)/python -m pytest -q

lint: install-test
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/mypy

bench: install
	$(BIN)/python -m pip install --quiet -e ".[bench]"
	for f in benchmarks/bench_*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) $(DEMO_DIR) build dist src/*.egg-info
