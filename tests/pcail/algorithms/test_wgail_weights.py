"""WGAIL's demonstration weights and their effective sample size."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from pcail.algorithms import METHODS, MethodContext
from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.algorithms.wgail import effective_share
from pcail.config import AlgoParams

N = 400


def test_effective_share_closed_form():
    assert effective_share(torch.ones(N)) == pytest.approx(1.0)
    one_hot = torch.zeros(N)
    one_hot[7] = N
    assert effective_share(one_hot) == pytest.approx(1.0 / N)
    half = torch.cat([torch.full((N // 2,), 2.0), torch.zeros(N // 2)])
    assert effective_share(half) == pytest.approx(0.5)


def _wgail() -> tuple[torch.nn.Module, PolicyBatch]:
    gen = torch.Generator().manual_seed(0)
    obs = torch.randn(N, 3, generator=gen)
    # the policy prefers small actions, so the weights are not uniform
    acts = torch.linspace(-2.0, 2.0, N).unsqueeze(1)
    demos = DemoTensors(
        obs=obs,
        acts=acts,
        next_obs=obs,
        dones=torch.zeros(N),
        labels=torch.full((N,), float("nan")),
        pairs=torch.zeros((0, 2), dtype=torch.long),
    )
    params = dataclasses.replace(
        AlgoParams(), wgail_every=1, wgail_until=10, disc_updates=2
    )
    ctx = MethodContext(
        params=params,
        label_fraction=0.0,
        gamma=0.99,
        policy_log_prob=lambda o, a: -2.0 * a.pow(2).sum(1),
        rng=np.random.default_rng(0),
        log=lambda line: None,
    )
    torch.manual_seed(0)
    method = METHODS["wgail"](demos, ctx)
    method.prepare()
    pol = torch.randn(N, 3, generator=gen)
    batch = PolicyBatch(
        obs=pol,
        acts=torch.zeros(N, 1),
        next_obs=pol,
        dones=torch.zeros(N),
        rews=torch.zeros(N),
    )
    return method, batch


def test_weights_narrow_and_the_share_says_by_how_much():
    method, batch = _wgail()
    first = method.update(batch, None)
    assert first["assess/weight_ess"] == pytest.approx(1.0)  # plain GAIL at first
    second = method.update(batch, None)
    w = method.weight.double()
    assert w.mean() == pytest.approx(1.0)
    expected = float(w.sum() ** 2 / (N * (w**2).sum()))
    assert second["assess/weight_ess"] == pytest.approx(expected)
    assert second["assess/weight_max"] == pytest.approx(float(w.max()))
    assert second["assess/weight_ess"] < 0.9  # exp(-a^2) over [-2, 2]
