"""The dashboard's committed API schema and its generated types match the backend.

Whoever changes a route regenerates both and commits them::

    .venv/bin/python -m pcail_service openapi frontend/openapi.json
    cd frontend && npm run gen:api
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from pcail_service import openapi

FRONTEND = Path(__file__).resolve().parents[2] / "frontend"
REGENERATE = (
    "regenerate: .venv/bin/python -m pcail_service openapi frontend/openapi.json "
    "&& (cd frontend && npm run gen:api)"
)


def test_openapi_json_is_the_backends_schema() -> None:
    committed = (FRONTEND / "openapi.json").read_text(encoding="utf-8")
    assert committed == openapi.render(), (
        f"frontend/openapi.json is stale; {REGENERATE}"
    )


def test_schema_types_are_generated_from_openapi_json(tmp_path) -> None:
    tool = FRONTEND / "node_modules" / ".bin" / "openapi-typescript"
    if shutil.which("node") is None:
        pytest.skip("Node.js is not installed")
    assert tool.exists(), "frontend/node_modules is missing: run `make frontend`"
    out = tmp_path / "schema.d.ts"
    subprocess.run(
        [str(tool), str(FRONTEND / "openapi.json"), "-o", str(out)],
        check=True,
        capture_output=True,
        timeout=120,
    )
    committed = (FRONTEND / "src" / "api" / "schema.d.ts").read_text(encoding="utf-8")
    assert committed == out.read_text(encoding="utf-8"), (
        f"frontend/src/api/schema.d.ts is stale; {REGENERATE}"
    )
