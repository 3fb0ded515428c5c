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
	$(PY) -m backend serve

test: $(STAMP)
	$(VENV)/bin/ruff check pcail backend workers alembic tests benchmarks
	$(PY) -m pytest -q -p no:cacheprovider

lint: $(STAMP)
	$(VENV)/bin/ruff check pcail backend workers alembic tests benchmarks
	$(VENV)/bin/ruff format --check pcail backend workers alembic tests benchmarks
	$(VENV)/bin/mypy pcail backend workers

clean:
	rm -rf $(VENV) runs
