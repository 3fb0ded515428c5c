"""A run's learned reward as a file that needs no pcail class to load.

At the end of an adversarial run the method's reward
``r(s, a, s', done)`` (``-log D(s, a)``, Eq. 14; AIRL's shaped
``f(s, a, s')``) is exported with :func:`torch.export.export` into
``reward.pt2``: the discriminator's weights, its input normalisation and the
method's reward formula as one graph over a batch of any size, in raw
(unnormalised) observations and actions clipped to the action space. That
is the reward the generator saw before the running scale
(``ppo.norm_reward``) divided it. :func:`load_reward` rebuilds it as a numpy
callable; ``reward.json`` beside it records the method, the widths and the
formula. AIRL's file holds ``f`` itself, the reward its paper recovers:
its ``-log D = log(1 + pi(a|s) e^-f)`` depends on the policy too.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

REWARD_FILE = "reward.pt2"
REWARD_META = "reward.json"


class _RewardGraph(nn.Module):
    """``forward(obs, acts, next_obs, dones)`` = the method's ``reward`` on raw
    transitions (AIRL's: its ``shaped_reward`` f, since its ``-log D`` also
    reads the current policy's ``log pi``). With ``absorbing`` the method
    reads observations in the absorbing-state encoding
    (:mod:`pcail.trainer.absorbing`: a last column, 0 on real states; a
    terminal step leads to ``s_a``, the flag alone, or with ``by_end`` the
    step's own observation and the flag, with ``done`` 0), so the graph
    encodes them first; the reward is the step's own, without the absorbing
    state's value that PPO adds on termination."""

    def __init__(self, method: Any, absorbing: bool, by_end: bool) -> None:
        super().__init__()
        self.method = method
        self.absorbing = absorbing
        self.by_end = by_end

    def forward(
        self,
        obs: torch.Tensor,
        acts: torch.Tensor,
        next_obs: torch.Tensor,
        dones: torch.Tensor,
    ) -> torch.Tensor:
        reward = getattr(self.method, "shaped_reward", self.method.reward)
        if not self.absorbing:
            return reward(obs, acts, next_obs, dones)
        zero = torch.zeros_like(obs[:, :1])
        kept = obs if self.by_end else torch.zeros_like(next_obs)
        s_a = torch.cat([kept, torch.ones_like(zero)], 1)
        ends = (dones > 0.5).unsqueeze(1)
        next_in = torch.where(ends, s_a, torch.cat([next_obs, zero], 1))
        return reward(torch.cat([obs, zero], 1), acts, next_in, torch.zeros_like(dones))


def save_reward(
    method: Any,
    out_dir: Path,
    obs_dim: int,
    act_dim: int,
    absorbing: bool = False,
    by_end: bool = False,
) -> Path:
    """Export ``method.reward`` into ``out_dir/reward.pt2`` (and ``reward.json``).

    Args:
        method: A trained :class:`~pcail.algorithms.base.AdversarialMethod`.
        out_dir: The run folder.
        obs_dim: Observation width of the task.
        act_dim: Action width.
        absorbing: Whether the method reads the absorbing-state encoding.
        by_end: Whether each terminal state has an absorbing state of its own.

    Returns:
        The path of the exported reward.
    """
    device = next(method.parameters()).device
    example = (
        torch.zeros(4, obs_dim, device=device),
        torch.zeros(4, act_dim, device=device),
        torch.zeros(4, obs_dim, device=device),
        torch.zeros(4, device=device),
    )
    batch = torch.export.Dim("batch", min=1)
    graph = _RewardGraph(method, absorbing, by_end).eval()
    program = torch.export.export(
        graph, example, dynamic_shapes=tuple({0: batch} for _ in example)
    )
    path = out_dir / REWARD_FILE
    torch.export.save(program, path)
    meta = {
        "algo": method.name,
        "obs_dim": obs_dim,
        "act_dim": act_dim,
        "inputs": ["obs", "acts", "next_obs", "dones"],
        "absorbing": absorbing,
        "absorbing_by_end": by_end,
        "formula": "f(s, a, s') = g(s, a) + gamma (1 - done) h(s') - h(s)"
        if hasattr(method, "shaped_reward")
        else "-log D(s, a)",
    }
    (out_dir / REWARD_META).write_text(json.dumps(meta, indent=2))
    return path


class LearnedReward:
    """A run's learned reward: ``reward(obs, acts, next_obs, dones) -> (B,)``.

    Inputs are numpy arrays (or anything ``np.asarray`` takes): ``obs`` and
    ``next_obs`` (B, obs_dim), ``acts`` (B, act_dim), ``dones`` (B,).
    """

    def __init__(self, program: Any, meta: dict[str, Any]) -> None:
        self._module = program.module()
        self.algo: str = meta["algo"]
        self.obs_dim: int = int(meta["obs_dim"])
        self.act_dim: int = int(meta["act_dim"])

    def __call__(
        self,
        obs: np.ndarray,
        acts: np.ndarray,
        next_obs: np.ndarray,
        dones: np.ndarray,
    ) -> np.ndarray:
        def t(x: Any, width: int | None, name: str) -> torch.Tensor:
            arr = np.asarray(x, dtype=np.float32)
            if width is not None and (arr.ndim != 2 or arr.shape[1] != width):
                raise ValueError(
                    f"{name} must be (batch, {width}), got shape {arr.shape}"
                )
            return torch.as_tensor(arr)

        obs_t = t(obs, self.obs_dim, "obs")
        with torch.no_grad():
            out = self._module(
                obs_t,
                t(acts, self.act_dim, "acts"),
                t(next_obs, self.obs_dim, "next_obs"),
                t(dones, None, "dones").reshape(len(obs_t)),
            )
        return out.numpy()


def load_reward(run_dir: str | Path) -> LearnedReward:
    """The learned reward of a finished adversarial run.

    Raises:
        FileNotFoundError: When the folder holds no exported reward (a BC run,
            or one that did not finish).
    """
    run_dir = Path(run_dir)
    path = run_dir / REWARD_FILE
    if not path.is_file():
        raise FileNotFoundError(
            f"{run_dir}: no {REWARD_FILE}; only a finished adversarial run "
            "(not bc or bc-conf) has a learned reward"
        )
    meta = json.loads((run_dir / REWARD_META).read_text())
    return LearnedReward(torch.export.load(path), meta)
