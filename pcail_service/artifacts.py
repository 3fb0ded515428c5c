"""Artifact storage behind one interface: local disk, or an S3-compatible bucket.

Artifacts are checkpoints and policies (a run's output folder), rollout
recordings and uploaded datasets, addressed by ``/``-separated keys such as
``runs/12/rollouts/3.json.gz``. Workers on other machines share them
through S3; the embedded stack keeps them under ``data_dir/artifacts``.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any, Protocol

from pcail_service.settings import Settings


class ArtifactStore(Protocol):
    """What the service needs from artifact storage."""

    def put_bytes(self, key: str, data: bytes) -> None:
        """Store ``data`` under ``key``."""
        ...

    def get_bytes(self, key: str) -> bytes:
        """The bytes under ``key``; ``FileNotFoundError`` when absent."""
        ...

    def put_file(self, key: str, path: Path) -> None:
        """Store a local file under ``key``."""
        ...

    def fetch(self, key: str, dest: Path) -> Path:
        """Copy the artifact to the local file ``dest`` and return it."""
        ...

    def push_dir(self, prefix: str, folder: Path) -> None:
        """Store every file under ``folder`` below ``prefix``."""
        ...

    def pull_dir(self, prefix: str, folder: Path) -> None:
        """Copy every artifact below ``prefix`` into ``folder``."""
        ...

    def delete_prefix(self, prefix: str) -> None:
        """Remove every artifact below ``prefix``."""
        ...

    def local_dir(self, prefix: str) -> Path | None:
        """A folder that *is* the prefix on local disk, if the store has one."""
        ...


def _key(key: str) -> str:
    parts = [p for p in key.split("/") if p]
    if not parts or any(p in (".", "..") for p in parts):
        raise ValueError(f"invalid artifact key {key!r}")
    return "/".join(parts)


class LocalArtifacts:
    """Artifacts as files under a root folder."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)

    def _path(self, key: str) -> Path:
        return self.root / _key(key)

    def put_bytes(self, key: str, data: bytes) -> None:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".part")
        tmp.write_bytes(data)
        tmp.replace(path)

    def get_bytes(self, key: str) -> bytes:
        return self._path(key).read_bytes()

    def put_file(self, key: str, path: Path) -> None:
        target = self._path(key)
        if Path(path).resolve() == target.resolve():
            return
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, target)

    def fetch(self, key: str, dest: Path) -> Path:
        source = self._path(key)
        if not source.is_file():
            raise FileNotFoundError(key)
        if source.resolve() != Path(dest).resolve():
            Path(dest).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source, dest)
        return Path(dest)

    def push_dir(self, prefix: str, folder: Path) -> None:
        target = self._path(prefix)
        if Path(folder).resolve() != target.resolve():
            shutil.copytree(folder, target, dirs_exist_ok=True)

    def pull_dir(self, prefix: str, folder: Path) -> None:
        source = self._path(prefix)
        if source.is_dir() and source.resolve() != Path(folder).resolve():
            shutil.copytree(source, folder, dirs_exist_ok=True)

    def delete_prefix(self, prefix: str) -> None:
        shutil.rmtree(self._path(prefix), ignore_errors=True)

    def local_dir(self, prefix: str) -> Path | None:
        return self._path(prefix)


class S3Artifacts:
    """Artifacts as objects in an S3-compatible bucket (AWS, MinIO...)."""

    def __init__(self, bucket: str, prefix: str = "", client: Any = None) -> None:
        self.bucket = bucket
        self.prefix = prefix.strip("/") + "/" if prefix.strip("/") else ""
        self.client = client

    def _k(self, key: str) -> str:
        return self.prefix + _key(key)

    def put_bytes(self, key: str, data: bytes) -> None:
        self.client.put_object(Bucket=self.bucket, Key=self._k(key), Body=data)

    def get_bytes(self, key: str) -> bytes:
        try:
            obj = self.client.get_object(Bucket=self.bucket, Key=self._k(key))
        except self.client.exceptions.NoSuchKey as exc:
            raise FileNotFoundError(key) from exc
        return obj["Body"].read()

    def put_file(self, key: str, path: Path) -> None:
        self.client.upload_file(str(path), self.bucket, self._k(key))

    def fetch(self, key: str, dest: Path) -> Path:
        Path(dest).parent.mkdir(parents=True, exist_ok=True)
        try:
            self.client.download_file(self.bucket, self._k(key), str(dest))
        except self.client.exceptions.ClientError as exc:
            raise FileNotFoundError(key) from exc
        return Path(dest)

    def _keys(self, prefix: str) -> list[str]:
        start = self._k(prefix) + "/"
        pages = self.client.get_paginator("list_objects_v2").paginate(
            Bucket=self.bucket, Prefix=start
        )
        return [obj["Key"] for page in pages for obj in page.get("Contents", [])]

    def push_dir(self, prefix: str, folder: Path) -> None:
        for path in sorted(Path(folder).rglob("*")):
            if path.is_file():
                rel = path.relative_to(folder).as_posix()
                self.put_file(f"{prefix}/{rel}", path)

    def pull_dir(self, prefix: str, folder: Path) -> None:
        start = self._k(prefix) + "/"
        for key in self._keys(prefix):
            dest = Path(folder) / key[len(start) :]
            dest.parent.mkdir(parents=True, exist_ok=True)
            self.client.download_file(self.bucket, key, str(dest))

    def delete_prefix(self, prefix: str) -> None:
        keys = self._keys(prefix)
        for i in range(0, len(keys), 1000):
            self.client.delete_objects(
                Bucket=self.bucket,
                Delete={"Objects": [{"Key": k} for k in keys[i : i + 1000]]},
            )

    def local_dir(self, prefix: str) -> Path | None:
        return None


def make_store(settings: Settings) -> ArtifactStore:
    """The store the settings name: S3 when a bucket is set, else local disk."""
    if not settings.s3_bucket:
        return LocalArtifacts(settings.artifacts_root)
    import boto3

    client = boto3.client(
        "s3",
        endpoint_url=settings.s3_endpoint_url or None,
        region_name=settings.s3_region,
    )
    return S3Artifacts(settings.s3_bucket, settings.s3_prefix, client)
