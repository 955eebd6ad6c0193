# The two commands of the README, and the lock. Everything runs inside .venv, made here.
#   make run    set up, then run the whole experiment at the demo scale (Snakemake, with the
#               local profile workflow/profiles/default)
#   make test   set up, then the import contract (lint-imports) and every test (the system
#               packages they need installed first)
#   make test-unit      the unit tier: no simulator, no workflow (under a minute)
#   make test-sim       the simulation tier: simulators, and the command lines that run them
#   make test-pipeline  the pipeline tier: Snakemake, dry and real, and every figure drawn
#   make test-fast  the tests marked neither slow nor system, for the edit loop (under 2 minutes;
#               no Debian packages, so no root)
#   make sizes      the longest modules and functions of src/ and the workflow's files
#               (limits: 400 and 60 lines; 400 a Snakefile or .smk)
#   make system     install the Debian packages the tests need, if any is missing
#   make lock   regenerate environment.lock from pyproject.toml (its extras dev and tracking)
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
CORES ?= 2
SCALE ?= demo
# The suite's workers (pytest-xdist): tests sharing a pipeline stay on one (tests/conftest.py).
# Three on 2 cores: a third fills the time the others wait on SLURM's polls and on serial steps
TEST_WORKERS ?= 3
PYTEST := $(BIN)/python -m pytest -n $(TEST_WORKERS) --dist loadgroup

.PHONY: setup system run test test-unit test-sim test-pipeline test-fast lint sizes lock clean

setup: $(VENV)/.installed

$(VENV)/.installed: environment.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip==26.3
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r environment.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

# check_urdf, pdflatex with booktabs, poppler, SLURM: the list and the check live in the script
system:
	.ci/system-packages.sh

run: setup
	$(BIN)/snakemake --cores $(CORES) --workflow-profile workflow/profiles/default \
		--config scale=$(SCALE) -- reports/figures

test: setup system
	$(BIN)/lint-imports
	$(PYTEST)

test-unit: setup
	$(PYTEST) -m unit

test-sim: setup
	$(PYTEST) -m sim

test-pipeline: setup system
	$(PYTEST) -m pipeline

test-fast: setup
	$(PYTEST) -m "not slow and not system"

lint: setup
	$(BIN)/ruff format --check .
	$(BIN)/ruff check .

sizes: setup
	$(BIN)/python tests/support/sizes.py src workflow Snakefile

lock: setup
	$(BIN)/pip-compile --quiet --generate-hashes --allow-unsafe --extra dev --extra tracking \
		--strip-extras \
		--no-emit-index-url --no-emit-find-links --output-file environment.lock pyproject.toml

clean:
	rm -rf $(VENV)
