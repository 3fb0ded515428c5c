"""Stored benchmark configs read back and serialise exactly as they were written.

The bench store compares a cell's ``config.json`` with the config a suite
builds now (``pcail.bench.store.comparable``), so a change in how
:class:`~pcail.config.TrainConfig` serialises would stale every stored cell.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pcail.config import AlgoParams, PPOParams, TrainConfig

RUNS = Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "bench"
STORED = [
    "paper-core/runs/ant-uid/airl/nolabels/s0",
    "paper-core/runs/halfcheetah-2iwil/bc/nolabels/s0",
    "paper-core/runs/swimmer-2iwil/bc-conf/lf200/s0",
    "paper-core/runs/usv-operators/2iwil/lf200/s0",
    "cpu/runs/hopper-2iwil/pcail-s/lf200/s0",
    "cpu/runs/hopper-2iwil/wgail/nolabels/s0",
    "cpu/runs/pendulum-pngail/pcail/lf010/s0",
]
ADDED_SINCE = {"episode_ends": "absorbing"}
"""Fields these cells predate, with the defaults a read fills in."""
ADDED_PARAMS_SINCE = {"disc_entropy_bonus": 0.0}

FIELD_ORDER = [
    "algo",
    "env_id",
    "dataset",
    "label_fraction",
    "label_file",
    "label_threshold",
    "soft_labels",
    "stratified_labels",
    "seed",
    "total_timesteps",
    "eval_every",
    "eval_episodes",
    "record_all_episodes",
    "eval_stochastic",
    "checkpoint_every",
    "episode_ends",
    "device",
    "ppo",
    "params",
    "tags",
]


def _stored(cell: str) -> dict:
    return json.loads((RUNS / cell / "config.json").read_text())


def _built(data: dict) -> TrainConfig:
    """The config built by keyword, as code (a suite, the CLI) builds one."""
    top = {k: v for k, v in data.items() if k not in ("ppo", "params", "tags")}
    return TrainConfig(
        **top,
        ppo=PPOParams(**data["ppo"]),
        params=AlgoParams(**data["params"]),
        tags=tuple(data["tags"]),
    )


@pytest.mark.parametrize("cell", STORED)
def test_stored_config_reads_back_as_written_plus_newer_defaults(cell):
    stored = _stored(cell)
    config = TrainConfig.from_dict(stored)
    again = json.loads(config.to_json())
    added = {k: v for k, v in ADDED_SINCE.items() if k not in stored}
    assert again == {
        **stored,
        **added,
        "params": {**ADDED_PARAMS_SINCE, **stored["params"]},
    }


@pytest.mark.parametrize("cell", STORED)
def test_a_config_built_by_keyword_serialises_as_the_parsed_one(cell):
    parsed = TrainConfig.from_dict(_stored(cell))
    built = _built(parsed.to_dict())
    assert built == parsed
    assert built.to_dict() == parsed.to_dict()
    assert built.to_json() == parsed.to_json()
    assert TrainConfig.from_json(parsed.to_json()).to_json() == parsed.to_json()


def test_to_dict_keeps_field_order_and_python_types():
    data = TrainConfig.from_dict(_stored(STORED[0])).to_dict()
    assert list(data) == FIELD_ORDER
    assert isinstance(data["tags"], tuple)
    assert list(data["ppo"]) == [
        "n_envs",
        "n_steps",
        "batch_size",
        "n_epochs",
        "learning_rate",
        "gamma",
        "gae_lambda",
        "clip_range",
        "ent_coef",
        "vf_coef",
        "max_grad_norm",
        "use_sde",
        "sde_sample_freq",
        "target_kl",
        "norm_reward",
    ]
    assert list(data["params"]) == list(AlgoParams.__dataclass_fields__)
    assert isinstance(data["ppo"]["learning_rate"], float)
