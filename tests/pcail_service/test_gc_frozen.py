"""While the app serves, what it built to start is out of the garbage
collector's full passes (each stopped the process's requests for about
150 ms), and back in them once it stops."""

from __future__ import annotations

import gc

from fastapi.testclient import TestClient

from pcail_service.main import create_app
from pcail_service.server import prepare
from pcail_service.testing import make_settings


def test_the_startup_heap_is_frozen_while_serving(tmp_path, sqlite_url) -> None:
    settings = make_settings(tmp_path, sqlite_url)
    prepare(settings)
    app = create_app(settings)
    before = gc.get_freeze_count()
    with TestClient(app) as client:
        assert client.get("/health").status_code in (200, 503)
        assert gc.get_freeze_count() > before + 10_000
    assert gc.get_freeze_count() == 0
