"""Launch presets: budgets per task with their expected time from measured speeds.

A task's speed (timesteps per second of PCAIL, evaluations included) is the
first of, in order:

1. this service's finished PCAIL runs of the task of at least
   :data:`MIN_MEASURED_STEPS` timesteps (``succeeded``, their timesteps over
   their wall time; with two or more budgets, a line
   ``wall = setup + steps / rate`` fitted through them): a shorter run is
   mostly set-up time, and another method's speed is not PCAIL's;
2. the committed ``paper-core`` store's finished PCAIL runs of the task
   (``benchmarks/results/bench/paper-core/index.json``: timesteps and wall
   seconds of each);
3. ``pcail bench speed``'s table (:data:`STEPS_PER_S`, 2026-12-17);
4. the speed of the measured task most like it, which the source says.

The presets of a task are ordered (quick < standard < paper): quick is about
three minutes but never past PCAIL's schedule window (its schedule does not
act, and the explanation says so), standard is twice the window, and paper is
the ``paper-core`` budget of that task, its ``total_timesteps`` as the suite
configures it (Pendulum 614,400 = 300 iterations; the MuJoCo tasks and the
USV 1,000,000, which training covers in whole iterations: Hopper's 489 of
2,048 steps end at 1,001,472, and the explanation says so).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pcail.bench.suites import PAPER_CORE
from pcail.config import GENERIC_PPO, PPO_DEFAULTS, AlgoParams
from pcail_service.paper_cells import stored_runs

MEASURED_AT = "2026-12-17"
STEPS_PER_S: dict[str, float] = {
    "Hopper-v5": 2438.0,
    "pcail/USVRecon-v0": 3099.0,
}
"""``pcail bench speed``'s PCAIL timesteps per second (``speed.json``)."""
SETUP_S: dict[str, float] = {"Hopper-v5": 3.2, "pcail/USVRecon-v0": 6.6}
"""Measured set-up time before the first iteration (assessor pre-training...)."""
DEFAULT_SETUP_S = 5.0
"""Set-up seconds assumed where none was measured (process, task, data)."""
LIKE = {
    "Pendulum-v1": "Hopper-v5",
    "Walker2d-v5": "Hopper-v5",
    "HalfCheetah-v5": "Hopper-v5",
    "Swimmer-v5": "Hopper-v5",
    "Ant-v5": "Hopper-v5",
}
"""Tasks without any measurement: whose speed stands in for theirs."""

MEASURED_METHOD = "pcail"
"""The method whose speed the presets' expected times are."""
MIN_MEASURED_STEPS = 50_000
"""Timesteps a finished run needs to measure speed by (set-up time dominates
a shorter one: a 2,048-step run can spend half its wall time starting)."""

QUICK_SECONDS = 180.0
"""The quick preset's target: about three minutes of training."""
PAPER_STEPS: dict[str, int] = {
    t.dataset.env_id: t.total_timesteps for t in PAPER_CORE.tasks
}
"""The ``paper-core`` budget of each task."""


@dataclass(frozen=True)
class Speed:
    """A task's training speed and where the figure comes from."""

    steps_per_s: float
    setup_s: float
    source: str


@dataclass(frozen=True)
class Preset:
    """A budget of a task: what to fill in and about how long it takes."""

    name: str
    label: str
    total_timesteps: int
    eval_every: int
    iterations: int
    expected_s: float
    explanation: str


def _fit(finished: Sequence[tuple[int, float]]) -> tuple[float, float]:
    """(steps/s, set-up s) through finished runs' (timesteps, wall seconds)."""
    steps = np.array([s for s, _ in finished], dtype=float)
    wall = np.array([w for _, w in finished], dtype=float)
    if len(set(steps.tolist())) >= 2:
        slope, intercept = np.polyfit(steps, wall, 1)
        if slope > 0 and intercept >= 0:
            return float(1.0 / slope), float(intercept)
    return float(steps.sum() / wall.sum()), 0.0


def speed_of(env_id: str, finished: Sequence[tuple[int, float]] = ()) -> Speed:
    """The speed of ``env_id`` (module docstring's order).

    Args:
        finished: (timesteps, wall seconds) of this service's finished
            :data:`MEASURED_METHOD` runs of the task; those under
            :data:`MIN_MEASURED_STEPS` are not counted.
    """
    done = [(s, w) for s, w in finished if s >= MIN_MEASURED_STEPS and w > 0]
    if done:
        rate, setup = _fit(done)
        runs = f"{len(done)} finished run{'s' if len(done) > 1 else ''}"
        return Speed(
            rate, setup, f"measured on this service's {runs} of PCAIL on this task"
        )
    stored = [
        (int(r["timesteps"]), float(r["wall_s"]))
        for entry in stored_runs().values()
        if entry.get("status") == "done"
        and (r := entry.get("result") or {}).get("env_id") == env_id
        and r.get("algo") == "pcail"
        and r.get("wall_s")
    ]
    if stored:
        rate = sum(s for s, _ in stored) / sum(w for _, w in stored)
        setup = SETUP_S.get(env_id, DEFAULT_SETUP_S)
        return Speed(
            rate, setup, f"measured: paper-core's {len(stored)} PCAIL runs of this task"
        )
    if env_id in STEPS_PER_S:
        return Speed(STEPS_PER_S[env_id], SETUP_S[env_id], f"measured {MEASURED_AT}")
    like = LIKE.get(env_id, "Hopper-v5")
    return Speed(STEPS_PER_S[like], SETUP_S[like], f"not measured; {like}'s speed")


def steps_per_iteration(env_id: str) -> int:
    ppo = PPO_DEFAULTS.get(env_id, GENERIC_PPO)
    return ppo.n_envs * ppo.n_steps


def presets_for(env_id: str, speed: Speed) -> list[Preset]:
    """Quick, standard and paper budgets of a task at its PPO defaults, ordered."""
    per_iter = steps_per_iteration(env_id)
    window = AlgoParams().window

    def make(
        name: str, label: str, iterations: int, evals: int, why: str, total: int = 0
    ) -> Preset:
        iterations = max(2, iterations)
        trained = iterations * per_iter
        return Preset(
            name=name,
            label=label,
            total_timesteps=total or trained,
            eval_every=max(1, iterations // evals),
            iterations=iterations,
            expected_s=round(speed.setup_s + trained / speed.steps_per_s, 1),
            explanation=why,
        )

    quick_iters = min(
        window, max(4, math.floor(QUICK_SECONDS * speed.steps_per_s / per_iter))
    )
    paper_steps = PAPER_STEPS.get(env_id, 1_000_000)
    paper_iters = math.ceil(paper_steps / per_iter)
    whole = (
        ""
        if paper_iters * per_iter == paper_steps
        else f" (training runs whole iterations of {per_iter:,} steps, so it "
        f"ends at {paper_iters * per_iter:,})"
    )
    return [
        make(
            "quick",
            "Quick look",
            quick_iters,
            10,
            f"a first look, about 10 evaluations; {quick_iters} iterations, so "
            f"PCAIL's schedule (window {window}) does not act yet",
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
            paper_iters,
            50,
            f"paper-core's budget of this task: {paper_steps:,} timesteps, "
            f"{paper_iters} iterations{whole}",
            paper_steps,
        ),
    ]
