"""Launch presets: budgets with their expected time from measured speeds.

``STEPS_PER_S`` is the one place the dashboard's time estimates come from:
PCAIL's training speed per task on this project's 2-core machine, measured
by ``pcail bench speed`` (``benchmarks/results/bench/speed/speed.json``,
2026-12-17, the task's PPO defaults: 2048 transitions per iteration from
several envs, minibatch 256; the training loop, evaluations apart). Tasks without a
measurement take the figure of the measured task most like them and say so.
When training gets faster (new PPO defaults, a faster machine), update this
table and every estimate follows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pcail.config import ENV_IDS, PPO_DEFAULTS, AlgoParams

MEASURED_AT = "2026-12-17"
STEPS_PER_S: dict[str, float] = {
    "Hopper-v5": 2438.0,
    "pcail/USVRecon-v0": 3099.0,
}
"""Measured PCAIL timesteps per second (``speed.json``: ``methods.<env>.pcail``)."""
SETUP_S: dict[str, float] = {"Hopper-v5": 3.2, "pcail/USVRecon-v0": 6.6}
"""Measured set-up time before the first iteration (assessor pre-training...)."""
LIKE = {
    "Pendulum-v1": "Hopper-v5",
    "Walker2d-v5": "Hopper-v5",
    "HalfCheetah-v5": "Hopper-v5",
    "Swimmer-v5": "Hopper-v5",
    "Ant-v5": "Hopper-v5",
}
"""Unmeasured tasks: whose measured speed stands in for theirs."""

QUICK_SECONDS = 180.0
"""The quick preset's target: about three minutes of training."""
PAPER_TIMESTEPS = 1_000_000
"""The paper's budget on every task."""


@dataclass(frozen=True)
class Preset:
    name: str
    label: str
    total_timesteps: int
    eval_every: int
    iterations: int
    expected_s: float
    explanation: str


def speed_of(env_id: str) -> tuple[float, float, str]:
    """(steps/s, set-up seconds, where the figure comes from) of a task."""
    if env_id in STEPS_PER_S:
        return STEPS_PER_S[env_id], SETUP_S[env_id], f"measured {MEASURED_AT}"
    like = LIKE.get(env_id, "Hopper-v5")
    return STEPS_PER_S[like], SETUP_S[like], f"not measured; {like}'s speed"


def presets_for(env_id: str) -> list[Preset]:
    """Quick, standard and paper budgets of a task at its PPO defaults."""
    ppo = PPO_DEFAULTS[env_id]
    per_iter = ppo.n_envs * ppo.n_steps
    window = AlgoParams().window
    rate, setup, _ = speed_of(env_id)

    def make(name: str, label: str, iterations: int, evals: int, why: str) -> Preset:
        iterations = max(2, iterations)
        eval_every = max(1, iterations // evals)
        total = iterations * per_iter
        return Preset(
            name=name,
            label=label,
            total_timesteps=total,
            eval_every=eval_every,
            iterations=iterations,
            expected_s=round(setup + total / rate, 1),
            explanation=why,
        )

    quick_iters = max(4, math.floor(QUICK_SECONDS * rate / per_iter))
    return [
        make(
            "quick",
            "Quick look",
            quick_iters,
            10,
            "a few minutes on this machine, about 10 evaluations; too short for "
            f"PCAIL's schedule to act if under {window + 1} iterations",
        ),
        make(
            "standard",
            "Standard",
            2 * window,
            20,
            f"{2 * window} iterations: PCAIL's schedule (window {window}) acts "
            "for the second half",
        ),
        make(
            "paper",
            "Paper budget",
            math.ceil(PAPER_TIMESTEPS / per_iter),
            50,
            "1M timesteps, the paper's budget",
        ),
    ]


def all_presets() -> dict[str, list[Preset]]:
    return {env: presets_for(env) for env in ENV_IDS}
