"""PCAIL's dual-score assessor (paper, Sec. IV-A).

A shared encoder ``f(s, a)`` (3 x 64, tanh) feeds a confidence head ``g``
(sigmoid: ``c = sigmoid(g(f))``, the immediate quality of a demonstration)
and a promise head ``h`` (raw; ``p = sigmoid(h(f))``, Eq. 7, its value for the
policy's progress).

Confidence loss (Eq. 4-6)::

    L_conf = BCE(c, y) on D_L
           + lambda_cons * mean over consecutive (t, t+1) in D_U of (c_t - c_{t+1})^2

Datasets of bare pairs have no consecutive steps, hence no consistency term.
Promise loss: ``MSE(h, Delta)`` on the anchors that carry a target
(:mod:`pcail.algorithms.promise`).
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from pcail.algorithms.demos import DemoTensors
from pcail.algorithms.networks import HIDDEN, FixedNormalizer, mlp


def consistency_loss(conf: torch.Tensor, pairs: torch.Tensor) -> torch.Tensor:
    """Mean squared difference of ``conf`` between the steps of each pair (Eq. 5)."""
    if len(pairs) == 0:
        return conf.new_zeros(())
    return ((conf[pairs[:, 0]] - conf[pairs[:, 1]]) ** 2).mean()


class DualScoreAssessor(nn.Module):
    """Encoder with a confidence and an optional promise head."""

    def __init__(self, demos: DemoTensors, with_promise: bool = True) -> None:
        super().__init__()
        x = torch.cat([demos.obs, demos.acts], 1)
        self.norm = FixedNormalizer(x)
        self.encoder = nn.Sequential(
            mlp(x.shape[1], HIDDEN[-1], HIDDEN[:-1]), nn.Tanh()
        )
        self.conf_head = nn.Linear(HIDDEN[-1], 1)
        self.promise_head = nn.Linear(HIDDEN[-1], 1) if with_promise else None

    def features(self, x: torch.Tensor) -> torch.Tensor:
        return self.encoder(self.norm(x))

    def conf_logits(self, x: torch.Tensor) -> torch.Tensor:
        return self.conf_head(self.features(x)).squeeze(1)

    def promise_raw(self, x: torch.Tensor) -> torch.Tensor:
        assert self.promise_head is not None
        return self.promise_head(self.features(x)).squeeze(1)


class AssessorTrainer:
    """Adam steps on the confidence and promise losses of a DualScoreAssessor."""

    def __init__(
        self,
        assessor: DualScoreAssessor,
        demos: DemoTensors,
        lr: float,
        lambda_cons: float,
        rng: np.random.Generator,
        batch_size: int = 256,
    ) -> None:
        self.assessor, self.demos, self.rng = assessor, demos, rng
        self.lambda_cons, self.batch_size = lambda_cons, batch_size
        self.x = torch.cat([demos.obs, demos.acts], 1)
        self.labeled = demos.labeled
        # Consistency pairs inside D_U: both steps unlabeled.
        pairs = demos.pairs
        if len(pairs):
            unl = torch.isnan(demos.labels)
            pairs = pairs[unl[pairs[:, 0]] & unl[pairs[:, 1]]]
        self.pairs = pairs
        # A sampled pair batch is scored flat as [t, t+1, t, t+1, ...].
        self._adjacent = torch.arange(2 * batch_size, device=self.x.device).view(-1, 2)
        self.opt = torch.optim.Adam(assessor.parameters(), lr=lr)

    def _pick(self, n: int) -> torch.Tensor:
        """``batch_size`` positions in ``range(n)``, with replacement."""
        i = self.rng.integers(0, n, size=self.batch_size)
        return torch.as_tensor(i, device=self.x.device)

    def conf_step(self) -> tuple[float, float]:
        """One step of Eq. 4-6; returns (BCE, consistency)."""
        idx = self.labeled[self._pick(len(self.labeled))]
        logits = self.assessor.conf_logits(self.x[idx])
        conf_loss = F.binary_cross_entropy_with_logits(logits, self.demos.labels[idx])
        cons = conf_loss.new_zeros(())
        if len(self.pairs) and self.lambda_cons > 0:
            pairs = self.pairs[self._pick(len(self.pairs))]
            conf = torch.sigmoid(self.assessor.conf_logits(self.x[pairs.reshape(-1)]))
            cons = consistency_loss(conf, self._adjacent)
        loss = conf_loss + self.lambda_cons * cons
        self.opt.zero_grad()
        loss.backward()
        self.opt.step()
        return conf_loss.item(), cons.item()

    def promise_step(self, anchors: torch.Tensor, target: torch.Tensor) -> float:
        """One MSE step of the promise head toward ``target`` on ``anchors``."""
        pick = self._pick(len(anchors))
        pred = self.assessor.promise_raw(self.x[anchors[pick]])
        loss = F.mse_loss(pred, target[pick])
        self.opt.zero_grad()
        loss.backward()
        self.opt.step()
        return loss.item()

    @torch.no_grad()
    def scores(self, idx: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """``(c, p)`` of the demonstrations ``idx`` (p None without promise head)."""
        feats = self.assessor.features(self.x[idx])
        c = torch.sigmoid(self.assessor.conf_head(feats).squeeze(1))
        head = self.assessor.promise_head
        p = None if head is None else torch.sigmoid(head(feats).squeeze(1))
        return c, p
