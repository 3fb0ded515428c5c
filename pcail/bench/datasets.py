"""Where a suite's datasets come from, resolved to files.

- ``peer``: a public file under the peer-demos folder
  (:func:`pcail.data.fetch.peer_demos_root`: ``$PCAIL_PEER_DEMOS``, else
  where ``pcail data fetch`` puts them); read in place, never copied;
- ``peer-progression``: UID's D1 files of one task under that folder, joined
  in training order with confidence from each file's mean return
  (:func:`pcail.data.importers.uid.load_progression`) and cached like a
  generated set;
- ``bundled``: a dataset shipped with the package
  (:func:`pcail.data.bundle.bundled_dataset_path`);
- ``generated``: made once by the generator registry
  (:func:`pcail.data.generators.generate`) and cached as
  ``<suite folder>/datasets/<key>-s<seed>.npz``.

A dataset that cannot be had (a missing peer folder, a generator whose
expert is not committed yet) raises :class:`DatasetUnavailable`; the runner
marks its runs unavailable and the report says they are not yet measured.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from pcail.bench.suites import DatasetSpec
from pcail.data.fetch import FETCH_COMMAND, peer_demos_root

if TYPE_CHECKING:
    from pcail.data.dataset import Dataset


class DatasetUnavailable(RuntimeError):
    """A suite dataset that cannot be read or made here; the message says why."""


def dataset_path(spec: DatasetSpec, suite_dir: Path) -> Path:
    """The file of ``spec``, generating and caching it if needed.

    Raises:
        DatasetUnavailable: When the file is missing or cannot be generated.
    """
    if spec.source == "peer":
        path = peer_demos_root() / spec.ref
        if not path.is_file():
            raise DatasetUnavailable(
                f"{spec.key}: {path} not found; run `{FETCH_COMMAND}` or set "
                "PCAIL_PEER_DEMOS to a copy of the public files"
            )
        return path
    if spec.source == "peer-progression":
        return _cached(spec, suite_dir, lambda: _uid_progression(spec))
    if spec.source == "file":
        path = Path(spec.ref)
        if not path.exists():
            raise DatasetUnavailable(f"{spec.key}: {path} not found")
        return path
    if spec.source == "bundled":
        from pcail.data.bundle import bundled_dataset_path

        return bundled_dataset_path(spec.ref)
    from pcail.data.generators import generate

    return _cached(
        spec,
        suite_dir,
        lambda: generate(spec.ref, seed=spec.seed, **dict(spec.options)),
    )


def _uid_progression(spec: DatasetSpec) -> Dataset:
    from pcail.data.importers.uid import load_progression

    folder = peer_demos_root() / spec.ref
    files = sorted(folder.glob("*_t[0-9]*.h5"))
    if not files:
        raise FileNotFoundError(
            f"no UID files *_t<N>.h5 in {folder}; run `{FETCH_COMMAND}` or set "
            "PCAIL_PEER_DEMOS to a copy of the public files"
        )
    return load_progression(files, spec.env_id)


def _cached(spec: DatasetSpec, suite_dir: Path, make: Callable[[], Dataset]) -> Path:
    """``<suite folder>/datasets/<key>-s<seed>.npz``, made once by ``make``."""
    path = suite_dir / "datasets" / f"{spec.key}-s{spec.seed}.npz"
    if not path.is_file():
        from pcail.data.dataset import DatasetError

        try:
            dataset = make()
        except (DatasetError, FileNotFoundError, KeyError) as exc:
            raise DatasetUnavailable(f"{spec.key}: cannot make it: {exc}") from exc
        path.parent.mkdir(parents=True, exist_ok=True)
        # a name of its own: cells in other processes may make the same file at
        # the same time (the same seeded content); the last rename wins
        tmp = path.with_name(f"{path.stem}.{uuid.uuid4().hex}.tmp.npz")
        dataset.save(tmp)
        tmp.replace(path)
    return path
