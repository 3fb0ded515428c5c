"""``python -m pcail_service serve``: one command starts everything, Ctrl-C stops
it all.

Driven over real HTTP by the typed client and the ``pcail remote`` commands.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

import pcail
from pcail.remote import Client
from pcail.remote.cli import register
from pcail.remote.client import RemoteError


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _processes_with(marker: str) -> list[int]:
    """Pids whose environment mentions ``marker`` (this test's data dir)."""
    found = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            if marker.encode() in (proc / "environ").read_bytes():
                found.append(int(proc.name))
        except OSError:
            continue
    return found


def _read_until(stream, pattern: str, timeout: float) -> re.Match:
    deadline = time.monotonic() + timeout
    seen = []
    while time.monotonic() < deadline:
        line = stream.readline()
        seen.append(line)
        match = re.search(pattern, line)
        if match:
            return match
    pytest.fail("server never printed " + pattern + ":\n" + "".join(seen))


def _cli(*argv: str) -> int:
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(list(argv))
    return args.func(args)


def test_embedded_server_end_to_end(tmp_path, capsys) -> None:
    port = _free_port()
    data_dir = str(tmp_path / "var")
    env = {
        **os.environ,
        "PCAIL_DATA_DIR": data_dir,
        "PCAIL_PORT": str(port),
        "PCAIL_HEARTBEAT_S": "0.5",
        "PCAIL_BROKER_POLL_S": "0.1",
        "OMP_NUM_THREADS": "1",
    }
    env.pop("PCAIL_ADMIN_PASSWORD", None)
    server = subprocess.Popen(
        [sys.executable, "-m", "pcail_service", "serve"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        url = _read_until(server.stdout, r"(http://127\.0\.0\.1:\d+)", 90).group(1)
        password = _read_until(server.stdout, r"one-time password: (\S+)", 10).group(1)
        deadline = time.monotonic() + 60
        client = None
        while time.monotonic() < deadline:
            try:
                if client is None:
                    client = Client.login(url, "admin@localhost", password)
                    with pytest.raises(RemoteError, match="one-time password"):
                        client.datasets()
                    client.change_password(password, "embedded-admin-pass-1")
                if any(w["alive"] for w in client.health()["workers"]):
                    break
            except httpx.TransportError:
                pass
            time.sleep(0.5)
        assert client is not None, "the API never answered"
        names = [d["name"] for d in client.datasets()]
        assert "bundled/pendulum_mixture" in names
        config = {
            "algo": "bc",
            "env_id": "Pendulum-v1",
            "dataset": "bundled/pendulum_mixture",
            "eval_episodes": 1,
            "params": {"bc_steps": 50, "bc_eval_every": 25},
        }
        run = client.submit(config, name="embedded")
        done = client.wait(run.id, timeout=120, poll_s=0.5)
        assert done.status == "succeeded", done.error
        assert done.score is not None
        submit_to_start = (done.started_at - done.created_at).total_seconds()
        print(f"embedded submit-to-start {submit_to_start:.2f} s")
        assert client.metrics(run.id, ["eval/return_mean"])["eval/return_mean"]
        assert client.versions(run.id)["pcail"] == pcail.__version__

        with pytest.raises(RemoteError, match="outlive"):  # a sign-in lasts hours
            client.create_token("cli")
        token = client.create_token("cli", current_password="embedded-admin-pass-1")
        assert _cli("remote", "--url", url, "--token", token, "wait", str(run.id)) == 0
        assert _cli("remote", "--url", url, "--token", token, "runs") == 0
        assert (
            _cli(
                "remote",
                "--url",
                url,
                "--token",
                token,
                "metrics",
                str(run.id),
                "--key",
                "bc/nll",
            )
            == 0
        )
        bad = tmp_path / "bad.json"
        bad.write_text('{"algo": "nope", "env_id": "Pendulum-v1", "dataset": "x"}')
        assert _cli("remote", "--url", url, "--token", token, "submit", str(bad)) == 2
        out = capsys.readouterr()
        assert f"{run.id}\tsucceeded\tbc" in out.out
        assert '"key": "bc/nll"' in out.out
        assert "algo: unknown algorithm" in out.err
        client.close()
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(timeout=40)
    deadline = time.monotonic() + 20
    while _processes_with(data_dir) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert _processes_with(data_dir) == []


def _children_running(parent: int, word: bytes) -> list[int]:
    found = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            stat = (proc / "stat").read_text().rsplit(")", 1)[1].split()
            if int(stat[1]) == parent and word in (proc / "cmdline").read_bytes():
                found.append(int(proc.name))
        except (OSError, IndexError, ValueError):
            continue
    return found


def test_dead_worker_is_restarted_and_sigterm_stops_everything(tmp_path) -> None:
    port = _free_port()
    data_dir = str(tmp_path / "var")
    env = {
        **os.environ,
        "PCAIL_DATA_DIR": data_dir,
        "PCAIL_PORT": str(port),
        "PCAIL_HEARTBEAT_S": "0.5",
        "PCAIL_HEARTBEAT_TIMEOUT_S": "3",
        "PCAIL_BROKER_POLL_S": "0.1",
        "PCAIL_ADMIN_PASSWORD": "embedded-admin-pass-1",
        "PCAIL_SHUTDOWN_GRACE_S": "10",
        "OMP_NUM_THREADS": "1",
    }
    server = subprocess.Popen(
        [sys.executable, "-m", "pcail_service", "serve"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        url = _read_until(server.stdout, r"(http://127\.0\.0\.1:\d+)", 90).group(1)

        def wait_health(code: int, timeout: float) -> dict:
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline:
                try:
                    r = httpx.get(f"{url}/api/v1/health", timeout=5)
                    if r.status_code == code:
                        return r.json()
                except httpx.TransportError:
                    pass
                time.sleep(0.3)
            pytest.fail(f"/health never answered {code}")

        wait_health(200, 120)
        workers = _children_running(server.pid, b"celery")
        assert len(workers) == 1, workers
        # A hung worker first: stopped, it stays alive to the supervisor but
        # stops beating, so /health must degrade. (Killed outright, it is
        # restarted in about 2 s, which on a fast machine beats the 3 s
        # heartbeat timeout and leaves no 503 to see.) Then a dead one: the
        # supervisor must restart it.
        os.kill(workers[0], signal.SIGSTOP)
        degraded = wait_health(503, 30)
        assert not any(w["alive"] for w in degraded["workers"])
        assert _children_running(server.pid, b"celery") == workers
        os.kill(workers[0], signal.SIGKILL)
        wait_health(200, 120)
        restarted = _children_running(server.pid, b"celery")
        assert len(restarted) == 1 and restarted != workers
        client = Client.login(url, "admin@localhost", "embedded-admin-pass-1")
        config = {
            "algo": "bc",
            "env_id": "Pendulum-v1",
            "dataset": "bundled/pendulum_mixture",
            "eval_episodes": 1,
            "params": {"bc_steps": 50, "bc_eval_every": 25},
        }
        run = client.submit(config, name="after-restart")
        assert client.wait(run.id, timeout=120, poll_s=0.5).status == "succeeded"
        client.close()
        assert len(_processes_with(data_dir)) >= 2
        started = time.monotonic()
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=40)
    finally:
        if server.poll() is None:
            server.kill()
    deadline = time.monotonic() + 20
    while _processes_with(data_dir) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert _processes_with(data_dir) == []
    print(f"SIGTERM to everything gone: {time.monotonic() - started:.1f} s")
