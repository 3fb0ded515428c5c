"""The interface both trainers implement, so :func:`pcail.training.run` drives either.

The adversarial trainer (:class:`~pcail.trainer.adversarial.AdversarialTrainer`,
PPO against a learned reward) and behavioural cloning
(:class:`~pcail.trainer.bc_trainer.BCTrainer`) are built with the same
arguments and run the same way: :meth:`Trainer.prepare`, then
:meth:`Trainer.train` (after :meth:`Trainer.restore` when resuming), then
:meth:`Trainer.save_checkpoint` and :meth:`Trainer.save_final`.
"""

from __future__ import annotations

from typing import Any, Protocol


class Trainer(Protocol):
    """One run's training loop (see the module docstring)."""

    iteration: int
    """Iterations done (BC: evaluation rounds of ``bc_eval_every`` steps)."""
    wall_s: float
    """Seconds spent training, without evaluation."""

    @property
    def score(self) -> float:
        """The run's score: the mean of its last evaluations."""
        ...

    @property
    def num_timesteps(self) -> int:
        """Environment steps the policy has trained on (0 for BC)."""
        ...

    def prepare(self) -> dict[str, float]:
        """Work before iteration 0; returns metrics to log."""
        ...

    def train(self) -> bool:
        """Train to the end of the budget; True if stopped early."""
        ...

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from a checkpoint's state."""
        ...

    def save_checkpoint(self) -> None:
        """Write the checkpoint that :meth:`restore` reads."""
        ...

    def save_final(self) -> None:
        """Write the final policy (and what else evaluating it needs)."""
        ...
