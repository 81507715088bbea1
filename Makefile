# Two commands on a fresh machine: `make sim` (play with YOLO in the browser, no robot
# needed) and `make test` (the whole test suite with lint and type checks). Both make the
# venv first: `make sim` installs only what the simulator and the panel need (the `web`
# extra), the developer targets the developer tools (`dev`). Each has its own stamp, so a
# venv made light by `make sim` gets the tools at the first `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
SIM_EXTRAS ?= web
DEV_EXTRAS ?= dev
SIM_STAMP := $(VENV)/.installed-sim
DEV_STAMP := $(VENV)/.installed-dev

.PHONY: sim story demo test lint bench docs screenshots clean pi-check

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

$(SIM_STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e '.[$(SIM_EXTRAS)]'
	touch $@

# The developer tools include the panel's extra: a dev venv is a sim venv too.
$(DEV_STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e '.[$(DEV_EXTRAS)]'
	touch $@ $(SIM_STAMP)

# The developer venv, by the name the developer targets (and CI) have always used.
$(BIN)/yolo-robot: $(DEV_STAMP)
	touch $@

# The main job: YOLO in the browser (the simulator and control panel) on localhost.
sim: $(SIM_STAMP)
	$(BIN)/yolo-robot sim

# A scripted story in the simulator, printed in the terminal as it happens.
story: $(SIM_STAMP)
	$(BIN)/yolo-robot simulate --scenario football --seed 7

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
