"""What a replay needs to know about each task: its kind, frame period and model.

The five locomotion tasks are MuJoCo models drawn from their geoms; Pendulum
(classic control, no MuJoCo model) is a rod and a bob turned by its angle; the
USV lake is drawn from the episode's layout and the boat's poses.
"""

from __future__ import annotations

import functools
from typing import Literal

import mujoco

from pcail.envs import USV_ENV_ID
from pcail.envs.factory import make_env

MUJOCO_IDS = ("Hopper-v5", "Walker2d-v5", "HalfCheetah-v5", "Swimmer-v5", "Ant-v5")
"""Tasks replayed by setting ``qpos``/``qvel`` on their MuJoCo model."""
PENDULUM_ID = "Pendulum-v1"

Kind = Literal["mujoco", "pendulum", "usv"]


class ReplayError(ValueError):
    """An episode that cannot be replayed (unknown task, missing states)."""


def task_kind(env_id: str) -> Kind:
    """How a task is drawn.

    Raises:
        ReplayError: For a task without a replay.
    """
    if env_id in MUJOCO_IDS:
        return "mujoco"
    if env_id == PENDULUM_ID:
        return "pendulum"
    if env_id == USV_ENV_ID:
        return "usv"
    raise ReplayError(f"env_id: no replay for {env_id!r}")


@functools.cache
def _task(env_id: str) -> tuple[mujoco.MjModel | None, float]:
    env = make_env(env_id)
    try:
        base = env.unwrapped
        if task_kind(env_id) == "usv":
            return None, float(base.task.control_period)  # type: ignore[attr-defined]
        return getattr(base, "model", None), float(base.dt)  # type: ignore[attr-defined]
    finally:
        env.close()


def frame_period(env_id: str) -> float:
    """Simulated seconds between two recorded frames (the env's control period)."""
    task_kind(env_id)
    return _task(env_id)[1]


def mujoco_model(env_id: str) -> mujoco.MjModel:
    """The task's MuJoCo model, built once per process and shared read-only."""
    if task_kind(env_id) != "mujoco":
        raise ReplayError(f"env_id: {env_id!r} has no MuJoCo model")
    model = _task(env_id)[0]
    assert model is not None
    return model
