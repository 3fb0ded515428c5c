"""PN-GAIL: positive-negative GAIL (Wang et al.).

With ``c`` the semi-supervised confidence (as in 2IWIL), every demonstration
is expert with weight ``c`` and non-expert with weight ``1 - c``::

    E_pi BCE(D, 1) + E_E[c BCE(D, 0)] + E_E[(1 - c) BCE(D, 1)]

From the authors' public code: the positive/negative split of the
demonstrations by confidence. Differences: PPO instead of TRPO, the shared
3 x 64 networks, 2IWIL's classifier for ``c``.
"""

from __future__ import annotations

import torch

from pcail.algorithms.base import bce
from pcail.algorithms.twoiwil import TwoIWIL


class PNGAIL(TwoIWIL):
    """Demonstrations split into positive and negative by their confidence."""

    name = "pngail"

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        c = self.conf[exp_idx]
        return (
            bce(pol_logits, 1.0).mean()
            + (c * bce(exp_logits, 0.0)).mean()
            + ((1 - c) * bce(exp_logits, 1.0)).mean()
        )
