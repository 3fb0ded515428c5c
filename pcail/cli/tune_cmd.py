"""``pcail tune SEARCH_FILE``: an Optuna search (:mod:`pcail.tune`), trials
trained here or, with ``--remote URL``, as runs on a service's workers."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import os
import sys
from pathlib import Path


def _tune(args: argparse.Namespace) -> int:
    from pcail.remote.client import RemoteError
    from pcail.remote.trials import RemoteTrialError

    try:
        return _search(args)
    except (RemoteError, RemoteTrialError) as exc:
        print(f"pcail tune: error: {exc}", file=sys.stderr)
        return 2


def _search(args: argparse.Namespace) -> int:
    from pcail.tune import load_search, run_search, write_report

    search = load_search(args.search_file)
    if args.trials is not None:
        search = dataclasses.replace(search, trials=args.trials)
    with contextlib.ExitStack() as stack:
        client = None
        if args.remote:
            from pcail.remote.client import Client

            client = stack.enter_context(Client(args.remote, args.token))
        study = run_search(
            search,
            args.out,
            storage=args.storage,
            study_name=args.study_name,
            client=client,
            jobs=args.jobs,
            poll_s=args.poll_s,
        )
    summary = write_report(study, Path(args.out))
    print(json.dumps(summary, indent=2))
    print(f"report: {args.out}/report.md")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    tune = sub.add_parser(
        "tune", help="Optuna search (TPE, median pruning) over config fields"
    )
    tune.add_argument("search_file", help="YAML, TOML or JSON: base, search, trials")
    tune.add_argument("--out", default="runs/tune", help="trial runs and the study")
    tune.add_argument(
        "--storage", help="Optuna storage URL (default sqlite:///<out>/optuna.db)"
    )
    tune.add_argument("--study-name", default="pcail")
    tune.add_argument(
        "--trials", type=int, help="finished trials to reach (overrides the file)"
    )
    remote = tune.add_argument_group("trials on a run service's workers")
    remote.add_argument("--remote", metavar="URL", help="the service, e.g. $PCAIL_URL")
    remote.add_argument(
        "--token",
        default=os.environ.get("PCAIL_TOKEN"),
        help="an API token of the service (default $PCAIL_TOKEN)",
    )
    remote.add_argument(
        "--jobs", type=int, default=1, help="trials at once (remote only)"
    )
    remote.add_argument(
        "--poll-s", type=float, default=2.0, help="how often a trial reads its run"
    )
    tune.set_defaults(func=_tune)
