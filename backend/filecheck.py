"""Dataset files checked from their headers before anything is expanded.

A ``.npz`` is a zip of ``.npy`` members: each member's header (name, dtype,
shape) is read without decompressing its data, only the project's array
names are allowed, every dtype must be numeric or boolean, ``meta`` must be
a small string, and the declared sizes must add up to at most the cap.
``.npy`` files (and their ``_conf.npy`` beside them) get the same header
check; for HDF5 files the datasets' declared shapes are summed. Only then
does :func:`pcail.data.load_dataset` read the file.
"""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path

import numpy as np

from pcail.data import DatasetError
from pcail.data.dataset import OPTIONAL_ARRAYS

NPZ_ARRAYS = frozenset({"obs", "acts", "episode_starts", *OPTIONAL_ARRAYS})
"""The arrays a pcail ``.npz`` dataset may hold (besides ``meta``)."""
META_MAX_BYTES = 16 * 2**20
"""Largest ``meta`` string (trajectory metadata and provenance)."""
META_KEYS = ("format_version", "env_id", "structured")
"""Keys ``meta`` must have."""


def _header(fh) -> tuple[tuple[int, ...], np.dtype]:
    version = np.lib.format.read_magic(fh)
    if version == (1, 0):
        shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
    elif version in ((2, 0), (3, 0)):
        shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
    else:
        raise ValueError(f"unknown .npy version {version}")
    return tuple(shape), dtype


def _nbytes(shape: tuple[int, ...], dtype: np.dtype) -> int:
    return math.prod(shape) * dtype.itemsize


def _numeric(name: str, dtype: np.dtype) -> None:
    if dtype.hasobject or dtype.kind not in "biuf":
        raise DatasetError(f"array {name!r} has dtype {dtype}; numbers are expected")


def check_npz(path: Path, cap: int, label: str) -> None:
    """Refuse an ``.npz`` whose headers break the rules (see the module doc)."""
    try:
        with zipfile.ZipFile(path) as zf:
            members = zf.infolist()
            total = 0
            for info in members:
                name = info.filename.removesuffix(".npy")
                if name != "meta" and name not in NPZ_ARRAYS:
                    raise DatasetError(
                        f"{label}: unexpected array {name!r}; a dataset holds "
                        f"meta and {', '.join(sorted(NPZ_ARRAYS))}"
                    )
                with zf.open(info) as fh:
                    shape, dtype = _header(fh)
                size = _nbytes(shape, dtype)
                if name == "meta":
                    if dtype.kind != "U" or shape != () or size > META_MAX_BYTES:
                        raise DatasetError(f"{label}: meta must be a short string")
                    continue
                _numeric(name, dtype)
                total += size
                if total > cap:
                    raise DatasetError(
                        f"{label}: its arrays expand to more than "
                        f"{cap // 2**20} MiB, the limit of this server"
                    )
            if "meta.npy" not in {m.filename for m in members}:
                raise DatasetError(f"{label}: not a pcail dataset (no meta)")
            with zf.open("meta.npy") as fh:
                meta = json.loads(str(np.lib.format.read_array(fh)))
    except DatasetError:
        raise
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as exc:
        raise DatasetError(
            f"{label}: it is not a readable file of that format (damaged, or not "
            "what its name says)"
        ) from exc
    if not isinstance(meta, dict) or any(k not in meta for k in META_KEYS):
        raise DatasetError(
            f"{label}: its meta must name {', '.join(META_KEYS)}; not a pcail dataset"
        )


def check_npy(path: Path, cap: int, label: str) -> None:
    """Refuse an ``.npy`` whose header declares a non-numeric or oversized array."""
    try:
        with path.open("rb") as fh:
            shape, dtype = _header(fh)
    except (ValueError, OSError, EOFError) as exc:
        raise DatasetError(f"{label}: not a numeric .npy array") from exc
    _numeric("data", dtype)
    if _nbytes(shape, dtype) > cap:
        raise DatasetError(
            f"{label}: its array expands to more than {cap // 2**20} MiB, "
            "the limit of this server"
        )


def check_h5(path: Path, cap: int, label: str) -> None:
    """Refuse an HDF5 file whose datasets declare more than ``cap`` bytes."""
    import h5py

    total = 0

    def visit(_: str, obj: object) -> None:
        nonlocal total
        if isinstance(obj, h5py.Dataset):
            total += _nbytes(tuple(obj.shape or ()), obj.dtype)

    try:
        with h5py.File(path, "r") as h5:
            h5.visititems(visit)
    except (OSError, ValueError) as exc:
        raise DatasetError(f"{label}: not an HDF5 file") from exc
    if total > cap:
        raise DatasetError(
            f"{label}: its datasets expand to more than {cap // 2**20} MiB, "
            "the limit of this server"
        )


def check_file(path: Path, cap: int, label: str | None = None) -> None:
    """Check a demonstration file's headers against the rules and ``cap`` bytes.

    Args:
        path: The file.
        cap: Most bytes its arrays may expand to.
        label: How messages name the file (default: its name, never a server path).

    Raises:
        DatasetError: Naming the rule the file breaks.
    """
    label = label or path.name
    suffix = path.suffix.lower()
    if suffix == ".npz":
        check_npz(path, cap, label)
    elif suffix == ".npy":
        check_npy(path, cap, label)
        conf = path.with_name(path.stem + "_conf.npy")
        if conf.is_file():
            check_npy(conf, cap, conf.name)
    elif suffix in (".h5", ".hdf5"):
        check_h5(path, cap, label)
