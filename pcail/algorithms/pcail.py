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

import math
from collections import deque
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch

from pcail.algorithms.assessor import AssessorTrainer, DualScoreAssessor
from pcail.algorithms.base import AdversarialMethod
from pcail.algorithms.demos import PolicyBatch
from pcail.algorithms.promise import PROMISE_TARGETS, PromiseInputs, r_squared

T = TypeVar("T", float, torch.Tensor)

HELD_OUT = 0.2
"""Share of the promise anchors kept out of the head's training, for R^2."""
R2_WINDOW = 20
"""Iterations over which a promise head under R^2 = 0.05 is said to predict nothing."""
R2_FLOOR = 0.05
METRIC_ROWS = 8192
"""Demonstrations scored each iteration for the ``assess/*`` means."""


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
    with_promise: ClassVar[bool] = True
    with_scheduler: ClassVar[bool] = True

    anchors: torch.Tensor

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
            self.n_train = n - int(HELD_OUT * n)
            self.promise = PROMISE_TARGETS[p.promise_target](
                PromiseInputs(
                    anchor_obs=d.obs[anchors],
                    anchor_acts=d.acts[anchors],
                    obs_mean=d.obs.mean(0),
                    obs_std=d.obs.std(0),
                    act_mean=d.acts.mean(0),
                    act_std=d.acts.std(0),
                    neighbours=p.promise_neighbours,
                    horizon=p.promise_horizon,
                    prior=p.promise_prior,
                    policy_log_prob=self.ctx.policy_log_prob,
                    reward=self._reward_sa,
                )
            )
            head = self.assessor.promise_head
            assert head is not None
            with torch.no_grad():  # the head starts at the prior: p = p0 everywhere
                head.weight.zero_()
                head.bias.fill_(math.log(p.promise_prior / (1 - p.promise_prior)))
            self.r2_history: deque[float] = deque(maxlen=R2_WINDOW)
            self.r2_warned = False
            self.ctx.log(
                f"{self.name}: promise target {p.promise_target!r} on {n} anchors "
                f"({n - self.n_train} held out for assess/promise_r2)"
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

    def _reward_sa(self, obs: torch.Tensor, acts: torch.Tensor) -> torch.Tensor:
        """The current discriminator's ``-log D(s, a)`` (PCAIL's D reads no s')."""
        zeros = torch.zeros(len(obs), device=obs.device)
        return self.reward(obs, acts, obs, zeros)

    def progress_value(self, ret: float) -> float:
        """``R_k`` on the scheduler's scale (``progress_scale``, docs/algorithms.md)."""
        p, span = self.params, self.ctx.return_range
        if p.progress_scale == "raw" or p.progress_signal != "true_return" or not span:
            return ret
        low, high = span
        return (ret - low) / (high - low)

    def _promise_r2(self, target: torch.Tensor) -> dict[str, float]:
        """R^2 of the head on the held-out anchors; logs once when it predicts
        nothing over a window (median under 0.05)."""
        held = self.anchors[self.n_train :]
        if len(held) < 2:
            return {}
        with torch.no_grad():
            pred = self.assessor.promise_raw(self.trainer.x[held])
        r2 = r_squared(pred, target[self.n_train :])
        if not np.isfinite(r2):
            return {}
        self.r2_history.append(r2)
        window = self.r2_history
        if len(window) == window.maxlen and not self.r2_warned:
            median = float(np.median(window))
            if median < R2_FLOOR:
                self.r2_warned = True
                self.ctx.log(
                    f"{self.name}: the promise head predicts nothing: held-out "
                    f"R^2 median {median:.3f} over the last {len(window)} "
                    f"iterations (under {R2_FLOOR}); its promise is noise around "
                    f"the prior p0 = {self.params.promise_prior}, so the targets "
                    "while alpha is high carry no per-demonstration information"
                )
        return {"assess/promise_r2": r2}

    def before_disc_update(
        self, batch: PolicyBatch, progress: float | None
    ) -> dict[str, float]:
        p = self.params
        metrics: dict[str, float] = {}
        target = None
        if self.with_promise:
            target = self.promise.update(batch)
        bce, cons, prom = [], [], []
        for _ in range(p.assess_updates):
            b, c = self.trainer.conf_step()
            bce.append(b)
            cons.append(c)
            if target is not None:
                prom.append(
                    self.trainer.promise_step(
                        self.anchors[: self.n_train], target[: self.n_train]
                    )
                )
        if p.assess_updates:
            metrics["assess/conf_loss"] = sum(bce) / len(bce)
            if len(self.trainer.pairs):
                metrics["assess/cons_loss"] = sum(cons) / len(cons)
            if prom:
                metrics["assess/promise_loss"] = sum(prom) / len(prom)
        if target is not None:
            metrics.update(self._promise_r2(target))
        if self.with_scheduler:
            metrics.update(self._schedule(progress))
        elif self.with_promise:
            metrics["schedule/alpha"] = self._alpha
        # Metrics on at most METRIC_ROWS evenly spaced demonstrations (all of a
        # small set); the discriminator reads the targets of its own samples.
        rows = self.metric_rows()
        conf, promise = self.trainer.scores(rows)
        y = self.targets(conf, promise)
        metrics["assess/conf_mean"] = float(conf.mean())
        if promise is not None:
            metrics["assess/promise_mean"] = float(promise.mean())
        metrics["assess/target_mean"] = float(y.mean())
        labels = self.demos.labels[rows]
        groups = {
            "optimal": labels >= 0.5,
            "suboptimal": labels < 0.5,
            "unlabeled": torch.isnan(labels),
        }
        for group, mask in groups.items():
            if bool(mask.any()):
                metrics[f"assess/target_mean_{group}"] = float(y[mask].mean())
                metrics[f"assess/conf_mean_{group}"] = float(conf[mask].mean())
        return metrics

    def metric_rows(self) -> torch.Tensor:
        """Evenly spaced demonstration rows, at most METRIC_ROWS of them."""
        n = len(self.demos)
        step = max(1, -(-n // METRIC_ROWS))
        return torch.arange(0, n, step, device=self.demos.obs.device)

    def sample_targets(self, idx: torch.Tensor) -> torch.Tensor:
        """Eq. 12's targets of the demonstrations ``idx`` (the assessor is fixed
        during the discriminator's steps, so they equal the iteration's)."""
        conf, promise = self.trainer.scores(idx)
        return self.targets(conf, promise)

    def _schedule(self, progress: float | None) -> dict[str, float]:
        """Advance the scheduler on a real return; alpha stays alpha0 before one."""
        if progress is None:
            return {"schedule/alpha": self._alpha}
        ret = self.progress_value(progress)
        self._alpha = self.scheduler.update(ret)
        s = self.scheduler
        return {
            "schedule/alpha": s.alpha,
            "schedule/rho": s.rho,
            "schedule/rbar": s.rbar,
            "schedule/return": ret,
        }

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
            torch.sigmoid(pol_logits),
            torch.sigmoid(exp_logits),
            self.sample_targets(exp_idx),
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
            state["r2"] = {"history": list(self.r2_history), "warned": self.r2_warned}
        return state

    def load_extra_state(self, state: dict[str, Any]) -> None:
        self.scheduler.load_state_dict(state["scheduler"])
        self._alpha = state["alpha"]
        if self.with_promise:
            self.promise.load_state(state["promise"])
            self.r2_history.extend(state["r2"]["history"])
            self.r2_warned = state["r2"]["warned"]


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
