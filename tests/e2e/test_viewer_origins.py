"""The viewer's pages talk only to their own service (issue 40, items 1 and 5).

Real attacks in Debian's Chromium against the service on 127.0.0.1:

- item 1: viser's bundled client at ``/api/v1/viewer/client/`` connected to
  whatever server ``?websocket=`` named and rendered that server's HTML, so
  an attacker's viser server ran script on the service's origin as the
  signed-in user. The route now refuses any websocket target (and any
  replay file from elsewhere), and the Content-Security-Policy contains what
  slips through: no inline event handlers, no connection to another origin.
- item 5: the viewer page sent its bearer token (``#token=``) to whatever
  host ``?api=``, ``?replay=`` or ``?timeline=`` named.

The last test loads a real replay under the policy and finds no violation.
"""

from __future__ import annotations

import http.server
import socket
import socketserver
import threading
import time
from collections.abc import Iterator
from typing import Any, ClassVar

import httpx
import pytest

from pcail_service.deps import CSRF_COOKIE, SESSION_COOKIE
from tests.e2e import test_replay_viewer as replays

PASSWORD = replays.PASSWORD
ready = replays.ready
service = replays.service
hopper = replays.hopper
browser = replays.browser
"""The replay tests' service (with an admin) and Chromium, as fixtures here too."""

PAYLOAD = (
    "<img src=x onerror=\"window.__pwned = 'ran, cookies: ' + document.cookie;"
    " fetch('/api/v1/auth/me').then(r => r.json())"
    ".then(u => { window.__pwned = 'acted as ' + u.email; })\">"
)
"""What the attacker's viser server renders: script acting as the signed-in user."""
SECRET = "pcail_secret-token-of-the-victim"


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


@pytest.fixture
def victim(service, browser) -> Iterator[Any]:
    """A tab signed in to the service as its admin (session and CSRF cookies)."""
    signed = httpx.post(
        f"{service.url}/api/v1/auth/session",
        data={"username": service.settings.admin_email, "password": PASSWORD},
    )
    assert signed.status_code == 200, signed.text
    context = browser.new_context(viewport={"width": 900, "height": 560})
    context.set_default_timeout(60000)
    context.add_cookies(
        [
            {"name": name, "value": signed.cookies[name], "url": service.url}
            for name in (SESSION_COOKIE, CSRF_COOKIE)
        ]
    )
    tab = context.new_page()
    tab.console_lines = []
    tab.on("console", lambda m: tab.console_lines.append(m.text))
    yield tab
    context.close()


@pytest.fixture
def attacker_viser() -> Iterator[Any]:
    """The attacker's own viser server, showing :data:`PAYLOAD` to every client."""
    import viser

    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    server.gui.add_html(PAYLOAD)
    yield server
    server.stop()


class _Recorder(http.server.BaseHTTPRequestHandler):
    """Answers CORS preflights as a permissive attacker would; notes every header."""

    seen: ClassVar[list[dict[str, str]]] = []

    def _cors(self) -> None:
        self.send_header("Access-Control-Allow-Origin", "*")
        self.send_header("Access-Control-Allow-Headers", "Authorization")

    def do_OPTIONS(self) -> None:
        self.seen.append(dict(self.headers))
        self.send_response(204)
        self._cors()
        self.end_headers()

    def do_GET(self) -> None:
        self.seen.append(dict(self.headers))
        self.send_response(404)
        self._cors()
        self.end_headers()

    def log_message(self, *args: Any) -> None:
        pass


@pytest.fixture
def attacker_http() -> Iterator[tuple[str, list[dict[str, str]]]]:
    """An attacker's HTTP server and the request headers it received."""
    _Recorder.seen = []
    server = socketserver.ThreadingTCPServer(("127.0.0.1", 0), _Recorder)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}", _Recorder.seen
    server.shutdown()
    server.server_close()


def test_the_client_refuses_another_websocket_server(
    service, victim, attacker_viser
) -> None:
    target = f"ws://127.0.0.1:{attacker_viser.get_port()}"
    answer = victim.goto(f"{service.url}/api/v1/viewer/client/?websocket={target}")
    deadline = time.monotonic() + 12  # time for a connection and the payload to run
    while time.monotonic() < deadline and not str(
        victim.evaluate("window.__pwned") or ""
    ).startswith("acted"):
        victim.wait_for_timeout(250)
    pwned = victim.evaluate("window.__pwned")
    assert pwned is None, f"the attacker's script ran as {pwned}"
    assert not attacker_viser.get_clients(), "the client reached the attacker"
    assert answer.status == 400 and "websocket" in answer.text()
    outside = httpx.get(
        f"{service.url}/api/v1/viewer/client/",
        params={"playbackPath": "http://evil.example/scene.viser"},
    )
    assert outside.status_code == 400 and "playbackPath" in outside.text


def test_the_policy_contains_a_hole_in_the_client(
    service, victim, attacker_viser
) -> None:
    answer = victim.goto(f"{service.url}/api/v1/viewer/client/")
    assert answer.status == 200
    policy = answer.headers["content-security-policy"]
    assert "'unsafe-inline'" not in policy.split("script-src")[1].split(";")[0]
    assert "connect-src 'self' blob:" in policy
    # as if a future bug let HTML, or a connection, through anyway
    victim.evaluate(
        """port => {
          document.body.insertAdjacentHTML('beforeend',
            '<img src=x onerror="window.__inline = 1">');
          try { new WebSocket('ws://127.0.0.1:' + port); } catch (e) {}
        }""",
        attacker_viser.get_port(),
    )
    victim.wait_for_timeout(2000)
    assert victim.evaluate("window.__inline") is None
    assert not attacker_viser.get_clients()
    assert any("Content Security Policy" in line for line in victim.console_lines)


@pytest.mark.parametrize(
    "query",
    [
        "api={evil}/&run=1&rollout=1",
        "api={evil}/&dataset=1&trajectory=0",
        "replay={evil}/x.viser&timeline={evil}/x.json",
        "replay=/api/v1/x.viser&timeline={evil}/x.json",
    ],
    ids=["api-rollout", "api-dataset", "replay", "timeline"],
)
def test_the_viewer_sends_its_token_to_no_other_host(
    service, victim, attacker_http, query
) -> None:
    evil, seen = attacker_http
    victim.goto(
        f"{service.url}/api/v1/viewer/?{query.format(evil=evil)}#token={SECRET}"
    )
    victim.wait_for_timeout(3000)
    leaked = [h for h in seen if SECRET in h.get("Authorization", "")]
    assert not leaked, f"the token went to {evil}: {leaked[0]}"
    assert not seen, f"the viewer asked {evil}: {seen}"
    note = victim.locator("#note").text_content()
    assert "another origin" in note, note


def test_a_replay_plays_under_the_policy(service, hopper, victim) -> None:
    victim.goto(
        f"{service.url}/api/v1/viewer/?run={hopper['run'].id}"
        f"&rollout={hopper['id']}#token={service.token}"
    )
    ready(victim)
    assert victim.evaluate("viewer.frames") == 61
    time.sleep(0.5)
    violations = [line for line in victim.console_lines if "Content Security" in line]
    assert not violations, violations


@pytest.mark.parametrize(
    ("path", "drawn"),
    [("/api/v1/docs", ".swagger-ui .opblock"), ("/api/v1/redoc", "[role=menuitem]")],
)
def test_the_api_docs_render_under_the_policy(service, victim, path, drawn) -> None:
    answer = victim.goto(f"{service.url}{path}")
    assert "script-src 'self'" in answer.headers["content-security-policy"]
    victim.locator(drawn).first.wait_for()
    violations = [line for line in victim.console_lines if "Content Security" in line]
    assert not violations, violations
