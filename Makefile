# One-command entry points (see README). Only the system python3 is needed: everything else
# is installed into .venv from the package registry.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup run test lint clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

setup: $(STAMP)

run: $(STAMP)
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/wbl synth --out runs/synth

test: $(STAMP)
	$(BIN)/ruff check wbl_mujoco tests scripts
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check wbl_mujoco tests scripts

clean:
	rm -rf $(VENV) runs
