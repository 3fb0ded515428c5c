"""Where the confidence-weighted losses put D: with demonstration density
``p_E``, policy density ``p_pi`` and confidence ``c``, PN-GAIL's
``E_pi BCE(D, 1) + E_E[c BCE(D, 0) + (1 - c) BCE(D, 1)]`` and PCAIL\\D's
``E_pi (D - 1)^2 + E_E (D - (1 - c))^2`` share the optimum

    D*(x) = (p_pi + (1 - c) p_E) / (p_pi + p_E),

so on a policy that reproduces the demonstrations exactly D* = 1 - c / 2,
above 0.95 wherever c < 0.1 (docs/benchmarks.md, "Discriminator")."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from pcail.algorithms import METHODS, MethodContext
from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.config import AlgoParams

N = 256


def _trained_median(algo: str, c: float) -> float:
    gen = torch.Generator().manual_seed(0)
    obs, acts = torch.randn(N, 2, generator=gen), torch.randn(N, 1, generator=gen)
    labels = torch.full((N,), float("nan"))
    labels[:32], labels[32:64] = 1.0, 0.0
    demos = DemoTensors(
        obs=obs,
        acts=acts,
        next_obs=obs,
        dones=torch.zeros(N),
        labels=labels,
        pairs=torch.zeros((0, 2), dtype=torch.long),
    )
    params = dataclasses.replace(
        AlgoParams(),
        disc_lr=3e-3,
        disc_updates=300,
        classifier_steps=5,
        assess_pretrain_steps=5,
    )
    ctx = MethodContext(
        params=params,
        label_fraction=64 / N,
        gamma=0.99,
        policy_log_prob=lambda o, a: -0.5 * a.pow(2).sum(1),
        rng=np.random.default_rng(0),
        log=lambda line: None,
        return_range=(0.0, 1.0),
    )
    torch.manual_seed(0)
    method = METHODS[algo](demos, ctx)
    method.prepare()
    conf = torch.full((N,), c)
    if algo == "pngail":
        method.conf = conf
    else:  # PCAIL\D's targets are 1 - c
        method.sample_targets = lambda idx: 1.0 - conf[idx]
    # the policy's samples are the demonstrations themselves: p_pi = p_E
    batch = PolicyBatch(
        obs=obs, acts=acts, next_obs=obs, dones=torch.zeros(N), rews=torch.zeros(N)
    )
    method.update(batch, 0.5)
    return method.update(batch, 0.5)["disc/policy_median"]


@pytest.mark.parametrize("algo", ["pngail", "pcail-d"])
@pytest.mark.parametrize("c", [1.0, 0.5, 0.04])
def test_a_policy_that_copies_the_demonstrations_reads_one_minus_half_c(algo, c):
    assert _trained_median(algo, c) == pytest.approx(1.0 - c / 2, abs=0.01)
