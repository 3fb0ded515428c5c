"""The discriminator's regularisers: the gradient penalty
(``params.disc_grad_penalty``) and the entropy bonus
(``params.disc_entropy_bonus``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from torch import nn

from pcail.algorithms import METHODS
from pcail.algorithms.base import output_entropy
from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.config import AlgoParams
from tests.pcail.algorithms.toy import prepared

N, OBS, ACT = 512, 3, 1


def _demos(gen: torch.Generator) -> DemoTensors:
    obs = torch.randn(N, OBS, generator=gen) + 2.0
    dones = torch.zeros(N)
    dones[99::100] = 1.0
    labels = torch.full((N,), float("nan"))
    labels[:100], labels[100:200] = 1.0, 0.0
    t = torch.arange(N - 1)
    pairs = torch.stack([t, t + 1], 1)[dones[:-1] == 0]
    return DemoTensors(
        obs=obs,
        acts=torch.randn(N, ACT, generator=gen) * 0.5 + 0.5,
        next_obs=obs + 0.1,
        dones=dones,
        labels=labels,
        pairs=pairs,
    )


def _batch(gen: torch.Generator) -> PolicyBatch:
    obs = torch.randn(N, OBS, generator=gen)
    return PolicyBatch(
        obs=obs,
        acts=torch.randn(N, ACT, generator=gen) * 0.5,
        next_obs=obs + 0.1,
        dones=torch.zeros(N),
        rews=torch.zeros(N),
    )


def _method(algo: str, penalty: float, seed: int = 0, bonus: float = 0.0):
    gen = torch.Generator().manual_seed(seed)
    params = dataclasses.replace(
        AlgoParams(),
        disc_grad_penalty=penalty,
        disc_entropy_bonus=bonus,
        disc_updates=5,
        classifier_steps=20,
        assess_pretrain_steps=5,
    )
    return prepared(algo, _demos(gen), params, seed=seed), _batch(gen)


def test_penalty_is_the_squared_slope_in_normalised_units():
    method, batch = _method("gail", 1.0)
    linear = nn.Linear(OBS + ACT, 1)
    method.disc = linear
    idx = torch.arange(64)
    penalty = method.gradient_penalty(batch, idx, idx)
    # logit = w . z + b with z the normalised input: slope w wherever it is read.
    assert penalty.item() == pytest.approx(linear.weight.pow(2).sum().item(), rel=1e-5)


@pytest.mark.parametrize("algo", sorted(METHODS))
def test_every_method_reports_the_penalty_and_it_flattens_the_logit(algo):
    def slope_after(penalty: float) -> tuple[float, dict[str, float]]:
        method, batch = _method(algo, penalty)
        for _ in range(20):
            metrics = method.update(batch, 0.5)
        idx = torch.arange(N)
        return method.gradient_penalty(batch, idx, idx).item(), metrics

    free, free_metrics = slope_after(0.0)
    held, held_metrics = slope_after(10.0)
    assert "disc/grad_penalty" not in free_metrics
    assert np.isfinite(held_metrics["disc/grad_penalty"])
    assert held < 0.5 * free


def test_entropy_is_the_binary_entropy_of_d():
    logits = torch.tensor([-30.0, -2.0, 0.0, 1.5, 30.0])  # float32: +-30 saturate
    d, not_d = torch.sigmoid(logits.double()), torch.sigmoid(-logits.double())
    expected = -(d * d.log() + not_d * not_d.log())
    assert torch.allclose(output_entropy(logits).double(), expected, atol=1e-6)
    assert output_entropy(torch.zeros(1)).item() == pytest.approx(np.log(2))


@pytest.mark.parametrize("algo", sorted(METHODS))
def test_the_entropy_bonus_keeps_d_on_policy_samples_from_saturating(algo):
    def medians(bonus: float) -> tuple[list[float], dict[str, float]]:
        method, batch = _method(algo, 0.0, bonus=bonus)
        rows = [method.update(batch, 0.5) for _ in range(40)]
        return [r["disc/policy_median"] for r in rows], rows[-1]

    free, free_last = medians(0.0)
    held, held_last = medians(0.5)
    assert "disc/entropy" not in free_last and 0 < held_last["disc/entropy"] < 0.7
    assert max(held) < min(0.92, max(free))  # beta z D = 1: D near 0.9 at most
