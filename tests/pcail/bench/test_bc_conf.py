"""bc-conf: weights are the 2IWIL confidence, labeled samples keep their labels."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch
from stable_baselines3.common.policies import ActorCriticPolicy

from pcail.algorithms.base import MethodError
from pcail.algorithms.bc import BCLearner
from pcail.algorithms.bc_conf import ConfidenceWeightedBC, confidence_weights
from pcail.algorithms.demos import DemoTensors
from pcail.config import AlgoParams
from pcail.trainer.setup import policy_kwargs, spaces_of


def _demos(n: int = 200, labeled: int = 40) -> DemoTensors:
    gen = torch.Generator().manual_seed(0)
    obs = torch.randn(n, 3, generator=gen)
    acts = torch.rand(n, 1, generator=gen) * 4 - 2
    labels = torch.full((n,), float("nan"))
    labels[:labeled] = torch.linspace(0, 1, labeled)
    return DemoTensors(
        obs=obs,
        acts=acts,
        next_obs=None,
        dones=torch.zeros(n),
        labels=labels,
        pairs=torch.zeros((0, 2), dtype=torch.long),
    )


def _policy() -> ActorCriticPolicy:
    obs_space, act_space = spaces_of("Pendulum-v1")
    return ActorCriticPolicy(obs_space, act_space, lambda _: 3e-4, **policy_kwargs())


def test_confidence_keeps_labels_and_lies_in_unit_interval():
    demos = _demos()
    conf = confidence_weights(
        demos, 0.2, AlgoParams(classifier_steps=20), np.random.default_rng(0)
    )
    lab = demos.labeled
    assert torch.equal(conf[lab], demos.labels[lab])
    assert bool(((conf >= 0) & (conf <= 1)).all())


def test_no_labels_is_a_clear_error():
    demos = _demos(labeled=0)
    with pytest.raises(MethodError, match="labeled"):
        confidence_weights(demos, 0.2, AlgoParams(), np.random.default_rng(0))


def test_loss_is_the_confidence_weighted_nll():
    torch.manual_seed(0)
    demos = _demos()
    conf = torch.rand(len(demos))
    learner = ConfidenceWeightedBC(
        _policy(), demos.obs, demos.acts, conf, 1e-3, 32, np.random.default_rng(3)
    )
    assert torch.allclose(learner.weights * conf.mean(), conf)
    idx = torch.as_tensor(copy.deepcopy(learner.rng).integers(0, len(demos), 32))
    with torch.no_grad():
        logp = learner.policy.get_distribution(demos.obs[idx]).log_prob(demos.acts[idx])
    expected = -(conf[idx] / conf.mean() * logp).mean()
    assert learner.step() == pytest.approx(float(expected), rel=1e-5)


def test_equal_confidences_give_plain_bc():
    demos = _demos()
    torch.manual_seed(1)
    weighted = ConfidenceWeightedBC(
        _policy(),
        demos.obs,
        demos.acts,
        torch.full((len(demos),), 0.3),
        1e-3,
        32,
        np.random.default_rng(5),
    )
    torch.manual_seed(1)
    plain = BCLearner(
        _policy(), demos.obs, demos.acts, 1e-3, 32, np.random.default_rng(5)
    )
    for _ in range(3):
        assert weighted.step() == pytest.approx(plain.step(), rel=1e-5)
