"""PCAIL: progressive confidence-based adversarial imitation learning.

Each demonstration is valued by its confidence ``c`` (immediate quality) and
its promise ``p`` (value for the policy's progress), from the dual-score
assessor (:mod:`pcail.algorithms.assessor`, :mod:`pcail.algorithms.promise`).
A phase-aware scheduler blends the two (Eq. 9-11) into the discriminator's
per-sample target for demonstrations (Eq. 12)::

    y = alpha * (1 - p) + (1 - alpha) * (1 - c)

and the discriminator minimises the least-squares loss (Eq. 13)::

    mean((D_pi - 1)^2) + mean((D_E - y)^2)

Early on (alpha near 1) demonstrations the policy is making progress around
look expert-like; as progress stalls or rises the scheduler shifts weight
toward confidence. Confidence uses the head's prediction ``g`` for every
sample, labeled ones included. Ablations: ``pcail-d`` (no dual score:
``y = 1 - c``, no promise head, no scheduler) and ``pcail-s`` (no scheduler:
``alpha = alpha_fixed``).
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar

import torch

from pcail.algorithms.assessor import AssessorTrainer, DualScoreAssessor
from pcail.algorithms.base import AdversarialMethod
from pcail.algorithms.demos import PolicyBatch
from pcail.algorithms.promise import PROMISE_TARGETS

T = TypeVar("T", float, torch.Tensor)


class PhaseAwareScheduler:
    """alpha(k) from the progress of the smoothed return (Eq. 9-11).

    Call :meth:`update` once per iteration ``k`` with that iteration's return
    ``R_k``. First call: ``Rbar(0) = R_0``, ``rho(0) = 0``, alpha = alpha0.
    Then::

        Rbar(k) = ema * Rbar(k-1) + (1 - ema) * R_k
        rho(k)  = (Rbar(k) - Rbar(k - window)) / window   if k >= window, else 0
        alpha(k) = min(1, alpha(k-1) + step_up)    if rho(k) < -eps
                   max(0, alpha(k-1) - step_down)  if rho(k) > eps
                   alpha(k-1)                      otherwise
    """

    def __init__(
        self,
        *,
        alpha0: float = 1.0,
        ema: float = 0.95,
        window: int = 100,
        eps: float = 0.005,
        step_up: float = 0.01,
        step_down: float = 0.05,
    ) -> None:
        self.alpha0, self.ema, self.window = alpha0, ema, window
        self.eps, self.step_up, self.step_down = eps, step_up, step_down
        self._alpha, self._rho, self._rbar, self._k = alpha0, 0.0, 0.0, -1
        self._rbar_history: list[float] = []

    @property
    def alpha(self) -> float:
        return self._alpha

    @property
    def rho(self) -> float:
        return self._rho

    @property
    def rbar(self) -> float:
        return self._rbar

    @property
    def k(self) -> int:
        return self._k

    def update(self, ret: float) -> float:
        """Advance to the next iteration with return ``ret``; returns alpha(k)."""
        self._k += 1
        if self._k == 0:
            self._rbar, self._rho, self._alpha = float(ret), 0.0, self.alpha0
        else:
            self._rbar = self.ema * self._rbar + (1.0 - self.ema) * float(ret)
            if self._k >= self.window:
                self._rho = (
                    self._rbar - self._rbar_history[self._k - self.window]
                ) / self.window
            else:
                self._rho = 0.0
            if self._rho < -self.eps:
                self._alpha = min(1.0, self._alpha + self.step_up)
            elif self._rho > self.eps:
                self._alpha = max(0.0, self._alpha - self.step_down)
        self._rbar_history.append(self._rbar)
        return self._alpha

    def state_dict(self) -> dict[str, Any]:
        return {
            "alpha": self._alpha,
            "rho": self._rho,
            "rbar": self._rbar,
            "k": self._k,
            "rbar_history": list(self._rbar_history),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._alpha, self._rho, self._rbar = state["alpha"], state["rho"], state["rbar"]
        self._k, self._rbar_history = state["k"], list(state["rbar_history"])


def dynamic_targets(alpha: float | T, promise: T, confidence: T) -> T:
    """``y = alpha * (1 - promise) + (1 - alpha) * (1 - confidence)`` (Eq. 12)."""
    return alpha * (1 - promise) + (1 - alpha) * (1 - confidence)


def least_squares_loss(
    d_pol: torch.Tensor, d_exp: torch.Tensor, targets: torch.Tensor
) -> torch.Tensor:
    """``mean((D_pi - 1)^2) + mean((D_E - y)^2)`` (Eq. 13), on probabilities."""
    return ((d_pol - 1.0) ** 2).mean() + ((d_exp - targets) ** 2).mean()


class PCAIL(AdversarialMethod):
    """Dual-score assessor + phase-aware scheduler + dynamic-margin discriminator."""

    name = "pcail"
    needs_labels = True
    with_promise: ClassVar[bool] = True
    with_scheduler: ClassVar[bool] = True

    anchors: torch.Tensor
    _targets: torch.Tensor

    def prepare(self) -> dict[str, float]:
        p, d = self.params, self.demos
        if len(d.pairs) == 0:
            self.ctx.log(
                f"{self.name}: the dataset has no trajectory structure, so the "
                "confidence loss has no consistency term"
            )
        self.assessor = DualScoreAssessor(d, with_promise=self.with_promise).to(
            d.obs.device
        )
        self.trainer = AssessorTrainer(
            self.assessor, d, p.disc_lr, p.lambda_cons, self.ctx.rng
        )
        bce, cons = [], []
        for _ in range(p.assess_pretrain_steps):
            b, c = self.trainer.conf_step()
            bce.append(b)
            cons.append(c)
        if self.with_promise:
            n = min(p.promise_anchors, len(d))
            anchors = torch.as_tensor(
                self.ctx.rng.choice(len(d), size=n, replace=False), device=d.obs.device
            )
            self.register_buffer("anchors", anchors)
            self.promise = PROMISE_TARGETS[p.promise_target](
                d.obs[anchors],
                d.obs.mean(0),
                d.obs.std(0),
                p.promise_neighbours,
                p.promise_horizon,
            )
        self.scheduler = PhaseAwareScheduler(
            alpha0=p.alpha0,
            ema=p.ema,
            window=p.window,
            eps=p.eps,
            step_up=p.step_up,
            step_down=p.step_down,
        )
        self._alpha = self.fixed_alpha()
        out = {"assess/conf_loss": float(sum(bce[-100:]) / max(len(bce[-100:]), 1))}
        if cons:
            out["assess/cons_loss"] = float(sum(cons[-100:]) / len(cons[-100:]))
        return out

    def fixed_alpha(self) -> float:
        return self.params.alpha0

    def before_disc_update(
        self, batch: PolicyBatch, progress: float
    ) -> dict[str, float]:
        p = self.params
        metrics: dict[str, float] = {}
        target = None
        if self.with_promise:
            target = self.promise.update(batch)
        bce, cons, prom = [], [], []
        for step in range(p.assess_updates):
            if target is not None and step % 2 == 1:
                prom.append(self.trainer.promise_step(self.anchors, target))
            else:
                b, c = self.trainer.conf_step()
                bce.append(b)
                cons.append(c)
        if p.assess_updates:
            metrics["assess/conf_loss"] = sum(bce) / len(bce)
            if len(self.trainer.pairs):
                metrics["assess/cons_loss"] = sum(cons) / len(cons)
            if prom:
                metrics["assess/promise_loss"] = sum(prom) / len(prom)
        if self.with_scheduler:
            self._alpha = self.scheduler.update(progress)
            s = self.scheduler
            metrics.update(
                {
                    "schedule/alpha": s.alpha,
                    "schedule/rho": s.rho,
                    "schedule/rbar": s.rbar,
                    "schedule/return": float(progress),
                }
            )
        elif self.with_promise:
            metrics["schedule/alpha"] = self._alpha
        conf, promise = self.trainer.scores(
            torch.arange(len(self.demos), device=self.demos.obs.device)
        )
        y = self.targets(conf, promise)
        metrics["assess/conf_mean"] = float(conf.mean())
        if promise is not None:
            metrics["assess/promise_mean"] = float(promise.mean())
        metrics["assess/target_mean"] = float(y.mean())
        self._targets = y
        return metrics

    @torch.no_grad()
    def step_scores(
        self, obs: torch.Tensor, acts: torch.Tensor
    ) -> dict[str, torch.Tensor]:
        feats = self.assessor.features(torch.cat([obs, acts], 1))
        scores = {"confidence": torch.sigmoid(self.assessor.conf_head(feats)[:, 0])}
        if self.assessor.promise_head is not None:
            scores["promise"] = torch.sigmoid(self.assessor.promise_head(feats)[:, 0])
        return scores

    def targets(self, conf: torch.Tensor, promise: torch.Tensor | None) -> torch.Tensor:
        assert promise is not None
        return dynamic_targets(self._alpha, promise, conf)

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        return least_squares_loss(
            torch.sigmoid(pol_logits), torch.sigmoid(exp_logits), self._targets[exp_idx]
        )

    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        return {**super().optimizers(), "assessor": self.trainer.opt}

    def extra_state(self) -> dict[str, Any]:
        state: dict[str, Any] = {
            "scheduler": self.scheduler.state_dict(),
            "alpha": self._alpha,
        }
        if self.with_promise:
            state["promise"] = self.promise.state()
        return state

    def load_extra_state(self, state: dict[str, Any]) -> None:
        self.scheduler.load_state_dict(state["scheduler"])
        self._alpha = state["alpha"]
        if self.with_promise:
            self.promise.load_state(state["promise"])


class PCAILWithoutDualScore(PCAIL):
    """PCAIL\\D: ``y = 1 - c``; no promise head, no scheduler."""

    name = "pcail-d"
    with_promise = False
    with_scheduler = False

    def targets(self, conf: torch.Tensor, promise: torch.Tensor | None) -> torch.Tensor:
        return 1.0 - conf


class PCAILWithoutScheduler(PCAIL):
    """PCAIL\\S: alpha fixed at ``alpha_fixed``."""

    name = "pcail-s"
    with_scheduler = False

    def fixed_alpha(self) -> float:
        return self.params.alpha_fixed
