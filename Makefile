# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

# Two entry points on a fresh machine: `make demo` (main job) and `make test` (whole suite).
PYTHON ?= python3.11
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.wing_model-installed

export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

.PHONY: venv demo test unit lint bench clean

venv: $(STAMP)

$(STAMP): setup.py requirements/ros.txt requirements/lock.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements/lock.txt -r requirements/ros.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $@

# Each run gets its own time-stamped directory: a second `make demo` never touches the first run's bag.
RUN_ID := $(shell date +%Y%m%d-%H%M%S)
demo: $(STAMP)
	mkdir -p runs
	$(BIN)/wing-model mission guillemot --speed max --record runs/guillemot-$(RUN_ID) --rerun runs/guillemot-$(RUN_ID).rrd
	@test -f runs/guillemot-$(RUN_ID).overview.rrd  # the light browser file the rerun_bridge writes beside
	@echo "view it: $(BIN)/rerun runs/guillemot-$(RUN_ID).rrd  (native, every sample)"
	@echo "     or: $(BIN)/rerun runs/guillemot-$(RUN_ID).overview.rrd --web-viewer --bind 127.0.0.1  (browser)"

lint: $(STAMP)
	$(BIN)/ruff check .

test: lint
	$(BIN)/python -m pytest

# The tests that start no ROS process (physics, codecs, parameter files, offline commands): seconds.
unit: lint
	$(BIN)/python -m pytest test/unit

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_physics.py
	$(BIN)/python benchmarks/bench_graph.py

clean:
	rm -rf $(VENV) build install log *.egg-info
