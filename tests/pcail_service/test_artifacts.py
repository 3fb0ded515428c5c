"""Both artifact stores behave alike: local disk, and S3 (moto server on loopback)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from pcail_service.artifacts import ArtifactStore, LocalArtifacts, make_store
from pcail_service.settings import Settings


@pytest.fixture
def s3_store(tmp_path, monkeypatch) -> Iterator[ArtifactStore]:
    import boto3
    from moto.server import ThreadedMotoServer

    for var in ("AWS_ACCESS_KEY_ID", "AWS_SECRET_ACCESS_KEY"):
        monkeypatch.setenv(var, "testing")
    server = ThreadedMotoServer(ip_address="127.0.0.1", port=0, verbose=False)
    server.start()
    host, port = server.get_host_and_port()
    endpoint = f"http://{host}:{port}"
    boto3.client("s3", endpoint_url=endpoint, region_name="us-east-1").create_bucket(
        Bucket="pcail"
    )
    settings = Settings(data_dir=tmp_path, s3_bucket="pcail", s3_endpoint_url=endpoint)
    yield make_store(settings)
    server.stop()


@pytest.fixture(params=["local", "s3"])
def store(request, tmp_path) -> ArtifactStore:
    if request.param == "local":
        return make_store(Settings(data_dir=tmp_path))
    return request.getfixturevalue("s3_store")


def test_bytes_files_and_folders_round_trip(store: ArtifactStore, tmp_path) -> None:
    store.put_bytes("runs/1/replays/a.json.gz", b"abc")
    assert store.get_bytes("runs/1/replays/a.json.gz") == b"abc"
    with pytest.raises(FileNotFoundError):
        store.get_bytes("runs/1/nothing")
    with pytest.raises(ValueError):
        store.put_bytes("../escape", b"x")

    out = tmp_path / "out"
    (out / "checkpoints" / "latest").mkdir(parents=True)
    (out / "checkpoints" / "latest" / "state.pt").write_bytes(b"weights")
    (out / "result.json").write_text("{}")
    store.push_dir("runs/2", out)
    back = tmp_path / "back"
    store.pull_dir("runs/2", back)
    assert (back / "checkpoints" / "latest" / "state.pt").read_bytes() == b"weights"
    assert store.fetch("runs/2/result.json", tmp_path / "r.json").read_text() == "{}"

    store.delete_prefix("runs/2")
    with pytest.raises(FileNotFoundError):
        store.get_bytes("runs/2/result.json")
    assert store.get_bytes("runs/1/replays/a.json.gz") == b"abc"


def test_local_store_is_the_run_folder(tmp_path) -> None:
    store = LocalArtifacts(tmp_path)
    assert store.local_dir("runs/3") == tmp_path / "runs" / "3"
