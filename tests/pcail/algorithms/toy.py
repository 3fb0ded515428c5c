"""Toy demonstrations, policy batches and prepared methods for the method tests."""

from __future__ import annotations

import numpy as np
import torch

from pcail.algorithms import METHODS, MethodContext
from pcail.algorithms.base import AdversarialMethod
from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.config import AlgoParams


def demo_tensors(
    obs: torch.Tensor, acts: torch.Tensor, labels: torch.Tensor | None = None
) -> DemoTensors:
    """Demonstrations without episode ends or pairs, next state = state;
    unlabeled unless ``labels`` (NaN where unlabeled) are given."""
    n = len(obs)
    return DemoTensors(
        obs=obs,
        acts=acts,
        next_obs=obs,
        dones=torch.zeros(n),
        labels=torch.full((n,), float("nan")) if labels is None else labels,
        pairs=torch.zeros((0, 2), dtype=torch.long),
    )


def policy_batch(obs: torch.Tensor, acts: torch.Tensor) -> PolicyBatch:
    """Policy samples that never end an episode, next state = state."""
    n = len(obs)
    return PolicyBatch(
        obs=obs, acts=acts, next_obs=obs, dones=torch.zeros(n), rews=torch.zeros(n)
    )


def prepared(
    algo: str,
    demos: DemoTensors,
    params: AlgoParams,
    policy_log_prob=lambda obs, acts: -0.5 * acts.pow(2).sum(1),
    seed: int = 0,
) -> AdversarialMethod:
    """``algo`` on ``demos``, seeded and prepared; the label fraction is the
    share of labeled rows and the progress scale is (0, 1)."""
    ctx = MethodContext(
        params=params,
        label_fraction=float(torch.isfinite(demos.labels).float().mean()),
        gamma=0.99,
        policy_log_prob=policy_log_prob,
        rng=np.random.default_rng(seed),
        log=lambda line: None,
        return_range=(0.0, 1.0),
    )
    torch.manual_seed(seed)
    method = METHODS[algo](demos, ctx)
    method.prepare()
    return method
