# Two commands on a fresh machine: `make sim` (play with YOLO in the browser, no robot
# needed) and `make test` (the whole test suite with lint and type checks). Both make the
# venv first.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
EXTRAS ?= dev

.PHONY: sim story demo test lint bench docs screenshots clean pi-check

$(BIN)/yolo-robot: pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[$(EXTRAS)]'
	touch $@

# The main job: YOLO in the browser (the simulator and control panel) on localhost.
sim: $(BIN)/yolo-robot
	$(BIN)/yolo-robot sim

# A scripted story in the simulator, printed in the terminal as it happens.
story: $(BIN)/yolo-robot
	$(BIN)/yolo-robot simulate --character exuberant --scenario football --seed 7

demo: story

lint: $(BIN)/yolo-robot
	$(BIN)/ruff check .
	$(BIN)/mypy

test: lint
	$(BIN)/pytest -q

# The documentation site (guide + API reference from the docstrings) into site/.
docs: $(BIN)/yolo-robot
	$(BIN)/mkdocs build --strict

bench: $(BIN)/yolo-robot
	$(BIN)/python benchmarks/session_speed.py

# Retake the README's screenshots of the web panel (the browser tests take them).
screenshots: $(BIN)/yolo-robot
	YOLO_UPDATE_SCREENSHOTS=1 $(BIN)/pytest -q -m browser tests/web

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache site

# Install the checkout on an emulated Pi OS base (Debian bookworm arm64 under qemu-user)
# and run the Pi tests and the self-test on mock pins there (root; slow; not part of CI).
pi-check:
	nice .ci/pi-check
