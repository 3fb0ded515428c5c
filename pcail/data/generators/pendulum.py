"""Scripted Pendulum-v1 demonstrators and the paper's 1:4 mixture.

The optimal demonstrator pumps energy into the pendulum with saturated torque
until it approaches the upright, then balances it with a PD law. With
``I = m l^2 / 3`` and ``E = I thdot^2 / 2 + (m g l / 2)(cos theta - 1)`` (zero
upright at rest), Pendulum-v1's dynamics give ``dE/dt = thdot * u``, so the
swing-up law is ``u = -k_E E sign(thdot)``; inside ``|theta| < catch_angle``
the balance law is ``u = -(k_p theta + k_d thdot)`` (``k_p > 5`` is needed to
beat gravity's 15 rad/s^2 per rad at 3 rad/s^2 per unit torque). It scores
about -155 per 200 steps from gymnasium's random starts.

The sub-optimal demonstrator is the same controller made worse: a weak
swing-up gain, a barely stabilising balance gain, an observation delay and
Gaussian torque noise (about -700 per 200 steps).

Ground-truth confidence: 1 on optimal trajectories; a sub-optimal one gets its
return normalised between doing nothing and the optimal controller from the
same start, ``(R - R_passive) / (R_optimal - R_passive)``, clipped to
``[0, 0.99]``.
"""

from __future__ import annotations

import dataclasses
from collections import deque

import gymnasium as gym
import numpy as np

from pcail.data.dataset import Dataset

ENV_ID = "Pendulum-v1"
MAX_TORQUE = 2.0
INERTIA = 1.0 / 3.0
"""``m l^2 / 3`` with Pendulum-v1's m = l = 1."""
GRAVITY_TORQUE = 5.0
"""``m g l / 2`` with g = 10."""
MAX_SUBOPTIMAL_CONFIDENCE = 0.99


@dataclasses.dataclass(frozen=True)
class ControllerParams:
    """Gains and imperfections of a scripted Pendulum demonstrator."""

    swing_gain: float = 10.0
    """k_E of the energy-pumping law (large: saturated, fastest swing-up)."""
    kp: float = 10.0
    """Proportional gain of the balance law."""
    kd: float = 2.0
    """Derivative gain of the balance law."""
    catch_angle: float = 0.8
    """|theta| (rad) below which the balance law takes over."""
    delay: int = 0
    """Steps by which the controller sees old observations."""
    noise_std: float = 0.0
    """Std of Gaussian noise added to the torque (before clipping)."""


OPTIMAL = ControllerParams()
SUBOPTIMAL = ControllerParams(swing_gain=0.6, kp=6.0, kd=0.5, delay=2, noise_std=0.5)


class PendulumController:
    """Energy swing-up plus PD balance, with optional delay and noise."""

    def __init__(self, params: ControllerParams, rng: np.random.Generator) -> None:
        self.params = params
        self.rng = rng
        self._seen: deque[np.ndarray] = deque(maxlen=params.delay + 1)

    def reset(self, obs: np.ndarray) -> None:
        """Start an episode: the delay buffer holds the first observation."""
        self._seen.clear()
        self._seen.extend([obs] * (self.params.delay + 1))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """The torque for the current observation, shape (1,)."""
        self._seen.append(obs)
        cos, sin, thdot = (float(v) for v in self._seen[0])
        p = self.params
        if cos > np.cos(p.catch_angle):
            torque = -(p.kp * np.arctan2(sin, cos) + p.kd * thdot)
        else:
            energy = 0.5 * INERTIA * thdot**2 + GRAVITY_TORQUE * (cos - 1.0)
            torque = -p.swing_gain * energy * (1.0 if thdot >= 0 else -1.0)
        if p.noise_std:
            torque += p.noise_std * self.rng.normal()
        return np.array([np.clip(torque, -MAX_TORQUE, MAX_TORQUE)], dtype=np.float32)


def _passive(obs: np.ndarray) -> np.ndarray:
    return np.zeros(1, dtype=np.float32)


def rollout(
    env: gym.Env,
    policy: PendulumController | None,
    reset_seed: int,
) -> dict[str, np.ndarray]:
    """One episode (to the time limit) from ``env.reset(seed=reset_seed)``.

    Args:
        env: A Pendulum-v1 env with its time limit.
        policy: The controller; None applies no torque.
        reset_seed: Seed of the start state.

    Returns:
        ``obs``, ``acts``, ``rews``, ``next_obs``, ``dones``, ``qpos`` (angle
        in [-pi, pi)) and ``qvel`` per step, ``qpos``/``qvel`` being the state
        that ``obs`` shows.
    """
    obs, _ = env.reset(seed=reset_seed)
    act_fn = _passive if policy is None else policy
    if policy is not None:
        policy.reset(obs)
    steps: dict[str, list[np.ndarray]] = {
        k: [] for k in ("obs", "acts", "rews", "next_obs", "dones", "qpos", "qvel")
    }
    done = False
    while not done:
        theta, thdot = env.unwrapped.state  # type: ignore[attr-defined]
        acts = act_fn(obs)
        next_obs, rew, terminated, truncated, _ = env.step(acts)
        done = terminated or truncated
        for key, value in (
            ("obs", obs),
            ("acts", acts),
            ("rews", rew),
            ("next_obs", next_obs),
            ("dones", terminated),
            ("qpos", [(theta + np.pi) % (2 * np.pi) - np.pi]),
            ("qvel", [thdot]),
        ):
            steps[key].append(np.asarray(value))
        obs = next_obs
    return {k: np.stack(v) for k, v in steps.items()}


def generate_pendulum_mixture(
    rng: np.random.Generator,
    n_optimal: int = 1,
    n_suboptimal: int = 4,
    optimal: ControllerParams = OPTIMAL,
    suboptimal: ControllerParams = SUBOPTIMAL,
) -> Dataset:
    """The paper's Pendulum mixture: optimal trajectories first, then sub-optimal.

    Args:
        rng: The only source of randomness (start states and torque noise).
        n_optimal: Trajectories of the optimal demonstrator.
        n_suboptimal: Trajectories of the sub-optimal demonstrator.
        optimal: Parameters of the optimal demonstrator.
        suboptimal: Parameters of the sub-optimal demonstrator.

    Returns:
        200-step trajectories with rewards, true next observations, ``qpos``/
        ``qvel`` and per-step ground-truth confidence (module docstring).
    """
    env = gym.make(ENV_ID)
    kinds = [("optimal", optimal)] * n_optimal + [("sub-optimal", suboptimal)] * (
        n_suboptimal
    )
    episodes, meta, confidence = [], [], []
    for kind, params in kinds:
        reset_seed = int(rng.integers(2**31))
        episode = rollout(env, PendulumController(params, rng), reset_seed)
        ret = float(episode["rews"].sum())
        if kind == "optimal":
            conf = 1.0
        else:
            best = rollout(env, PendulumController(optimal, rng), reset_seed)
            passive = rollout(env, None, reset_seed)
            best_ret, passive_ret = (
                float(best["rews"].sum()),
                float(passive["rews"].sum()),
            )
            conf = (ret - passive_ret) / max(best_ret - passive_ret, 1e-6)
            conf = float(np.clip(conf, 0.0, MAX_SUBOPTIMAL_CONFIDENCE))
        episodes.append(episode)
        confidence.append(np.full(len(episode["obs"]), conf))
        meta.append({"demonstrator": kind, "reset_seed": reset_seed, "return": ret})
    env.close()
    lengths = [len(e["obs"]) for e in episodes]
    cat = {k: np.concatenate([e[k] for e in episodes]) for k in episodes[0]}
    return Dataset(
        obs=cat["obs"].astype(np.float32),
        acts=cat["acts"].astype(np.float32),
        episode_starts=np.concatenate([[0], np.cumsum(lengths)[:-1]]),
        env_id=ENV_ID,
        next_obs=cat["next_obs"].astype(np.float32),
        rews=cat["rews"].astype(np.float64),
        terminals=cat["dones"].astype(bool),
        confidence=np.concatenate(confidence),
        qpos=cat["qpos"].astype(np.float64),
        qvel=cat["qvel"].astype(np.float64),
        traj_meta=tuple(meta),
        provenance={
            "source": "pcail",
            "env_id": ENV_ID,
            "gymnasium_version": gym.__version__,
            "generator": f"{__name__}.generate_pendulum_mixture",
            "params": {
                "n_optimal": n_optimal,
                "n_suboptimal": n_suboptimal,
                "optimal": dataclasses.asdict(optimal),
                "suboptimal": dataclasses.asdict(suboptimal),
            },
        },
    )


def pendulum_mixture(
    seed: int = 0, n_optimal: int = 1, n_suboptimal: int = 4
) -> Dataset:
    """The registry's ``pendulum-mixture``: :func:`generate_pendulum_mixture` seeded.

    Args:
        seed: Seed of ``np.random.default_rng``.
        n_optimal: Trajectories of the optimal demonstrator.
        n_suboptimal: Trajectories of the sub-optimal demonstrator.
    """
    return generate_pendulum_mixture(
        np.random.default_rng(seed), n_optimal=n_optimal, n_suboptimal=n_suboptimal
    )
