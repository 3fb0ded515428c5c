"""Metric ingestion into SQLite and PostgreSQL: points per second, size, reads.

Writes one run's million points (40 keys x 25,000 steps) the way a worker
does, one transaction per iteration (40 points) and, separately, in batches
of 1,000 points; then times a full-resolution read of one 25,000-point
series and its downsampled read (2,000 points). Writes
``benchmarks/results/service_ingest.md``.

    .venv/bin/python benchmarks/service_ingest.py [--steps 25000]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from service_common import ROOT, database
from sqlalchemy import text

from pcail_service import metrics, migrate
from pcail_service.db import session_factory
from pcail_service.models import Run

KEYS = [f"group{g}/metric{k}" for g in range(8) for k in range(5)]


def measure(kind: str, steps: int, per_tx_steps: int) -> dict[str, float]:
    """Ingestion rate and read times on a fresh database of ``kind``."""
    with database(kind) as url:
        migrate.upgrade(url)
        factory = session_factory(url)
        with factory() as session:
            run = Run(algo="pcail", env_id="Pendulum-v1", config={})
            session.add(run)
            session.commit()
            run_id = run.id
        start = time.perf_counter()
        for first in range(0, steps, per_tx_steps):
            batch = [
                (s, k, s * 0.001 + i)
                for s in range(first, min(first + per_tx_steps, steps))
                for i, k in enumerate(KEYS)
            ]
            with factory() as session, session.begin():
                metrics.write_points(session, run_id, batch)
        elapsed = time.perf_counter() - start
        with factory() as session:
            t0 = time.perf_counter()
            full = metrics.read_series(session, run_id, KEYS[:1], None, 10**7)[0]
            t1 = time.perf_counter()
            small = metrics.read_series(session, run_id, KEYS[:1], None, 2000)[0]
            t2 = time.perf_counter()
            size = _size(session, kind, url)
        assert len(full.steps) == steps and len(small.steps) <= 2000
        return {
            "points_per_s": steps * len(KEYS) / elapsed,
            "read_full_ms": (t1 - t0) * 1000,
            "read_down_ms": (t2 - t1) * 1000,
            "mb": size / 2**20,
        }


def _size(session, kind: str, url: str) -> float:
    if kind == "postgresql":
        return session.scalar(text("SELECT pg_total_relation_size('metrics')"))
    session.execute(text("PRAGMA wal_checkpoint(TRUNCATE)"))
    return Path(url.removeprefix("sqlite:///")).stat().st_size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=25_000)
    args = parser.parse_args()
    rows = []
    load = os.getloadavg()[0]
    for kind in ("sqlite", "postgresql"):
        for per_tx in (1, 25):
            r = measure(kind, args.steps if per_tx > 1 else args.steps // 5, per_tx)
            rows.append((kind, per_tx * len(KEYS), r))
            print(
                kind,
                per_tx * len(KEYS),
                {k: round(v, 1) for k, v in r.items()},
                flush=True,
            )
    lines = [
        "# Metric ingestion (benchmarks/service_ingest.py)",
        "",
        f"{len(KEYS)} keys; one run; {args.steps} steps for 1,000-point transactions "
        f"({args.steps * len(KEYS):,} points), a fifth of that for per-iteration ones.",
        f"Machine load average at the start: {load:.1f} "
        f"on {os.cpu_count()} shared cores.",
        "",
        "| database | points per transaction | points/s | read 1 series, full (ms) "
        "| read downsampled to 2,000 (ms) | database size (MB) |",
        "|---|---|---|---|---|---|",
    ]
    for kind, per, r in rows:
        lines.append(
            f"| {kind} | {per} | {r['points_per_s']:,.0f} | {r['read_full_ms']:.0f} "
            f"| {r['read_down_ms']:.0f} | {r['mb']:.1f} |"
        )
    out = ROOT / "benchmarks/results/service_ingest.md"
    out.write_text("\n".join(lines) + "\n")
    print(out.read_text())


if __name__ == "__main__":
    main()
