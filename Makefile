# Set-up and everyday commands for hingeless. Everything runs in .venv, which `venv`
# creates and installs into; the stamp .venv/.installed is redone when pyproject.toml
# changes, so a new dependency is installed by the next `make` of any target.

PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
CASE := seed-eq15
THETA := 0.195

.PHONY: venv demo test bench mutate

venv: $(STAMP)

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(VENV)/bin/python
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install -e ".[test]"
	touch $(STAMP)

demo: venv
	$(VENV)/bin/hingeless equilibrium --case $(CASE) --theta $(THETA)
	$(VENV)/bin/hingeless stability --case $(CASE) --theta $(THETA)
	$(VENV)/bin/hingeless flutter --case $(CASE)
	$(VENV)/bin/hingeless flutter --case $(CASE) --set aero=quasi-steady

test: venv
	$(VENV)/bin/python -m pytest -q

bench: venv
	$(VENV)/bin/python benchmarks/run.py
	$(VENV)/bin/python benchmarks/speed.py

mutate: venv  # physics mutants against the independent tests (docs/validation.md §3c)
	$(VENV)/bin/python scripts/mutate.py --markdown
