"""2IWIL's ``<Env>-v2_mixture.npy`` files.

From kristery/Imitation-Learning-from-Imperfect-Demonstration, demonstrations/.

Each row is ``[obs | act]``, a bare state-action pair: the rows are not time
steps, so the dataset is unstructured (every row its own length-1
trajectory, no next observations, rewards or done flags). The
``*_mixture_conf.npy`` file beside it holds one confidence per row.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pcail.data.dataset import Dataset
from pcail.data.importers._common import (
    load_npy,
    provenance,
    read_confidence,
    resolve_env_id,
    split_rows,
)

SOURCE = "2iwil"


def load(path: Path, env_id: str | None = None) -> Dataset:
    """Import a 2IWIL mixture file (and its confidence file, where present).

    Args:
        path: The ``*_mixture.npy`` file.
        env_id: The task; defaults to the file name's id at v5.

    Returns:
        An unstructured dataset with ``confidence`` from the conf file.
    """
    env_id, original = resolve_env_id(path, env_id)
    raw = load_npy(path)
    obs, acts = split_rows(raw, env_id, path)
    return Dataset(
        obs=obs,
        acts=acts,
        episode_starts=np.arange(len(obs), dtype=np.int64),
        env_id=env_id,
        structured=False,
        confidence=read_confidence(path, len(obs)),
        provenance=provenance(path, SOURCE, env_id, original),
    )
