"""What a run learns from besides its config: the per-step labels it reads and
a hash over them and the demonstrations (``inputs_hash`` in ``result.json``).

Kept apart from :mod:`pcail.training` so that readers of stored runs (the bench
store, the run service's paper cells) need neither torch nor the trainer.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

import numpy as np

from pcail.config import ConfigError, TrainConfig
from pcail.data.dataset import Dataset
from pcail.methods import method_spec


def step_labels(config: TrainConfig, dataset: Dataset) -> np.ndarray:
    """Per-step labels in [0, 1] (NaN unlabeled): the label file's, else the
    dataset's own (a user's ``labels`` field), else simulated."""
    from pcail.data.label_sets import LabelSet, simulate_labels

    if config.label_file:
        return LabelSet.load(config.label_file).to_step_labels(dataset)
    if dataset.labels is not None:
        return np.asarray(dataset.labels, dtype=np.float32)
    if config.label_fraction == 0 or not method_spec(config.algo).reads_labels:
        return np.full(len(dataset), np.nan, dtype=np.float32)
    if dataset.confidence is None:
        raise ConfigError(
            "label_fraction",
            f"{config.algo} needs labels, and the dataset {config.dataset} has no "
            "ground-truth confidence to simulate them from: give a label_file",
        )
    rng = np.random.default_rng([config.seed, 1])
    threshold = None if config.soft_labels else config.label_threshold
    labels = simulate_labels(
        dataset,
        config.label_fraction,
        rng=rng,
        threshold=threshold,
        stratified=config.stratified_labels,
    )
    return labels.to_step_labels(dataset)


def inputs_hash(data_hash: str, labels: np.ndarray) -> str:
    """SHA-256 over what a run learns from besides its config: the
    demonstrations' ``content_hash`` and the per-step labels it reads (NaN
    where unlabeled). Two runs of one config with different hashes saw
    different data or labels, e.g. after the label rule or a generated
    dataset changed."""
    digest = hashlib.sha256(data_hash.encode())
    digest.update(np.ascontiguousarray(labels, dtype=np.float32).tobytes())
    return digest.hexdigest()


@functools.lru_cache(maxsize=8)
def _cached_dataset(path: str, env_id: str, mtime_ns: int) -> tuple[Dataset, str]:
    from pcail.data.loading import load_dataset

    dataset = load_dataset(path, env_id=env_id)
    return dataset, dataset.content_hash()


def current_inputs_hash(config: TrainConfig) -> str:
    """:func:`inputs_hash` of the run ``config`` would make now (the dataset
    is loaded and hashed once per file version)."""
    path = Path(config.dataset)
    dataset, data_hash = _cached_dataset(
        str(path), config.env_id, path.stat().st_mtime_ns
    )
    return inputs_hash(data_hash, step_labels(config, dataset))
