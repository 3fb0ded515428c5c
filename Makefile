# The two commands that matter on a fresh machine: `make run` and `make test`.
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test lint bench clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -e '.[dev]'
	$(PY) -c "import pcail, torch, stable_baselines3, mujoco"
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/pcail demo

test: $(STAMP)
	$(VENV)/bin/ruff check pcail tests benchmarks
	$(VENV)/bin/lint-imports
	$(PY) -m pytest -q -p no:cacheprovider

lint: $(STAMP)
	$(VENV)/bin/ruff check pcail tests benchmarks
	$(VENV)/bin/ruff format --check pcail tests benchmarks
	$(VENV)/bin/mypy

clean:
	rm -rf $(VENV) runs
