# The two commands that matter on a fresh machine: `make run` and `make test`.
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test lint bench clean frontend

# The dashboard (frontend/): npm ci from the lock file, then a production build
# into frontend/dist, each redone only when its inputs changed (stamp files).
NPM_STAMP := frontend/node_modules/.installed
WEB_STAMP := frontend/dist/.built
WEB_SOURCES := $(shell find frontend/src -type f 2>/dev/null) frontend/index.html \
	frontend/vite.config.ts frontend/tsconfig.json frontend/openapi.json

$(STAMP): pyproject.toml setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -e '.[dev]'
	$(PY) -c "import pcail, torch, stable_baselines3, mujoco"
	touch $(STAMP)

$(NPM_STAMP): frontend/package.json frontend/package-lock.json
	cd frontend && npm ci --no-audit --no-fund
	touch $(NPM_STAMP)

$(WEB_STAMP): $(NPM_STAMP) $(WEB_SOURCES)
	cd frontend && npm run build
	touch $(WEB_STAMP)

frontend: $(WEB_STAMP)

run: $(STAMP) $(WEB_STAMP)
	$(PY) -m pcail_service serve

test: $(STAMP) $(WEB_STAMP)
	$(VENV)/bin/ruff check pcail pcail_service pcail_workers tests benchmarks
	cd frontend && npm test
	$(PY) -m pytest -q -p no:cacheprovider

lint: $(STAMP)
	$(VENV)/bin/ruff check pcail pcail_service pcail_workers tests benchmarks
	$(VENV)/bin/ruff format --check pcail pcail_service pcail_workers tests benchmarks
	$(VENV)/bin/mypy pcail pcail_service pcail_workers

clean:
	rm -rf $(VENV) runs frontend/node_modules frontend/dist
