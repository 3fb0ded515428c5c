"""Many boats in one numpy step: the simulator behind every USV env.

:class:`BatchedUSV` holds the state of ``B`` boats, each in its own lake
(:class:`~pcail.envs.usv.layout.Layout`), and advances them together. The
single-boat gymnasium env is this class with ``B = 1`` and the SB3 VecEnv is
this class with ``B = num_envs``, so the physics, sensing, reward and
termination code exists once.

One control step of a boat, with commands ``a = (left, right)`` clipped to
[-1, 1]:

1. ``n_substeps`` physics steps of ``control_period / n_substeps`` s
   (:func:`~pcail.envs.usv.dynamics.physics_step`), the path length growing by
   the distance moved in each;
2. distance ``d`` to the target and hull clearance ``c``
   (:func:`~pcail.envs.usv.sensors.clearance`); ``collision = c < 0``,
   ``success = d <= success_radius and not collision``; both terminate, and
   ``max_steps`` control steps truncate;
3. reward ``r = r_progress + r_time + r_energy + r_success + r_collision`` with
   ``r_progress = w_p (d_prev - d)``, ``r_time = -c_t``,
   ``r_energy = -w_e (a_left^2 + a_right^2)``,
   ``r_success = R_s [success]``, ``r_collision = -R_c [collision]``.

Contact is checked once per control step; the boat moves at most about 1 m in
one, less than the smallest obstacle radius, so it cannot pass through one.
A boat whose episode has ended keeps moving until it is reset.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from pcail.envs.usv.dynamics import (
    VesselParams,
    ground_velocity,
    physics_step,
    thrust,
    wrap_angle,
)
from pcail.envs.usv.layout import Layout
from pcail.envs.usv.sensors import clearance, range_finder

SURGE_SCALE = 2.5
"""Surge speed (m/s) that maps to observation 1."""
SWAY_SCALE = 1.0
"""Sway speed (m/s) that maps to observation 1."""
YAW_RATE_SCALE = 1.0
"""Yaw rate (rad/s) that maps to observation 1."""

INFO_KEYS = (
    "success",
    "collision",
    "path_length",
    "straight_line_distance",
    "distance_to_target",
    "clearance",
    "min_clearance",
    "reward_progress",
    "reward_time",
    "reward_energy",
    "reward_success",
    "reward_collision",
)
"""Per-step scalar ``info`` entries (``pose`` comes besides them)."""


@dataclasses.dataclass(frozen=True)
class TaskParams:
    """Control, sensing, termination and reward of the reconnaissance task."""

    max_steps: int = 400
    """Control steps before the episode is truncated."""
    control_period: float = 0.5
    """Seconds between two actions."""
    n_substeps: int = 5
    """Physics steps per control period."""
    success_radius: float = 5.0
    """Distance to the target in m that counts as reaching it."""
    n_beams: int = 24
    """Range-finder beams over 360 degrees."""
    beam_range: float = 50.0
    """Range-finder range in m."""
    progress_reward_weight: float = 0.1
    """w_p: reward per metre of progress toward the target."""
    time_cost: float = 0.01
    """c_t: cost of each control step."""
    energy_cost_weight: float = 0.01
    """w_e: cost per unit of squared thruster command."""
    success_reward: float = 10.0
    """R_s: bonus on reaching the target."""
    collision_penalty: float = 10.0
    """R_c: penalty on touching an obstacle or the shore."""
    vessel: VesselParams = dataclasses.field(default_factory=VesselParams)
    """The boat's physical constants."""

    def __post_init__(self) -> None:
        for name in ("max_steps", "n_substeps", "n_beams"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name}: must be >= 1, got {getattr(self, name)}")
        for name in ("control_period", "success_radius", "beam_range"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")

    @property
    def obs_dim(self) -> int:
        """3 velocities + 3 target terms + the beams + 2 previous commands."""
        return 3 + 3 + self.n_beams + 2


@dataclasses.dataclass(frozen=True)
class BatchStep:
    """What one :meth:`BatchedUSV.step` returns for all boats."""

    obs: np.ndarray
    """(B, obs_dim) float32 observations after the step."""
    rews: np.ndarray
    """(B,) rewards."""
    terminated: np.ndarray
    """(B,) success or collision."""
    truncated: np.ndarray
    """(B,) step limit reached without termination."""
    pose: np.ndarray
    """(B, 3) poses ``(x, y, heading)`` after the step."""
    infos: dict[str, np.ndarray]
    """(B,) arrays under :data:`INFO_KEYS`."""

    def info(self, index: int) -> dict[str, Any]:
        """The gymnasium ``info`` dict of one boat (Python scalars, pose array)."""
        info: dict[str, Any] = {"pose": self.pose[index].copy()}
        for key in INFO_KEYS:
            value = self.infos[key][index]
            info[key] = bool(value) if value.dtype == bool else float(value)
        return info


class BatchedUSV:
    """State and step of ``n_boats`` boats (see module docstring).

    Args:
        n_boats: batch size B.
        task: task constants shared by all boats.
        max_obstacles: room for obstacles per boat; layouts are padded to it,
            and it grows when a layout has more.
    """

    def __init__(
        self, n_boats: int, task: TaskParams = TaskParams(), max_obstacles: int = 16
    ) -> None:
        if n_boats < 1:
            raise ValueError(f"n_boats: must be >= 1, got {n_boats}")
        self.n_boats = n_boats
        self.task = task
        self.max_obstacles = max_obstacles
        self.pose = np.zeros((n_boats, 3))
        self.nu_r = np.zeros((n_boats, 3))
        self.prev_acts = np.zeros((n_boats, 2))
        self.current = np.zeros((n_boats, 2))
        self.target = np.zeros((n_boats, 2))
        self.half_size = np.full(n_boats, 100.0)
        self.obstacles = np.zeros((n_boats, max_obstacles, 3))
        self.mask = np.zeros((n_boats, max_obstacles), dtype=bool)
        self.steps = np.zeros(n_boats, dtype=np.int64)
        self.path_length = np.zeros(n_boats)
        self.straight_line_distance = np.zeros(n_boats)
        self.distance = np.zeros(n_boats)
        self.min_clearance = np.zeros(n_boats)

    def reset(
        self, indices: Sequence[int] | np.ndarray, layouts: Sequence[Layout]
    ) -> np.ndarray:
        """Start new episodes for some boats, at rest at their layouts' start.

        Args:
            indices: the boats to reset.
            layouts: one scene per index.

        Returns:
            Their first observations, shape (len(indices), obs_dim).
        """
        idx = np.asarray(indices, dtype=np.int64)
        if len(idx) != len(layouts):
            raise ValueError(f"{len(idx)} indices but {len(layouts)} layouts")
        self._make_room(max((len(layout.obstacles) for layout in layouts), default=0))
        for i, layout in zip(idx, layouts, strict=True):
            k = len(layout.obstacles)
            self.obstacles[i] = 0.0
            self.obstacles[i, :k] = layout.obstacles
            self.mask[i] = np.arange(self.max_obstacles) < k
            self.pose[i] = layout.start
            self.target[i] = layout.target
            self.current[i] = layout.current
            self.half_size[i] = layout.half_size
        self.nu_r[idx] = 0.0
        self.prev_acts[idx] = 0.0
        self.steps[idx] = 0
        self.path_length[idx] = 0.0
        self.distance[idx] = np.hypot(*(self.target[idx] - self.pose[idx, :2]).T)
        self.straight_line_distance[idx] = self.distance[idx]
        self.min_clearance[idx] = self._clearance(idx)
        return self._observe(idx)

    def step(self, acts: np.ndarray) -> BatchStep:
        """Advance every boat by one control step (see module docstring).

        Args:
            acts: thruster commands ``(left, right)``, shape (B, 2).
        """
        task = self.task
        acts = np.clip(
            np.asarray(acts, dtype=np.float64).reshape(self.n_boats, 2), -1, 1
        )
        tau = thrust(acts, task.vessel)
        dt = task.control_period / task.n_substeps
        for _ in range(task.n_substeps):
            previous = self.pose[:, :2]
            self.pose, self.nu_r = physics_step(
                self.pose, self.nu_r, tau, self.current, task.vessel, dt
            )
            self.path_length += np.hypot(*(self.pose[:, :2] - previous).T)
        self.steps += 1
        self.prev_acts = acts
        distance = np.hypot(*(self.target - self.pose[:, :2]).T)
        gap = self._clearance(slice(None))
        self.min_clearance = np.minimum(self.min_clearance, gap)
        collision = gap < 0.0
        success = (distance <= task.success_radius) & ~collision
        terminated = success | collision
        truncated = (self.steps >= task.max_steps) & ~terminated
        infos = {
            "success": success,
            "collision": collision,
            "path_length": self.path_length.copy(),
            "straight_line_distance": self.straight_line_distance.copy(),
            "distance_to_target": distance,
            "clearance": gap,
            "min_clearance": self.min_clearance.copy(),
            "reward_progress": task.progress_reward_weight * (self.distance - distance),
            "reward_time": np.full(self.n_boats, -task.time_cost),
            "reward_energy": -task.energy_cost_weight * (acts**2).sum(axis=1),
            "reward_success": task.success_reward * success,
            "reward_collision": -task.collision_penalty * collision,
        }
        self.distance = distance
        rews = sum(infos[key] for key in INFO_KEYS if key.startswith("reward_"))
        return BatchStep(
            obs=self._observe(slice(None)),
            rews=np.asarray(rews, dtype=np.float64),
            terminated=terminated,
            truncated=truncated,
            pose=self.pose.copy(),
            infos=infos,
        )

    def _make_room(self, n_obstacles: int) -> None:
        """Widen the obstacle padding to at least ``n_obstacles``."""
        extra = n_obstacles - self.max_obstacles
        if extra > 0:
            self.obstacles = np.pad(self.obstacles, ((0, 0), (0, extra), (0, 0)))
            self.mask = np.pad(self.mask, ((0, 0), (0, extra)))
            self.max_obstacles = n_obstacles

    def _clearance(self, idx: np.ndarray | slice) -> np.ndarray:
        return clearance(
            self.pose[idx],
            self.obstacles[idx],
            self.mask[idx],
            self.half_size[idx],
            self.task.vessel.hull_radius,
        )

    def _observe(self, idx: np.ndarray | slice) -> np.ndarray:
        """Observation rows (see :class:`~pcail.envs.usv.env.USVReconEnv`)."""
        task = self.task
        pose = self.pose[idx]
        nu = ground_velocity(pose, self.nu_r[idx], self.current[idx])
        velocity = np.clip(nu / (SURGE_SCALE, SWAY_SCALE, YAW_RATE_SCALE), -1.0, 1.0)
        offset = self.target[idx] - pose[:, :2]
        distance = np.hypot(offset[:, 0], offset[:, 1])
        bearing = wrap_angle(np.arctan2(offset[:, 1], offset[:, 0]) - pose[:, 2])
        diagonal = 2.0 * np.sqrt(2.0) * self.half_size[idx]
        beams = range_finder(
            pose,
            self.obstacles[idx],
            self.mask[idx],
            self.half_size[idx],
            task.n_beams,
            task.beam_range,
        )
        obs = np.concatenate(
            [
                velocity,
                np.minimum(distance / diagonal, 1.0)[:, None],
                np.sin(bearing)[:, None],
                np.cos(bearing)[:, None],
                beams / task.beam_range,
                self.prev_acts[idx],
            ],
            axis=1,
        )
        return obs.astype(np.float32)
