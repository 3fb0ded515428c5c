"""``pcail tune SEARCH_FILE``: an Optuna search (:mod:`pcail.tune`)."""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path


def _tune(args: argparse.Namespace) -> int:
    from pcail.tune import load_search, run_search, write_report

    search = load_search(args.search_file)
    if args.trials is not None:
        search = dataclasses.replace(search, trials=args.trials)
    study = run_search(
        search, args.out, storage=args.storage, study_name=args.study_name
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
    tune.set_defaults(func=_tune)
