"""Semi-supervised confidence classifier shared by 2IWIL and PN-GAIL.

Step 1 of 2IWIL (Wu et al., 2019): a classifier ``g(s, a)`` (logit) is fit on
the labeled set ``D_L`` with confidences ``r`` and the unlabeled set ``D_U``
by minimising the unbiased semi-confidence risk with the logistic loss
``l(z, +1) = log(1 + exp(-z))``, ``l(z, -1) = log(1 + exp(z))`` and class
prior ``beta = 1 - label_fraction``. When the labeled confidences mean
above 0.5 the risk is written around the positive class::

    R = E_L[(1 - r) l(g, -1)] + { E_L[(r - beta) l(g, +1)] + beta E_U[l(g, +1)] }

otherwise around the negative class::

    R = E_L[r l(g, +1)] + { E_L[(1 - beta - r) l(g, -1)] + beta E_U[l(g, -1)] }

and the bracketed part, which can go negative on finite samples, is clamped
at 0 (the non-negative correction). Taken from the 2IWIL authors' public
code (``loss.py``, ``CULoss`` with ``non=True``); differences: per-sample
weights inside the means (their code multiplies already-averaged losses),
the shared 3 x 64 tanh MLP instead of their network, Adam for
``classifier_steps`` steps on minibatches of 256. Labeled samples keep their
own value; the classifier's ``sigmoid(g)`` is the confidence of the rest.
"""

from __future__ import annotations

import numpy as np
import torch
from torch.nn import functional as F

from pcail.algorithms.demos import DemoTensors
from pcail.algorithms.networks import FixedNormalizer, mlp


def semi_conf_risk(
    logits_l: torch.Tensor,
    conf: torch.Tensor,
    logits_u: torch.Tensor,
    beta: float,
    positive_side: bool,
) -> torch.Tensor:
    """The non-negative unbiased risk of the module docstring."""
    pos_l, neg_l = F.softplus(-logits_l), F.softplus(logits_l)
    if positive_side:
        fixed = ((1 - conf) * neg_l).mean()
        corrected = ((conf - beta) * pos_l).mean() + beta * F.softplus(-logits_u).mean()
    else:
        fixed = (conf * pos_l).mean()
        corrected = ((1 - beta - conf) * neg_l).mean() + beta * F.softplus(
            logits_u
        ).mean()
    return fixed + corrected.clamp_min(0.0)


def estimate_confidence(
    demos: DemoTensors,
    label_fraction: float,
    steps: int,
    lr: float,
    rng: np.random.Generator,
    batch_size: int = 256,
) -> torch.Tensor:
    """Confidence of every demonstration: labels where given, else ``sigmoid(g)``."""
    x = torch.cat([demos.obs, demos.acts], 1)
    net = torch.nn.Sequential(FixedNormalizer(x), mlp(x.shape[1], 1)).to(x.device)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    lab, unl = demos.labeled, demos.unlabeled
    conf_l = demos.labels[lab]
    beta = 1.0 - label_fraction
    positive_side = bool(conf_l.mean() > 0.5)
    pool_u = unl if len(unl) else lab
    for _ in range(steps):
        i = lab[torch.as_tensor(rng.integers(0, len(lab), batch_size), device=x.device)]
        j = pool_u[
            torch.as_tensor(rng.integers(0, len(pool_u), batch_size), device=x.device)
        ]
        loss = semi_conf_risk(
            net(x[i]).squeeze(1),
            demos.labels[i],
            net(x[j]).squeeze(1),
            beta,
            positive_side,
        )
        opt.zero_grad()
        loss.backward()
        opt.step()
    with torch.no_grad():
        conf = torch.sigmoid(net(x).squeeze(1))
    conf[lab] = conf_l
    return conf
