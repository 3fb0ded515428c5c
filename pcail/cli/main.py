"""``pcail``: train, evaluate and inspect methods from the command line.

Commands: ``train`` (every TrainConfig field as a flag, or ``--config``
FILE), ``config`` (a method's defaults as a file), ``tune`` (an Optuna
search), ``eval`` (a saved
run's policy), ``algos`` (methods and their hyper-parameters), ``demo`` (a
short PCAIL run on the bundled Pendulum set), ``data`` (datasets), ``bench``
(benchmark suites and reports) and ``remote`` (the run service over HTTP).
Errors in the input print one line naming the field and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pcail.cli.config_flags import add_config_flags, config_from_args
from pcail.config import AlgoParams, ConfigError, field_docs
from pcail.methods import METHOD_SPECS


def _train(args: argparse.Namespace) -> int:
    from pcail.api import train
    from pcail.cli.progress import ProgressBarReporter
    from pcail.config_files import file_format, write_resolved
    from pcail.trackers import parse_trackers

    config = config_from_args(args)
    trackers = parse_trackers(args.log)
    env_name = config.env_id.replace("/", "_").replace(":", "_")
    out = Path(args.out or f"runs/{env_name}-{config.algo}-s{config.seed}")
    bar = ProgressBarReporter(f"{config.algo} {config.env_id}")
    try:
        result = train(
            config, out_dir=out, reporter=bar, resume=args.resume, log=trackers
        )
    finally:
        bar.close()
    if args.config_file:
        write_resolved(result.config, out, file_format(args.config_file))
    print(
        f"score {result.score:.2f} after {result.iterations} iterations, "
        f"{result.timesteps} timesteps, {result.wall_s:.0f} s"
    )
    print(f"results in {out}/ (metrics.jsonl, result.json, policy, rollouts/)")
    return 0


def _eval(args: argparse.Namespace) -> int:
    from pcail.evaluate_run import evaluate_run
    from pcail.provenance import describe, read_versions, versions

    run_dir = Path(args.run_dir)
    metrics = evaluate_run(run_dir, episodes=args.episodes, seed=args.seed)
    recorded = read_versions(run_dir)
    made_by = describe(recorded) if recorded else "not recorded (made before 0.2.0)"
    print(f"{'trained with':24s} {made_by}")
    print(f"{'evaluated with':24s} {describe(versions())}")
    for key, value in metrics.items():
        print(f"{key:24s} {value:.4f}")
    if args.json:
        Path(args.json).write_text(json.dumps(metrics, indent=2))
    return 0


def _algos(args: argparse.Namespace) -> int:
    docs, defaults = field_docs(AlgoParams), AlgoParams()
    for algo, spec in METHOD_SPECS.items():
        print(f"{algo}: {spec.description}")
        for name in spec.params:
            flag, default = "--" + name.replace("_", "-"), getattr(defaults, name)
            print(f"    {flag:26s} {default!s:10s} {docs[name]}")
    print("\nPPO and run flags: pcail train --help")
    return 0


def _demo(args: argparse.Namespace) -> int:
    from pcail.cli.progress import ProgressBarReporter
    from pcail.config import TrainConfig
    from pcail.data.bundle import bundled_dataset_path
    from pcail.training import run

    dataset = bundled_dataset_path("pendulum_mixture")
    config = TrainConfig(
        algo="pcail",
        env_id="Pendulum-v1",
        dataset=str(dataset),
        total_timesteps=args.timesteps,
        eval_every=5,
        seed=0,
    )
    out = Path(args.out)
    print(
        f"PCAIL on Pendulum-v1, bundled 1:4 mixture ({dataset.name}), "
        f"{config.total_timesteps} timesteps, {config.n_iterations} iterations"
    )
    bar = ProgressBarReporter("pcail Pendulum-v1")
    try:
        result = run(config, out_dir=out, reporter=bar)
    finally:
        bar.close()
    print(f"score {result.score:.1f} (mean eval return of the last evaluations)")
    print(f"results in {out.resolve()}/: metrics.jsonl, result.json, policy.zip")
    return 0


class _VersionAction(argparse.Action):
    """``pcail --version``: :func:`pcail.provenance.describe` of this install."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any):
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, *_: Any) -> None:
        from pcail.provenance import describe, versions

        print(describe(versions()))
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pcail", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--version",
        action=_VersionAction,
        help="print the version, the git commit and the key packages' versions",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    train = sub.add_parser("train", help="train one method on one task")
    add_config_flags(train)
    train.add_argument(
        "--out", help="output folder (default runs/<env>-<algo>-s<seed>)"
    )
    train.add_argument(
        "--resume", action="store_true", help="continue from the checkpoint in --out"
    )
    train.add_argument(
        "--log",
        default="",
        help="trackers that also receive every metric, comma-separated: "
        "tensorboard, mlflow, wandb (optional extras; docs/python-api.md)",
    )
    train.set_defaults(func=_train)

    from pcail.cli import config_cmd, tune_cmd

    config_cmd.register(sub)
    tune_cmd.register(sub)

    ev = sub.add_parser("eval", help="evaluate a saved run's policy")
    ev.add_argument("run_dir", help="a run's output folder")
    ev.add_argument("--episodes", type=int, default=10)
    ev.add_argument("--seed", type=int, default=0)
    ev.add_argument("--json", help="also write the metrics to this file")
    ev.set_defaults(func=_eval)

    algos = sub.add_parser("algos", help="list methods and their hyper-parameters")
    algos.set_defaults(func=_algos)

    demo = sub.add_parser("demo", help="a short PCAIL run on the bundled Pendulum data")
    demo.add_argument("--timesteps", type=int, default=20_480)
    demo.add_argument("--out", default="runs/demo-pcail-pendulum")
    demo.set_defaults(func=_demo)

    from pcail.cli import data as data_cli

    data_cli.register(sub)
    from pcail.bench import cli as bench_cli

    bench_cli.register(sub)
    from pcail.remote.cli import register as remote_register

    remote_register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from pcail.algorithms.base import MethodError
    from pcail.data.dataset import DatasetError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (ConfigError, DatasetError, MethodError, FileNotFoundError) as exc:
        print(f"pcail {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            "interrupted; run the same command again (train: add --resume) to "
            "continue from the last checkpoint",
            file=sys.stderr,
        )
        return 130


if __name__ == "__main__":
    sys.exit(main())
