"""Demonstrations as the methods see them: tensors on the training device."""

from __future__ import annotations

import dataclasses

import numpy as np
import torch


@dataclasses.dataclass
class DemoTensors:
    """``D_E = D_L u D_U`` on a device.

    Attributes:
        obs, acts: (N, d) demonstrations, actions clipped to the action space.
        next_obs: (N, d) or None; rows with unknown next state are NaN.
        dones: (N,) float, 1 where the step terminated the episode.
        labels: (N,) float in [0, 1], NaN where unlabeled.
        pairs: (P, 2) long indices ``(t, t+1)`` of consecutive steps inside a
            trajectory; empty for datasets of bare pairs.
        n_absorbing: rows at the end that are absorbing states, not steps
            (pcail.trainer.absorbing); the first ``n_steps`` rows are the
            dataset's own.
    """

    obs: torch.Tensor
    acts: torch.Tensor
    next_obs: torch.Tensor | None
    dones: torch.Tensor
    labels: torch.Tensor
    pairs: torch.Tensor
    n_absorbing: int = 0

    def __len__(self) -> int:
        return len(self.obs)

    @property
    def n_steps(self) -> int:
        """The dataset's own rows (absorbing rows left out)."""
        return len(self) - self.n_absorbing

    @property
    def labeled(self) -> torch.Tensor:
        """Indices of labeled samples."""
        return torch.nonzero(~torch.isnan(self.labels)).squeeze(1)

    @property
    def unlabeled(self) -> torch.Tensor:
        return torch.nonzero(torch.isnan(self.labels)).squeeze(1)

    def sample(
        self, n: int, rng: np.random.Generator, among: torch.Tensor | None = None
    ) -> torch.Tensor:
        """``n`` indices drawn uniformly with replacement (from ``among`` if given)."""
        pool = len(self) if among is None else len(among)
        idx = torch.as_tensor(rng.integers(0, pool, size=n), device=self.obs.device)
        return idx if among is None else among[idx]


@dataclasses.dataclass
class PolicyBatch:
    """One iteration's policy samples (raw observations, clipped actions).

    ``rews`` are the learned rewards ``-log D`` given during collection.
    """

    obs: torch.Tensor
    acts: torch.Tensor
    next_obs: torch.Tensor
    dones: torch.Tensor
    rews: torch.Tensor

    def __len__(self) -> int:
        return len(self.obs)
