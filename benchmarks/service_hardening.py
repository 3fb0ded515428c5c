"""The run service under attack and under read load, on loopback (issue 16's figures).

Starts the API alone (``python -m pcail_service api``, one uvicorn process) from a
source tree (this one, or ``--tree`` for the code before a change) and
measures, each bounded in count and time:

- login flood: 30 loops of wrong logins for 15 s while one client reads
  ``/auth/me`` every 0.2 s (its p50/p99), the answers' status codes and the
  API's resident memory (now and peak);
- how long refusing a known and an unknown email takes (4 tries each);
- a chunked 300 MiB body to ``POST /runs`` without a token: status, memory;
- a 438 KB ``.npz`` whose ``junk`` array expands to 800 MB: status, memory;
- 50 clients x 10 ``GET /runs`` (100 runs stored) on SQLite and on
  PostgreSQL: p50/p99.

Writes ``benchmarks/results/service_hardening[-<label>].md``.

    .venv/bin/python benchmarks/service_hardening.py [--tree DIR --label before]
"""

from __future__ import annotations

import argparse
import asyncio
import io
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np
from service_common import REDIS, ROOT, database, free_port, login, process
from service_common import service_env as _service_env

FLOOD_LOOPS = 30
FLOOD_S = 15.0
EMAILS = ("admin@localhost", "nobody@localhost")
"""The flood tries a real account and an unknown one."""


def _rss_mib(pid: int) -> tuple[float, float]:
    """Resident and peak resident memory of a process (MiB)."""
    values = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, rest = line.partition(":")
        if key in ("VmRSS", "VmHWM"):
            values[key] = int(rest.split()[0]) / 1024
    return values["VmRSS"], values["VmHWM"]


def _pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))] * 1000


def _env(tree: Path, tmp: Path, db_url: str, broker: str, port: int) -> dict:
    env = _service_env(tmp, db_url, broker, PCAIL_PORT=str(port))
    env["PYTHONPATH"] = str(tree)
    env["PCAIL_REAPER_INTERVAL_S"] = "0"
    return env


def _setup(env: dict, tree: Path) -> None:
    import subprocess

    subprocess.run(
        [sys.executable, "-m", "pcail_service", "setup"],
        env=env,
        cwd=tree,
        check=True,
        capture_output=True,
    )


async def _flood(url: str, token: str) -> dict:
    codes: dict[int, int] = {}
    probes: list[float] = []
    stop = time.monotonic() + FLOOD_S

    async def attacker(c: httpx.AsyncClient, i: int) -> None:
        while time.monotonic() < stop:
            r = await c.post(
                "/auth/login",
                data={"username": EMAILS[i % 2], "password": "wrong"},
            )
            codes[r.status_code] = codes.get(r.status_code, 0) + 1

    async def prober(c: httpx.AsyncClient) -> None:
        headers = {"Authorization": f"Bearer {token}"}
        while time.monotonic() < stop:
            start = time.perf_counter()
            r = await c.get("/auth/me", headers=headers)
            probes.append(time.perf_counter() - start)
            assert r.status_code == 200, r.text
            await asyncio.sleep(0.2)

    async with httpx.AsyncClient(base_url=f"{url}/api/v1", timeout=120) as c:
        await asyncio.gather(prober(c), *(attacker(c, i) for i in range(FLOOD_LOOPS)))
    return {"codes": codes, "probes": probes}


def _refusal_times(url: str) -> dict[str, float]:
    out = {}
    for label, email in (("known", "admin@localhost"), ("unknown", "nobody@x.org")):
        times = []
        for _ in range(4):
            start = time.perf_counter()
            httpx.post(
                f"{url}/api/v1/auth/login",
                data={"username": email, "password": "wrong-password"},
                timeout=60,
            )
            times.append(time.perf_counter() - start)
        out[label] = statistics.median(times) * 1000
    return out


def _chunked_anonymous(url: str) -> int:
    def body():
        yield b'{"config": {"algo": "'
        for _ in range(300):
            yield b"x" * 2**20
        yield b'"}}'

    try:
        r = httpx.post(
            f"{url}/api/v1/runs",
            content=body(),
            headers={"Content-Type": "application/json"},
            timeout=120,
        )
        return r.status_code
    except httpx.HTTPError:  # the server closed the connection after answering
        return -1


def _bomb(url: str, token: str) -> tuple[int, str]:
    meta = {"format_version": 1, "env_id": "Pendulum-v1", "structured": True}
    out = io.BytesIO()
    np.savez_compressed(
        out,
        meta=np.array(json.dumps(meta)),
        obs=np.zeros((10, 3), np.float32),
        acts=np.zeros((10, 1), np.float32),
        episode_starts=np.zeros(1, np.int64),
        junk=np.zeros(10**8),
    )
    r = httpx.post(
        f"{url}/api/v1/datasets/upload",
        files={"file": ("bomb.npz", out.getvalue())},
        data={"name": "bomb"},
        headers={"Authorization": f"Bearer {token}"},
        timeout=300,
    )
    return r.status_code, f"{len(out.getvalue()) / 1000:.0f} KB"


async def _read_load(url: str, token: str, clients: int, rounds: int) -> list[float]:
    times: list[float] = []
    headers = {"Authorization": f"Bearer {token}"}

    async def one(c: httpx.AsyncClient) -> None:
        for _ in range(rounds):
            start = time.perf_counter()
            r = await c.get("/runs")
            times.append(time.perf_counter() - start)
            assert r.status_code == 200, r.text

    async with httpx.AsyncClient(
        base_url=f"{url}/api/v1", headers=headers, timeout=120
    ) as c:
        await asyncio.gather(*(one(c) for _ in range(clients)))
    return times


def _store_runs(url: str, token: str, n: int) -> None:
    headers = {"Authorization": f"Bearer {token}"}
    config = {
        "algo": "bc",
        "env_id": "Pendulum-v1",
        "dataset": "bundled/pendulum_mixture",
    }
    with httpx.Client(base_url=f"{url}/api/v1", headers=headers, timeout=60) as c:
        for i in range(n):
            r = c.post("/runs", json={"config": config, "name": f"load {i}"})
            assert r.status_code == 202, r.text


def attacks(tree: Path) -> list[str]:
    """The unauthenticated-exhaustion figures on SQLite."""
    lines = []
    with tempfile.TemporaryDirectory() as tmp, database("sqlite") as db_url:
        port = free_port()
        env = _env(tree, Path(tmp), db_url, "", port)
        _setup(env, tree)
        url = f"http://127.0.0.1:{port}"
        with process(
            [sys.executable, "-m", "pcail_service", "api"], env, Path(tmp) / "api.log"
        ) as api:
            token = login(url)
            quiet = []
            for _ in range(20):
                start = time.perf_counter()
                httpx.get(
                    f"{url}/api/v1/auth/me",
                    headers={"Authorization": f"Bearer {token}"},
                )
                quiet.append(time.perf_counter() - start)
            refusals = _refusal_times(url)
            rss0, _ = _rss_mib(api.pid)
            flood = asyncio.run(_flood(url, token))
            rss1, peak1 = _rss_mib(api.pid)
            lines += [
                f"| `/auth/me` quiet, p50 / p99 | {_pct(quiet, 0.5):.0f} / "
                f"{_pct(quiet, 0.99):.0f} ms |",
                f"| refusing a known / an unknown email (median of 4) | "
                f"{refusals['known']:.0f} / {refusals['unknown']:.0f} ms |",
                f"| `/auth/me` during a {FLOOD_LOOPS}-loop login flood, p50 / p99 | "
                f"{_pct(flood['probes'], 0.5):.0f} / {_pct(flood['probes'], 0.99):.0f}"
                f" ms ({len(flood['probes'])} probes) |",
                f"| login flood answers ({FLOOD_S:.0f} s) | "
                + ", ".join(f"{k}: {v}" for k, v in sorted(flood["codes"].items()))
                + " |",
                f"| API memory before / after / peak, login flood | {rss0:.0f} / "
                f"{rss1:.0f} / {peak1:.0f} MiB |",
            ]
            rss0, _ = _rss_mib(api.pid)
            code = _chunked_anonymous(url)
            rss1, peak = _rss_mib(api.pid)
            lines.append(
                f"| chunked 300 MiB `POST /runs`, no token | {code}; memory {rss0:.0f}"
                f" -> {rss1:.0f} MiB (peak {peak:.0f}) |"
            )
            rss0, _ = _rss_mib(api.pid)
            code, size = _bomb(url, token)  # the token from before the flood
            rss1, peak = _rss_mib(api.pid)
            lines.append(
                f"| {size} `.npz` with a 10^8-zero `junk` array | {code}; memory "
                f"{rss0:.0f} -> {rss1:.0f} MiB (peak {peak:.0f}) |"
            )
    return lines


def read_load(tree: Path, kind: str, clients: int, rounds: int) -> str:
    """p50/p99 of ``GET /runs`` under ``clients`` concurrent readers."""
    with tempfile.TemporaryDirectory() as tmp, database(kind) as db_url:
        port = free_port()
        broker = "" if kind == "sqlite" else REDIS
        env = _env(tree, Path(tmp), db_url, broker, port)
        _setup(env, tree)
        url = f"http://127.0.0.1:{port}"
        with process(
            [sys.executable, "-m", "pcail_service", "api"], env, Path(tmp) / "api.log"
        ):
            token = login(url)
            _store_runs(url, token, 100)
            times = asyncio.run(_read_load(url, token, clients, rounds))
    return (
        f"| `GET /runs`, {clients} clients x {rounds}, {kind} | "
        f"{_pct(times, 0.5):.0f} / {_pct(times, 0.99):.0f} ms |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", type=Path, default=ROOT, help="source tree to run")
    parser.add_argument("--label", default="", help="results file suffix")
    parser.add_argument("--clients", type=int, default=50)
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument(
        "--load-only", action="store_true", help="only the GET /runs read load"
    )
    args = parser.parse_args()
    tree = args.tree.resolve()
    os.chdir(tree)  # ``python -m pcail_service`` imports the tree it starts in
    lines = [
        "# The run service under attack and read load "
        f"(benchmarks/service_hardening.py {args.label})",
        "",
        f"Tree: `{tree.name}`. Load average when started: {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} shared cores. Loopback only, one uvicorn process.",
        "",
        "| measurement | result |",
        "|---|---|",
    ]
    if not args.load_only:
        lines += attacks(tree)
    print("\n".join(lines), flush=True)
    for kind in ("sqlite", "postgresql"):
        lines.append(read_load(tree, kind, args.clients, args.rounds))
        print(lines[-1], flush=True)
    suffix = f"-{args.label}" if args.label else ""
    path = ROOT / f"benchmarks/results/service_hardening{suffix}.md"
    path.write_text("\n".join(lines) + "\n")
    print(path)


if __name__ == "__main__":
    main()
