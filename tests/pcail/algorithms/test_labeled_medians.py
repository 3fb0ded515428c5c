"""``disc/labeled_{optimal,suboptimal}_median``: where D puts the labeled
demonstrations, beside ``disc/policy_median``."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from pcail.algorithms import METHODS, MethodContext
from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.config import AlgoParams

N = 300


def _method(labels: torch.Tensor, algo: str = "gail"):
    gen = torch.Generator().manual_seed(0)
    obs = torch.randn(N, 2, generator=gen)
    demos = DemoTensors(
        obs=obs,
        acts=torch.randn(N, 1, generator=gen),
        next_obs=obs,
        dones=torch.zeros(N),
        labels=labels,
        pairs=torch.zeros((0, 2), dtype=torch.long),
    )
    ctx = MethodContext(
        params=AlgoParams(disc_updates=1, classifier_steps=5),
        label_fraction=float(torch.isfinite(labels).float().mean()),
        gamma=0.99,
        policy_log_prob=lambda o, a: -0.5 * a.pow(2).sum(1),
        rng=np.random.default_rng(0),
        log=lambda line: None,
    )
    torch.manual_seed(0)
    method = METHODS[algo](demos, ctx)
    method.prepare()
    return method


def _batch() -> PolicyBatch:
    obs = torch.randn(N, 2, generator=torch.Generator().manual_seed(1))
    return PolicyBatch(
        obs=obs,
        acts=torch.zeros(N, 1),
        next_obs=obs,
        dones=torch.zeros(N),
        rews=torch.zeros(N),
    )


def test_medians_of_each_labeled_class_before_the_update():
    labels = torch.full((N,), float("nan"))
    labels[:40], labels[40:100] = 1.0, 0.0
    method = _method(labels)
    with torch.no_grad():
        d = torch.sigmoid(method.expert_logits(torch.arange(N)))
    metrics = method.update(_batch(), None)
    assert metrics["disc/labeled_optimal_median"] == pytest.approx(
        float(d[:40].median())
    )
    assert metrics["disc/labeled_suboptimal_median"] == pytest.approx(
        float(d[40:100].median())
    )


def test_soft_labels_split_at_one_half_and_rows_are_capped():
    labels = torch.full((N,), float("nan"))
    labels[:100] = torch.linspace(0.0, 1.0, 100)
    method = _method(labels, "2iwil")
    with torch.no_grad():
        d = torch.sigmoid(method.expert_logits(torch.arange(N)))
    out = method.labeled_medians(most=10)
    high = torch.arange(100)[labels[:100] >= 0.5]
    low = torch.arange(100)[labels[:100] < 0.5]
    assert out["disc/labeled_optimal_median"] == pytest.approx(
        float(d[high[::5]].median())
    )
    assert out["disc/labeled_suboptimal_median"] == pytest.approx(
        float(d[low[::5]].median())
    )


def test_no_labels_no_metric():
    method = _method(torch.full((N,), float("nan")))
    metrics = method.update(_batch(), None)
    assert not any(k.startswith("disc/labeled_") for k in metrics)
