"""Time from submit to a worker starting the run, per broker.

For each stack (SQLite + kombu's filesystem broker; PostgreSQL + Redis) it
starts the API and one worker, then submits tiny BC runs one after another
(each after the previous ended) and reads the
server's timestamps: ``started_at - created_at`` (commit, enqueue, broker
delivery, claim). Writes ``benchmarks/results/service_queue.md``.

    .venv/bin/python benchmarks/service_queue.py [--runs 5]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

import httpx
from service_common import (
    PENDULUM,
    REDIS,
    ROOT,
    database,
    free_port,
    login,
    process,
    service_env,
    setup,
)

CONFIG = {
    "algo": "bc",
    "env_id": "Pendulum-v1",
    "dataset": "pendulum",
    "eval_episodes": 1,
    "params": {"bc_steps": 20, "bc_eval_every": 20},
}


def measure(kind: str, runs: int) -> dict[str, list[float]]:
    """Submit-to-start seconds of sequential runs, idle and back to back."""
    with tempfile.TemporaryDirectory() as tmp, database(kind) as db_url:
        broker = "" if kind == "sqlite" else REDIS
        port = free_port()
        env = service_env(Path(tmp), db_url, broker, PCAIL_PORT=str(port))
        setup(env)
        url = f"http://127.0.0.1:{port}"
        api = [sys.executable, "-m", "pcail_service", "api"]
        worker = [sys.executable, "-m", "pcail_service", "worker"]
        with (
            process(api, env, Path(tmp) / "api.log"),
            process(worker, env, Path(tmp) / "worker.log"),
        ):
            token = login(url)
            client = httpx.Client(
                base_url=f"{url}/api/v1", headers={"Authorization": f"Bearer {token}"}
            )
            client.post(
                "/datasets", json={"name": "pendulum", "path": str(PENDULUM)}
            ).raise_for_status()
            _wait_for_worker(client)
            out: dict[str, list[float]] = {}
            for mode, pause in (("idle", IDLE_S), ("back to back", 0.0)):
                delays = []
                for _ in range(runs + 1):
                    delays.append(_one(client))
                    time.sleep(pause)
                out[mode] = delays[1:]
            return out


def _one(client: httpx.Client) -> float:
    run = client.post("/runs", json={"config": CONFIG}).json()
    while run["status"] in ("pending", "running"):
        time.sleep(0.05)
        run = client.get(f"/runs/{run['id']}").json()
    assert run["status"] == "succeeded", run
    start = datetime.fromisoformat(run["started_at"])
    return (start - datetime.fromisoformat(run["created_at"])).total_seconds()


IDLE_S = 10.0
"""Pause before an idle submission: the worker has replaced its pool process."""


def _wait_for_worker(client: httpx.Client, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    while not any(w["alive"] for w in client.get("/health").json()["workers"]):
        if time.monotonic() > deadline:
            raise TimeoutError("no worker came up")
        time.sleep(0.5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    lines = [
        "# Submit to start (benchmarks/service_queue.py)",
        "",
        f"{args.runs} sequential runs per stack on an idle worker (the first, warm-up "
        "run is not counted); server timestamps, started_at - created_at.",
        "",
        "Idle: submitted 10 s after the previous run ended, when the worker's fresh",
        "pool process (one per run) is ready; back to back: submitted as soon as the",
        "previous run ended, so the time includes forking that process.",
        "",
        "| stack | submitted | median (s) | min (s) | max (s) |",
        "|---|---|---|---|---|",
    ]
    for kind, label in (
        ("sqlite", "SQLite + filesystem broker (poll 0.2 s)"),
        ("postgresql", "PostgreSQL + Redis"),
    ):
        for mode, d in measure(kind, args.runs).items():
            lines.append(
                f"| {label} | {mode} | {statistics.median(d):.2f} | {min(d):.2f} "
                f"| {max(d):.2f} |"
            )
            print(lines[-1], flush=True)
    path = ROOT / "benchmarks/results/service_queue.md"
    path.write_text("\n".join(lines) + "\n")
    print(path.read_text())


if __name__ == "__main__":
    main()
