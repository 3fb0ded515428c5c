"""Whether a dataset's observations and actions fit an environment's spaces."""

from __future__ import annotations

from typing import TYPE_CHECKING

from pcail.data.dataset import Dataset, DatasetError

if TYPE_CHECKING:
    import gymnasium as gym


def validate_for_env(
    dataset: Dataset, observation_space: gym.Space, action_space: gym.Space
) -> None:
    """Check that a dataset's observations and actions fit an environment.

    Args:
        dataset: The demonstrations.
        observation_space: The environment's observation space.
        action_space: The environment's action space.

    Raises:
        DatasetError: On a shape mismatch; the message names both shapes.
    """
    for what, data_shape, space in (
        ("observation", dataset.obs.shape[1:], observation_space),
        ("action", dataset.acts.shape[1:], action_space),
    ):
        if tuple(data_shape) != tuple(space.shape or ()):
            raise DatasetError(
                f"{what} shape mismatch: dataset {dataset.env_id!r} has "
                f"{tuple(data_shape)}, environment {what} space has "
                f"{tuple(space.shape or ())}"
            )
