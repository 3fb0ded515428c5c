"""API latency under 50 concurrent clients on loopback: run creation, metric reads.

Starts the API (``python -m pcail_service api``, one uvicorn process) on SQLite
with the filesystem broker and on PostgreSQL with Redis; 50 asyncio clients
each create runs and read a preloaded run's metrics (two keys of 20,000
points downsampled to 500, and an incremental ``since`` poll), all at once.
No worker runs: created runs stay queued. Writes
``benchmarks/results/service_load.md``.

    .venv/bin/python benchmarks/service_load.py [--clients 50 --requests 10]
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import sys
import tempfile
import time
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

from pcail_service import metrics
from pcail_service.db import session_factory


def preload(db_url: str, run_id: int, steps: int) -> None:
    """Points of 20 keys at ``steps`` steps on one run, as a worker writes them."""
    keys = [f"eval/k{i}" for i in range(18)] + ["eval/return_mean", "schedule/alpha"]
    factory = session_factory(db_url)
    for first in range(0, steps, 500):
        batch = [(s, k, float(s)) for s in range(first, first + 500) for k in keys]
        with factory() as session, session.begin():
            metrics.write_points(session, run_id, batch)


async def client_loop(
    url: str, token: str, run_id: int, n: int, out: dict[str, list[float]]
) -> None:
    headers = {"Authorization": f"Bearer {token}"}
    config = {"algo": "bc", "env_id": "Pendulum-v1", "dataset": "pendulum"}
    async with httpx.AsyncClient(
        base_url=f"{url}/api/v1", headers=headers, timeout=120
    ) as c:
        for _ in range(n):
            for name, call in (
                ("create run", lambda: c.post("/runs", json={"config": config})),
                (
                    "read metrics (2 x 20k points -> 500)",
                    lambda: c.get(
                        f"/runs/{run_id}/metrics",
                        params={
                            "keys": ["eval/return_mean", "schedule/alpha"],
                            "max_points": 500,
                        },
                    ),
                ),
                (
                    "poll metrics since (all keys, last 10 steps)",
                    lambda: c.get(f"/runs/{run_id}/metrics", params={"since": 19_990}),
                ),
            ):
                start = time.perf_counter()
                r = await call()
                out.setdefault(name, []).append(time.perf_counter() - start)
                assert r.status_code in (200, 202), r.text


def measure(kind: str, clients: int, requests: int) -> dict[str, list[float]]:
    with tempfile.TemporaryDirectory() as tmp, database(kind) as db_url:
        broker = "" if kind == "sqlite" else REDIS
        port = free_port()
        env = service_env(Path(tmp), db_url, broker, PCAIL_PORT=str(port))
        setup(env)
        url = f"http://127.0.0.1:{port}"
        with process(
            [sys.executable, "-m", "pcail_service", "api"], env, Path(tmp) / "api.log"
        ):
            token = login(url)
            headers = {"Authorization": f"Bearer {token}"}
            httpx.post(
                f"{url}/api/v1/datasets",
                json={"name": "pendulum", "path": str(PENDULUM)},
                headers=headers,
            ).raise_for_status()
            run = httpx.post(
                f"{url}/api/v1/runs",
                json={
                    "config": {
                        "algo": "bc",
                        "env_id": "Pendulum-v1",
                        "dataset": "pendulum",
                    }
                },
                headers=headers,
            ).json()
            preload(db_url, run["id"], 20_000)
            out: dict[str, list[float]] = {}

            async def all_clients() -> None:
                await asyncio.gather(
                    *(
                        client_loop(url, token, run["id"], requests, out)
                        for _ in range(clients)
                    )
                )

            start = time.perf_counter()
            asyncio.run(all_clients())
            out["_wall"] = [time.perf_counter() - start]
        return out


def pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))] * 1000


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=50)
    parser.add_argument("--requests", type=int, default=10)
    args = parser.parse_args()
    lines = [
        "# API latency under load (benchmarks/service_load.py)",
        "",
        f"{args.clients} concurrent clients x {args.requests} rounds on loopback, one "
        "uvicorn process; each round: create a run, read two downsampled series, "
        "poll with since.",
        "",
        f"Machine load average when run: {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} cores (shared).",
        "",
        "| stack | request | n | p50 (ms) | p99 (ms) | mean (ms) |",
        "|---|---|---|---|---|---|",
    ]
    stacks = (("sqlite", "SQLite + filesystem"), ("postgresql", "PostgreSQL + Redis"))
    for kind, label in stacks:
        for clients, rounds in ((1, 30), (args.clients, args.requests)):
            out = measure(kind, clients, rounds)
            wall = out.pop("_wall")[0]
            where = f"{label}, {clients} client{'s' if clients > 1 else ''}"
            for name, values in out.items():
                mean = statistics.mean(values) * 1000
                lines.append(
                    f"| {where} | {name} | {len(values)} | {pct(values, 0.5):.0f} "
                    f"| {pct(values, 0.99):.0f} | {mean:.0f} |"
                )
            total = sum(len(v) for v in out.values())
            lines.append(
                f"| {where} | all: {total / wall:.0f} requests/s | {total} | | | |"
            )
            print("\n".join(lines[-4:]), flush=True)
    path = ROOT / "benchmarks/results/service_load.md"
    path.write_text("\n".join(lines) + "\n")
    print(path.read_text())


if __name__ == "__main__":
    main()
