"""The shared adversarial method: discriminator, reward and update loop.

Convention (paper, Sec. IV-C): ``D(s, a) = sigmoid(logit) in (0, 1)``; near 0
is expert-like, near 1 policy-like; policy samples have target 1. The
generator's reward is ``r(s, a) = -log D(s, a)`` (Eq. 14) with ``D`` clipped
to ``[1e-6, 1 - 1e-6]``. A method is a small subclass that supplies its
discriminator loss (and, if it has them, per-sample demonstration scores);
the loop, the sampling and the metrics live here, once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.algorithms.networks import FixedNormalizer, mlp
from pcail.config import AlgoParams
from pcail.methods import method_spec

D_CLIP = 1e-6


class MethodError(ValueError):
    """A method that cannot run on the data it was given."""


@dataclasses.dataclass
class MethodContext:
    """What a method may ask of the trainer.

    Attributes:
        params: the run's method hyper-parameters.
        label_fraction: fraction of transitions labeled (the class prior of
            the semi-supervised classifier is ``1 - label_fraction``).
        gamma: the generator's discount (AIRL's shaping term).
        policy_log_prob: ``(obs, acts) -> log pi(a|s)`` of the current policy
            on raw observations, without gradient.
        rng: the run's generator for all sampling.
        log: a line for the run's log.
        return_range: (low, high) true return that maps to 0 and 1 on PCAIL's
            progress scale, or None (see ``pcail.trainer.setup.return_range``).
    """

    params: AlgoParams
    label_fraction: float
    gamma: float
    policy_log_prob: Callable[[torch.Tensor, torch.Tensor], torch.Tensor]
    rng: np.random.Generator
    log: Callable[[str], None] = print
    return_range: tuple[float, float] | None = None


def bce(logits: torch.Tensor, target: float | torch.Tensor) -> torch.Tensor:
    """Per-sample binary cross-entropy of ``D = sigmoid(logits)`` against ``target``."""
    if not torch.is_tensor(target):
        target = torch.full_like(logits, float(target))
    return F.binary_cross_entropy_with_logits(logits, target, reduction="none")


def reward_from_logits(logits: torch.Tensor) -> torch.Tensor:
    """``-log D`` with ``D = sigmoid(logits)`` clipped to ``[1e-6, 1 - 1e-6]``."""
    d = torch.sigmoid(logits).clamp(D_CLIP, 1.0 - D_CLIP)
    return -torch.log(d)


def label_groups(demos: DemoTensors, most: int = 4096) -> dict[str, torch.Tensor]:
    """Indices of the labeled demonstrations, ``optimal`` (label >= 0.5) and
    ``suboptimal`` apart, at most ``most`` evenly spaced rows of each; a class
    without labels is left out."""
    lab = demos.labeled
    groups = {
        "optimal": lab[demos.labels[lab] >= 0.5],
        "suboptimal": lab[demos.labels[lab] < 0.5],
    }
    return {
        name: idx[:: (len(idx) + most - 1) // most]
        for name, idx in groups.items()
        if len(idx)
    }


def output_entropy(logits: torch.Tensor) -> torch.Tensor:
    """``H(D) = -D log D - (1 - D) log(1 - D)`` of ``D = sigmoid(z)``, computed
    stably as ``softplus(z) - z sigmoid(z)``."""
    return F.softplus(logits) - logits * torch.sigmoid(logits)


class AdversarialMethod(nn.Module):
    """Base of every adversarial method (see the module docstring).

    Subclasses set ``name`` (their entry in :mod:`pcail.methods`, which says
    what data they need) and implement
    :meth:`disc_loss`; they may override :meth:`prepare` (work before
    iteration 0), :meth:`before_disc_update` (per-iteration score updates,
    returning metrics) and :meth:`disc_logits` (AIRL's structured D).
    """

    name: ClassVar[str] = ""

    def __init__(self, demos: DemoTensors, ctx: MethodContext) -> None:
        super().__init__()
        self.demos = demos
        self.ctx = ctx
        self.params = ctx.params
        spec = method_spec(self.name)
        if spec.reads_labels and len(demos.labeled) == 0:
            raise MethodError(
                f"{self.name} needs labeled demonstrations: give label_fraction > 0 "
                "on a dataset with ground-truth confidence, or a label_file"
            )
        if spec.needs_next_obs and (
            demos.next_obs is None or not bool(torch.isfinite(demos.next_obs).any())
        ):
            raise MethodError(
                f"{self.name} needs next states, but this dataset has only "
                "state-action pairs (no trajectories); use a dataset with "
                "trajectories in order"
            )
        self.input_norm = FixedNormalizer(torch.cat([demos.obs, demos.acts], 1))
        self.build_discriminator(demos.obs.shape[1], demos.acts.shape[1])
        self.disc_opt = torch.optim.Adam(self.disc_parameters(), lr=self.params.disc_lr)
        self.label_groups = label_groups(demos)
        self.iteration = 0

    # -- discriminator -------------------------------------------------------
    def build_discriminator(self, obs_dim: int, act_dim: int) -> None:
        self.disc = mlp(obs_dim + act_dim, 1)

    def disc_parameters(self) -> list[nn.Parameter]:
        return list(self.disc.parameters())

    def disc_logits(
        self,
        obs: torch.Tensor,
        acts: torch.Tensor,
        next_obs: torch.Tensor | None = None,
        dones: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Logit of ``D(s, a)``, shape (B,)."""
        return self.disc(self.input_norm(torch.cat([obs, acts], 1))).squeeze(1)

    @torch.no_grad()
    def reward(
        self,
        obs: torch.Tensor,
        acts: torch.Tensor,
        next_obs: torch.Tensor,
        dones: torch.Tensor,
    ) -> torch.Tensor:
        """The generator's reward ``-log D(s, a)`` (Eq. 14)."""
        return reward_from_logits(self.disc_logits(obs, acts, next_obs, dones))

    # -- per-method hooks ----------------------------------------------------
    def prepare(self) -> dict[str, float]:
        """Work before iteration 0 (pre-training of scores); returns metrics."""
        return {}

    def before_disc_update(
        self, batch: PolicyBatch, progress: float | None
    ) -> dict[str, float]:
        """Per-iteration update of the method's scores; returns metrics."""
        return {}

    def disc_loss(
        self,
        pol_logits: torch.Tensor,
        exp_logits: torch.Tensor,
        exp_idx: torch.Tensor,
    ) -> torch.Tensor:
        raise NotImplementedError

    def sample_expert(self, n: int) -> torch.Tensor:
        return self.demos.sample(n, self.ctx.rng)

    def step_scores(
        self, obs: torch.Tensor, acts: torch.Tensor
    ) -> dict[str, torch.Tensor]:
        """Per-sample scores of arbitrary (s, a) for replays (PCAIL: c and p)."""
        return {}

    # -- the loop ------------------------------------------------------------
    def update(self, batch: PolicyBatch, progress: float | None) -> dict[str, float]:
        """One iteration: the method's scores, then ``disc_updates`` D steps,
        each on the method's loss plus ``disc_grad_penalty`` times
        :meth:`gradient_penalty` and minus ``disc_entropy_bonus`` times the
        entropy of D's output (:func:`output_entropy`; its mean over each
        minibatch, summed like the two classes' losses) when those weights
        are positive.

        Args:
            batch: this iteration's policy samples.
            progress: ``R_k``, this iteration's progress signal (PCAIL's
                scheduler); None until a training episode has ended.
        """
        metrics = {
            "disc/policy_median": self.policy_median(batch),
            **self.labeled_medians(),
        }
        metrics.update(self.before_disc_update(batch, progress))
        n = self.params.disc_batch_size
        weight = self.params.disc_grad_penalty or 0.0
        bonus = self.params.disc_entropy_bonus or 0.0
        losses, exp_d, pol_d, acc, penalties, entropies = [], [], [], [], [], []
        for _ in range(self.params.disc_updates):
            pol_idx = torch.as_tensor(
                self.ctx.rng.integers(0, len(batch), size=n), device=batch.obs.device
            )
            exp_idx = self.sample_expert(n)
            pol_logits = self.disc_logits(
                batch.obs[pol_idx],
                batch.acts[pol_idx],
                batch.next_obs[pol_idx],
                batch.dones[pol_idx],
            )
            exp_logits = self.expert_logits(exp_idx)
            loss = self.disc_loss(pol_logits, exp_logits, exp_idx)
            if bonus > 0:
                entropy = output_entropy(pol_logits).mean()
                entropy = entropy + output_entropy(exp_logits).mean()
                entropies.append(0.5 * entropy.item())
                loss = loss - bonus * entropy
            if weight > 0:
                penalty = self.gradient_penalty(batch, pol_idx, exp_idx)
                penalties.append(penalty.item())
                loss = loss + weight * penalty
            self.disc_opt.zero_grad()
            loss.backward()
            self.disc_opt.step()
            with torch.no_grad():
                d_pol, d_exp = torch.sigmoid(pol_logits), torch.sigmoid(exp_logits)
                losses.append(loss.item())
                exp_d.append(d_exp.mean().item())
                pol_d.append(d_pol.mean().item())
                acc.append(
                    0.5
                    * (
                        (d_pol > 0.5).float().mean() + (d_exp < 0.5).float().mean()
                    ).item()
                )
        self.iteration += 1
        metrics.update(
            {
                "disc/loss": float(np.mean(losses)),
                "disc/expert_mean": float(np.mean(exp_d)),
                "disc/policy_mean": float(np.mean(pol_d)),
                "disc/accuracy": float(np.mean(acc)),
            }
        )
        if penalties:
            metrics["disc/grad_penalty"] = float(np.mean(penalties))
        if entropies:
            metrics["disc/entropy"] = float(np.mean(entropies))
        return metrics

    def gradient_penalty(
        self, batch: PolicyBatch, pol_idx: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        """``E ||d logit(x_hat) / d z||^2`` at ``x_hat = u x_E + (1 - u) x_pi``,
        ``u ~ U(0, 1)`` per pair, ``z = (x - mean) / std`` the normalised
        ``(s, a)``: a zero-centred penalty on the logit's slope between the two
        sample sets, so the learned reward cannot turn into a step.

        The slope is taken in normalised units (scale-free across tasks); AIRL's
        next-state term is interpolated with its state but not differentiated.
        """
        d = self.demos
        u = torch.as_tensor(
            self.ctx.rng.random(len(pol_idx)),
            dtype=batch.obs.dtype,
            device=batch.obs.device,
        ).unsqueeze(1)

        def mix(pol: torch.Tensor, exp: torch.Tensor) -> torch.Tensor:
            return u * exp + (1.0 - u) * pol

        obs = mix(batch.obs[pol_idx], d.obs[exp_idx]).requires_grad_(True)
        acts = mix(batch.acts[pol_idx], d.acts[exp_idx]).requires_grad_(True)
        next_obs = batch.next_obs[pol_idx]
        if d.next_obs is not None:
            exp_next = d.next_obs[exp_idx]
            known = torch.isfinite(exp_next).all(1, keepdim=True)
            next_obs = torch.where(known, mix(next_obs, exp_next), next_obs)
        logits = self.disc_logits(obs, acts, next_obs, batch.dones[pol_idx])
        g_obs, g_acts = torch.autograd.grad(
            logits.sum(), (obs, acts), create_graph=True
        )
        slope = torch.cat([g_obs, g_acts], 1) * self.input_norm.std
        return slope.pow(2).sum(1).mean()

    @torch.no_grad()
    def policy_median(self, batch: PolicyBatch) -> float:
        """Median ``D`` over the rollout, as the generator's reward saw it: near 1
        the learned reward ``-log D`` vanishes (the discriminator has won)."""
        logits = self.disc_logits(batch.obs, batch.acts, batch.next_obs, batch.dones)
        return float(torch.sigmoid(logits).median())

    @torch.no_grad()
    def labeled_medians(self) -> dict[str, float]:
        """Median ``D`` on each of :func:`label_groups` (``disc/labeled_*``).

        Beside ``disc/policy_median`` they say where the policy sits: a method
        that puts sub-optimal demonstrations on the policy's side (PN-GAIL,
        the PCAIL family) rates those demonstrators near 1 too, so a policy
        that acts like them is told apart by design, not by a discriminator
        that has won.
        """
        return {
            f"disc/labeled_{name}_median": float(
                torch.sigmoid(self.expert_logits(idx)).median()
            )
            for name, idx in self.label_groups.items()
        }

    def expert_logits(self, idx: torch.Tensor) -> torch.Tensor:
        d = self.demos
        next_obs = None if d.next_obs is None else d.next_obs[idx]
        return self.disc_logits(d.obs[idx], d.acts[idx], next_obs, d.dones[idx])

    # -- persistence ---------------------------------------------------------
    def extra_state(self) -> dict[str, Any]:
        """Non-tensor state a subclass must checkpoint (scheduler, histories)."""
        return {}

    def load_extra_state(self, state: dict[str, Any]) -> None:
        pass

    def checkpoint(self) -> dict[str, Any]:
        return {
            "modules": self.state_dict(),
            "optimizers": {k: v.state_dict() for k, v in self.optimizers().items()},
            "iteration": self.iteration,
            "extra": self.extra_state(),
        }

    def restore(self, state: dict[str, Any]) -> None:
        self.load_state_dict(state["modules"])
        for name, opt in self.optimizers().items():
            opt.load_state_dict(state["optimizers"][name])
        self.iteration = state["iteration"]
        self.load_extra_state(state["extra"])

    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        return {"disc": self.disc_opt}
