"""Every number field declares its bounds beside it, and both ways of building
a config (keywords, JSON) enforce them, naming the field."""

from __future__ import annotations

import dataclasses
import typing

import pytest

from pcail.config import AlgoParams, ConfigError, PPOParams, TrainConfig
from pcail.params import bounds_of

BASE = {"algo": "gail", "env_id": "Pendulum-v1", "dataset": "x.npz"}


@pytest.mark.parametrize("cls", [TrainConfig, PPOParams, AlgoParams])
def test_every_number_field_declares_its_bounds(cls) -> None:
    hints = typing.get_type_hints(cls)
    for field in dataclasses.fields(cls):
        numeric = set(typing.get_args(hints[field.name])) | {hints[field.name]}
        if numeric & {int, float}:
            assert bounds_of(field) is not None, field.name


def test_bounds_hold_for_keywords_and_json_alike() -> None:
    cases = [
        ({"ppo": {"n_envs": 257}}, r"^ppo\.n_envs: must be <= 256, got 257$"),
        ({"ppo": {"gamma": 1.5}}, r"^ppo\.gamma: must lie in \[0, 1\], got 1\.5$"),
        ({"eval_every": 0}, r"^eval_every: must be >= 1, got 0$"),
        ({"label_threshold": 0.0}, r"^label_threshold: must lie in \(0, 1\]"),
        ({"params": {"disc_lr": 0.0}}, r"^params\.disc_lr: must be > 0, got 0\.0$"),
    ]
    groups = {"ppo": PPOParams, "params": AlgoParams}
    for change, message in cases:
        with pytest.raises(ConfigError, match=message):
            TrainConfig.from_dict({**BASE, **change})
        keywords = {k: groups[k](**v) if k in groups else v for k, v in change.items()}
        with pytest.raises(ConfigError, match=message):
            TrainConfig(**BASE, **keywords)


def test_a_keyword_of_the_wrong_type_is_named() -> None:
    with pytest.raises(ConfigError, match=r"^eval_every: must be a number, got None$"):
        TrainConfig(**BASE, eval_every=None)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"^params\.bc_lr: must be a number"):
        TrainConfig(**BASE, params=AlgoParams(bc_lr="1"))  # type: ignore[arg-type]
