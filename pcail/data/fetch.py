"""The public demonstration files: where they live here, and fetching them.

The files published by 2IWIL, PN-GAIL, UID and WGAIL (see
``public_datasets.json`` beside this module: each file's original URL, pinned
to a commit of its repository, its size and its SHA-256) are never part of
this repository. :func:`fetch` downloads them into a cache, checks each one's
SHA-256 before it takes its place, and records where it came from in
``provenance.json`` in that folder.

Folders:

- the data home: ``$PCAIL_DATA_HOME``, else ``$XDG_CACHE_HOME/pcail``, else
  ``~/.cache/pcail``; fetched files go to ``<data home>/peer-demos``;
- the peer-demos folder the tests and benchmarks read: ``$PCAIL_PEER_DEMOS``
  when it is set (a copy kept elsewhere), else ``<data home>/peer-demos``.
"""

from __future__ import annotations

import dataclasses
import datetime
import hashlib
import json
import os
import urllib.request
import uuid
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import IO, Any

from pcail.data.dataset import DatasetError

MANIFEST = Path(__file__).resolve().parent / "public_datasets.json"
PROVENANCE = "provenance.json"
FETCH_COMMAND = "pcail data fetch"
_CHUNK = 1 << 20


class FetchError(DatasetError):
    """A public file that could not be fetched; the message says which and why."""


@dataclasses.dataclass(frozen=True)
class PublicFile:
    """One published file.

    Attributes:
        path: Where it lies under the peer-demos folder (``2iwil/...``).
        url: Its original public location.
        sha256: Hex SHA-256 of its bytes, recorded when it was added here.
        size: Its length in bytes; a download longer than this is refused.
    """

    path: str
    url: str
    sha256: str
    size: int

    @property
    def group(self) -> str:
        """The publishing project: the first folder of :attr:`path`."""
        return self.path.split("/", 1)[0]


def data_home() -> Path:
    """``$PCAIL_DATA_HOME``, else ``$XDG_CACHE_HOME/pcail``, else ``~/.cache/pcail``."""
    explicit = os.environ.get("PCAIL_DATA_HOME")
    if explicit:
        return Path(explicit).expanduser()
    cache = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(cache) / "pcail"


def fetch_dir() -> Path:
    """Where :func:`fetch` puts the files by default: ``<data home>/peer-demos``."""
    return data_home() / "peer-demos"


def peer_demos_root() -> Path:
    """The folder read for public files: ``$PCAIL_PEER_DEMOS`` or :func:`fetch_dir`."""
    explicit = os.environ.get("PCAIL_PEER_DEMOS")
    return Path(explicit).expanduser() if explicit else fetch_dir()


def public_files(groups: Iterable[str] = ()) -> list[PublicFile]:
    """The manifest's files, all or those of ``groups`` (``2iwil``, ``uid``, ...).

    Raises:
        FetchError: When a group is not in the manifest.
    """
    manifest = json.loads(MANIFEST.read_text())
    files = [PublicFile(**entry) for entry in manifest["files"]]
    wanted = set(groups)
    unknown = wanted - {f.group for f in files}
    if unknown:
        known = ", ".join(sorted(manifest["sources"]))
        raise FetchError(f"no public dataset {sorted(unknown)}; known: {known}")
    return [f for f in files if not wanted or f.group in wanted]


def missing_files(root: Path, files: Sequence[PublicFile] | None = None) -> list[str]:
    """Paths of ``files`` (default: all) that are not under ``root``."""
    files = public_files() if files is None else files
    return [f.path for f in files if not (root / f.path).is_file()]


def sha256_of(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        while chunk := handle.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


@dataclasses.dataclass(frozen=True)
class Fetched:
    """What :func:`fetch` did with one file: ``downloaded`` or ``present``."""

    path: str
    status: str
    source: str


def fetch(
    files: Sequence[PublicFile],
    dest: Path,
    *,
    mirror: str | None = None,
    force: bool = False,
    timeout_s: float = 60.0,
    on_file: Callable[[Fetched], None] | None = None,
) -> list[Fetched]:
    """Download ``files`` into ``dest``, each checked against its SHA-256.

    A file already in ``dest`` with the right hash is kept (unless ``force``).
    A download goes to a temporary name beside its target and replaces it
    only once its length and hash are right, so a failure leaves what was
    there. Each downloaded file's origin is recorded in ``dest/provenance.json``.

    Args:
        files: What to fetch (:func:`public_files`).
        dest: The peer-demos folder to fill.
        mirror: A base URL (``file:///...`` or ``http://...``) holding the same
            tree as ``dest``; taken instead of each file's original URL.
        force: Download even files that are present and intact.
        timeout_s: Socket timeout of each request.
        on_file: Called after each file, for progress output.

    Returns:
        One :class:`Fetched` per file, in order.

    Raises:
        FetchError: On the first file that cannot be downloaded, is longer
            than recorded, or whose SHA-256 differs (nothing is kept of it).
    """
    done: list[Fetched] = []
    for item in files:
        target = dest / item.path
        if not force and target.is_file() and sha256_of(target) == item.sha256:
            outcome = Fetched(item.path, "present", str(target))
        else:
            source = mirror.rstrip("/") + "/" + item.path if mirror else item.url
            _download(item, source, target, timeout_s)
            _record(dest, item, source)
            outcome = Fetched(item.path, "downloaded", source)
        done.append(outcome)
        if on_file is not None:
            on_file(outcome)
    return done


def _download(item: PublicFile, source: str, target: Path, timeout_s: float) -> None:
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.{uuid.uuid4().hex}.part")
    try:
        try:
            with urllib.request.urlopen(source, timeout=timeout_s) as response:
                digest = _copy_bounded(response, tmp, item)
        except OSError as exc:  # URLError, HTTPError, timeouts, missing files
            raise FetchError(f"{item.path}: cannot download {source}: {exc}") from exc
        if digest != item.sha256:
            raise FetchError(
                f"{item.path}: SHA-256 of {source} is {digest}, expected "
                f"{item.sha256}; the file was not kept"
            )
        tmp.replace(target)
    finally:
        tmp.unlink(missing_ok=True)


def _copy_bounded(response: IO[bytes], tmp: Path, item: PublicFile) -> str:
    digest, received = hashlib.sha256(), 0
    with tmp.open("wb") as out:
        while chunk := response.read(_CHUNK):
            received += len(chunk)
            if received > item.size:
                raise FetchError(
                    f"{item.path}: more than the recorded {item.size} bytes; "
                    "the file was not kept"
                )
            digest.update(chunk)
            out.write(chunk)
    return digest.hexdigest()


def _record(dest: Path, item: PublicFile, source: str) -> None:
    path = dest / PROVENANCE
    records: dict[str, Any] = json.loads(path.read_text()) if path.is_file() else {}
    records[item.path] = {
        "source": source,
        "original_url": item.url,
        "sha256": item.sha256,
        "size": item.size,
        "fetched_at": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
    tmp = path.with_name(f".{PROVENANCE}.{uuid.uuid4().hex}")
    tmp.write_text(json.dumps(records, indent=2, sort_keys=True) + "\n")
    tmp.replace(path)
