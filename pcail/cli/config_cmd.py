"""``pcail config show``: a method's defaults as a config file to start from."""

from __future__ import annotations

import argparse

from pcail.config import ALGORITHMS


def _show(args: argparse.Namespace) -> int:
    from pcail.config_files import dump_config, starter_config

    data = starter_config(args.algo, args.env, args.dataset)
    print(dump_config(data, args.format), end="")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    config = sub.add_parser("config", help="config files: a method's defaults")
    commands = config.add_subparsers(dest="config_command", required=True)
    show = commands.add_parser(
        "show",
        help="print a method's defaults as a file for pcail train --config",
    )
    show.add_argument("--algo", choices=ALGORITHMS, default="pcail")
    show.add_argument(
        "--env", default="Pendulum-v1", help="the task (its PPO defaults are shown)"
    )
    show.add_argument("--dataset", default="path/to/demos.npz")
    show.add_argument("--format", choices=("yaml", "toml", "json"), default="yaml")
    show.set_defaults(func=_show)
