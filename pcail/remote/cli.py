"""``pcail remote``: submit runs to a service, list them, wait, read metrics.

The service URL and token come from ``--url``/``--token`` or the
``PCAIL_URL``/``PCAIL_TOKEN`` variables (make a token with the web app or
``POST /api/v1/auth/tokens``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable
from pathlib import Path

from pcail.remote.client import Client, RemoteError, Run


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``remote`` command to a CLI's subparsers.

    Every subcommand sets ``func(args) -> int``.
    """
    remote = subparsers.add_parser("remote", help="use a PCAIL run service over HTTP")
    remote.add_argument(
        "--url", default=os.environ.get("PCAIL_URL", "http://127.0.0.1:8000")
    )
    remote.add_argument("--token", default=os.environ.get("PCAIL_TOKEN"))
    sub = remote.add_subparsers(dest="remote_command", required=True)

    submit = sub.add_parser("submit", help="launch a run from a TrainConfig JSON file")
    submit.add_argument("config", help="JSON file ('-' for stdin)")
    submit.add_argument("--name", default="")
    submit.add_argument("--dataset-id", type=int)
    submit.add_argument("--label-set-id", type=int)
    submit.add_argument("--wait", action="store_true", help="wait for the end")
    submit.set_defaults(func=_submit)

    runs = sub.add_parser("runs", help="list runs, newest first")
    runs.add_argument("--status", action="append", default=[])
    runs.add_argument("--algo")
    runs.add_argument("--env-id")
    runs.add_argument("--tag")
    runs.add_argument("--limit", type=int, default=20)
    runs.set_defaults(func=_runs)

    wait = sub.add_parser("wait", help="wait for a run; exit 0 only if it succeeded")
    wait.add_argument("run_id", type=int)
    wait.add_argument("--timeout", type=float)
    wait.set_defaults(func=_wait)

    metrics = sub.add_parser("metrics", help="print a run's metrics as JSON lines")
    metrics.add_argument("run_id", type=int)
    metrics.add_argument("--key", action="append", default=[], help="repeatable")
    metrics.add_argument("--since", type=int)
    metrics.add_argument("--max-points", type=int, default=2000)
    metrics.set_defaults(func=_metrics)
    return remote


def _client(args: argparse.Namespace) -> Client:
    return Client(args.url, args.token)


def _line(run: Run) -> str:
    score = "-" if run.score is None else f"{run.score:.1f}"
    return f"{run.id}\t{run.status}\t{run.algo}\t{run.env_id}\t{score}\t{run.name}"


Command = Callable[[argparse.Namespace], int]


def _guard(func: Command) -> Command:
    """Turn a refused request into a message and exit status 2."""

    def wrapped(args: argparse.Namespace) -> int:
        try:
            return func(args)
        except RemoteError as exc:
            print(f"pcail remote: {exc}", file=sys.stderr)
            return 2

    return wrapped


@_guard
def _submit(args: argparse.Namespace) -> int:
    text = sys.stdin.read() if args.config == "-" else Path(args.config).read_text()
    with _client(args) as client:
        run = client.submit(
            json.loads(text),
            name=args.name,
            dataset_id=args.dataset_id,
            label_set_id=args.label_set_id,
        )
        print(run.id)
        if args.wait:
            run = client.wait(run.id)
            print(_line(run))
            return 0 if run.status == "succeeded" else 1
    return 0


@_guard
def _runs(args: argparse.Namespace) -> int:
    with _client(args) as client:
        for run in client.runs(
            status=args.status,
            algo=args.algo,
            env_id=args.env_id,
            tag=args.tag,
            limit=args.limit,
        ):
            print(_line(run))
    return 0


@_guard
def _wait(args: argparse.Namespace) -> int:
    with _client(args) as client:
        run = client.wait(args.run_id, timeout=args.timeout)
    print(_line(run))
    return 0 if run.status == "succeeded" else 1


@_guard
def _metrics(args: argparse.Namespace) -> int:
    with _client(args) as client:
        series = client.metrics(
            args.run_id, args.key, since=args.since, max_points=args.max_points
        )
    for key, points in series.items():
        for step, value in points:
            print(json.dumps({"key": key, "step": step, "value": value}))
    return 0
