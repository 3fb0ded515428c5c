"""Confidence-weighted behavioural cloning (``bc-conf``): the strong simple baseline.

Each demonstration ``i`` gets the confidence ``c_i`` that 2IWIL uses
(:func:`pcail.algorithms.confidence.estimate_confidence`: labeled samples
keep their label, the others get the semi-supervised classifier's
``sigmoid(g(s_i, a_i))``), and the policy maximises the confidence-weighted
likelihood of Eq. 2::

    L(pi) = -(1 / N) sum_i w_i log pi(a_i | s_i),   w_i = c_i / mean_j c_j

estimated on uniform minibatches, so that the expected minibatch loss is
``E_{i ~ c}[-log pi(a_i | s_i)]``: cloning the demonstrations drawn in
proportion to their confidence. With near-binary confidences this is BC on
the demonstrations judged optimal; with all ``c_i`` equal it is plain BC.
The classifier uses the 2IWIL hyper-parameters (``classifier_steps``,
``disc_lr``), so both methods see the same confidence.
"""

from __future__ import annotations

import numpy as np
import torch

from pcail.algorithms.base import MethodError
from pcail.algorithms.bc import BCLearner
from pcail.algorithms.confidence import estimate_confidence
from pcail.algorithms.demos import DemoTensors
from pcail.config import AlgoParams


def confidence_weights(
    demos: DemoTensors,
    label_fraction: float,
    params: AlgoParams,
    rng: np.random.Generator,
) -> torch.Tensor:
    """The 2IWIL confidence ``c`` of every demonstration (labels kept where given).

    Raises:
        MethodError: When no demonstration is labeled.
    """
    if len(demos.labeled) == 0:
        raise MethodError(
            "bc-conf needs labeled demonstrations: give a label_file or a "
            "label_fraction > 0 on a dataset with ground-truth confidence"
        )
    return estimate_confidence(
        demos, label_fraction, params.classifier_steps, params.disc_lr, rng
    )


class ConfidenceWeightedBC(BCLearner):
    """Adam steps of the confidence-weighted negative log-likelihood."""

    def __init__(
        self,
        policy: torch.nn.Module,
        obs: torch.Tensor,
        acts: torch.Tensor,
        confidence: torch.Tensor,
        lr: float,
        batch_size: int,
        rng: np.random.Generator,
    ) -> None:
        super().__init__(policy, obs, acts, lr, batch_size, rng)
        self.confidence = confidence
        self.weights = confidence / confidence.mean().clamp_min(1e-8)

    def step(self) -> float:
        idx = torch.as_tensor(
            self.rng.integers(0, len(self.obs), self.batch_size), device=self.obs.device
        )
        dist = self.policy.get_distribution(self.obs[idx])  # type: ignore[operator]
        nll = -(self.weights[idx] * dist.log_prob(self.acts[idx])).mean()
        self.opt.zero_grad()
        nll.backward()
        self.opt.step()
        return float(nll.item())
