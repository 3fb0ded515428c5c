"""WGAIL's demonstration weights and their effective sample size."""

from __future__ import annotations

import pytest
import torch

from pcail.algorithms.wgail import effective_share
from pcail.config import AlgoParams
from tests.pcail.algorithms.toy import demo_tensors, policy_batch, prepared

N = 400


def test_effective_share_closed_form():
    assert effective_share(torch.ones(N)) == pytest.approx(1.0)
    one_hot = torch.zeros(N)
    one_hot[7] = N
    assert effective_share(one_hot) == pytest.approx(1.0 / N)
    half = torch.cat([torch.full((N // 2,), 2.0), torch.zeros(N // 2)])
    assert effective_share(half) == pytest.approx(0.5)


def test_weights_narrow_and_the_share_says_by_how_much():
    gen = torch.Generator().manual_seed(0)
    # the policy prefers small actions, so the weights are not uniform
    demos = demo_tensors(
        torch.randn(N, 3, generator=gen), torch.linspace(-2.0, 2.0, N).unsqueeze(1)
    )
    params = AlgoParams(wgail_every=1, wgail_until=10, disc_updates=2)
    method = prepared(
        "wgail", demos, params, policy_log_prob=lambda o, a: -2.0 * a.pow(2).sum(1)
    )
    batch = policy_batch(torch.randn(N, 3, generator=gen), torch.zeros(N, 1))
    first = method.update(batch, None)
    assert first["assess/weight_ess"] == pytest.approx(1.0)  # plain GAIL at first
    second = method.update(batch, None)
    w = method.weight.double()
    assert w.mean() == pytest.approx(1.0)
    # with mean-1 weights the share is 1 / E[w^2]
    assert second["assess/weight_ess"] == pytest.approx(float(1.0 / w.pow(2).mean()))
    assert second["assess/weight_max"] == pytest.approx(float(w.max()))
    assert second["assess/weight_ess"] < 0.9  # exp(-a^2) over [-2, 2]
