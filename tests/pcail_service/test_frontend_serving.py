"""The built dashboard at /: files, index.html for client routes, never over the API."""

from __future__ import annotations

from fastapi.testclient import TestClient

from pcail_service.main import create_app
from pcail_service.server import prepare
from pcail_service.testing import make_settings


def _client(tmp_path, sqlite_url, dist) -> TestClient:
    settings = make_settings(tmp_path, sqlite_url, frontend_dir=dist)
    prepare(settings)
    return TestClient(create_app(settings))


def test_client_routes_get_index_and_the_api_keeps_its_404s(tmp_path, sqlite_url):
    dist = tmp_path / "dist"
    (dist / "assets").mkdir(parents=True)
    (dist / "index.html").write_text("<div id=root></div>")
    (dist / "assets" / "app.js").write_text("console.log(1)")
    client = _client(tmp_path, sqlite_url, dist)
    for path in ("/", "/runs", "/runs/12", "/launch?from=3"):
        answer = client.get(path)
        assert answer.status_code == 200, path
        assert answer.text == "<div id=root></div>"
        assert answer.headers["cache-control"] == "no-cache"
    assert client.get("/assets/app.js").text == "console.log(1)"
    assert client.get("/assets/gone.js").status_code == 404
    for path in ("/api/v1/nothing", "/api", "/viewer/x", "/docs/x"):
        assert client.get(path).status_code == 404, path
    assert client.get("/api/v1/health").status_code in (200, 503)


def test_an_unbuilt_dashboard_says_how_to_build_it(tmp_path, sqlite_url):
    client = _client(tmp_path, sqlite_url, tmp_path / "not-built")
    answer = client.get("/runs")
    assert answer.status_code == 503
    assert "make frontend" in answer.text
    assert client.get("/api/v1/nothing").status_code == 404
