"""Read trajectories saved by the ``imitation`` library.

``imitation.data.serialize.save(path, trajectories)`` writes a HuggingFace
``datasets`` folder (``save_to_disk``): one row per trajectory with columns
``obs`` (T + 1 states), ``acts`` (T actions), ``infos`` (T JSON strings),
``terminal`` and, when every trajectory has them, ``rews``. Each row becomes
one trajectory of :func:`pcail.data.schema.from_trajectories`; ``infos`` are
not read. Reading needs the ``datasets`` package, which ``imitation``
installs (here: the ``imitation`` extra).
"""

from __future__ import annotations

from pathlib import Path

from pcail.data.dataset import Dataset, DatasetError
from pcail.data.schema import from_trajectories

_COLUMNS = {"obs", "acts", "terminal"}


def is_saved_trajectories(path: Path) -> bool:
    """Whether ``path`` looks like a ``save_to_disk`` folder."""
    return (path / "dataset_info.json").is_file() and (path / "state.json").is_file()


def load(path: Path, env_id: str) -> Dataset:
    """The trajectories in ``path`` as a dataset for ``env_id``.

    Raises:
        DatasetError: When ``datasets`` is missing or a column is missing.
    """
    try:
        import datasets
    except ImportError:
        raise DatasetError(
            f"{path}: reading imitation's saved trajectories needs the datasets "
            "package: pip install 'pcail[imitation]'"
        ) from None
    table = datasets.load_from_disk(str(path))
    missing = sorted(_COLUMNS - set(table.column_names))
    if missing:
        raise DatasetError(
            f"{path}: {missing[0]}: column missing from imitation's trajectories "
            f"(found {', '.join(table.column_names)})"
        )
    rows = table.with_format("numpy")
    columns = [
        "obs",
        "acts",
        "terminal",
        *(["rews"] if "rews" in rows.column_names else []),
    ]
    trajectories = (
        {name: row[name] for name in columns} for row in rows.select_columns(columns)
    )
    try:
        return from_trajectories(trajectories, env_id=env_id, source=str(path))
    except DatasetError as exc:
        raise DatasetError(f"{path}: {exc}") from None
