"""An SB3 VecEnv of ``num_envs`` boats simulated together in one numpy step.

:class:`USVVecEnv` runs :class:`~pcail.envs.usv.batched.BatchedUSV` with one
boat per sub-env and behaves like ``DummyVecEnv`` over
:class:`~pcail.envs.usv.env.USVReconEnv`: sub-env ``i`` draws its scenes from
its own generator, seeded with ``seed + i`` at the first reset after
:meth:`seed`, and is reset automatically when its episode ends (the last
observation goes to ``infos[i]["terminal_observation"]``, truncation to
``infos[i]["TimeLimit.truncated"]``, the new reset info to
``reset_infos[i]``). With the same seeds and actions it gives the same
observations, rewards and dones as ``num_envs`` single envs.

The sub-envs are rows of one simulator, not objects: :meth:`get_attr` and
:meth:`set_attr` reach the attributes they share (``task``,
``layout_params``, ``fixed_layout``, ``render_mode``), and the current scenes
are :attr:`USVVecEnv.layouts`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils.seeding import np_random
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from pcail.envs.usv.batched import BatchedUSV, TaskParams
from pcail.envs.usv.env import action_space, observation_space
from pcail.envs.usv.layout import Layout, LayoutParams, as_layout, sample_layout


class USVVecEnv(VecEnv):
    """``num_envs`` USV reconnaissance episodes stepped as one batch.

    Args:
        num_envs: number of boats.
        seed: sub-env ``i`` is seeded with ``seed + i`` at the first reset;
            None seeds from the operating system.
        layout_params: scene distribution (see ``USVReconEnv.layout_params``);
            None for the defaults.
        task: task constants (see ``USVReconEnv.task``); None for the defaults.
        layout: a fixed scene for every episode of every sub-env.
    """

    def __init__(
        self,
        num_envs: int,
        seed: int | None = None,
        *,
        layout_params: LayoutParams | None = None,
        task: TaskParams | None = None,
        layout: Layout | dict[str, Any] | None = None,
    ) -> None:
        self.render_mode = None
        self.layout_params = layout_params or LayoutParams()
        self.task = task or TaskParams()
        self.fixed_layout = None if layout is None else as_layout(layout)
        self.sim = BatchedUSV(
            num_envs, self.task, max_obstacles=self.layout_params.n_obstacles[1]
        )
        self.layouts: list[Layout | None] = [None] * num_envs
        self._rngs = [np_random()[0] for _ in range(num_envs)]
        self._acts = np.zeros((num_envs, 2))
        super().__init__(num_envs, observation_space(self.task), action_space())
        if seed is not None:
            self.seed(seed)

    def reset(self) -> VecEnvObs:
        for i, seed in enumerate(self._seeds):
            if seed is not None:
                self._rngs[i] = np_random(seed)[0]
        indices = np.arange(self.num_envs)
        obs = self._reset_envs(indices)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._acts = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2)

    def step_wait(self) -> VecEnvStepReturn:
        result = self.sim.step(self._acts)
        dones = result.terminated | result.truncated
        infos = [result.info(i) for i in range(self.num_envs)]
        for info, truncated in zip(infos, result.truncated, strict=True):
            info["TimeLimit.truncated"] = bool(truncated)
        obs = result.obs
        ended = np.flatnonzero(dones)
        if len(ended):
            for i in ended:
                infos[i]["terminal_observation"] = obs[i].copy()
            obs[ended] = self._reset_envs(ended)
        return obs, result.rews.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """A shared attribute, once per index (see module docstring)."""
        return [getattr(self, attr_name) for _ in self._get_indices(indices)]

    def set_attr(
        self, attr_name: str, value: Any, indices: VecEnvIndices = None
    ) -> None:
        """Set a shared attribute; only for all sub-envs at once."""
        if len(list(self._get_indices(indices))) != self.num_envs:
            raise ValueError("USVVecEnv sub-envs share attributes: set them for all")
        setattr(self, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Not available: the sub-envs are rows of one simulator, not objects."""
        raise NotImplementedError(
            f"USVVecEnv has no sub-env objects to call {method_name!r} on"
        )

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        """No sub-env is wrapped."""
        return [False for _ in self._get_indices(indices)]

    def _reset_envs(self, indices: Sequence[int] | np.ndarray) -> np.ndarray:
        layouts = [self._next_layout(int(i)) for i in indices]
        obs = self.sim.reset(indices, layouts)
        for i, layout in zip(indices, layouts, strict=True):
            self.layouts[i] = layout
            self.reset_infos[i] = {
                "layout": layout.to_dict(),
                "pose": self.sim.pose[i].copy(),
                "straight_line_distance": layout.straight_line_distance,
            }
        return obs

    def _next_layout(self, index: int) -> Layout:
        """The scene of sub-env ``index``'s next episode (as ``USVReconEnv.reset``)."""
        options = self._options[index]
        if options and "layout" in options:
            return as_layout(options["layout"])
        if self.fixed_layout is not None:
            return self.fixed_layout
        return sample_layout(self._rngs[index], self.layout_params)
