"""One driven episode of ``pcail/USVRecon-v0``: its steps, its state, its record.

:class:`DrivenEpisode` wraps the task's gymnasium env (the same simulator
that training and the simulated operators use), applies one
``(throttle, steering)`` input per control step through
:func:`~pcail_service.drive.mixing.mix_thrusters`, and keeps what a dataset
trajectory needs, in the layout of the simulated operators' set
(:mod:`pcail.data.generators.usv_operators`): ``obs``, ``next_obs``,
``acts`` (the thruster commands), ``rews``, ``terminals`` (success or
collision only) and ``qpos`` (the pose ``(x, y, heading)`` at each ``obs``).

The state sent to the browser after every step (:meth:`DrivenEpisode.state`)
holds the pose, the speed over ground (m/s), the distance (m) and relative
bearing to the target (degrees, clockwise from the bow: positive means the
target lies to starboard), the clearance (m) between the hull and the nearest
obstacle or the shore, the thruster commands and the step index.
"""

from __future__ import annotations

import dataclasses
import math
from datetime import datetime
from typing import Any

import numpy as np

from pcail.envs import USV_ENV_ID
from pcail.envs.usv.batched import SURGE_SCALE, SWAY_SCALE, TaskParams
from pcail.envs.usv.env import USVReconEnv
from pcail.envs.usv.layout import as_layout
from pcail.envs.usv.sensors import clearance
from pcail_service.drive.mixing import mix_thrusters
from pcail_service.models import DriveOutcome, utcnow

DRIVABLE_TASKS = (USV_ENV_ID,)
"""Tasks with a keyboard and gamepad mapping (throttle and steering)."""


@dataclasses.dataclass(frozen=True)
class RecordedEpisode:
    """A finished episode: its dataset arrays and its summary."""

    arrays: dict[str, np.ndarray]
    """``obs``, ``next_obs``, ``acts``, ``rews``, ``terminals``, ``qpos`` (T rows)."""
    outcome: DriveOutcome
    summary: dict[str, Any]
    """Final ``success``, ``collision``, ``path_length``,
    ``straight_line_distance``, ``path_efficiency``, ``min_clearance``,
    ``final_pose``, ``layout``, ``return``, ``steps``."""
    started_at: datetime
    ended_at: datetime

    @property
    def steps(self) -> int:
        """Control steps driven."""
        return len(self.arrays["acts"])


class DrivenEpisode:
    """An episode driven one input at a time (see module docstring).

    Args:
        layout_seed: seed of the scene (the same seed gives the same lake,
            start, target and current); None draws a fresh one.
    """

    env_id = USV_ENV_ID
    obs_dim = TaskParams().obs_dim
    act_dim = 2

    def __init__(self, layout_seed: int | None) -> None:
        self.env = USVReconEnv()
        obs, info = self.env.reset(seed=layout_seed)
        self.layout: dict[str, Any] = info["layout"]
        self.started_at = utcnow()
        self.obs = [obs]
        self.poses = [np.asarray(info["pose"], dtype=np.float64)]
        self.acts: list[tuple[float, float]] = []
        self.rews: list[float] = []
        gap = self._clearance(self.poses[0])
        self.info: dict[str, Any] = {
            "success": False,
            "collision": False,
            "path_length": 0.0,
            "straight_line_distance": info["straight_line_distance"],
            "distance_to_target": info["straight_line_distance"],
            "clearance": gap,
            "min_clearance": gap,
        }
        self.outcome: DriveOutcome | None = None

    @property
    def control_period(self) -> float:
        """Seconds of simulated time per step."""
        return self.env.task.control_period

    @property
    def max_steps(self) -> int:
        """Steps before the episode times out."""
        return self.env.task.max_steps

    def scene(self) -> dict[str, Any]:
        """What the browser draws once: layout, lake bounds, target radius."""
        return {
            "layout": self.layout,
            "bounds": {"half_size": self.layout["half_size"]},
            "success_radius": self.env.task.success_radius,
            "hull_radius": self.env.task.vessel.hull_radius,
            "control_period": self.control_period,
            "max_steps": self.max_steps,
        }

    def step(self, throttle: float, steering: float) -> None:
        """Apply one input for one control period; sets :attr:`outcome` at the end."""
        if self.outcome is not None:
            raise RuntimeError("the episode has ended")
        left, right = mix_thrusters(throttle, steering)
        obs, reward, terminated, truncated, info = self.env.step(
            np.array([left, right], dtype=np.float32)
        )
        self.obs.append(obs)
        self.poses.append(np.asarray(info["pose"], dtype=np.float64))
        self.acts.append((left, right))
        self.rews.append(reward)
        self.info = info
        if info["success"]:
            self.outcome = DriveOutcome.success
        elif info["collision"]:
            self.outcome = DriveOutcome.collision
        elif truncated or terminated:
            self.outcome = DriveOutcome.timeout

    def truncate(self) -> None:
        """End the episode early (stopped, connection lost, server shutting down)."""
        if self.outcome is None:
            self.outcome = DriveOutcome.truncated

    def state(self) -> dict[str, Any]:
        """The browser's per-step state (see module docstring)."""
        obs = self.obs[-1]
        bearing = -math.degrees(math.atan2(float(obs[4]), float(obs[5])))
        left, right = self.acts[-1] if self.acts else (0.0, 0.0)
        return {
            "step": len(self.acts),
            "pose": self.poses[-1].tolist(),
            "speed": math.hypot(
                float(obs[0]) * SURGE_SCALE, float(obs[1]) * SWAY_SCALE
            ),
            "distance": float(self.info["distance_to_target"]),
            "bearing": bearing,
            "clearance": float(self.info["clearance"]),
            "thrusters": [left, right],
            "outcome": None if self.outcome is None else self.outcome.value,
        }

    def record(self) -> RecordedEpisode:
        """The ended episode's arrays and summary."""
        if self.outcome is None:
            raise RuntimeError("the episode has not ended")
        n = len(self.acts)
        obs = np.asarray(self.obs, dtype=np.float32)
        terminals = np.zeros(n, dtype=bool)
        if n and self.outcome in (DriveOutcome.success, DriveOutcome.collision):
            terminals[-1] = True
        info = self.info
        success = bool(info["success"])
        straight = float(info["straight_line_distance"])
        summary = {
            "success": success,
            "collision": bool(info["collision"]),
            "path_length": float(info["path_length"]),
            "straight_line_distance": straight,
            "path_efficiency": float(info["path_length"]) / straight
            if success
            else None,
            "min_clearance": float(info["min_clearance"]),
            "final_pose": self.poses[-1].tolist(),
            "layout": self.layout,
            "return": float(sum(self.rews)),
            "steps": n,
        }
        return RecordedEpisode(
            arrays={
                "obs": obs[:n],
                "next_obs": obs[1 : n + 1],
                "acts": np.asarray(self.acts, dtype=np.float32).reshape(n, 2),
                "rews": np.asarray(self.rews, dtype=np.float32),
                "terminals": terminals,
                "qpos": np.asarray(self.poses[:n], dtype=np.float64).reshape(n, 3),
            },
            outcome=self.outcome,
            summary=summary,
            started_at=self.started_at,
            ended_at=utcnow(),
        )

    def _clearance(self, pose: np.ndarray) -> float:
        lake = as_layout(self.layout)
        return float(
            clearance(
                pose[None],
                lake.obstacles[None],
                np.ones((1, len(lake.obstacles)), dtype=bool),
                np.array([lake.half_size]),
                self.env.task.vessel.hull_radius,
            )[0]
        )
