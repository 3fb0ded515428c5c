"""pcail_service/Dockerfile builds the dashboard with Node from the lock file and
ships it.

Containers cannot run on the test machine. What can be checked without them:
the stages and their order here, and the build steps themselves, run the same
way outside Docker: the dashboard stage's ``npm ci`` and ``npm run build`` are
the Makefile's (``make frontend``, before every ``make test``), and the wheel
stage is built from exactly the files it copies by tests/test_packaging.py,
which installs that wheel and serves the dashboard from it.
"""

from __future__ import annotations

import re
from pathlib import Path

from tests.test_packaging import dockerfile_stage

ROOT = Path(__file__).resolve().parents[1]


def _runs(stage: str) -> list[str]:
    return [" ".join(w[1:]) for w in dockerfile_stage(stage) if w[0] == "RUN"]


def test_the_dashboard_stage_is_nodes_lockfile_install_and_the_makefiles_build():
    stage = dockerfile_stage("dashboard")
    assert stage[0][:2] == ["FROM", "node:20-slim"]
    first_copy = next(w for w in stage if w[0] == "COPY")
    assert first_copy[1:] == [
        "frontend/package.json",
        "frontend/package-lock.json",
        "./",
    ]  # npm ci sees the lock file before the sources, so the layer caches
    assert _runs("dashboard") == ["npm ci --no-audit --no-fund", "npm run build"]
    makefile = (ROOT / "Makefile").read_text()
    for command in _runs("dashboard"):
        assert f"cd frontend && {command}" in makefile


def test_the_image_installs_the_wheel_with_the_service_extra_and_nothing_else():
    final = dockerfile_stage("")
    assert final[0] == ["FROM", "python:3.11-slim"]
    copies = [w[1:] for w in final if w[0] == "COPY"]
    assert copies == [["--from=wheel", "/wheels", "/wheels"]]
    assert any(re.search(r"pip install .*\[service\]", r) for r in _runs(""))
    assert final[-1] == ["CMD", '["python",', '"-m",', '"pcail_service",', '"api"]']


def test_copied_paths_exist_and_local_builds_stay_out_of_the_context():
    for stage in ("dashboard", "wheel"):
        for words in dockerfile_stage(stage):
            if words[0] == "COPY" and not words[1].startswith("--from"):
                for source in words[1:-1]:
                    assert (ROOT / source).exists(), source
    ignored = (ROOT / ".dockerignore").read_text().split()
    assert {"frontend/node_modules", "frontend/dist", ".venv", ".git"} <= set(ignored)
