"""The references that put scores on one scale are the measured ones."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import pcail
from pcail.bench.references import RANDOM_RETURNS, REFERENCES, Reference
from pcail.data.loading import load_dataset

EXPERTS = Path(pcail.__file__).parent / "experts" / "weights" / "experts.json"


def test_the_random_policy_return_is_the_one_measured():
    assert round(pcail.random_return("Pendulum-v1"), 1) == RANDOM_RETURNS["Pendulum-v1"]


def test_best_demonstrators_come_from_the_data_or_the_experts():
    experts = json.loads(EXPERTS.read_text())
    for key, env in (("hopper-2iwil", "Hopper-v5"), ("ant-uid", "Ant-v5")):
        assert REFERENCES[key].best == pytest.approx(
            experts[env]["return_mean"], abs=0.05
        )
    bundled = Path(pcail.__file__).parent / "data" / "bundled" / "pendulum_mixture.npz"
    data = load_dataset(bundled)
    returns = np.add.reduceat(np.asarray(data.rews), data.episode_starts)
    assert REFERENCES["pendulum-bundled"].best == pytest.approx(returns.max(), abs=0.05)


def test_learning_starts_a_tenth_of_the_way_to_the_best_demonstrator():
    ref = Reference(random=-10.0, best=90.0, best_source="hand")
    assert ref.normalise(40.0) == pytest.approx(0.5)
    assert ref.learns(0.0) and not ref.learns(-0.1)


def test_the_usv_best_demonstrator_is_the_best_operators_mean():
    from pcail.data.generators.usv_operators import generate_operator_dataset

    data = generate_operator_dataset()
    returns = np.add.reduceat(np.asarray(data.rews), data.episode_starts)
    operator = np.array([m["operator"] for m in data.traj_meta])
    best = max(float(returns[operator == k].mean()) for k in set(operator))
    assert REFERENCES["usv-operators"].best == pytest.approx(best, abs=0.05)
