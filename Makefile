# The two commands of the README, and the lock. Everything runs inside .venv, made here.
#   make run    set up, then run the whole experiment at the demo scale (Snakemake)
#   make test   set up, then run the tests (the system packages they need installed first)
#   make test-fast  the tests not marked slow, for the edit loop (under 2 minutes)
#   make system     install the Debian packages the tests need, if any is missing
#   make lock   regenerate environment.lock from pyproject.toml
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
CORES ?= 2
SCALE ?= demo

.PHONY: setup system run test test-fast lint lock clean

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
	$(BIN)/snakemake --cores $(CORES) --config scale=$(SCALE) -- reports/figures

test: setup system
	$(BIN)/python -m pytest

test-fast: setup system
	$(BIN)/python -m pytest -m "not slow"

lint: setup
	$(BIN)/ruff format --check .
	$(BIN)/ruff check .

lock: setup
	$(BIN)/pip-compile --quiet --generate-hashes --allow-unsafe --extra dev --strip-extras \
		--no-emit-index-url --no-emit-find-links --output-file environment.lock pyproject.toml

clean:
	rm -rf $(VENV)
