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

# the main job: synthesize the planner, run paper_fig6 in closed loop with video and log, plot
# Figs. 6 and 7 from the log (also after a failed run), exit with the run's status
run: $(STAMP)
	$(BIN)/wbl synth --out runs/synth
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/wbl run scenarios/paper_fig6.toml \
		--automaton runs/synth/automaton.json --video runs/fig6.mp4 --mcap runs/fig6.mcap \
		--json runs/fig6.json; status=$$?; \
	$(BIN)/wbl plot runs/fig6.mcap --out runs/plots; exit $$status

test: $(STAMP)
	$(BIN)/ruff check wbl_mujoco tests scripts
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check wbl_mujoco tests scripts

clean:
	rm -rf $(VENV) runs
