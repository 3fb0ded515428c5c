"""A throwaway service for tests and benchmarks: settings, a signed-in client,
the browser they drive, and an operator that drives the USV over the websocket.

The tests (``tests/pcail_service``, ``tests/pcail_workers``, ``tests/e2e``) and
the scripts of ``benchmarks/`` import these from here, so that nothing outside
``tests/`` imports a test module.
"""

from __future__ import annotations

import contextlib
import socket
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from pcail.data.fetch import peer_demos_root
from pcail_service.settings import Settings

CHROMIUM = Path("/usr/bin/chromium")
"""Debian's chromium, the only browser the tests and benchmarks drive."""
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-gl=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
]
DRIVE_SEED = 27
"""A lake whose straight course to the target runs into a rock (the "aim at
the target" operator collides) while the planned route reaches the target."""
DRIVE_FAST = 10.0
"""Drive 10 times faster than the task's control rate."""


@contextlib.contextmanager
def serving(app: Any) -> Iterator[str]:
    """``app`` under uvicorn on a free loopback port, in a thread; yields its
    URL (``http://127.0.0.1:PORT``) and stops it on exit."""
    import uvicorn

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    config = uvicorn.Config(app, host="127.0.0.1", port=port, log_level="error")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    for _ in range(200):
        if server.started:
            break
        thread.join(0.05)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(10)


def cheap_password_hashes() -> None:
    """Argon2 at its minimum cost (tests check behaviour, not hash strength)."""
    from argon2 import PasswordHasher

    from pcail_service import security

    security._hasher = PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)


def make_settings(tmp_path: Path, url: str, **changes: Any) -> Settings:
    """Settings of a throwaway service under ``tmp_path``."""
    values = {
        "data_dir": tmp_path / "var",
        "database_url": url,
        "admin_password": "admin-password",
        "reaper_interval_s": 0,
        "bundled_datasets_dir": tmp_path / "no-bundled",
        "suite_datasets": False,
        "dataset_roots": [tmp_path, peer_demos_root()],
        **changes,
    }
    return Settings(**values)


class Api:
    """A TestClient of a migrated service with one user per role."""

    def __init__(self, client: Any, settings: Settings) -> None:
        self.client = client
        self.settings = settings
        self.tokens: dict[str, str] = {}

    def login(self, email: str, password: str) -> str:
        r = self.client.post(
            "/api/v1/auth/login", data={"username": email, "password": password}
        )
        assert r.status_code == 200, r.text
        return r.json()["access_token"]

    def as_(self, role: str) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.tokens[role]}"}

    def call(self, method: str, path: str, role: str = "researcher", **kwargs: Any):
        headers = {**self.as_(role), **kwargs.pop("headers", {})}
        return self.client.request(method, f"/api/v1{path}", headers=headers, **kwargs)


def start_api(settings: Settings) -> Api:
    """Migrate, start the app in a TestClient and sign in an admin, a
    researcher and a labeler."""
    from fastapi.testclient import TestClient

    from pcail_service.main import create_app
    from pcail_service.server import prepare

    prepare(settings)
    client = TestClient(create_app(settings))
    api = Api(client, settings)
    api.tokens["admin"] = api.login(settings.admin_email, "admin-password")
    for role in ("researcher", "labeler"):
        r = api.call(
            "POST",
            "/users",
            "admin",
            json={
                "email": f"{role}@x.org",
                "password": "password-1",
                "role": role,
                "must_change_password": False,
            },
        )
        assert r.status_code == 201, r.text
        api.tokens[role] = api.login(f"{role}@x.org", "password-1")
    return api


def steer_to(pose: list[float], point: np.ndarray) -> tuple[float, float]:
    """Keyboard-like operator: full throttle when roughly facing ``point``."""
    dx, dy = point - np.asarray(pose[:2])
    error = np.arctan2(dy, dx) - pose[2]
    bearing = -np.degrees(np.arctan2(np.sin(error), np.cos(error)))  # + starboard
    steering = 1.0 if bearing > 8 else -1.0 if bearing < -8 else 0.0
    return (1.0 if abs(bearing) < 50 else 0.0), steering


def aim_at_target(layout: dict):
    """An operator that steers straight at the layout's target."""
    target = np.asarray(layout["target"])
    return lambda state: steer_to(state["pose"], target)


def open_session(api: Api, dataset_id: int, role: str = "labeler", **extra) -> dict:
    """A new drive session recording into ``dataset_id``."""
    body = {"env_id": "pcail/USVRecon-v0", "dataset_id": dataset_id, **extra}
    r = api.call("POST", "/drive/sessions", role, json=body)
    assert r.status_code == 201, r.text
    return r.json()


def connect(api: Api, session: dict, role: str = "labeler"):
    """The session's websocket, signed in as ``role``."""
    return api.client.websocket_connect(
        f"{session['websocket']}?access_token={api.tokens[role]}"
    )


def drive(ws: Any, operator_for) -> tuple[dict, list[dict], dict]:
    """One episode: start, answer every state with the operator's input."""
    ws.send_json({"type": "start"})
    episode = ws.receive_json()
    assert episode["type"] == "episode"
    operator = operator_for(episode["layout"])
    states, seq = [episode["state"]], 0
    while True:
        message = ws.receive_json()
        if message["type"] == "end":
            return episode, states, message
        assert message["type"] == "state", message
        states.append(message)
        throttle, steering = operator(message)
        seq += 1
        ws.send_json(
            {
                "type": "input",
                "throttle": throttle,
                "steering": steering,
                "seq": seq,
                "device": "keyboard",
            }
        )
