"""Drive page: input-to-screen latency on loopback, and the server's CPU per driver.

Starts the API alone (``python -m pcail_service api``, one uvicorn process, SQLite)
serving the built dashboard (``make frontend`` first), then

1. **latency**: headless Chromium (Debian's ``/usr/bin/chromium``) drives the
   boat on the Drive page at the task's own rate (2 Hz, ``time_scale`` 1) and
   at 4x; Playwright presses and releases D and A alternately at random
   moments; the page itself records, with the User Timing API, the time from
   each key event to the first animation frame drawn from a server step that
   applied it (``drive-input-to-frame``) and from each step's server stamp to
   the frame that drew it (``drive-step-to-frame``, the loopback + render
   part). The wait for the next step is on average half a step period.
2. **cost per driver**: N websocket clients (Python, asyncio) drive at once at
   ``time_scale`` 1, changing input 10 times a second; the API process's CPU
   time (``/proc``) over the window, per driver and per simulated second, the
   step-period jitter they see, then the CPU time to store their N truncated
   episodes (appends to one dataset).

Writes ``benchmarks/results/drive.md``.

    .venv/bin/python benchmarks/drive_latency.py [--presses 40 --drivers 1 8 32]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx
from service_common import ROOT, database, free_port, login, process, service_env, setup

sys.path.insert(0, str(ROOT))
from pcail_service.testing import CHROMIUM, CHROMIUM_ARGS

USV = "pcail/USVRecon-v0"
SEED = 27
TICK = os.sysconf("SC_CLK_TCK")


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a process so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def row(name: str, values: list[float]) -> str:
    return (
        f"| {name} | {len(values)} | {statistics.median(values):.0f} | "
        f"{pct(values, 0.9):.0f} | {pct(values, 0.99):.0f} | "
        f"{statistics.fmean(values):.0f} |"
    )


def measure_latency(
    url: str, token: str, dataset_id: int, time_scale: float, presses: int
) -> dict[str, list[float]]:
    """Key presses on the Drive page; the page's own timings (ms)."""
    from playwright.sync_api import sync_playwright

    rng = random.Random(0)
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        page = browser.new_context(
            base_url=url, viewport={"width": 1280, "height": 860}
        ).new_page()
        page.goto("/signin")
        page.evaluate("t => sessionStorage.setItem('pcail.token', t)", token)
        page.goto("/drive")
        page.get_by_label("Record into").select_option(str(dataset_id))
        page.get_by_label("Layout seed").fill(str(SEED))
        page.get_by_label("Simulation speed").fill(str(time_scale))
        page.get_by_role("button", name="Connect").click()
        page.get_by_role("button", name="Start episode").click()
        page.get_by_label("Step", exact=True).wait_for()
        period = 0.5 / time_scale
        for i in range(presses):
            key = "KeyD" if i % 2 == 0 else "KeyA"
            page.keyboard.down(key)
            time.sleep(rng.uniform(1.5, 3.0) * period)
            page.keyboard.up(key)
            time.sleep(rng.uniform(1.5, 3.0) * period)
        out = page.evaluate(
            """() => ({
              input: performance.getEntriesByName('drive-input-to-frame')
                .map(e => e.duration),
              step: performance.getEntriesByName('drive-step-to-frame')
                .map(e => e.detail.ms),
              fps: 0 })"""
        )
        out["fps"] = [
            page.evaluate(
                """() => new Promise(done => { let n = 0; const t0 = performance.now();
                const f = now => { n++; if (now - t0 < 2000) requestAnimationFrame(f);
                  else done(n / 2); }; requestAnimationFrame(f); })"""
            )
        ]
        page.get_by_role("button", name="Stop episode").click()
        browser.close()
    return out


async def driver(ws_url: str, gaps: list[float], stop_at: asyncio.Event) -> None:
    import websockets

    async with websockets.connect(ws_url) as ws:
        await ws.send(json.dumps({"type": "start"}))
        last = None
        seq = 0

        async def inputs() -> None:
            nonlocal seq
            while not stop_at.is_set():
                seq += 1
                steering = random.choice((-1.0, 0.0, 1.0))
                await ws.send(
                    json.dumps(
                        {
                            "type": "input",
                            "throttle": 0.0,
                            "steering": steering,
                            "seq": seq,
                            "device": "keyboard",
                        }
                    )
                )
                await asyncio.sleep(0.1)
            await ws.send(json.dumps({"type": "stop"}))

        sender = asyncio.create_task(inputs())
        async for raw in ws:
            message = json.loads(raw)
            if message["type"] == "state":
                now = time.monotonic()
                if last is not None and not stop_at.is_set():
                    gaps.append((now - last) * 1000)
                last = now
            elif message["type"] == "end":
                break
        await sender


async def measure_cost(
    url: str, token: str, dataset_id: int, pid: int, n: int, seconds: float
) -> dict[str, float]:
    headers = {"Authorization": f"Bearer {token}"}
    async with httpx.AsyncClient(base_url=f"{url}/api/v1", headers=headers) as c:
        paths = []
        for _ in range(n):
            r = await c.post(
                "/drive/sessions",
                json={"env_id": USV, "dataset_id": dataset_id, "layout_seed": SEED},
            )
            r.raise_for_status()
            paths.append(r.json()["websocket"])
    ws = url.replace("http://", "ws://")
    stop_at = asyncio.Event()
    gaps: list[float] = []
    tasks = [
        asyncio.create_task(driver(f"{ws}{p}?access_token={token}", gaps, stop_at))
        for p in paths
    ]
    await asyncio.sleep(1.0)  # all connected and stepping
    cpu0, t0 = cpu_seconds(pid), time.monotonic()
    await asyncio.sleep(seconds)
    cpu1, t1 = cpu_seconds(pid), time.monotonic()
    stop_at.set()
    await asyncio.gather(*tasks)
    cpu2 = cpu_seconds(pid)
    driving = cpu1 - cpu0
    simulated = n * (t1 - t0)  # time_scale 1: simulated seconds = wall seconds
    return {
        "drivers": n,
        "cpu_pct_per_driver": 100 * driving / (t1 - t0) / n,
        "cpu_ms_per_sim_s": 1000 * driving / simulated,
        "gap_p50": pct(gaps, 0.5),
        "gap_p99": pct(gaps, 0.99),
        "store_ms_per_episode": 1000 * (cpu2 - cpu1) / n,
    }


def idle_cpu_pct(pid: int, seconds: float = 5.0) -> float:
    cpu0 = cpu_seconds(pid)
    time.sleep(seconds)
    return 100 * (cpu_seconds(pid) - cpu0) / seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--presses", type=int, default=40)
    parser.add_argument("--drivers", type=int, nargs="+", default=[1, 8, 32])
    parser.add_argument("--seconds", type=float, default=15.0)
    args = parser.parse_args()
    if not (ROOT / "frontend/dist/index.html").is_file():
        sys.exit("build the dashboard first: make frontend")
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp, database("sqlite") as db_url:
        env = service_env(Path(tmp), db_url, "", PCAIL_REAPER_INTERVAL_S="0")
        setup(env)
        port = free_port()
        with process(
            [sys.executable, "-m", "pcail_service", "--port", str(port), "api"],
            env,
            Path(tmp) / "api.log",
        ) as api:
            url = f"http://127.0.0.1:{port}"
            token = login(url)
            headers = {"Authorization": f"Bearer {token}"}
            made = httpx.post(
                f"{url}/api/v1/drive/datasets",
                json={"name": "bench-drives", "env_id": USV},
                headers=headers,
            )
            made.raise_for_status()
            dataset_id = made.json()["id"]
            latency = {
                scale: measure_latency(url, token, dataset_id, scale, args.presses)
                for scale in (1.0, 4.0)
            }
            idle = idle_cpu_pct(api.pid)
            costs = [
                asyncio.run(
                    measure_cost(url, token, dataset_id, api.pid, n, args.seconds)
                )
                for n in args.drivers
            ]
    lines = [
        "# Drive page: latency and server cost (benchmarks/drive_latency.py)",
        "",
        "Loopback, one uvicorn process (SQLite), headless Chromium with software "
        "WebGL (SwiftShader, no GPU).",
        f"Machine load average when run: {load:.1f} on {os.cpu_count()} cores "
        "(shared).",
        "",
        "## Input-to-screen latency",
        "",
        "Key event in the page -> first animation frame drawn from a server step "
        "that applied the input (User Timing, in the page). It includes the wait "
        "for the next control step (uniform over one step period), so at the "
        "task's 2 Hz it averages about 250 ms plus the loopback and drawing part "
        "(server step stamp -> frame).",
        "",
        "| measure (ms) | n | p50 | p90 | p99 | mean |",
        "|---|---|---|---|---|---|",
    ]
    for scale, out in latency.items():
        period = 500 / scale
        lines.append(
            row(
                f"key -> frame, {1000 / period:.0f} Hz steps ({period:.0f} ms)",
                out["input"],
            )
        )
        lines.append(
            row(f"step stamp -> frame, {1000 / period:.0f} Hz steps", out["step"])
        )
    fps = ", ".join(f"{out['fps'][0]:.0f}" for out in latency.values())
    lines += [
        "",
        f"Frames per second while driving (2 Hz, 8 Hz): {fps}.",
        "",
        "## Server CPU per active driver",
        "",
        f"Each driver: one websocket at the task's rate (2 steps/s), input changed "
        f"10 times a second, {args.seconds:.0f} s measured. API process idle: "
        f"{idle:.1f} % of a core.",
        "",
        "| drivers | CPU % of a core per driver | CPU ms per simulated second | "
        "step gap p50 (ms) | step gap p99 (ms) | CPU ms to store one episode |",
        "|---|---|---|---|---|---|",
    ]
    for c in costs:
        lines.append(
            f"| {c['drivers']} | {c['cpu_pct_per_driver']:.2f} | "
            f"{c['cpu_ms_per_sim_s']:.1f} | {c['gap_p50']:.0f} | {c['gap_p99']:.0f} | "
            f"{c['store_ms_per_episode']:.0f} |"
        )
    text = "\n".join(lines) + "\n"
    out_path = ROOT / "benchmarks/results/drive.md"
    out_path.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
