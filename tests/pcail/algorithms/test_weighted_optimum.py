"""Where the confidence-weighted losses put D: with demonstration density
``p_E``, policy density ``p_pi`` and confidence ``c``, PN-GAIL's
``E_pi BCE(D, 1) + E_E[c BCE(D, 0) + (1 - c) BCE(D, 1)]`` and PCAIL\\D's
``E_pi (D - 1)^2 + E_E (D - (1 - c))^2`` share the optimum

    D*(x) = (p_pi + (1 - c) p_E) / (p_pi + p_E),

so on a policy that reproduces the demonstrations exactly D* = 1 - c / 2,
above 0.95 wherever c < 0.1 (docs/benchmarks.md, "Discriminator")."""

from __future__ import annotations

import pytest
import torch

from pcail.config import AlgoParams
from tests.pcail.algorithms.toy import demo_tensors, policy_batch, prepared

N = 256


def _trained_median(algo: str, c: float) -> float:
    gen = torch.Generator().manual_seed(0)
    obs, acts = torch.randn(N, 2, generator=gen), torch.randn(N, 1, generator=gen)
    labels = torch.full((N,), float("nan"))
    labels[:32], labels[32:64] = 1.0, 0.0
    params = AlgoParams(
        disc_lr=3e-3, disc_updates=300, classifier_steps=5, assess_pretrain_steps=5
    )
    method = prepared(algo, demo_tensors(obs, acts, labels), params)
    conf = torch.full((N,), c)
    if algo == "pngail":
        method.conf = conf
    else:  # PCAIL\D's targets are 1 - c
        method.sample_targets = lambda idx: 1.0 - conf[idx]
    batch = policy_batch(obs, acts)  # the demonstrations themselves: p_pi = p_E
    method.update(batch, 0.5)
    return method.policy_median(batch)


@pytest.mark.parametrize("algo", ["pngail", "pcail-d"])
@pytest.mark.parametrize("c", [1.0, 0.5, 0.04])
def test_a_policy_that_copies_the_demonstrations_reads_one_minus_half_c(algo, c):
    assert _trained_median(algo, c) == pytest.approx(1.0 - c / 2, abs=0.01)
