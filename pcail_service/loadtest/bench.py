"""``pcail bench service``: the run service under a lab's load (SQLite, PostgreSQL).

For each database it makes a throwaway one (a SQLite file; a new PostgreSQL
database, dropped afterwards), applies the migrations, fills the lab
(:mod:`pcail_service.loadtest.lab`), starts the API (``python -m pcail_service api``,
``PCAIL_API_WORKERS`` processes) on 127.0.0.1 and runs locust headless once
per scenario, each bounded by ``--seconds`` and by ``--max-tasks`` tasks per
user. Clients start ``--spawn-rate`` a second (default 10) and the counts
start once all have started (locust's ``--reset-stats``): the figures are the
steady state, not 50 first requests sent in the same instant to cold
processes. Scenarios: each page alone (``health``, ``static``, ``runs``,
``run_page`` as the dashboard loads it, the same run's endpoints one by one,
``compare``), then the run list and a run's page while 20 runs
report metrics, and while 100 event streams are open on one run. During
each, the API's processes are sampled for CPU (their CPU seconds over the
wall time, 100 % = one core) and resident memory (the peak of their sum).
It also times metric ingestion (points/s of :func:`pcail_service.metrics.
write_points` in worker-sized and large batches). Results go to
``<out>/<label>.json``; ``report.md`` is rewritten from every JSON there
(``before`` and ``after`` side by side).

    pcail bench service [--label after] [--databases sqlite postgresql]
        [--users 50] [--seconds 20] [--target http://127.0.0.1:8000 --tokens T ...]

``--target`` measures a running service instead (no lab is made: its runs
are used; tokens of its users are needed).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urlparse

import httpx

from pcail_service.loadtest import lab, report
from pcail_service.loadtest.background import beat_worker

HERE = Path(__file__).resolve().parent
PG_ADMIN = os.environ.get(
    "PCAIL_TEST_PG_URL", "postgresql://postgres@127.0.0.1:5432/postgres"
)
REDIS = os.environ.get("PCAIL_BENCH_REDIS_URL", "redis://127.0.0.1:6379/13")
SCENARIOS = (
    ("health", "health", None),
    ("static", "static", None),
    ("runs", "runs", None),
    ("run_page", "run_page", None),
    ("run_page, each endpoint in turn", "run_page_each", None),
    ("compare", "compare", None),
    ("runs + 20 reporting", "runs", "reporters"),
    ("run_page + 20 reporting", "run_page", "reporters"),
    ("runs + 100 streams", "runs", "streams"),
    ("run_page + 100 streams", "run_page", "streams"),
)
"""(name, locust scenario, what runs beside it)."""


@contextlib.contextmanager
def database(kind: str, tmp: Path) -> Iterator[str]:
    """A fresh SQLite file or PostgreSQL database URL, dropped afterwards."""
    if kind == "sqlite":
        yield f"sqlite:///{tmp}/bench.sqlite"
        return
    import psycopg

    name = f"pcail_bench_{uuid.uuid4().hex[:8]}"
    with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    base = PG_ADMIN.rsplit("/", 1)[0].replace("postgresql://", "postgresql+psycopg://")
    try:
        yield f"{base}/{name}"
    finally:
        from pcail_service.db import get_engine

        get_engine(f"{base}/{name}").dispose()
        with psycopg.connect(PG_ADMIN, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


def free_port() -> int:
    """A free TCP port on loopback."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _service_env(tmp: Path, db: str, broker: str, port: int, workers: int) -> dict:
    return {
        **os.environ,
        "PCAIL_DATA_DIR": str(tmp / "data"),
        "PCAIL_DATABASE_URL": db,
        "PCAIL_BROKER_URL": broker,
        "PCAIL_ADMIN_PASSWORD": lab.PASSWORD,
        "PCAIL_TASK_QUEUE": f"bench-{uuid.uuid4().hex[:8]}",
        "PCAIL_HOST": "127.0.0.1",
        "PCAIL_PORT": str(port),
        "PCAIL_HEARTBEAT_TIMEOUT_S": "3600",  # lab runs stay running
        "PCAIL_SSE_STREAMS_PER_USER": "10",  # 100 streams over the 10 users
        "PCAIL_API_WORKERS": str(workers),
        "OMP_NUM_THREADS": "1",
    }


@contextlib.contextmanager
def _process(args: list[str], env: dict, log: Path) -> Iterator[subprocess.Popen]:
    proc = subprocess.Popen(
        args,
        env=env,
        stdout=log.open("wb"),
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        yield proc
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, 15)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, 9)
            proc.wait()


def _login(url: str, email: str, timeout: float = 90.0) -> str:
    deadline = time.monotonic() + timeout
    while True:
        try:
            r = httpx.post(
                f"{url}/api/v1/auth/login",
                data={"username": email, "password": lab.PASSWORD},
                timeout=30,
            )
            if r.status_code == 200:
                return r.json()["access_token"]
            if r.status_code != 429:
                r.raise_for_status()
        except httpx.TransportError:
            pass
        if time.monotonic() > deadline:
            raise TimeoutError(f"no login for {email} at {url}")
        time.sleep(0.5)


class ServerSampler:
    """CPU seconds and peak resident memory of a process and its children."""

    def __init__(self, pid: int | None) -> None:
        import psutil

        self.root = psutil.Process(pid) if pid else None
        self.peak = 0
        self._stop = threading.Event()
        self._cpu: dict[int, float] = {}
        self._thread = threading.Thread(target=self._sample, daemon=True)

    def _procs(self) -> list:
        if self.root is None:
            return []
        return [self.root, *self.root.children(recursive=True)]

    def _sample(self) -> None:
        import psutil

        while not self._stop.wait(0.25):
            rss = 0
            for p in self._procs():
                with contextlib.suppress(psutil.Error):
                    t = p.cpu_times()
                    self._cpu[p.pid] = t.user + t.system
                    rss += p.memory_info().rss
            self.peak = max(self.peak, rss)

    def __enter__(self) -> ServerSampler:
        import psutil

        self._start = time.monotonic()
        for p in self._procs():
            with contextlib.suppress(psutil.Error):
                t = p.cpu_times()
                self._cpu[p.pid] = t.user + t.system
        self._base = dict(self._cpu)
        self.processes = len(self._cpu)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        self.wall = time.monotonic() - self._start
        used = sum(v - self._base.get(pid, 0.0) for pid, v in self._cpu.items())
        self.cpu_percent = 100 * used / self.wall if self.root else None
        self.peak_mb = self.peak / 2**20 if self.root else None


def _locust(
    url: str, scenario: str, tokens: list[str], runs: list[int], args, tmp: Path
) -> dict[str, dict]:
    prefix = tmp / f"locust-{uuid.uuid4().hex[:6]}"
    env = {
        **os.environ,
        "PCAIL_LOAD_SCENARIO": scenario,
        "PCAIL_LOAD_TOKENS": json.dumps(tokens),
        "PCAIL_LOAD_RUNS": json.dumps(runs),
        "PCAIL_LOAD_MAX_TASKS": str(args.max_tasks),
        "PCAIL_LOAD_WAIT_S": str(args.wait),
    }
    done = subprocess.run(
        [
            shutil.which("locust", path=str(Path(sys.executable).parent)) or "locust",
            "-f",
            str(HERE / "locustfile.py"),
            "--headless",
            "-u",
            str(args.users),
            "-r",
            str(args.spawn_rate),
            "--reset-stats",
            "-t",
            f"{args.seconds}s",
            "--host",
            url,
            "--csv",
            str(prefix),
            "--only-summary",
            "--stop-timeout",
            "10",
            "--loglevel",
            "ERROR",
        ],
        env=env,
        check=False,
        capture_output=True,
        text=True,
    )
    rows = {}
    with open(f"{prefix}_stats.csv") as f:
        for row in csv.DictReader(f):
            if row["Name"] == "Aggregated" or row["Request Count"] == "0":
                continue  # locust gives no percentiles ("N/A") for no requests
            rows[row["Name"]] = {
                "requests": int(row["Request Count"]),
                "failures": int(row["Failure Count"]),
                "rps": float(row["Requests/s"]),
                "p50": float(row["50%"]),
                "p95": float(row["95%"]),
                "p99": float(row["99%"]),
            }
    with open(f"{prefix}_failures.csv") as f:
        failures = [
            f"{r['Occurrences']} x {r['Error'][:200]}" for r in csv.DictReader(f)
        ]
    if failures:
        rows["_failures"] = failures[:3]
    if not rows:
        rows["_failures"] = [f"locust recorded nothing: {done.stderr[-400:]}"]
    return rows


def _beside(kind: str | None, db: str, url: str, lab_: dict, tokens, seconds, tmp):
    if kind is None:
        return contextlib.nullcontext(None)
    out = tmp / f"{kind}-{uuid.uuid4().hex[:6]}.json"
    module = [sys.executable, "-m", "pcail_service.loadtest.background", kind]
    if kind == "reporters":
        module += ["--db", db, "--runs", *map(str, lab_["running_ids"])]
    else:
        module += ["--api", url, "--db", db, "--run", str(lab_["running_ids"][0])]
        module += ["--count", str(len(tokens) * 10 + 10), "--tokens", *tokens]
    module += ["--seconds", str(seconds + 8), "--out", str(out)]
    return _Background(module, out)


class _Background:
    def __init__(self, command: list[str], out: Path) -> None:
        self.command, self.out = command, out

    def __enter__(self) -> _Background:
        self.proc = subprocess.Popen(self.command, start_new_session=True)
        time.sleep(3)  # streams open, reporters start
        return self

    def __exit__(self, *exc: object) -> None:
        self.proc.wait(timeout=120)
        self.result = json.loads(self.out.read_text()) if self.out.exists() else {}


INGEST_PASSES = 5
"""Passes per batch size: one pass of 52,000 points lasts about a second,
which a checkpoint or an autovacuum of the lab's tables can halve."""


def _ingest(db: str, run_id: int) -> list[dict]:
    """Points/s of write_points into ``run_id``: 40 keys a step, one writer,
    the keys linked to the run with the first batch, as the worker's
    reporter does; the median of :data:`INGEST_PASSES` passes, each pass's
    rate kept."""
    from pcail_service import metrics
    from pcail_service.db import session_factory

    factory = session_factory(db)
    keys = [f"ingest/k{i}" for i in range(40)]
    out = []
    step0 = 50_000_000
    for batch_points, total in ((520, 52_000), (10_000, 200_000)):
        steps = batch_points // len(keys)
        rates = []
        for _ in range(INGEST_PASSES):
            start = time.perf_counter()
            for first in range(step0, step0 + total // len(keys), steps):
                batch = [
                    (s, k, s * 0.5 + i)
                    for s in range(first, first + steps)
                    for i, k in enumerate(keys)
                ]
                with factory() as session, session.begin():
                    metrics.write_points(session, run_id, batch, link=first == step0)
            rates.append(total / (time.perf_counter() - start))
            step0 += total
        out.append(
            {
                "batch": steps * len(keys),
                "points": total,
                "points_per_s": statistics.median(rates),
                "passes": rates,
                "links": "first batch",
            }
        )
    return out


def measure_database(kind: str, args) -> dict:
    """The whole measurement on one database kind."""
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        with database(kind, tmp) as db:
            port = free_port()
            url = f"http://127.0.0.1:{port}"
            env = _service_env(
                tmp, db, REDIS if kind == "postgresql" else "", port, args.workers
            )
            t0 = time.monotonic()
            subprocess.run(
                [sys.executable, "-m", "pcail_service", "setup"],
                env=env,
                check=True,
                capture_output=True,
            )
            made = lab.fill(
                db,
                tmp / "data" / "artifacts",
                runs=args.lab_runs,
                series_runs=args.lab_series_runs,
            )
            fill_s = time.monotonic() - t0
            lab_ = made.__dict__
            result = {"database": kind, "fill_s": fill_s, "scenarios": {}}
            stop = threading.Event()
            threading.Thread(
                target=beat_worker, args=(db, stop, "bench-idle@lab"), daemon=True
            ).start()
            with _process(
                [sys.executable, "-m", "pcail_service", "api"], env, tmp / "api.log"
            ) as proc:
                tokens = [_login(url, e) for e in made.emails]
                runs = made.series_run_ids
                for name, scenario, beside in SCENARIOS:
                    if args.only and name not in args.only:
                        continue
                    load = os.getloadavg()
                    background = _beside(
                        beside, db, url, lab_, tokens, args.seconds, tmp
                    )
                    with background as bg, ServerSampler(proc.pid) as server:
                        rows = _locust(url, scenario, tokens, runs, args, tmp)
                    result["scenarios"][name] = {
                        "rows": rows,
                        "load": load[0],
                        "cpu_percent": server.cpu_percent,
                        "peak_mb": server.peak_mb,
                        "processes": server.processes,
                        "beside": getattr(bg, "result", None),
                    }
                    print(kind, name, json.dumps(result["scenarios"][name]), flush=True)
                result["ingest"] = _ingest(db, made.run_ids[-1])
                print(kind, "ingest", result["ingest"], flush=True)
                result["api_log_tail"] = (tmp / "api.log").read_text()[-2000:]
            stop.set()
            return result


def measure_target(args) -> dict:
    """Scenarios without a lab or background load, against a running service."""
    host = urlparse(args.target).hostname
    if host not in ("127.0.0.1", "localhost", "::1"):
        raise SystemExit("--target: only a service on this machine (127.0.0.1)")
    runs = [
        r["id"]
        for r in httpx.get(
            f"{args.target}/api/v1/runs",
            params={"limit": 200},
            headers={"Authorization": f"Bearer {args.tokens[0]}"},
        ).json()["data"]
    ]
    result = {"database": "target", "scenarios": {}}
    with tempfile.TemporaryDirectory() as tmp_name:
        for name, scenario, beside in SCENARIOS:
            if beside is not None or (args.only and name not in args.only):
                continue
            rows = _locust(
                args.target, scenario, args.tokens, runs, args, Path(tmp_name)
            )
            result["scenarios"][name] = {"rows": rows, "load": os.getloadavg()[0]}
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="pcail bench service", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--label", default="after", help="name of this measurement")
    parser.add_argument(
        "--databases",
        nargs="+",
        default=["sqlite", "postgresql"],
        choices=["sqlite", "postgresql"],
    )
    parser.add_argument("--users", type=int, default=50, help="concurrent clients")
    parser.add_argument("--seconds", type=int, default=20, help="per scenario")
    parser.add_argument("--max-tasks", type=int, default=60, help="per client")
    parser.add_argument(
        "--spawn-rate",
        type=float,
        default=10.0,
        help="clients started a second; counting starts once all have",
    )
    parser.add_argument(
        "--wait", type=float, default=1.0, help="mean pause between a client's tasks"
    )
    parser.add_argument(
        "--workers", type=int, default=0, help="API processes (0: the setting)"
    )
    parser.add_argument("--lab-runs", type=int, default=1000)
    parser.add_argument("--lab-series-runs", type=int, default=200)
    parser.add_argument("--only", nargs="*", default=(), help="only these scenarios")
    parser.add_argument("--target", help="a running service on 127.0.0.1")
    parser.add_argument("--tokens", nargs="*", default=(), help="with --target")
    parser.add_argument("--out", default="docs/results/service")
    args = parser.parse_args(argv)
    if args.workers == 0:
        args.workers = int(os.environ.get("PCAIL_API_WORKERS", os.cpu_count() or 1))
    random.seed(0)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = {
        "label": args.label,
        "when": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "users": args.users,
        "seconds": args.seconds,
        "max_tasks": args.max_tasks,
        "wait_s": args.wait,
        "spawn_rate": args.spawn_rate,
        "workers": args.workers,
        "cpus": os.cpu_count(),
        "load_start": os.getloadavg()[0],
        "results": [],
    }
    if args.target:
        started["results"].append(measure_target(args))
    else:
        for kind in args.databases:
            started["results"].append(measure_database(kind, args))
    started["load_end"] = os.getloadavg()[0]
    (out / f"{args.label}.json").write_text(json.dumps(started, indent=1))
    report.write(out)
    print((out / "report.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
