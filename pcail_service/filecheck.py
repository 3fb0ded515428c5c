"""Dataset files checked from their headers before anything is expanded.

A ``.npz`` is a zip of ``.npy`` members: each member's header (name, dtype,
shape) is read without decompressing its data, only the project's array
names are allowed, every dtype must be numeric or boolean, ``meta`` must be
a small string, and the declared sizes must add up to at most the cap.
``.npy`` files (and their ``_conf.npy`` beside them) get the same header
check; for HDF5 files the datasets' declared shapes are summed, and anything
that would read outside the file (external links or storage, virtual
datasets, filter plugins) is refused. Only then does
:func:`pcail.data.load_dataset` read the file.
"""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path

import numpy as np

from pcail.data import DatasetError
from pcail.data.dataset import OPTIONAL_ARRAYS
from pcail.data.schema import ALIASES, FIELDS

NPZ_ARRAYS = frozenset({"obs", "acts", "episode_starts", *OPTIONAL_ARRAYS})
"""The arrays a pcail ``.npz`` dataset may hold (besides ``meta``)."""
SCHEMA_ARRAYS = frozenset({*FIELDS, *ALIASES})
"""The arrays of a user-schema ``.npz`` (pcail.data.schema; no ``meta``, an
optional ``env_id`` string)."""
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
                known = NPZ_ARRAYS | SCHEMA_ARRAYS | {"meta", "env_id"}
                if name not in known:
                    raise DatasetError(
                        f"{label}: unexpected array {name!r}; a dataset holds "
                        f"meta and {', '.join(sorted(NPZ_ARRAYS))}, or the "
                        f"schema's {', '.join(FIELDS)} (docs/datasets.md)"
                    )
                with zf.open(info) as fh:
                    shape, dtype = _header(fh)
                size = _nbytes(shape, dtype)
                if name in ("meta", "env_id"):
                    if dtype.kind != "U" or shape != () or size > META_MAX_BYTES:
                        raise DatasetError(f"{label}: {name} must be a short string")
                    continue
                _numeric(name, dtype)
                total += size
                if total > cap:
                    raise DatasetError(
                        f"{label}: its arrays expand to more than "
                        f"{cap // 2**20} MiB, the limit of this server"
                    )
            names = {m.filename.removesuffix(".npy") for m in members}
            if "meta" not in names:
                _check_schema_names(names, label)
                return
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


def _check_schema_names(names: set[str], label: str) -> None:
    """A file without ``meta`` is the user schema: its arrays only, with obs
    and acts (under either name)."""
    extra = sorted(names - SCHEMA_ARRAYS - {"env_id"})
    if extra:
        raise DatasetError(
            f"{label}: not a pcail dataset (no meta) and {extra[0]!r} is not a "
            f"field of the demonstration schema ({', '.join(FIELDS)})"
        )
    for name, alias in (("obs", "observations"), ("acts", "actions")):
        if not {name, alias} & names:
            raise DatasetError(f"{label}: {name}: required field is missing")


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


BUILTIN_FILTERS = frozenset({1, 2, 3, 4, 5, 6, 32000})
"""HDF5 filters built into the library or h5py (deflate, shuffle, fletcher32,
szip, n-bit, scale-offset, LZF); any other id would load a plugin from the
server's disk."""


def _outside_reads(name: str, obj: object) -> str | None:
    """Why reading dataset ``name`` would read outside its file, or None."""
    import h5py

    if not isinstance(obj, h5py.Dataset):
        return None
    if obj.external:
        return f"dataset {name!r} uses external storage (its data lies in other files)"
    if obj.is_virtual:
        return f"dataset {name!r} is a virtual dataset (it maps other files)"
    plist = obj.id.get_create_plist()
    for i in range(plist.get_nfilters()):
        code = plist.get_filter(i)[0]
        if code not in BUILTIN_FILTERS:
            return f"dataset {name!r} needs filter {code}, which is not built in"
    return None


def check_h5(path: Path, cap: int, label: str) -> None:
    """Refuse an HDF5 file that reads outside itself or declares over ``cap`` bytes.

    External links, external storage, virtual datasets and filters that are not
    built in (plugins) would make the server read other files; each is refused.
    """
    import h5py

    total = 0
    problems: list[str] = []

    def visit_link(name: str, link: object) -> None:
        if isinstance(link, h5py.ExternalLink):
            problems.append(f"{name!r} is an external link (to another file)")
        elif not isinstance(link, h5py.HardLink | h5py.SoftLink):
            problems.append(f"{name!r} is a user-defined link")

    def visit(name: str, obj: object) -> None:
        nonlocal total
        if isinstance(obj, h5py.Dataset):
            total += _nbytes(tuple(obj.shape or ()), obj.dtype)
            problems.extend(filter(None, [_outside_reads(name, obj)]))

    try:
        with h5py.File(path, "r") as h5:
            h5.visititems_links(visit_link)
            if not problems:
                h5.visititems(visit)
    except (OSError, ValueError) as exc:
        raise DatasetError(f"{label}: not an HDF5 file") from exc
    if problems:
        raise DatasetError(
            f"{label}: {problems[0]}; files that read outside themselves are refused"
        )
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
