"""The real stack for browser tests of the dashboard (fixtures re-exported by conftest).

``stack`` (one per test session) builds the dashboard if its sources changed
(``make frontend``), then starts the run service in this process (uvicorn on
a free loopback port, SQLite, the filesystem broker, artifacts in a temporary
folder, the bundled datasets registered, the built ``frontend/dist`` at ``/``)
and one real Celery worker process, with an admin, a researcher and a labeler.
``browser_page`` is a fresh tab of Debian's ``/usr/bin/chromium`` (driven by
Playwright, never a downloaded browser) whose relative URLs go to the stack;
any uncaught page error fails the test. Use::

    def test_x(stack, browser_page):
        stack.open_as(browser_page, "researcher", "/runs")
        shot(browser_page, "runs")            # test-artifacts/runs.png
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import threading
import time
import uuid
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from pcail_service.testing import CHROMIUM, CHROMIUM_ARGS

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "test-artifacts"
ROLES = ("admin", "researcher", "labeler")
PASSWORD = "e2e-password"
"""Every account's password; the emails are ``<role>@example.org``."""


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def _worker_env(settings: Any) -> dict[str, str]:
    env = dict(os.environ)
    for name, value in settings.model_dump().items():
        if value is None or value == [] or name == "admin_password":
            continue
        if isinstance(value, list):
            value = json.dumps([str(v) for v in value])
        env[f"PCAIL_{name.upper()}"] = str(value)
    env["OMP_NUM_THREADS"] = "1"
    return env


class Stack:
    """The service, its worker and a logged-in API client per role."""

    def __init__(self, tmp: Path, frontend: Path) -> None:
        import uvicorn
        from argon2 import PasswordHasher

        from pcail_service import security
        from pcail_service.db import session_factory
        from pcail_service.main import create_app
        from pcail_service.server import prepare, worker_command
        from pcail_service.settings import Settings

        security._hasher = PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)
        self.tmp = tmp
        self.settings = Settings(
            data_dir=tmp / "var",
            admin_email="admin@example.org",
            admin_password=PASSWORD,
            heartbeat_s=1.0,
            heartbeat_timeout_s=60.0,
            reaper_interval_s=0,
            broker_poll_s=0.1,
            sse_poll_s=0.3,
            frontend_dir=frontend,
            dataset_roots=[tmp.parent],
        )
        prepare(self.settings)
        self.factory = session_factory(self.settings.sqlalchemy_url)
        self.worker_log = tmp / "worker.log"
        self.worker = subprocess.Popen(
            worker_command(self.settings, f"e2e{uuid.uuid4().hex[:6]}"),
            env=_worker_env(self.settings),
            stdout=self.worker_log.open("ab"),
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        self.app = create_app(self.settings)
        port = _free_port()
        config = uvicorn.Config(
            self.app, host="127.0.0.1", port=port, log_level="warning"
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        while not self.server.started:
            time.sleep(0.05)
        self.url = f"http://127.0.0.1:{port}"
        self.emails = {role: f"{role}@example.org" for role in ROLES}
        self.tokens: dict[str, str] = {"admin": self._login("admin")}
        for role in ("researcher", "labeler"):
            made = self.http("admin").post(
                "/users",
                json={
                    "email": self.emails[role],
                    "password": PASSWORD,
                    "role": role,
                    "must_change_password": False,
                },
            )
            assert made.status_code == 201, made.text
            self.tokens[role] = self._login(role)

    def _login(self, role: str) -> str:
        answer = httpx.post(
            f"{self.url}/api/v1/auth/login",
            data={"username": self.emails[role], "password": PASSWORD},
        )
        assert answer.status_code == 200, answer.text
        return str(answer.json()["access_token"])

    def http(self, role: str = "researcher") -> httpx.Client:
        """An API client (base URL ``/api/v1``) holding ``role``'s token."""
        return httpx.Client(
            base_url=f"{self.url}/api/v1",
            headers={"Authorization": f"Bearer {self.tokens[role]}"},
            timeout=60,
        )

    def open_as(self, page: Any, role: str, path: str = "/") -> None:
        """Open ``path`` already signed in as ``role`` (its session cookies set)."""
        from pcail_service.deps import CSRF_COOKIE, SESSION_COOKIE, csrf_of

        token = self.tokens[role]
        page.context.add_cookies(
            [
                {
                    "name": SESSION_COOKIE,
                    "value": token,
                    "url": self.url,
                    "httpOnly": True,
                    "sameSite": "Strict",
                },
                {
                    "name": CSRF_COOKIE,
                    "value": csrf_of(token),
                    "url": self.url,
                    "sameSite": "Strict",
                },
            ]
        )
        page.goto(path)

    def sign_in(self, page: Any, role: str) -> None:
        """Sign in through the form, as a person does."""
        page.goto("/signin")
        page.get_by_label("Email").fill(self.emails[role])
        page.get_by_label("Password").fill(PASSWORD)
        page.get_by_role("button", name="Sign in").click()
        page.get_by_role("button", name="Sign out").wait_for()

    def add_finished_run(
        self,
        algo: str,
        env_id: str,
        seed: int,
        returns: list[float],
        *,
        name: str = "",
        steps_per_iteration: int = 1000,
        owner: str = "researcher",
    ) -> int:
        """Store a succeeded run with an evaluation curve, as a worker leaves one.

        ``returns`` are its evaluation returns, one per iteration; its score is
        the mean of the last five; it belongs to ``owner`` (a role). Returns
        the run id.
        """
        from datetime import UTC, datetime, timedelta

        from sqlalchemy import select

        from pcail_service import metrics
        from pcail_service.models import Run, User

        done = steps_per_iteration * len(returns)
        now = datetime.now(UTC)
        with self.factory() as session:
            run = Run(
                name=name or f"{algo} {env_id} s{seed}",
                algo=algo,
                env_id=env_id,
                config={"algo": algo, "env_id": env_id, "seed": seed},
                status="succeeded",
                score=sum(returns[-5:]) / len(returns[-5:]),
                progress_done=done,
                progress_total=done,
                started_at=now - timedelta(seconds=len(returns)),
                finished_at=now,
                created_by_id=session.scalar(
                    select(User.id).where(User.email == self.emails[owner])
                ),
            )
            session.add(run)
            session.flush()
            points = []
            for k, value in enumerate(returns):
                points.append((k, "eval/return_mean", float(value)))
                points.append(
                    (k, "time/timesteps", float((k + 1) * steps_per_iteration))
                )
            metrics.write_points(session, run.id, points)
            session.commit()
            return int(run.id)

    def wait_run(
        self, run_id: int, until: Callable[[dict], bool], timeout: float = 120.0
    ) -> dict:
        """Poll a run until ``until(run)``; fail with the worker's log."""
        deadline = time.monotonic() + timeout
        with self.http("admin") as client:
            while time.monotonic() < deadline:
                run = client.get(f"/runs/{run_id}").json()
                if until(run):
                    return dict(run)
                time.sleep(0.3)
        log = self.worker_log.read_text()[-4000:]
        pytest.fail(f"run {run_id} stuck at {run['status']}; worker log:\n{log}")

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)
        if self.worker.poll() is None:
            os.killpg(self.worker.pid, signal.SIGTERM)
            try:
                self.worker.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.worker.pid, signal.SIGKILL)
                self.worker.wait()


def shot(page: Any, name: str) -> Path:
    """Save a full-page screenshot as ``test-artifacts/<name>.png``."""
    ARTIFACTS.mkdir(exist_ok=True)
    path = ARTIFACTS / f"{name}.png"
    page.screenshot(path=str(path), full_page=True)
    return path


def _built_copy(dest: Path) -> Path:
    """Build the dashboard if its sources changed and copy the build to ``dest``.

    The copy keeps the tests' app whole while someone rebuilds
    ``frontend/dist``; the lock keeps test sessions from building at once.
    """
    lock = Path(tempfile.gettempdir()) / "pcail-dashboard-build.lock"
    with lock.open("w") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        for _ in range(2):  # a build started by hand may hold Vite's lock
            build = subprocess.run(
                ["make", "-s", "frontend"],
                cwd=ROOT,
                capture_output=True,
                text=True,
                timeout=900,
            )
            if build.returncode == 0:
                break
            time.sleep(10)
        assert build.returncode == 0, (
            f"the dashboard build failed:\n{build.stdout}{build.stderr}"
        )
        shutil.copytree(ROOT / "frontend" / "dist", dest)
    return dest


@pytest.fixture(scope="session")
def stack(tmp_path_factory) -> Iterator[Stack]:
    """The service and one worker, shared by every dashboard test of the session."""
    if not CHROMIUM.is_file():
        pytest.skip("Debian's chromium is not installed (apt-get install chromium)")
    tmp = tmp_path_factory.mktemp("e2e-stack")
    running = Stack(tmp, _built_copy(tmp / "dist"))
    yield running
    running.stop()


@pytest.fixture(scope="module")
def chromium(stack) -> Iterator[Any]:
    """One headless Chromium per test module (Playwright's sync API allows one
    at a time, and other modules start their own)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=str(CHROMIUM), args=CHROMIUM_ARGS
        )
        yield browser
        browser.close()


@pytest.fixture
def browser_page(stack, chromium) -> Iterator[Any]:
    """A new tab (own storage) whose relative URLs go to the stack."""
    context = chromium.new_context(
        base_url=stack.url, viewport={"width": 1280, "height": 860}
    )
    context.set_default_timeout(60000)  # a loaded 2-core machine is slow
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    yield page
    context.close()
    assert not errors, errors
