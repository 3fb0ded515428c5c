"""``disc/labeled_{optimal,suboptimal}_median``: where D puts the labeled
demonstrations, beside ``disc/policy_median``."""

from __future__ import annotations

import pytest
import torch

from pcail.algorithms.base import label_groups
from pcail.config import AlgoParams
from tests.pcail.algorithms.toy import demo_tensors, policy_batch, prepared

N = 300


def _method(labels: torch.Tensor, algo: str = "gail"):
    gen = torch.Generator().manual_seed(0)
    demos = demo_tensors(
        torch.randn(N, 2, generator=gen), torch.randn(N, 1, generator=gen), labels
    )
    return prepared(algo, demos, AlgoParams(disc_updates=1, classifier_steps=5))


def _batch():
    return policy_batch(
        torch.randn(N, 2, generator=torch.Generator().manual_seed(1)),
        torch.zeros(N, 1),
    )


def test_medians_of_each_labeled_class_before_the_update():
    labels = torch.full((N,), float("nan"))
    labels[:40], labels[40:100] = 1.0, 0.0
    method = _method(labels, "2iwil")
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
    labels[100:200] = torch.linspace(0.0, 1.0, 100)
    zeros = torch.zeros(N, 1)
    groups = label_groups(demo_tensors(zeros, zeros, labels), most=10)
    # 50 rows per class, at most 10 each: every fifth
    assert groups["suboptimal"].tolist() == list(range(100, 150, 5))
    assert groups["optimal"].tolist() == list(range(150, 200, 5))
    assert label_groups(demo_tensors(zeros, zeros)) == {}


def test_no_labels_no_metric():
    method = _method(torch.full((N,), float("nan")))
    metrics = method.update(_batch(), None)
    assert not any(k.startswith("disc/labeled_") for k in metrics)
