"""Load beside the dashboard users: reporting runs, open event streams, a worker.

``reporters``: each of the running runs writes, from a thread of its own,
one iteration of the lab's keys every ``period`` seconds in the transaction
a worker's reporter writes (``pcail_workers/reporter.py``: the iteration's points
through :func:`pcail_service.metrics.write_points` and the run's progress
together) and a heartbeat every 5 s; no training happens. ``streams``:
``count`` event streams (``/runs/{id}/events``) opened round-robin over
the tokens and kept open, reading every event. Both write what they did
as JSON to ``--out`` and keep a ``workers`` row fresh, so ``/health``
reports a live worker.

    python -m pcail_service.loadtest.background reporters --db URL --runs 1 2 ...
    python -m pcail_service.loadtest.background streams --api URL --run 1 --tokens T ...
"""

from __future__ import annotations

import argparse
import asyncio
import json
import random
import threading
import time
from pathlib import Path

import httpx
from sqlalchemy import update

from pcail_service import metrics
from pcail_service.db import session_factory
from pcail_service.loadtest.lab import SERIES_KEYS
from pcail_service.models import Run, Worker, utcnow


def beat_worker(db: str, stop: threading.Event, hostname: str = "bench@lab") -> None:
    """Keep a ``workers`` row's heartbeat fresh until ``stop`` (every 2 s)."""
    factory = session_factory(db)
    while not stop.is_set():
        with factory() as session, session.begin():
            row = session.get(Worker, hostname) or Worker(hostname=hostname)
            row.heartbeat_at = utcnow()
            session.add(row)
        stop.wait(2.0)


def report(db: str, run_ids: list[int], period: float, seconds: float) -> dict:
    """Every run reports an iteration per ``period`` s for ``seconds``."""
    factory = session_factory(db)
    stop = threading.Event()
    counts = dict.fromkeys(run_ids, 0)
    latencies: list[float] = []

    def one(run_id: int) -> None:
        rng = random.Random(run_id)
        step = 10_000_000 + 2048
        next_at = time.monotonic() + rng.uniform(0, period)
        beat_at = 0.0
        while not stop.is_set():
            stop.wait(max(0.0, next_at - time.monotonic()))
            next_at += period
            start = time.perf_counter()
            values = {"progress_done": step, "progress_total": 20_000_000}
            if time.monotonic() > beat_at:
                values["heartbeat_at"] = utcnow()
                beat_at = time.monotonic() + 5.0
            with factory() as session, session.begin():
                points = [(step, k, rng.gauss(0, 1)) for k in SERIES_KEYS]
                metrics.write_points(session, run_id, points)
                session.execute(update(Run).where(Run.id == run_id).values(**values))
            latencies.append(time.perf_counter() - start)
            counts[run_id] += 1
            step += 2048

    threads = [threading.Thread(target=one, args=(r,)) for r in run_ids]
    for t in threads:
        t.start()
    time.sleep(seconds)
    stop.set()
    for t in threads:
        t.join()
    iterations = sum(counts.values())
    latencies.sort()
    return {
        "runs": len(run_ids),
        "iterations": iterations,
        "points": iterations * len(SERIES_KEYS),
        "seconds": seconds,
        "write_p99_ms": 1000 * latencies[int(0.99 * (len(latencies) - 1))]
        if latencies
        else None,
    }


async def _streams(
    api: str, run_id: int, tokens: list[str], count: int, seconds: float
):
    opened: list[int] = []
    events = [0]
    refused: list[str] = []

    async def one(client: httpx.AsyncClient, token: str) -> None:
        url = f"{api}/api/v1/runs/{run_id}/events"
        headers = {"Authorization": f"Bearer {token}"}
        async with client.stream("GET", url, headers=headers) as r:
            if r.status_code != 200:
                body = await r.aread()
                refused.append(f"{r.status_code}: {body.decode()[:200]}")
                return
            opened.append(1)
            async for line in r.aiter_lines():
                if line.startswith("event:"):
                    events[0] += 1

    limits = httpx.Limits(max_connections=count + 10)
    async with httpx.AsyncClient(timeout=None, limits=limits) as client:
        tasks = [
            asyncio.create_task(one(client, tokens[i % len(tokens)]))
            for i in range(count)
        ]
        done, pending = await asyncio.wait(tasks, timeout=seconds)
        for t in pending:
            t.cancel()
        await asyncio.gather(*pending, return_exceptions=True)
        errors = [repr(t.exception()) for t in done if t.exception() is not None]
    return {
        "asked": count,
        "open": len(opened) - len(errors),
        "events": events[0],
        "refused": refused[:3],
        "refused_count": len(refused),
        "errors": errors[:3],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="what", required=True)
    rep = sub.add_parser("reporters")
    rep.add_argument("--db", required=True)
    rep.add_argument("--runs", type=int, nargs="+", required=True)
    rep.add_argument("--period", type=float, default=1.0)
    stream = sub.add_parser("streams")
    stream.add_argument("--api", required=True)
    stream.add_argument("--db", required=True)
    stream.add_argument("--run", type=int, required=True)
    stream.add_argument("--tokens", nargs="+", required=True)
    stream.add_argument("--count", type=int, default=100)
    for p in (rep, stream):
        p.add_argument("--seconds", type=float, required=True)
        p.add_argument("--out", required=True)
    args = parser.parse_args()
    stop = threading.Event()
    beat = threading.Thread(target=beat_worker, args=(args.db, stop), daemon=True)
    beat.start()
    if args.what == "reporters":
        result = report(args.db, args.runs, args.period, args.seconds)
    else:
        result = asyncio.run(
            _streams(args.api, args.run, args.tokens, args.count, args.seconds)
        )
    stop.set()
    Path(args.out).write_text(json.dumps(result))


if __name__ == "__main__":
    main()
