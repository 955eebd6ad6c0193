# The two commands of the README, and the lock. Everything runs inside .venv, made here.
#   make run    set up, then run the whole experiment at the demo scale (Snakemake)
#   make test   set up, then run the tests
#   make lock   regenerate environment.lock from pyproject.toml
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
CORES ?= 2
SCALE ?= demo

.PHONY: setup run test lint lock clean

setup: $(VENV)/.installed

$(VENV)/.installed: environment.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip==26.3
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r environment.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

run: setup
	$(BIN)/snakemake --cores $(CORES) --config scale=$(SCALE) -- reports/figures

test: setup
	$(BIN)/python -m pytest

lint: setup
	$(BIN)/ruff format --check .
	$(BIN)/ruff check .

lock: setup
	$(BIN)/pip-compile --quiet --generate-hashes --allow-unsafe --extra dev --strip-extras \
		--no-emit-index-url --no-emit-find-links --output-file environment.lock pyproject.toml

clean:
	rm -rf $(VENV)
