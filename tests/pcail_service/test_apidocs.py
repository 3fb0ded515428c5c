"""Swagger UI and ReDoc from the service's own assets; /docs leads there."""

from __future__ import annotations

import re

from fastapi.testclient import TestClient

from pcail_service.main import create_app
from pcail_service.server import prepare
from pcail_service.testing import make_settings

LINK = r"""(?:src|href|url)\s*[=:]\s*['"]([^'"]+)['"]"""


def test_api_docs_load_only_from_the_service(tmp_path, sqlite_url):
    settings = make_settings(tmp_path, sqlite_url)
    prepare(settings)
    client = TestClient(create_app(settings))
    home = client.get("/docs", follow_redirects=False)
    assert home.status_code in (302, 307)
    assert home.headers["location"] == "/api/v1/docs"
    for page in ("/api/v1/docs", "/api/v1/redoc"):
        answer = client.get(page)
        assert answer.status_code == 200, page
        urls = re.findall(LINK, answer.text)
        assert urls, page
        for url in urls:
            assert url.startswith("/"), f"{page} loads {url} from outside the service"
            assert client.get(url).status_code == 200, url
        assert "fonts.googleapis" not in answer.text
    assert client.get("/docs/x").status_code == 404
    bundle = client.get("/api/v1/docs-assets/redoc.standalone.js").text
    assert "cdn.redoc.ly" not in bundle and len(bundle) > 100_000
