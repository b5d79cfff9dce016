# Set-up and everyday commands for hingeless. Everything runs in .venv, which `venv`
# creates and installs into at the exact versions of requirements/lock.txt (pip itself
# included); the stamp .venv/.installed is redone when pyproject.toml or the lock changes,
# so a new dependency or a new pin is installed by the next `make` of any target. The
# package's bytecode is compiled there too, as pip compiles an installed wheel's: where
# PYTHONDONTWRITEBYTECODE is set (this machine), an editable install's modules would
# otherwise be compiled from source at every start (~0.2 s of `import hingeless`'s 0.5 s).
# `make lock` refreshes the lock: the newest releases pyproject.toml allows, in a fresh
# venv, written to the lock only if the whole suite passes there.

PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
LOCK := requirements/lock.txt
LOCK_VENV := .venv-lock
# The suite in parallel (pytest-xdist): one worker per core; the files that must stay in one
# worker are marked xdist_group. `make test PYTEST_WORKERS=0` runs it in one process.
PYTEST_WORKERS ?= auto
PYTEST_ARGS = -q -n $(PYTEST_WORKERS) --dist loadgroup
CASE := seed-eq15
THETA := 0.195

.PHONY: venv demo test bench lock mutate

venv: $(STAMP)

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml $(LOCK) | $(VENV)/bin/python
	$(VENV)/bin/python -m pip install --quiet -c $(LOCK) pip
	$(VENV)/bin/python -m pip install -c $(LOCK) -e ".[test]"
	$(VENV)/bin/python -m compileall -q src
	touch $(STAMP)

demo: venv
	$(VENV)/bin/hingeless equilibrium --case $(CASE) --theta $(THETA)
	$(VENV)/bin/hingeless stability --case $(CASE) --theta $(THETA)
	$(VENV)/bin/hingeless flutter --case $(CASE)
	$(VENV)/bin/hingeless flutter --case $(CASE) --set aero=quasi-steady

test: venv
	$(VENV)/bin/python -m pytest $(PYTEST_ARGS)

lock:
	rm -rf $(LOCK_VENV)
	$(PYTHON) -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(LOCK_VENV)/bin/python -m pip install --quiet --upgrade -e ".[test]"
	$(LOCK_VENV)/bin/python -m pytest $(PYTEST_ARGS)
	{ echo "# Exact versions the test suite passed with (make lock, $$(date -u +%F), Python $$($(LOCK_VENV)/bin/python -c 'import platform; print(platform.python_version())')):"; \
	  echo "# make venv installs these (pip -c). Refresh with make lock; do not edit by hand."; \
	  $(LOCK_VENV)/bin/python -m pip freeze --all --exclude-editable; } > $(LOCK).new
	mv $(LOCK).new $(LOCK)
	rm -rf $(LOCK_VENV)
	$(MAKE) venv

bench: venv
	$(VENV)/bin/python benchmarks/run.py
	$(VENV)/bin/python benchmarks/speed.py
	$(VENV)/bin/python benchmarks/stations.py
	$(VENV)/bin/python benchmarks/response.py
	$(VENV)/bin/python benchmarks/startup.py

mutate: venv  # physics mutants against the independent tests (docs/validation.md §3c)
	$(VENV)/bin/python scripts/mutate.py --markdown
