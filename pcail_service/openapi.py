"""The service's OpenAPI schema as the dashboard's client is generated from it."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from pcail_service.settings import Settings


def render() -> str:
    """The schema served at ``/api/v1/openapi.json``, as indented JSON text.

    The app is built on throwaway settings: the schema depends on the code
    only, never on the machine's configuration.
    """
    from pcail_service.main import create_app

    with tempfile.TemporaryDirectory() as tmp:
        app = create_app(Settings(data_dir=Path(tmp), reaper_interval_s=0))
        schema = app.openapi()
    return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"


def dump(path: Path) -> None:
    """Write the schema to ``path`` (``frontend/openapi.json``)."""
    path.write_text(render(), encoding="utf-8")
