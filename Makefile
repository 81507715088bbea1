# Two commands on a fresh machine: `make sim` (play with YOLO, no robot needed) and
# `make test` (the whole test suite with lint and type checks). Both make the venv first.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
EXTRAS ?= dev

.PHONY: sim demo test lint bench clean

$(BIN)/yolo-robot: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[$(EXTRAS)]'
	touch $@

# The main job: a scripted story in the simulator, printed as it happens.
sim: $(BIN)/yolo-robot
	$(BIN)/yolo-robot simulate --character exuberant --scenario football --seed 7

demo: sim

lint: $(BIN)/yolo-robot
	$(BIN)/ruff check .
	$(BIN)/mypy

test: lint
	$(BIN)/pytest -q

bench: $(BIN)/yolo-robot
	$(BIN)/python benchmarks/session_speed.py

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
