# Two entry points for a fresh clone: `make run` (the main job, small) and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
# Packages the type checker covers.
TYPED := primitives converter simulator gp templates

.PHONY: setup run test test-slow lint typecheck bench fidelity
setup: $(VENV)/.installed

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev,env]'
	touch $@

run: setup  # a small GP run of the search options: about 15 s once set up (15.4 s, benchmarks/bench_first_run.py, load 4-5); the first time also sets up .venv (about 50 s) and compiles the kernels (about 105 s); --force: make run twice replaces runs/search-quick
	$(BIN)/gp evolve --preset search-quick --out runs/search-quick --force

test: setup  # the suite about 3 min (178 s in CI's fresh clone, 157 s warm, nothing else running; its budget 3 min); the first time also sets up and compiles; test-slow: about 13 min more (766 s in CI)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy $(TYPED)
	$(BIN)/lint-imports
	$(BIN)/pytest -n 2

test-slow: setup  # the tests marked slow, which make test leaves out
	$(BIN)/pytest -n 2 -m slow

typecheck: setup
	$(BIN)/mypy $(TYPED)

lint: setup
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

bench: setup
	$(BIN)/python benchmarks/bench_converter.py
	$(BIN)/python benchmarks/bench_simulator.py
	$(BIN)/python benchmarks/bench_compare.py
	$(BIN)/python benchmarks/bench_gp.py
	$(BIN)/python benchmarks/bench_flight_parts.py
	$(BIN)/python benchmarks/bench_cluster.py
	$(BIN)/python benchmarks/bench_env.py
	$(BIN)/python benchmarks/bench_physics.py
	$(BIN)/python benchmarks/bench_roles.py
	$(BIN)/python benchmarks/bench_missions.py
	$(BIN)/python benchmarks/bench_search.py

fidelity: setup  # docs/fidelity.md: the hand-coded controllers against the thesis's figures
	$(BIN)/python benchmarks/fidelity.py
