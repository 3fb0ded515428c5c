"""The method registry: one entry per training method.

An entry declares what the rest of the project needs to know of a method
without importing it (the run service imports no algorithm): its name and
one-line description, the data it needs, the :class:`~pcail.params.AlgoParams`
fields it reads and which trainer runs it. Config validation, ``pcail algos``,
the launch form, the bench suites and :func:`pcail.training.run` read it; a new
method is its module plus one entry here.
"""

from __future__ import annotations

import dataclasses
import importlib
from typing import Literal

_DISC = (
    "disc_lr",
    "disc_updates",
    "disc_batch_size",
    "disc_grad_penalty",
    "disc_entropy_bonus",
)
_ASSESSOR = (*_DISC, "lambda_cons", "assess_pretrain_steps", "assess_updates")
_PROMISE = (
    *_ASSESSOR,
    "promise_neighbours",
    "promise_horizon",
    "promise_anchors",
    "promise_target",
    "promise_prior",
)
_BC = ("bc_steps", "bc_batch_size", "bc_lr", "bc_eval_every")
_SCHEDULE = ("alpha0", "ema", "window", "eps", "step_up", "step_down")


@dataclasses.dataclass(frozen=True)
class MethodSpec:
    """What the project knows of one method before importing it."""

    name: str
    """The config's ``algo``."""
    description: str
    """One line for ``pcail algos`` and the launch form."""
    trainer: Literal["adversarial", "bc"]
    """Which trainer runs it: the adversarial trainer (PPO against a learned
    reward) or behavioural cloning (no environment interaction)."""
    implementation: str
    """``module:Class``: the adversarial method's
    :class:`~pcail.algorithms.base.AdversarialMethod` subclass, or the BC
    method's trainer."""
    params: tuple[str, ...]
    """The :class:`~pcail.params.AlgoParams` fields it reads; it ignores the
    others."""
    reads_labels: bool = False
    """It reads labels: a label set, or labels simulated at ``label_fraction``
    from the dataset's ground-truth confidence."""
    needs_next_obs: bool = False
    """It needs next states, so cannot train on bare state-action pairs."""
    version: int = 1
    """The implementation's version, raised when its behaviour changes without
    a config change; ``result.json`` records it and the bench store reruns a
    cell made by another."""

    @property
    def reads_episode_ends(self) -> bool:
        """Whether ``episode_ends`` (absorbing states) matters: the learned
        reward of an adversarial method sees terminations, BC does not."""
        return self.trainer == "adversarial"

    def load(self) -> type:
        """The class of :attr:`implementation` (imports the method's code)."""
        module, _, name = self.implementation.partition(":")
        cls: type = getattr(importlib.import_module(module), name)
        return cls


_ENTRIES = (
    MethodSpec(
        "pcail",
        "Dual-score assessor + phase-aware scheduler + dynamic-margin discriminator.",
        "adversarial",
        "pcail.algorithms.pcail:PCAIL",
        (*_PROMISE, *_SCHEDULE, "progress_signal", "progress_scale"),
        reads_labels=True,
        # 2: every assessor step is a confidence step and a promise step (1
        # alternated them, so the confidence head got half of PCAIL-D's
        # updates), and the promise head is not trained on the prior before
        # its target has evidence.
        version=2,
    ),
    MethodSpec(
        "pcail-d",
        "PCAIL\\D: ``y = 1 - c``; no promise head, no scheduler.",
        "adversarial",
        "pcail.algorithms.pcail:PCAILWithoutDualScore",
        _ASSESSOR,
        reads_labels=True,
    ),
    MethodSpec(
        "pcail-s",
        "PCAIL\\S: alpha fixed at ``alpha_fixed``.",
        "adversarial",
        "pcail.algorithms.pcail:PCAILWithoutScheduler",
        (*_PROMISE, "alpha_fixed"),
        reads_labels=True,
        version=2,  # as pcail's 2
    ),
    MethodSpec(
        "gail",
        "``E_pi BCE(D, 1) + E_E BCE(D, 0)``.",
        "adversarial",
        "pcail.algorithms.gail:GAIL",
        _DISC,
    ),
    MethodSpec(
        "airl",
        "``logit = log pi(a|s) - (g(s, a) + gamma h(s') - h(s))``.",
        "adversarial",
        "pcail.algorithms.airl:AIRL",
        _DISC,
        needs_next_obs=True,
    ),
    MethodSpec(
        "2iwil",
        "Weighted GAIL with semi-supervised confidence weights.",
        "adversarial",
        "pcail.algorithms.twoiwil:TwoIWIL",
        (*_DISC, "classifier_steps"),
        reads_labels=True,
    ),
    MethodSpec(
        "icgail",
        "Confidence on the labeled set enters the discriminator directly.",
        "adversarial",
        "pcail.algorithms.icgail:ICGAIL",
        (*_DISC, "icgail_z_min"),
        reads_labels=True,
    ),
    MethodSpec(
        "wgail",
        "GAIL with demonstration weights ``(exp(-logit) pi)^(1/(1+beta))``.",
        "adversarial",
        "pcail.algorithms.wgail:WGAIL",
        (*_DISC, "wgail_beta", "wgail_every", "wgail_until"),
    ),
    MethodSpec(
        "pngail",
        "Demonstrations split into positive and negative by their confidence.",
        "adversarial",
        "pcail.algorithms.pngail:PNGAIL",
        (*_DISC, "classifier_steps"),
        reads_labels=True,
    ),
    MethodSpec(
        "bc",
        "Behavioural cloning: maximum likelihood of all demonstrations.",
        "bc",
        "pcail.trainer.bc_trainer:BCTrainer",
        _BC,
    ),
    MethodSpec(
        "bc-conf",
        "Behavioural cloning weighted by 2IWIL's semi-supervised confidence.",
        "bc",
        "pcail.trainer.bc_trainer:ConfidenceBCTrainer",
        # Its confidence classifier trains with disc_lr for classifier_steps.
        (*_BC, "classifier_steps", "disc_lr"),
        reads_labels=True,
    ),
)

METHOD_SPECS: dict[str, MethodSpec] = {m.name: m for m in _ENTRIES}
"""Every method by name, in the order ``pcail algos`` lists them."""


def method_spec(name: str) -> MethodSpec:
    """The registry entry of ``name`` (KeyError if there is none)."""
    return METHOD_SPECS[name]
