"""Load any supported demonstration file as a :class:`~pcail.data.dataset.Dataset`.

:func:`load_dataset` recognises the file by its format:

- ``*.npz``: a pcail dataset (:meth:`Dataset.load`);
- ``*_mixture.npy``: PN-GAIL's Pendulum file when the task is Pendulum,
  otherwise a 2IWIL mixture of bare state-action pairs;
- ``*_stage<k>.npy``: a WGAIL stage file;
- ``*.h5`` / ``*.hdf5``: a UID trajectory file;
- ``*.npz`` / ``*.h5`` with top-level ``obs`` (or ``observations``) arrays:
  the user schema (:mod:`pcail.data.schema`);
- a folder: a local Minari dataset, or ``imitation``'s saved trajectories
  (:mod:`pcail.data.imitation_io`);
- ``bundled/<name>``, when no such path exists: a dataset shipped with the
  package (:mod:`pcail.data.bundle`), the name the run service gives it, so
  a config downloaded from the service trains here as is.

A confidence file ``X_conf.npy`` beside ``X.npy`` is read with it.
"""

from __future__ import annotations

from pathlib import Path

from pcail.data.dataset import Dataset, DatasetError
from pcail.data.env_ids import env_dims, env_family
from pcail.data.importers import pngail, twoiwil, uid, wgail

FORMATS = (
    "a pcail dataset (*.npz)",
    "a 2IWIL or PN-GAIL mixture (*_mixture.npy)",
    "a WGAIL stage file (*_stage1.npy, *_stage2.npy)",
    "a UID trajectory file (*.h5, *.hdf5)",
    "the demonstration schema (*.npz, *.h5 with obs and acts; docs/datasets.md)",
    "a local Minari dataset folder or imitation's saved trajectories (a folder)",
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
    from pcail.data import schema
    from pcail.data.bundle import bundled_dataset_path

    path = Path(path)
    if not path.exists() and len(path.parts) == 2 and path.parts[0] == "bundled":
        path = bundled_dataset_path(path.name)
    if path.is_dir():
        return _load_folder(path, env_id)
    if not path.is_file():
        raise DatasetError(f"{path}: no such file")
    name, suffix = path.stem, path.suffix.lower()
    user = (
        schema.load_file(path, env_id) if suffix in (".npz", ".h5", ".hdf5") else None
    )
    if user is not None:
        dataset = user
    elif suffix == ".npz":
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


def _load_folder(path: Path, env_id: str | None) -> Dataset:
    """A local Minari dataset (``data/metadata.json`` inside) or imitation's
    saved trajectories (a HuggingFace ``save_to_disk`` folder)."""
    import json

    from pcail.data import imitation_io
    from pcail.data.minari_io import import_minari

    metadata = path / "data" / "metadata.json"
    if metadata.is_file():
        dataset_id = str(json.loads(metadata.read_text()).get("dataset_id", ""))
        parts = Path(dataset_id).parts
        if not dataset_id or path.parts[-len(parts) :] != parts:
            raise DatasetError(
                f"{path}: a Minari folder must sit at <root>/{dataset_id or '<id>'}"
            )
        root = Path(*path.parts[: -len(parts)])
        return import_minari(dataset_id, datasets_path=root, env_id=env_id)
    if imitation_io.is_saved_trajectories(path):
        if env_id is None:
            raise DatasetError(f"{path}: env_id: imitation's files name no task")
        return imitation_io.load(path, env_id)
    raise DatasetError(
        f"{path}: a folder that is neither a local Minari dataset nor "
        "imitation's saved trajectories; expected " + "; ".join(FORMATS)
    )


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
