"""The seven tasks behind one factory (:mod:`pcail.envs.factory`)."""

import gymnasium as gym

USV_ENV_ID = "pcail/USVRecon-v0"

if USV_ENV_ID not in gym.registry:
    gym.register(
        id=USV_ENV_ID,
        entry_point="pcail.envs.usv:USVReconEnv",
        max_episode_steps=None,
    )
