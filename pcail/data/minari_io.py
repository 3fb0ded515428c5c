"""Minari (Farama's offline-RL dataset standard) export and import.

A :class:`Dataset` becomes one Minari episode per trajectory, stored in the
HDF5 format under ``$MINARI_DATASETS_PATH/<dataset_id>`` (``datasets_path``
overrides the variable for one call). Per episode: ``observations`` (T + 1
rows: the last is the final step's next observation, NaN where unknown),
``actions``, ``rewards`` (zeros where the source has none), ``terminations``,
``truncations`` (the last step of every episode that did not terminate), and
``infos`` with the per-step arrays ``confidence``, ``qpos`` and ``qvel``
where present. The pcail description (task, structure, which arrays are
known, per-trajectory metadata, provenance) goes into the dataset metadata
under ``pcail``, so that import restores the dataset exactly. Datasets made
elsewhere import too: all their arrays count as known and the task comes
from the recorded environment spec.

Unstructured datasets (bare state-action pairs) have no episodes and cannot
be exported.
"""

from __future__ import annotations

import contextlib
import json
import os
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from pcail.data.dataset import Dataset, DatasetError
from pcail.data.env_fit import validate_for_env

META_KEY = "pcail"
INFO_ARRAYS = ("confidence", "qpos", "qvel")
KNOWN_ARRAYS = ("next_obs", "rews", "terminals", *INFO_ARRAYS)


@contextlib.contextmanager
def _datasets_root(datasets_path: str | Path | None) -> Iterator[None]:
    """Point ``MINARI_DATASETS_PATH`` at ``datasets_path`` for the block."""
    if datasets_path is None:
        yield
        return
    old = os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = str(datasets_path)
    try:
        yield
    finally:
        if old is None:
            del os.environ["MINARI_DATASETS_PATH"]
        else:
            os.environ["MINARI_DATASETS_PATH"] = old


def _make_env(env_id: str) -> gym.Env | None:
    """The task's env (so Minari records its spec), or None if not makeable."""
    from pcail.envs.factory import ENV_KWARGS

    try:
        return gym.make(env_id, **ENV_KWARGS.get(env_id, {}))
    except (gym.error.Error, ImportError):
        return None


def _episode_buffers(dataset: Dataset) -> list[Any]:
    from minari.data_collector import EpisodeBuffer

    n = len(dataset)
    rews = dataset.rews if dataset.rews is not None else np.zeros(n)
    terminals = (
        dataset.terminals if dataset.terminals is not None else np.zeros(n, bool)
    )
    nan_row = np.full((1, dataset.obs_dim), np.nan, dtype=np.float32)
    buffers = []
    for k, sl in enumerate(dataset.trajectory_slices()):
        last = sl.stop - 1
        final = (
            dataset.next_obs[last : last + 1]
            if dataset.next_obs is not None
            else nan_row
        )
        truncations = np.zeros(sl.stop - sl.start, dtype=bool)
        truncations[-1] = not terminals[last]
        infos = {
            name: np.asarray(getattr(dataset, name)[sl])
            for name in INFO_ARRAYS
            if getattr(dataset, name) is not None
        }
        buffers.append(
            EpisodeBuffer(
                id=k,
                observations=np.concatenate([dataset.obs[sl], final]).astype(
                    np.float32
                ),
                actions=np.asarray(dataset.acts[sl], dtype=np.float32),
                rewards=list(np.asarray(rews[sl], dtype=np.float64)),
                terminations=list(np.asarray(terminals[sl], dtype=bool)),
                truncations=list(truncations),
                infos=infos or None,
            )
        )
    return buffers


def export_minari(
    dataset: Dataset,
    dataset_id: str,
    *,
    datasets_path: str | Path | None = None,
    author: str | None = None,
    description: str | None = None,
) -> Path:
    """Write ``dataset`` as the Minari dataset ``dataset_id``.

    Args:
        dataset: Structured demonstrations.
        dataset_id: Minari id, ``(namespace/)name-v<version>``.
        datasets_path: Root of the local Minari datasets; default
            ``$MINARI_DATASETS_PATH`` (Minari's own default: ~/.minari/datasets).
        author: Recorded as the dataset's author.
        description: Recorded as the dataset's description.

    Returns:
        The Minari dataset's directory.

    Raises:
        DatasetError: When the dataset is unstructured, the id is malformed or
            taken, or the data does not fit the task's spaces.
    """
    import minari

    if not dataset.structured:
        raise DatasetError(
            f"cannot export {dataset.env_id} state-action pairs to Minari: it "
            "stores episodes, and this dataset has no trajectories"
        )
    env = _make_env(dataset.env_id)
    box = gym.spaces.Box
    spaces = {
        "observation_space": box(-np.inf, np.inf, (dataset.obs_dim,), np.float32),
        "action_space": box(-np.inf, np.inf, (dataset.act_dim,), np.float32),
    }
    if env is not None:
        validate_for_env(dataset, env.observation_space, env.action_space)
        spaces = {}
    meta = {
        "format_version": 1,
        "env_id": dataset.env_id,
        "known": [name for name in KNOWN_ARRAYS if getattr(dataset, name) is not None],
        "traj_meta": list(dataset.traj_meta),
        "provenance": dataset.provenance,
        "content_hash": dataset.content_hash(),
    }
    with _datasets_root(datasets_path), warnings.catch_warnings():
        # Minari warns about every metadata field left empty (e-mail, permalink).
        warnings.filterwarnings("ignore", category=UserWarning, module="minari")
        try:
            created = minari.create_dataset_from_buffers(
                dataset_id=dataset_id,
                buffer=_episode_buffers(dataset),
                env=env,
                algorithm_name=str(dataset.provenance.get("generator", "pcail")),
                author=author or "pcail",
                description=description
                or f"pcail dataset from {dataset.provenance.get('source', 'unknown')}",
                data_format="hdf5",
                **spaces,
            )
        except ValueError as exc:
            raise DatasetError(f"Minari dataset {dataset_id!r}: {exc}") from exc
        finally:
            if env is not None:
                env.close()
        created.storage.update_metadata({META_KEY: json.dumps(meta)})
        return Path(created.storage.data_path).parent


def import_minari(
    dataset_id: str,
    *,
    datasets_path: str | Path | None = None,
    env_id: str | None = None,
) -> Dataset:
    """Read the local Minari dataset ``dataset_id`` (never downloads).

    Args:
        dataset_id: Minari id of a dataset already on disk.
        datasets_path: Root of the local Minari datasets (see
            :func:`export_minari`).
        env_id: The task, for datasets that record none (otherwise it must
            name the same task).

    Returns:
        The dataset; one trajectory per Minari episode.

    Raises:
        DatasetError: When the dataset is not found or its spaces are not flat
            boxes.
    """
    import minari

    with _datasets_root(datasets_path):
        try:
            source = minari.load_dataset(dataset_id)
        except (FileNotFoundError, ValueError) as exc:
            raise DatasetError(f"Minari dataset {dataset_id!r}: {exc}") from exc
        metadata = source.storage.metadata
        episodes = list(source.iterate_episodes())
    for name in ("observation_space", "action_space"):
        space = metadata[name]
        if not isinstance(space, gym.spaces.Box) or len(space.shape) != 1:
            raise DatasetError(
                f"Minari dataset {dataset_id!r}: {name} is {space}; only flat "
                "Box spaces import"
            )
    meta = json.loads(metadata[META_KEY]) if META_KEY in metadata else {}
    recorded = meta.get("env_id") or (
        source.env_spec.id if source.env_spec is not None else None
    )
    if recorded is None and env_id is None:
        raise DatasetError(
            f"Minari dataset {dataset_id!r} records no environment; pass env_id"
        )
    if recorded is not None and env_id is not None and recorded != env_id:
        raise DatasetError(
            f"Minari dataset {dataset_id!r} holds {recorded} data, not {env_id}"
        )
    known = set(meta.get("known", KNOWN_ARRAYS))
    arrays = _episode_arrays(episodes)
    lengths = [len(e.rewards) for e in episodes]
    optional: dict[str, Any] = {
        name: arrays.get(name) if name in known else None for name in KNOWN_ARRAYS
    }
    return Dataset(
        obs=arrays["obs"],
        acts=arrays["acts"],
        episode_starts=np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64),
        env_id=str(env_id or recorded),
        **optional,
        traj_meta=tuple(meta.get("traj_meta", ())),
        provenance=meta.get(
            "provenance",
            {"source": "minari", "dataset_id": dataset_id, "env_id": recorded},
        ),
    )


def _episode_arrays(episodes: list[Any]) -> dict[str, np.ndarray]:
    """Concatenate Minari episodes into flat per-step arrays."""
    parts: dict[str, list[np.ndarray]] = {
        k: [] for k in ("obs", "acts", "next_obs", "rews", "terminals")
    }
    for episode in episodes:
        observations = np.asarray(episode.observations, dtype=np.float32)
        parts["obs"].append(observations[:-1])
        parts["next_obs"].append(observations[1:])
        parts["acts"].append(np.asarray(episode.actions, dtype=np.float32))
        parts["rews"].append(np.asarray(episode.rewards, dtype=np.float64))
        parts["terminals"].append(np.asarray(episode.terminations, dtype=bool))
        steps = len(episode.rewards)
        for name in INFO_ARRAYS:
            value = (episode.infos or {}).get(name)
            if value is not None:
                parts.setdefault(name, []).append(np.asarray(value)[:steps])
    return {
        k: np.concatenate(v) for k, v in parts.items() if v and len(v) == len(episodes)
    }
