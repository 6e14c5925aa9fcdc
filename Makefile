# The two set-up commands of the README: `make run` and `make test` create the virtual
# environment and install what they need by themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# perception's numba kernels, compiled once into their cache (again when they change)
KERNELS := $(VENV)/.kernels

.PHONY: run test lint format bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

$(KERNELS): $(STAMP) $(wildcard bookbot_bt/perception/kernels/*.py)
	$(BIN)/python -m bookbot_bt.perception.kernels
	touch $(KERNELS)

run: $(KERNELS)
	$(BIN)/bookbot run fetch_book

test: $(KERNELS) lint
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

bench: $(STAMP)
	$(BIN)/bookbot bench executive
	$(BIN)/bookbot bench perception
	$(BIN)/bookbot bench kinematics
	$(BIN)/bookbot bench drivers
	$(BIN)/bookbot bench fetch_book

clean:
	rm -rf $(VENV) build dist .pytest_cache .mypy_cache .ruff_cache
