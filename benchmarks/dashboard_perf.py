"""The dashboard's size and speed in headless Chromium on this machine.

Measures, and writes ``benchmarks/results/dashboard.md``:

- the production bundle (``frontend/dist``, built by ``make frontend``):
  raw and gzip (level 6) bytes of every file, and of what the first page
  load fetches;
- time to first render of the Runs page with 500 runs in the database: from
  navigation start to the first table row on screen (a MutationObserver in
  the page), cold (new browser context each time: the bundle is fetched
  and parsed again), at 50 rows per page (the default) and 500;
- uPlot redraw time with 10^6 points: ``setData`` of one million points
  until uPlot's draw hook has run, the same library the dashboard bundles.

The service runs in this process (uvicorn, SQLite in a temporary folder);
the browser is Debian's ``/usr/bin/chromium`` with the e2e tests' flags.

    .venv/bin/python benchmarks/dashboard_perf.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import gzip
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from datetime import UTC, datetime, timedelta
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
DIST = ROOT / "frontend" / "dist"
UPLOT = ROOT / "frontend" / "node_modules" / "uplot" / "dist" / "uPlot.iife.min.js"
RESULT = ROOT / "benchmarks" / "results" / "dashboard.md"
sys.path.insert(0, str(ROOT))
from pcail_service.testing import CHROMIUM, CHROMIUM_ARGS  # noqa: E402

PASSWORD = "bench-password"
FIRST_ROW = """
window.__firstRow = null;
new MutationObserver((_, observer) => {
  if (document.querySelector('tr[data-run-id]')) {
    window.__firstRow = performance.now();
    observer.disconnect();
  }
}).observe(document, {childList: true, subtree: true});
"""
REDRAW = """
async (n) => {
  const xs = new Float64Array(n), ys = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    xs[i] = i;
    ys[i] = Math.sin(i / 5000) + 0.1 * Math.sin(i);
  }
  const el = document.createElement('div'); document.body.appendChild(el);
  let drawn = null;
  const opts = {width: 900, height: 300, scales: {x: {time: false}},
    series: [{}, {label: 'y', stroke: '#2f6fed'}],
    hooks: {draw: [() => { drawn && drawn(); }]}};
  const wait = () => new Promise((resolve) => { drawn = resolve; });
  let t0 = performance.now();
  let done = wait();
  const u = new uPlot(opts, [xs, ys], el);
  await done;
  const create = performance.now() - t0;
  const redraws = [];
  for (let k = 0; k < REPEATS; k++) {
    const shifted = ys.map((v) => v + k * 1e-3);
    done = wait();
    t0 = performance.now();
    u.setData([xs, shifted]);
    await done;
    redraws.push(performance.now() - t0);
  }
  const zooms = [];
  for (let k = 0; k < REPEATS; k++) {
    done = wait();
    t0 = performance.now();
    u.setScale('x', {min: 0, max: n / (2 + k)});
    await done;
    zooms.push(performance.now() - t0);
  }
  return {create, redraws, zooms};
}
"""


def bundle() -> list[tuple[str, int, int]]:
    """(file, raw bytes, gzip bytes) of the build, largest first."""
    subprocess.run(["make", "-s", "frontend"], cwd=ROOT, check=True)
    rows = []
    for path in sorted(DIST.rglob("*")):
        if path.is_file() and path.name != ".built":
            data = path.read_bytes()
            rows.append(
                (str(path.relative_to(DIST)), len(data), len(gzip.compress(data, 6)))
            )
    return sorted(rows, key=lambda r: -r[1])


class Service:
    """The API and the built dashboard on a free port, 500 runs in its database."""

    def __init__(self, tmp: Path, n_runs: int) -> None:
        import socket

        import uvicorn
        from argon2 import PasswordHasher

        from pcail_service import security
        from pcail_service.db import session_factory
        from pcail_service.main import create_app
        from pcail_service.server import prepare
        from pcail_service.settings import Settings

        security._hasher = PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)
        settings = Settings(
            data_dir=tmp,
            admin_email="admin@example.org",
            admin_password=PASSWORD,
            reaper_interval_s=0,
            bundled_datasets_dir=tmp / "none",
            frontend_dir=DIST,
        )
        prepare(settings)
        self._add_runs(session_factory(settings.sqlalchemy_url), n_runs)
        with socket.socket() as probe:
            probe.bind(("127.0.0.1", 0))
            port = probe.getsockname()[1]
        self.server = uvicorn.Server(
            uvicorn.Config(
                create_app(settings), host="127.0.0.1", port=port, log_level="warning"
            )
        )
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        while not self.server.started:
            time.sleep(0.05)
        self.url = f"http://127.0.0.1:{port}"
        self.token = httpx.post(
            f"{self.url}/api/v1/auth/login",
            data={"username": settings.admin_email, "password": PASSWORD},
        ).json()["access_token"]

    @staticmethod
    def _add_runs(factory, n: int) -> None:
        from pcail_service.models import Run, RunTag

        algos = ["pcail", "gail", "2iwil", "icgail", "airl"]
        envs = ["Hopper-v5", "Walker2d-v5", "HalfCheetah-v5", "Pendulum-v1"]
        now = datetime.now(UTC)
        with factory() as session:
            for i in range(n):
                algo, env = algos[i % 5], envs[(i // 5) % 4]
                session.add(
                    Run(
                        name=f"bench {algo} {env} s{i % 10}",
                        algo=algo,
                        env_id=env,
                        config={"algo": algo, "env_id": env, "seed": i % 10},
                        status="succeeded" if i % 7 else "running",
                        score=float(1000 + (i * 37) % 2500),
                        progress_done=1_000_000 if i % 7 else 400_000,
                        progress_total=1_000_000,
                        started_at=now - timedelta(hours=2),
                        finished_at=now - timedelta(minutes=i % 60) if i % 7 else None,
                        tags=[RunTag(tag="bench")],
                    )
                )
            session.commit()

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)


def first_render(browser, service: Service, size: int, repeats: int) -> list[float]:
    """Milliseconds from navigation start to the first runs-table row, cold."""
    times = []
    for _ in range(repeats):
        context = browser.new_context(viewport={"width": 1280, "height": 860})
        context.add_init_script(
            f"sessionStorage.setItem('pcail.token', {service.token!r});" + FIRST_ROW
        )
        page = context.new_page()
        page.goto(f"{service.url}/runs?size={size}")
        page.wait_for_function("window.__firstRow !== null", timeout=60_000)
        rows = page.locator("tr[data-run-id]").count()
        assert rows == size, f"{rows} rows shown, {size} expected"
        times.append(page.evaluate("window.__firstRow"))
        context.close()
    return times


def redraw(browser, points: int, repeats: int) -> dict[str, list[float] | float]:
    """uPlot's creation, redraw (setData) and zoom (setScale) times in ms."""
    context = browser.new_context()
    page = context.new_page()
    page.set_content("<!doctype html><body></body>")
    page.add_script_tag(path=str(UPLOT))
    result = page.evaluate(REDRAW.replace("REPEATS", str(repeats)), points)
    context.close()
    return result


def _ms(values: list[float]) -> str:
    low, high = min(values), max(values)
    return f"{statistics.median(values):.0f} ms (min {low:.0f}, max {high:.0f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--runs", type=int, default=500)
    parser.add_argument("--points", type=int, default=1_000_000)
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    files = bundle()
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as playwright:
        service = Service(Path(tmp), args.runs)
        browser = playwright.chromium.launch(
            executable_path=str(CHROMIUM), args=CHROMIUM_ARGS
        )
        try:
            render = {
                size: first_render(browser, service, size, args.repeats)
                for size in (50, 500)
            }
            plot = redraw(browser, args.points, args.repeats)
            version = browser.version
        finally:
            browser.close()
            service.stop()
    total_raw = sum(f[1] for f in files)
    total_gz = sum(f[2] for f in files)
    html = (DIST / "index.html").read_text()
    first = {
        "index.html",
        *(m.lstrip("/") for m in re.findall(r'="(/assets/[^"]+)"', html)),
    }
    first_raw = sum(f[1] for f in files if f[0] in first)
    first_gz = sum(f[2] for f in files if f[0] in first)
    lines = [
        "# Dashboard size and speed",
        "",
        f"Measured {datetime.now(UTC):%Y-%m-%d %H:%M} UTC by "
        "`benchmarks/dashboard_perf.py` in headless Chromium "
        f"{version} (Debian, software rendering) on {os.cpu_count()} CPU cores "
        f"({platform.processor() or platform.machine()}), load average "
        f"{os.getloadavg()[0]:.1f} at the end (the machine is shared).",
        "",
        "## Production bundle (`frontend/dist`)",
        "",
        "| file | raw | gzip |",
        "|---|---:|---:|",
        *[
            f"| `{name}` | {raw / 1024:.1f} KiB | {gz / 1024:.1f} KiB |"
            for name, raw, gz in files
        ],
        f"| **total** | **{total_raw / 1024:.1f} KiB** "
        f"| **{total_gz / 1024:.1f} KiB** |",
        "",
        f"Loaded to open any page (index.html and what it references): "
        f"{first_raw / 1024:.1f} KiB raw, {first_gz / 1024:.1f} KiB gzip; every "
        "other page is a chunk fetched on its first visit (Drive's holds three.js).",
        "",
        f"## Runs page, {args.runs} runs in the database",
        "",
        "Navigation start to the first table row, new browser context each time "
        f"(bundle fetched and parsed again), median of {args.repeats}:",
        "",
        *[f"- {size} rows per page: {_ms(times)}" for size, times in render.items()],
        "",
        f"## uPlot with {args.points:,} points",
        "",
        f"- first draw (new uPlot): {plot['create']:.0f} ms",
        f"- redraw after setData: {_ms(plot['redraws'])}",
        f"- redraw after a zoom (setScale): {_ms(plot['zooms'])}",
        "",
    ]
    text = "\n".join(lines)
    RESULT.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
