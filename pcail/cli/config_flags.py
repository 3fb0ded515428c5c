"""TrainConfig <-> argparse flags, generated from the config dataclasses.

Every field of :class:`~pcail.config.TrainConfig`, :class:`~pcail.config.PPOParams`
and :class:`~pcail.config.AlgoParams` becomes a ``--kebab-case`` flag with the
field's docstring as help. PPO flags override the environment's defaults
field by field; ``--env`` is accepted for ``--env-id``. ``--config FILE``
(YAML, TOML or JSON, :mod:`pcail.config_files`) gives the fields first; the
flags override it.
"""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any, Literal, get_args, get_origin, get_type_hints

from pcail.config import AlgoParams, PPOParams, TrainConfig, field_docs

_NESTED = {"ppo": PPOParams, "params": AlgoParams}


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def _add_fields(group: argparse._ArgumentGroup, cls: type) -> None:
    docs = field_docs(cls)
    hints = get_type_hints(cls)
    for field in dataclasses.fields(cls):
        if field.name in _NESTED:
            continue
        hint = hints[field.name]
        default = field.default if field.default is not dataclasses.MISSING else None
        kwargs: dict[str, Any] = {"dest": field.name, "default": None}
        help_text = docs.get(field.name, "")
        if default not in (None, ()):
            help_text += f" (default: {default})"
        help_text = help_text.replace("%", "%%")  # argparse formats help with %
        args = [a for a in get_args(hint) if a is not type(None)]
        base = args[0] if get_origin(hint) is not Literal and args else hint
        if get_origin(hint) is Literal:
            kwargs["choices"] = get_args(hint)
        elif get_origin(base) is Literal:
            kwargs["choices"] = get_args(base)
        elif base is bool:
            kwargs["action"] = argparse.BooleanOptionalAction
        elif get_origin(hint) is tuple:
            kwargs["nargs"] = "*"
        elif base in (int, float, str):
            kwargs["type"] = base
        names = [_flag(field.name)]
        if field.name == "env_id":
            names.append("--env")
        group.add_argument(*names, help=help_text, **kwargs)


def add_config_flags(parser: argparse.ArgumentParser) -> None:
    run = parser.add_argument_group("run (algo, env and dataset: flags or --config)")
    run.add_argument(
        "--config",
        dest="config_file",
        help="a YAML, TOML or JSON file of TrainConfig fields; flags override it",
    )
    _add_fields(run, TrainConfig)
    _add_fields(parser.add_argument_group("PPO (defaults per environment)"), PPOParams)
    _add_fields(
        parser.add_argument_group("method hyper-parameters (see `pcail algos`)"),
        AlgoParams,
    )


def config_from_args(args: argparse.Namespace) -> TrainConfig:
    """Build the config from parsed flags; unset flags keep their defaults."""
    values = vars(args)

    def given(cls: type) -> dict[str, Any]:
        return {
            f.name: values[f.name]
            for f in dataclasses.fields(cls)
            if f.name not in _NESTED and values.get(f.name) is not None
        }

    from pcail.config_files import complete_ppo, merge, read_config_file

    path = values.get("config_file")
    top = merge(read_config_file(path) if path else {}, given(TrainConfig))
    ppo_over, algo_over = given(PPOParams), given(AlgoParams)
    if ppo_over:
        top = merge(top, {"ppo": ppo_over})
    if algo_over:
        top = merge(top, {"params": algo_over})
    return TrainConfig.from_dict(complete_ppo(top))
