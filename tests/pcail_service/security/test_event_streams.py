"""Event streams hold no database connection, are capped per user, and end
with their token (issue 40, item 3).

The attack: a labeler opens sixteen ``/runs/{id}/events`` streams; each kept
its request's database session, so a pooled connection, for its whole life
(SQLite's pool is 5 + 10), and ``/auth/me`` then waited 28 s and later
requests failed with 500. Streams also went on sending after their token was
revoked, the user signed out or was deactivated.

The service runs under uvicorn on a loopback port (streams need a real
server); the users and the run are made through its API.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator

import httpx
import pytest

from pcail_service.testing import make_settings, start_api

BUNDLED = "pcail/data/bundled/pendulum_mixture.npz"
POOL = 15
"""SQLite's pool: 5 connections and 10 overflow."""


class Live:
    """The service under uvicorn, with a pending run and one token per role."""

    def __init__(self, tmp_path, url: str, **changes) -> None:
        import uvicorn

        from pcail_service.main import create_app

        self.api = start_api(make_settings(tmp_path, url, sse_poll_s=0.1, **changes))
        with socket.socket() as probe:
            probe.bind(("127.0.0.1", 0))
            port = probe.getsockname()[1]
        config = uvicorn.Config(
            create_app(self.api.settings),
            host="127.0.0.1",
            port=port,
            log_level="error",
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        while not self.server.started:
            time.sleep(0.05)
        self.url = f"http://127.0.0.1:{port}/api/v1"
        self.http = httpx.Client(base_url=self.url, timeout=10)
        config = {"algo": "bc", "env_id": "Pendulum-v1", "dataset": BUNDLED}
        made = self.http.post(
            "/runs", json={"config": config}, headers=self.api.as_("researcher")
        )
        assert made.status_code == 202, made.text
        self.run_id = made.json()["id"]

    def open_stream(self, token: str, timeout: float = 10) -> httpx.Response:
        """An events stream whose headers have arrived (the body is not read)."""
        request = self.http.build_request(
            "GET",
            f"/runs/{self.run_id}/events",
            headers={"Authorization": f"Bearer {token}"},
            timeout=timeout,
        )
        return self.http.send(request, stream=True)

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(10)
        self.http.close()


@pytest.fixture
def live(tmp_path, sqlite_url) -> Iterator[Live]:
    service = Live(tmp_path, sqlite_url)
    yield service
    service.stop()


def _drained(stream: httpx.Response) -> threading.Event:
    """Set once the stream's body ends (the server closed it); read in a thread."""
    done = threading.Event()

    def drain() -> None:
        try:
            for _ in stream.iter_bytes():
                pass
        finally:
            done.set()

    threading.Thread(target=drain, daemon=True).start()
    return done


def test_open_streams_hold_no_database_connection(live) -> None:
    tokens = [live.api.tokens["labeler"]] * 8 + [live.api.tokens["researcher"]] * 7
    streams = []
    try:
        for token in tokens:
            stream = live.open_stream(token, timeout=5)
            assert stream.status_code == 200
            streams.append(stream)
        assert len(streams) == POOL
        started = time.perf_counter()
        me = live.http.get(
            "/auth/me", headers=live.api.as_("admin"), timeout=httpx.Timeout(20)
        )
        took = time.perf_counter() - started
        assert me.status_code == 200, me.text
        assert took < 2.0, f"/auth/me took {took:.1f} s beside {POOL} streams"
    finally:
        for stream in streams:
            stream.close()


def test_streams_per_user_are_capped(live) -> None:
    token = live.api.tokens["labeler"]
    cap = live.api.settings.sse_streams_per_user
    streams = [live.open_stream(token) for _ in range(cap)]
    try:
        assert [s.status_code for s in streams] == [200] * cap
        over = live.open_stream(token)
        assert over.status_code == 429, over.status_code
        over.read()
        assert "streams" in over.json()["detail"]
        assert int(over.headers["Retry-After"]) >= 1
        other = live.open_stream(live.api.tokens["researcher"])
        assert other.status_code == 200  # the cap is per user
        other.close()
        streams.pop().close()
        deadline = time.monotonic() + 5
        while (again := live.open_stream(token)).status_code == 429:
            again.close()
            assert time.monotonic() < deadline, "a closed stream's slot was not freed"
            time.sleep(0.1)
        streams.append(again)
    finally:
        for stream in streams:
            stream.close()


def test_a_stream_ends_when_its_token_is_revoked(live) -> None:
    made = live.http.post(
        "/auth/tokens",
        json={
            "name": "watcher",
            "expires_in_days": 1,
            "current_password": "password-1",
        },
        headers=live.api.as_("labeler"),
    ).json()
    stream = live.open_stream(made["token"])
    assert stream.status_code == 200
    ended = _drained(stream)
    assert not ended.wait(0.5)
    revoked = live.http.delete(
        f"/auth/tokens/{made['id']}", headers=live.api.as_("labeler")
    )
    assert revoked.status_code == 204
    assert ended.wait(5), "the stream went on after its token was revoked"


def test_a_stream_ends_when_its_user_signs_out_or_is_deactivated(live) -> None:
    browser = httpx.Client(base_url=live.url, timeout=10)
    signed = browser.post(
        "/auth/session", data={"username": "labeler@x.org", "password": "password-1"}
    )
    assert signed.status_code == 200
    request = browser.build_request("GET", f"/runs/{live.run_id}/events")
    cookie_stream = browser.send(request, stream=True)
    assert cookie_stream.status_code == 200
    bearer_stream = live.open_stream(live.api.tokens["researcher"])
    cookie_ended, bearer_ended = _drained(cookie_stream), _drained(bearer_stream)
    assert not cookie_ended.wait(0.5)
    out = browser.delete(
        "/auth/session", headers={"X-CSRF-Token": signed.json()["csrf_token"]}
    )
    assert out.status_code == 204
    assert cookie_ended.wait(5), "the stream went on after sign-out"
    assert not bearer_ended.is_set()

    users = live.http.get("/users", headers=live.api.as_("admin")).json()["data"]
    rid = next(u["id"] for u in users if u["email"] == "researcher@x.org")
    off = live.http.patch(
        f"/users/{rid}", json={"is_active": False}, headers=live.api.as_("admin")
    )
    assert off.status_code == 200
    assert bearer_ended.wait(5), "the stream went on after deactivation"
    browser.close()
