"""``pcail bench``: run suites, write their report, measure training speed.

Subcommands::

    pcail bench run --suite NAME [--jobs N] [--out DIR] [--remote URL] [--token T]
    pcail bench report [--suite NAME] [--root DIR] [--out DIR] [--speed FILE]
    pcail bench speed [--out DIR] [--timesteps N] [--no-imitation]
    pcail bench peer [--tasks K ...] [--sides S ...] [--seeds N ...] [--jobs N]
    pcail bench list
    pcail bench service [--label L] [--databases D ...] [--users N] [--seconds S]

``--out``/``--root`` default to ``runs/bench/<suite>``, except the ``cpu`` suite's
committed store ``benchmarks/results/bench/cpu``; speed results go to the
committed ``benchmarks/results/bench/speed`` (only its ``speed.json`` is
kept) and the report picks them up from there. The main CLI calls
:func:`register`.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from pcail.bench.suites import SUITES, Suite, get_suite
from pcail.config import ConfigError

DEFAULT_ROOT = Path("runs/bench")
COMMITTED_ROOTS = {
    "cpu": Path("benchmarks/results/bench/cpu"),
    "paper-core": Path("benchmarks/results/bench/paper-core"),
    "paper": Path("benchmarks/results/bench/paper-core"),
    "ablation": Path("benchmarks/results/bench/paper-core"),
    "few-labels": Path("benchmarks/results/bench/paper-core"),
    "episode-ends": Path("benchmarks/results/bench/paper-core"),
}
"""Suites whose store is committed (results only), so that they resume on any
clone: they span sessions and machines. ``paper``, ``ablation``,
``few-labels`` and ``episode-ends`` share ``paper-core``'s store, so cells
they have in common run once."""
PEER_ROOT = Path("benchmarks/results/bench/peer")
"""Where ``pcail bench peer`` stores its cells (committed, one small JSON each)."""
PEER_REPORT = Path("docs/results/peer")
SPEED_ROOT = Path("benchmarks/results/bench/speed")
"""Where ``pcail bench speed`` writes by default; its ``speed.json`` is committed
beside the cpu suite's store, so the report can be rewritten on any clone."""
_ROOT_HELP = "suite folder (default runs/bench/<suite>; cpu: its committed store)"


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``bench`` command to a CLI's subparsers (each sets ``func``)."""
    bench = subparsers.add_parser(
        "bench", help="benchmark suites, their report, training speed"
    )
    sub = bench.add_subparsers(dest="bench_command", required=True)

    run = sub.add_parser("run", help="run a suite's missing runs (resumable)")
    run.add_argument("--suite", choices=list(SUITES))
    run.add_argument(
        "--suite-file", help="a suite of your own (YAML, TOML or JSON; see docs)"
    )
    run.add_argument("--jobs", type=int, default=2, help="worker processes")
    run.add_argument("--out", help=_ROOT_HELP)
    run.add_argument("--remote", help="submit to the run service at this URL")
    run.add_argument("--token", default=os.environ.get("PCAIL_TOKEN"))
    run.add_argument("--methods", nargs="*", default=(), help="only these methods")
    run.add_argument(
        "--datasets", nargs="*", default=(), help="only these dataset keys"
    )
    run.add_argument("--seeds", nargs="*", type=int, default=(), help="only these")
    run.set_defaults(func=_run)

    report = sub.add_parser("report", help="write report.md and figures")
    report.add_argument("--suite", default="cpu", choices=list(SUITES))
    report.add_argument("--suite-file", help="the file of a suite of your own")
    report.add_argument("--root", help=_ROOT_HELP)
    report.add_argument("--out", help="where report.md goes (default: --root)")
    report.add_argument(
        "--speed",
        default=str(SPEED_ROOT / "speed.json"),
        help="speed results to include",
    )
    report.set_defaults(func=_report)

    speed = sub.add_parser("speed", help="timesteps/s of every method, vs imitation")
    speed.add_argument("--out", default=str(SPEED_ROOT))
    speed.add_argument("--timesteps", type=int, default=20_480)
    speed.add_argument(
        "--no-imitation", action="store_true", help="skip the imitation library"
    )
    speed.set_defaults(func=_speed)

    peer = sub.add_parser(
        "peer", help="our GAIL beside imitation's on the same job, then its report"
    )
    peer.add_argument("--tasks", nargs="*", help="task keys (default: all)")
    peer.add_argument("--sides", nargs="*", help="ours, imitation, ppo, ppo-legacy")
    peer.add_argument("--seeds", nargs="*", type=int, default=[0, 1, 2, 3, 4])
    peer.add_argument("--jobs", type=int, default=2, help="worker processes")
    peer.add_argument("--root", default=str(PEER_ROOT), help="the cell store")
    peer.add_argument("--out", default=str(PEER_REPORT), help="report folder")
    peer.add_argument(
        "--report-only", action="store_true", help="rewrite the report only"
    )
    peer.set_defaults(func=_peer)

    listing = sub.add_parser("list", help="the suites and their sizes")
    listing.set_defaults(func=_list)

    service = sub.add_parser(
        "service",
        help="the run service under a lab's load (locust; docs/benchmarks.md)",
    )
    service.add_argument("--label", default="after", help="name of the measurement")
    service.add_argument("--databases", nargs="+", default=["sqlite", "postgresql"])
    service.add_argument("--users", default="50", help="concurrent clients")
    service.add_argument("--seconds", default="20", help="per scenario")
    service.add_argument("--only", nargs="*", default=(), help="only these scenarios")
    service.add_argument("--target", help="a running service on 127.0.0.1")
    service.add_argument("--tokens", nargs="*", default=(), help="with --target")
    service.add_argument("--out", default="docs/results/service")
    service.set_defaults(func=_service)
    return bench


def _root(suite: str, given: str | None) -> Path:
    if given:
        return Path(given)
    return COMMITTED_ROOTS.get(suite, DEFAULT_ROOT / suite)


def _chosen_suite(args: argparse.Namespace) -> Suite:
    """The built-in ``--suite`` or the one in ``--suite-file``."""
    if args.suite_file:
        from pcail.bench.suite_file import load_suite_file

        return load_suite_file(args.suite_file)
    if not args.suite:
        raise ConfigError("suite", "give --suite NAME or --suite-file FILE")
    return get_suite(args.suite)


def _run(args: argparse.Namespace) -> int:
    suite = _chosen_suite(args)
    root = _root(suite.name, args.out)
    try:
        suite = suite.subset(args.methods, args.datasets, args.seeds)
    except ValueError as exc:
        print(exc)
        return 2
    if args.remote:
        from pcail.bench.remote import submit_suite

        outcome = submit_suite(suite, root, args.remote, args.token)
    else:
        from pcail.bench.runner import run_suite

        outcome = run_suite(suite, root, jobs=args.jobs)
    print(
        f"{suite.name}: {outcome.done_before} of {outcome.total} were done, "
        f"ran {outcome.ran} ({outcome.failed} failed), "
        f"{outcome.unavailable} unavailable; results in {root}/"
    )
    return 1 if outcome.failed else 0


def _report(args: argparse.Namespace) -> int:
    from pcail.bench.report import write_report

    suite = _chosen_suite(args)
    path = write_report(
        suite, _root(suite.name, args.root), out_dir=args.out, speed_path=args.speed
    )
    print(f"report: {path}")
    return 0


def _speed(args: argparse.Namespace) -> int:
    from pcail.bench.speed import measure, speed_markdown

    data = measure(args.out, timesteps=args.timesteps, imitation=not args.no_imitation)
    print("\n".join(speed_markdown(data)))
    print(f"written: {Path(args.out) / 'speed.json'}")
    return 0


def _peer(args: argparse.Namespace) -> int:
    from pcail.bench.peer import SIDES, cells, load_cells, peer_tasks, run_cells
    from pcail.bench.peer_report import write_report

    tasks = peer_tasks()
    known = {t.key for t in tasks}
    for key in args.tasks or ():
        if key not in known:
            print(f"--tasks: no task {key!r}; known: {', '.join(sorted(known))}")
            return 2
    for side in args.sides or ():
        if side not in SIDES:
            print(f"--sides: no side {side!r}; known: {', '.join(SIDES)}")
            return 2
    chosen = [t for t in tasks if not args.tasks or t.key in args.tasks]
    root = Path(args.root)
    failures: dict[str, str] = {}
    if not args.report_only:
        todo = cells(chosen, args.sides or SIDES, args.seeds)
        failures = run_cells(todo, root, jobs=args.jobs)
    records, stale = load_cells(root, tasks)
    path = write_report(tasks, records, Path(args.out), stale=stale)
    print(f"report: {path}")
    return 1 if failures else 0


def _service(args: argparse.Namespace) -> int:
    """Run ``pcail_service.loadtest.bench`` (the service extra and locust: the
    library itself never imports the web stack)."""
    command = [
        sys.executable,
        "-m",
        "pcail_service.loadtest.bench",
        "--label",
        args.label,
    ]
    command += ["--databases", *args.databases, "--users", args.users]
    command += ["--seconds", args.seconds, "--out", args.out]
    if args.only:
        command += ["--only", *args.only]
    if args.target:
        command += ["--target", args.target, "--tokens", *args.tokens]
    return subprocess.call(command)


def _list(args: argparse.Namespace) -> int:
    for suite in SUITES.values():
        print(f"{suite.name}: {len(suite.runs())} runs; {suite.description}")
    return 0
