"""Load any supported demonstration file as a :class:`~pcail.data.dataset.Dataset`.

:func:`load_dataset` recognises the file by its format:

- ``*.npz``: a pcail dataset (:meth:`Dataset.load`);
- ``*_mixture.npy``: PN-GAIL's Pendulum file when the task is Pendulum,
  otherwise a 2IWIL mixture of bare state-action pairs;
- ``*_stage<k>.npy``: a WGAIL stage file;
- ``*.h5`` / ``*.hdf5``: a UID trajectory file.

A confidence file ``X_conf.npy`` beside ``X.npy`` is read with it.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from pcail.data.dataset import Dataset, DatasetError
from pcail.data.env_ids import env_dims, env_family
from pcail.data.importers import pngail, twoiwil, uid, wgail

if TYPE_CHECKING:
    import gymnasium as gym

FORMATS = (
    "a pcail dataset (*.npz)",
    "a 2IWIL or PN-GAIL mixture (*_mixture.npy)",
    "a WGAIL stage file (*_stage1.npy, *_stage2.npy)",
    "a UID trajectory file (*.h5, *.hdf5)",
)


def load_dataset(path: str | Path, env_id: str | None = None) -> Dataset:
    """Load a demonstration file of any supported format.

    Args:
        path: The file (see the module docstring for the formats).
        env_id: The task the data is for. When the file names its own task
            (``Hopper-v2``), this must be the same task and replaces the
            file's version (a v2 file loads as the given version; without
            ``env_id`` public files load at v5). When it does not, this
            supplies it.

    Returns:
        The dataset, with provenance naming the source file.

    Raises:
        DatasetError: When the file is missing or not recognised, or its
            contents do not match its format or the task.
    """
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: no such file")
    name, suffix = path.stem, path.suffix.lower()
    if suffix == ".npz":
        dataset = _with_env_id(Dataset.load(path), env_id, path)
    elif suffix in (".h5", ".hdf5"):
        dataset = uid.load(path, env_id)
    elif suffix == ".npy" and name.endswith("_conf"):
        raise DatasetError(
            f"{path}: this is a confidence file; load the data file "
            f"{name.removesuffix('_conf')}.npy beside it"
        )
    elif suffix == ".npy" and name.endswith("_mixture"):
        is_pendulum = pngail.is_pendulum_file(path, env_id)
        dataset = (pngail if is_pendulum else twoiwil).load(path, env_id)
    elif suffix == ".npy" and wgail.NAME_PATTERN.search(name):
        dataset = wgail.load(path, env_id)
    else:
        raise DatasetError(
            f"{path}: unrecognised demonstration file; expected " + "; ".join(FORMATS)
        )
    _check_dims(dataset, path)
    return dataset


def _with_env_id(dataset: Dataset, env_id: str | None, path: Path) -> Dataset:
    """Check ``env_id`` against a saved dataset's task and adopt its version."""
    if env_id is None or env_id == dataset.env_id:
        return dataset
    if env_family(env_id) != env_family(dataset.env_id):
        raise DatasetError(
            f"{path}: the file holds {dataset.env_id} data, not {env_id}"
        )
    provenance = {**dataset.provenance, "env_id_overridden_from": dataset.env_id}
    return dataset.replace(env_id=env_id, provenance=provenance)


def _check_dims(dataset: Dataset, path: Path) -> None:
    dims = env_dims(dataset.env_id)
    if dims is not None and dims != (dataset.obs_dim, dataset.act_dim):
        raise DatasetError(
            f"{path}: obs/act widths ({dataset.obs_dim}, {dataset.act_dim}) do not "
            f"match {dataset.env_id}'s {dims}"
        )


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
