"""Absorbing states at episode ends (Kostrikov et al. 2019, DAC).

A learned reward ``r = -log D > 0`` on every step pays a policy for surviving:
a termination (the USV reaching its target, a hopper falling) gives up every
later step's reward, since nothing follows it (value 0). Instead, here a
terminated episode moves to an absorbing state ``s_a`` that it never leaves.
The discriminator scores ``s_a`` like any sample, on the policy's side (one
row per termination in the rollout) and on the demonstrations' (one row per
terminal step of the dataset, with that step's label), so its reward
``r_a = -log D(s_a)`` is learned: high where the demonstrators end their
episodes more often than the policy, low where the policy ends them more
often, and at the optimum ``D(s_a) = 1/2`` when both end them alike. To PPO
the terminating step is worth

    r(s_T, a_T) + gamma * r_a / (1 - gamma),

the closed form of staying in ``s_a`` forever; truncations bootstrap from the
critic as before.

Encoding (DAC's): observations gain a last column, 0 on every real state and
1 on ``s_a``, whose other entries and action are 0. A terminal transition's
next state is ``s_a`` and its ``done`` flag 0, so AIRL's potential ``h(s_a)``
is learned too. Demonstrations without terminal flags (2IWIL's pairs of
states and actions) add no row: their absorbing state then has policy
samples only, ``D(s_a)`` goes to 1 and ``r_a`` to 0, which is the value-0
treatment of ``episode_ends = "zero"``.

``episode_ends = "absorbing-by-end"`` (the project's option, not DAC's) gives
each terminal state an absorbing state of its own: ``s_a(s_T)`` is the
terminal step's observation with the flag set to 1 (action 0). The MDP is the
same up to that relabeling, so matching occupancies still imitates; but the
discriminator can now tell where an episode ended. DAC's single ``s_a`` is the
one input on which policy and demonstrations look alike, so while D separates
the policy's ordinary steps it reads ``s_a`` as the most expert-like state
(GAIL on the USV task: D(s_a) 0.58-0.68 against D(policy) 0.73-0.89), and any
end pays, a crash as much as reaching the target. With one absorbing state
per end, ending where the demonstrators end pays and ending where only the
policy ends (a collision the operators avoid) costs.
"""

from __future__ import annotations

import dataclasses

import torch

from pcail.algorithms.demos import DemoTensors


def with_flag(obs: torch.Tensor, flag: float = 0.0) -> torch.Tensor:
    """``obs`` with the absorbing column appended, set to ``flag``."""
    column = torch.full((len(obs), 1), flag, dtype=obs.dtype, device=obs.device)
    return torch.cat([obs, column], 1)


def absorbing_rows(
    n: int,
    obs_dim: int,
    act_dim: int,
    like: torch.Tensor,
    ends: torch.Tensor | None = None,
):
    """``n`` absorbing states ``(obs, acts)``; ``obs_dim`` counts the flag.
    With ``ends`` (``n`` terminal observations, without the flag) each row is
    the absorbing state of its own end (``"absorbing-by-end"``); without, all
    are DAC's one ``s_a``."""
    obs = torch.zeros(n, obs_dim, dtype=like.dtype, device=like.device)
    if ends is not None:
        obs[:, :-1] = ends
    obs[:, -1] = 1.0
    return obs, torch.zeros(n, act_dim, dtype=like.dtype, device=like.device)


def transitions_with_absorbing(
    obs: torch.Tensor,
    acts: torch.Tensor,
    next_obs: torch.Tensor,
    terminated: torch.Tensor,
    by_end: bool = False,
) -> dict[str, torch.Tensor]:
    """A batch of transitions in the absorbing encoding: real rows first (a
    terminal one leads to ``s_a``, ``done`` 0), then one ``s_a -> s_a`` row per
    termination, in the order of the terminal rows; ``by_end``: each end's own
    ``s_a(s_T)``."""
    ends = terminated > 0.5
    obs_a, next_a = with_flag(obs), with_flag(next_obs)
    n_end = int(ends.sum())
    kept = obs[ends] if by_end else None
    s_a, a_a = absorbing_rows(n_end, obs_a.shape[1], acts.shape[1], obs, kept)
    next_a[ends] = s_a
    return {
        "obs": torch.cat([obs_a, s_a]),
        "acts": torch.cat([acts, a_a]),
        "next_obs": torch.cat([next_a, s_a]),
        "dones": torch.zeros(len(obs) + n_end, dtype=obs.dtype, device=obs.device),
    }


def terminal_rewards(
    rews: torch.Tensor, terminated: torch.Tensor, gamma: float
) -> torch.Tensor:
    """The reward PPO gets per real step from the rewards of a batch made by
    :func:`transitions_with_absorbing` (real rows, then absorbing ones):
    ``r_t``, plus ``gamma r_a / (1 - gamma)`` on each terminating step."""
    n = len(terminated)
    out = rews[:n].clone()
    out[terminated > 0.5] += gamma * rews[n:] / (1.0 - gamma)
    return out


def demos_with_absorbing(demos: DemoTensors, by_end: bool = False) -> DemoTensors:
    """The demonstrations in the absorbing encoding, one ``s_a`` row appended per
    terminal step (labeled as that step), its next state ``s_a``; ``by_end``:
    each end's own ``s_a(s_T)``."""
    obs_dim = demos.obs.shape[1] + 1
    ends = torch.nonzero(demos.dones > 0.5).squeeze(1)
    kept = demos.obs[ends] if by_end else None
    s_a, a_a = absorbing_rows(len(ends), obs_dim, demos.acts.shape[1], demos.obs, kept)
    next_obs = None
    if demos.next_obs is not None:
        next_obs = with_flag(demos.next_obs)
        next_obs[ends] = s_a
        next_obs = torch.cat([next_obs, s_a])
    return dataclasses.replace(
        demos,
        obs=torch.cat([with_flag(demos.obs), s_a]),
        acts=torch.cat([demos.acts, a_a]),
        next_obs=next_obs,
        dones=torch.zeros(len(demos) + len(ends), device=demos.dones.device),
        labels=torch.cat([demos.labels, demos.labels[ends]]),
        n_absorbing=len(ends),
    )
