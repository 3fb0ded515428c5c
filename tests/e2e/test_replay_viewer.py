"""3D replays end to end: the run service on 127.0.0.1 and headless Chromium.

The service runs in this process (uvicorn on a free loopback port, SQLite,
artifacts on disk); rollouts reach it the way a worker's do, through
``pcail_workers.reporter.DatabaseReporter.on_rollout``. The browser is Debian's
``chromium`` driven by Playwright (never a downloaded one) with software
WebGL; the test is skipped where it is not installed. Screenshots of a
Hopper and a USV replay are written to ``test-artifacts/`` for review.
"""

from __future__ import annotations

import io
import os
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from pcail.data.generators.usv_operators import generate_operator_dataset
from pcail.envs import USV_ENV_ID
from pcail.replay.poses import frame_poses
from pcail.replay.scene_file import read_replay
from pcail.replay.task_scenes import frame_period
from pcail_service.testing import CHROMIUM, CHROMIUM_ARGS
from tests.pcail.replay.recorded import record

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
PASSWORD = "admin-password"


class Service:
    """The run service in a thread, and what the tests put into it."""

    def __init__(self, tmp: Path) -> None:
        import uvicorn
        from argon2 import PasswordHasher

        from pcail_service import security
        from pcail_service.db import session_factory
        from pcail_service.main import create_app
        from pcail_service.server import prepare
        from pcail_service.settings import Settings

        security._hasher = PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)
        self.settings = Settings(
            data_dir=tmp / "var",
            admin_password=PASSWORD,
            reaper_interval_s=0,
            bundled_datasets_dir=tmp / "no-bundled",
            dataset_roots=[tmp.parent],  # the test's demos folder beside it
        )
        prepare(self.settings)
        self.factory = session_factory(self.settings.sqlalchemy_url)
        self.app = create_app(self.settings)
        with socket.socket() as probe:
            probe.bind(("127.0.0.1", 0))
            port = probe.getsockname()[1]
        config = uvicorn.Config(
            self.app, host="127.0.0.1", port=port, log_level="warning"
        )
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        while not self.server.started:
            time.sleep(0.05)
        self.url = f"http://127.0.0.1:{port}"
        self.http = httpx.Client(base_url=f"{self.url}/api/v1", timeout=60)
        login = self.http.post(
            "/auth/login",
            data={"username": self.settings.admin_email, "password": PASSWORD},
        )
        self.token = login.json()["access_token"]
        self.http.headers["Authorization"] = f"Bearer {self.token}"

    def add_run(self, env_id: str) -> Any:
        from pcail_service.models import Run

        with self.factory() as session, session.begin():
            run = Run(name="replay", algo="gail", env_id=env_id, config={})
            run.status = "running"
            session.add(run)
            session.flush()
            run.out_prefix = f"runs/{run.id}"
        return run

    def report(self, run: Any, recording: dict[str, Any]) -> int:
        """Store a rollout as the worker does; returns its id."""
        from pcail_workers.reporter import DatabaseReporter

        DatabaseReporter(self.factory, self.app.state.artifacts, run).on_rollout(
            recording
        )
        return self.http.get(f"/runs/{run.id}/rollouts/latest").json()["id"]

    def viewer(self, query: str) -> str:
        return f"{self.url}/api/v1/viewer/?{query}#token={self.token}"

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)


@pytest.fixture(scope="module")
def service(tmp_path_factory) -> Iterator[Service]:
    running = Service(tmp_path_factory.mktemp("replay-service"))
    yield running
    running.stop()


@pytest.fixture(scope="module")
def hopper(service) -> dict[str, Any]:
    recording, _ = record("Hopper-v5", 60, seed=0, keep_going=True)
    run = service.add_run("Hopper-v5")
    return {"recording": recording, "run": run, "id": service.report(run, recording)}


@pytest.fixture(scope="module")
def demos(service, tmp_path_factory) -> dict[str, Any]:
    data = generate_operator_dataset(n_trajectories=2, n_operators=1, seed=3)
    path = data.save(tmp_path_factory.mktemp("demos") / "usv.npz")
    created = service.http.post("/datasets", json={"name": "usv", "path": str(path)})
    assert created.status_code == 201, created.text
    return {"data": data, "id": created.json()["id"]}


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    if not CHROMIUM.is_file():
        pytest.skip("Debian's chromium is not installed (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(
            executable_path=str(CHROMIUM), args=CHROMIUM_ARGS
        )
        yield chromium
        chromium.close()


@pytest.fixture
def page(browser) -> Iterator[Any]:
    context = browser.new_context(viewport={"width": 900, "height": 560})
    context.set_default_timeout(60000)  # software WebGL on a busy machine is slow
    tab = context.new_page()
    errors: list[str] = []
    tab.on("pageerror", lambda e: errors.append(str(e)))
    yield tab
    context.close()
    assert not errors, errors


def ready(page: Any, timeout_s: float = 30) -> None:
    page.wait_for_function(
        "['ready', 'error'].includes(document.getElementById('viewer').dataset.state)",
        timeout=timeout_s * 1000,
    )
    state = page.evaluate("document.getElementById('viewer').dataset.state")
    assert state == "ready", page.locator(".pcail-replay-status").text_content()


def stage_shot(page: Any, path: Path | None = None) -> bytes:
    """A screenshot of the 3D view (no waiting for a still page: it may be playing)."""
    box = page.locator(".pcail-replay-stage").bounding_box()
    return page.screenshot(clip=box, path=None if path is None else str(path))


def not_blank(png: bytes) -> None:
    from PIL import Image

    pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)
    assert pixels.std() > 10, "the 3D view is blank"
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 50


def client_position(page: Any, node: str) -> np.ndarray:
    """Where viser's client has put a scene node (its position in its parent)."""
    return np.array(
        page.evaluate(f"viewer._client.nodeRefFromName[{node!r}].position.toArray()")
    )


def assert_client_at(page: Any, node: str, position: Any, timeout: float = 10) -> None:
    """The node's leading ``len(position)`` coordinates reach ``position`` within
    ``timeout`` s (the frame counter moves first; viser's client applies the
    scene update a moment later)."""
    position = np.asarray(position, dtype=float)
    deadline = time.monotonic() + timeout
    while True:
        shown = client_position(page, node)[: len(position)]
        if np.allclose(shown, position, rtol=0, atol=1e-5):
            return
        if time.monotonic() > deadline:
            np.testing.assert_allclose(shown, position, rtol=0, atol=1e-5)
        time.sleep(0.05)


# -- the service's replay routes ------------------------------------------------
def test_replay_routes_need_the_api_token(service, hopper) -> None:
    path = f"/runs/{hopper['run'].id}/rollouts/{hopper['id']}/replay"
    assert httpx.get(f"{service.url}/api/v1{path}").status_code == 401
    assert service.http.get(path).status_code == 200
    page = httpx.get(f"{service.url}/api/v1/viewer/")
    assert page.status_code == 200 and "viewer.js" in page.text
    assert httpx.get(f"{service.url}/api/v1/viewer/client/").status_code == 200
    assert httpx.get(f"{service.url}/api/v1/viewer/secret.py").status_code == 404


def test_a_rollout_replay_is_built_once_and_kept(service, hopper) -> None:
    run, rid = hopper["run"].id, hopper["id"]
    first = service.http.get(f"/runs/{run}/rollouts/{rid}/replay")
    kept = list((service.settings.artifacts_root / f"runs/{run}").rglob("*.viser"))
    assert len(kept) == 1
    assert (
        service.http.get(f"/runs/{run}/rollouts/{rid}/replay").content == first.content
    )
    scene = read_replay(first.content)
    dt = frame_period("Hopper-v5")
    shown = scene.poses_at(10.5 * dt)
    for name, (position, _) in frame_poses(hopper["recording"], 10).items():
        np.testing.assert_allclose(shown[name][0], position, atol=1e-6)
    line = service.http.get(f"/runs/{run}/rollouts/{rid}/timeline").json()
    assert line["frames"] == 61 and line["follow"]["node"] == "/main/torso"
    assert line["info"]["iteration"] == 3
    assert (
        service.http.get(f"/runs/{run}/rollouts/{rid + 99}/replay").status_code == 404
    )


def test_demonstrations_replay_and_overlay_a_rollout(service, demos) -> None:
    base = f"/datasets/{demos['id']}/trajectories"
    scene = read_replay(service.http.get(f"{base}/1/replay").content)
    assert "/main/boat" in scene.node_names()
    line = service.http.get(f"{base}/1/timeline").json()
    assert line["frames"] == 400 and "confidence" not in {
        s["key"] for s in line["series"]
    }
    assert service.http.get(f"{base}/2/replay").status_code == 404
    recording, _ = record(USV_ENV_ID, 20, seed=8)
    run = service.add_run(USV_ENV_ID)
    rid = service.report(run, recording)
    ghost = f"ghost_dataset={demos['id']}&ghost_trajectory=0"
    overlaid = service.http.get(f"/runs/{run.id}/rollouts/{rid}/replay?{ghost}")
    assert {"/main/boat", "/ghost/boat"} <= read_replay(overlaid.content).node_names()
    keys = {
        s["key"]
        for s in service.http.get(
            f"/runs/{run.id}/rollouts/{rid}/timeline?{ghost}"
        ).json()["series"]
    }
    assert {"return", "ghost.return"} <= keys
    pendulum, _ = record("Pendulum-v1", 5)
    other = service.add_run("Pendulum-v1")
    pid = service.report(other, pendulum)
    assert (
        service.http.get(f"/runs/{other.id}/rollouts/{pid}/replay?{ghost}").status_code
        == 422
    )


# -- the viewer in Chromium -----------------------------------------------------
def test_a_hopper_replay_plays_scrubs_loops_and_draws(service, hopper, page) -> None:
    page.goto(service.viewer(f"run={hopper['run'].id}&rollout={hopper['id']}"))
    ready(page)
    assert page.evaluate("viewer.frames") == 61
    page.evaluate("viewer.setLoop(false); viewer.setSpeed(0.25); viewer.seek(0)")
    # 61 frames last 2 s at 0.25x: a loaded browser that stalls that long
    # plays them to the end (and stops, loop off), so wait on the clock having
    # moved, not on catching it while it moves
    page.wait_for_function("viewer.frame > 3", timeout=45000)
    page.evaluate("viewer.pause(); viewer.seek(12)")
    dt = frame_period("Hopper-v5")
    assert page.evaluate("viewer.frame") == 12
    time_field = page.frame_locator("iframe").locator("input.mantine-NumberInput-input")
    assert float(time_field.input_value()) == pytest.approx(12.5 * dt, abs=0.06)
    for name, (position, _) in frame_poses(hopper["recording"], 12).items():
        assert_client_at(page, name, position)
    assert page.locator(".pcail-replay-values td[data-key=return]").text_content() == (
        f"{float(np.sum(hopper['recording']['rews'][:12])):.3f}"
    )
    page.locator(".pcail-replay-scrub").focus()
    page.keyboard.press("End")
    page.wait_for_function("viewer.frame === 60", timeout=30000)
    for name, (position, _) in frame_poses(hopper["recording"], 60).items():
        assert_client_at(page, name, position)
    page.select_option(".pcail-replay-speed", "4")
    assert page.evaluate("viewer.speed") == 4
    page.evaluate("viewer.seek(50); viewer.play()")  # loop is off: stops at the end
    page.wait_for_function("!viewer.playing", timeout=45000)
    assert page.evaluate("viewer.frame") == 60
    page.locator(".pcail-replay-loop").check()
    assert page.evaluate("viewer.loop") is True
    page.evaluate("viewer.seek(3)")
    page.locator(".pcail-replay-follow").check()
    assert page.evaluate("viewer.follow") is True
    ARTIFACTS.mkdir(exist_ok=True)
    client_position(page, "/main/torso")
    not_blank(stage_shot(page))
    page.screenshot(path=str(ARTIFACTS / "replay_hopper.png"))


def test_a_usv_demonstration_replay(service, demos, page) -> None:
    page.goto(service.viewer(f"dataset={demos['id']}&trajectory=1"))
    ready(page)
    page.evaluate("viewer.pause(); viewer.seek(300)")
    x, y, _ = demos["data"].qpos[int(demos["data"].episode_starts[1]) + 300]
    assert_client_at(page, "/main/boat", [x, y])
    not_blank(stage_shot(page))
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "replay_usv.png"))
    page.evaluate("viewer.setFollow(true)")
    page.wait_for_timeout(1000)
    page.screenshot(path=str(ARTIFACTS / "replay_usv_follow.png"))


def test_a_1000_step_episode_loads_whole_and_reports_its_load_time(
    service, page
) -> None:
    """Every frame arrives, on the first and on cached visits; the load time is
    printed (a measurement, not a pass/fail budget: see docs/replay.md)."""
    recording, _ = record("Hopper-v5", 1000, seed=1, keep_going=True)
    run = service.add_run("Hopper-v5")
    rid = service.report(run, recording)
    started = time.perf_counter()
    built = service.http.get(f"/runs/{run.id}/rollouts/{rid}/replay")
    build_s = time.perf_counter() - started
    assert built.status_code == 200
    page.goto(service.viewer(f"run={run.id}&rollout={rid}"))
    loads = []
    for visit in range(3):  # visits 2 and 3 find the client in the browser's cache
        if visit:
            page.reload()
        ready(page)
        assert page.evaluate("viewer.frames") == 1001
        loads.append(page.evaluate("viewer.loadMs"))
    print(
        f"\n1000-step Hopper replay: {len(built.content) / 1e3:.0f} kB, "
        f"first build {build_s:.2f} s, browser loads "
        + ", ".join(f"{ms:.0f}" for ms in loads)
        + f" ms (load average {os.getloadavg()[0]:.1f})"
    )
    assert all(ms > 0 for ms in loads)


def test_the_live_view_shows_episodes_recorded_after_it_opened(service, page) -> None:
    run = service.add_run("Pendulum-v1")
    page.goto(service.viewer(f"run={run.id}&live=1"))
    page.wait_for_function("window.live !== undefined")
    page.wait_for_timeout(500)
    assert page.evaluate("document.getElementById('viewer').dataset.state") == "empty"
    first, _ = record("Pendulum-v1", 30, seed=1)
    rid = service.report(run, first)
    page.wait_for_function(f"live.rolloutId === {rid}", timeout=45000)
    ready(page)
    assert page.evaluate("viewer.frames") == 31
    second, _ = record("Pendulum-v1", 50, seed=2)
    rid2 = service.report(run, second)
    page.wait_for_function(f"live.rolloutId === {rid2}", timeout=45000)
    ready(page)
    assert page.evaluate("viewer.frames") == 51
    assert "rollout" in page.locator("#note").text_content()
