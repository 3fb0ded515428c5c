"""One factory for every task, used by the trainer, the evaluator and the viewer.

``make_env(env_id, seed=..., record=True)`` returns a gymnasium env; with
``record`` the :class:`~pcail.envs.state_recorder.StateRecorder` wrapper adds the
simulator state (MuJoCo ``qpos``/``qvel``, USV pose) of every step to ``info``
so an episode can be replayed in 3D.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym

from pcail.envs import USV_ENV_ID
from pcail.envs.ids import check_env_id
from pcail.envs.state_recorder import StateRecorder

ENV_KWARGS: dict[str, dict[str, Any]] = {
    "Ant-v5": {"include_cfrc_ext_in_observation": False},
}
"""Constructor keywords that make gymnasium's v5 tasks match the paper's data
(Ant: 27-wide observations, the v2 layout without contact forces)."""


def make_env(env_id: str, *, record: bool = False, **kwargs: Any) -> gym.Env:
    """Build one task by id; ``kwargs`` override :data:`ENV_KWARGS`.

    Any id :func:`pcail.envs.ids.check_env_id` accepts; ``module:EnvId`` imports
    ``module`` first (gymnasium's rule).
    """
    check_env_id(env_id)
    if env_id == USV_ENV_ID:
        import pcail.envs.usv  # noqa: F401  (registers the module's class)
    env = gym.make(env_id, **{**ENV_KWARGS.get(env_id, {}), **kwargs})
    return StateRecorder(env) if record else env
