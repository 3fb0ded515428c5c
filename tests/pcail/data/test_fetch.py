"""`pcail data fetch`: downloads checked by SHA-256, provenance, the cache folders.

No outside network here: the downloads come from a real HTTP server on
127.0.0.1 and from ``file://`` URLs, serving files made in the test.
"""

from __future__ import annotations

import functools
import hashlib
import http.server
import json
import os
import re
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest

from pcail.cli.main import main
from pcail.data import fetch
from pcail.data.fetch import FetchError, PublicFile

ROOT = Path(__file__).resolve().parents[3]


class _Server(http.server.ThreadingHTTPServer):
    requests: list[str]


@pytest.fixture
def served(tmp_path) -> Iterator[tuple[Path, str, _Server]]:
    """A folder, the base URL of an HTTP server on 127.0.0.1 serving it, the server."""
    folder = tmp_path / "served"
    folder.mkdir()

    class Handler(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args: object) -> None:
            server.requests.append(self.path)

    handler = functools.partial(Handler, directory=str(folder))
    server = _Server(("127.0.0.1", 0), handler)
    server.requests = []
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield folder, f"http://127.0.0.1:{server.server_address[1]}", server
    finally:
        server.shutdown()
        server.server_close()


def _publish(folder: Path, path: str, data: bytes) -> PublicFile:
    """Write ``data`` under ``folder/path``; its manifest entry (url left to fill)."""
    target = folder / path
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_bytes(data)
    return PublicFile(path, "", hashlib.sha256(data).hexdigest(), len(data))


def test_http_download_is_checked_and_its_origin_recorded(served, tmp_path):
    folder, base, server = served
    files = [
        _publish(folder, "2iwil/a.npy", b"A" * 5000),
        _publish(folder, "uid/D1/b.h5", os.urandom(3000)),
    ]
    dest = tmp_path / "cache"
    done = fetch.fetch(files, dest, mirror=base)
    assert [d.status for d in done] == ["downloaded", "downloaded"]
    for item in files:
        assert (dest / item.path).read_bytes() == (folder / item.path).read_bytes()
    prov = json.loads((dest / "provenance.json").read_text())
    assert prov["uid/D1/b.h5"]["source"] == f"{base}/uid/D1/b.h5"
    assert prov["uid/D1/b.h5"]["sha256"] == files[1].sha256
    assert prov["uid/D1/b.h5"]["size"] == 3000
    assert re.match(r"\d{4}-\d\d-\d\dT", prov["2iwil/a.npy"]["fetched_at"])
    assert not list(dest.rglob("*.part"))

    # intact files are kept, not downloaded again
    server.requests.clear()
    again = fetch.fetch(files, dest, mirror=base)
    assert [d.status for d in again] == ["present", "present"]
    assert server.requests == []


def test_a_corrupted_download_is_refused_and_the_old_file_kept(served, tmp_path):
    folder, base, _ = served
    good = _publish(folder, "pn-gail/p.npy", b"x" * 1000)
    dest = tmp_path / "cache"
    fetch.fetch([good], dest, mirror=base)
    (folder / good.path).write_bytes(b"y" + b"x" * 999)  # same length, one byte off

    with pytest.raises(FetchError, match=r"pn-gail/p.npy: SHA-256 .* expected"):
        fetch.fetch([good], dest, mirror=base, force=True)
    assert (dest / good.path).read_bytes() == b"x" * 1000
    assert not list(dest.rglob("*.part"))

    # a corrupted cached copy is found and replaced by a good download
    (dest / good.path).write_bytes(b"z" * 1000)
    (folder / good.path).write_bytes(b"x" * 1000)
    assert fetch.fetch([good], dest, mirror=base)[0].status == "downloaded"
    assert fetch.sha256_of(dest / good.path) == good.sha256


def test_a_download_longer_than_recorded_is_cut_off(served, tmp_path):
    folder, base, _ = served
    item = _publish(folder, "wgail/w.npy", b"w" * 100)
    (folder / item.path).write_bytes(b"w" * 10_000_000)
    with pytest.raises(FetchError, match="more than the recorded 100 bytes"):
        fetch.fetch([item], tmp_path / "cache", mirror=base)
    assert not (tmp_path / "cache" / item.path).exists()


def test_a_missing_file_names_itself_and_the_url(served, tmp_path):
    _, base, _ = served
    item = PublicFile("2iwil/gone.npy", "", "0" * 64, 10)
    with pytest.raises(FetchError, match=r"2iwil/gone.npy: cannot download .*404"):
        fetch.fetch([item], tmp_path / "cache", mirror=base)


def test_file_urls_as_original_locations(tmp_path):
    item = _publish(tmp_path / "origin", "uid/f.h5", b"hdf5-ish bytes")
    item = PublicFile(
        item.path, (tmp_path / "origin" / item.path).as_uri(), item.sha256, item.size
    )
    done = fetch.fetch([item], tmp_path / "cache")
    assert done[0].source == item.url
    assert (tmp_path / "cache/uid/f.h5").read_bytes() == b"hdf5-ish bytes"


def test_cli_fetch_and_its_errors(tmp_path, monkeypatch, capsys):
    origin = tmp_path / "origin"
    entries = [_publish(origin, "pn-gail/p.npy", b"p" * 64)]
    manifest = tmp_path / "manifest.json"
    manifest.write_text(
        json.dumps(
            {
                "sources": {"pn-gail": {}},
                "files": [
                    {**e.__dict__, "url": "https://example.invalid/p"} for e in entries
                ],
            }
        )
    )
    monkeypatch.setattr(fetch, "MANIFEST", manifest)
    dest = tmp_path / "cache"
    args = ["data", "fetch", "--dest", str(dest), "--mirror", origin.as_uri()]
    assert main(args) == 0
    assert "all 1 files present" in capsys.readouterr().out
    assert main(["data", "fetch", "--dest", str(dest), "--list"]) == 0
    assert capsys.readouterr().out.startswith("present")

    (origin / "pn-gail/p.npy").write_bytes(b"q" * 64)
    assert main([*args, "--force"]) == 2
    err = capsys.readouterr().err
    assert "pcail data: error: pn-gail/p.npy: SHA-256" in err
    assert main(["data", "fetch", "--only", "imagenet", "--dest", str(dest)]) == 2
    assert "no public dataset ['imagenet']; known: pn-gail" in capsys.readouterr().err


def test_folders_follow_the_environment(monkeypatch, tmp_path):
    for name in ("PCAIL_DATA_HOME", "PCAIL_PEER_DEMOS", "XDG_CACHE_HOME"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert fetch.peer_demos_root() == tmp_path / "home/.cache/pcail/peer-demos"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert fetch.fetch_dir() == tmp_path / "xdg/pcail/peer-demos"
    monkeypatch.setenv("PCAIL_DATA_HOME", str(tmp_path / "data"))
    assert fetch.peer_demos_root() == tmp_path / "data/peer-demos"
    monkeypatch.setenv("PCAIL_PEER_DEMOS", str(tmp_path / "copy"))
    assert fetch.peer_demos_root() == tmp_path / "copy"
    assert fetch.fetch_dir() == tmp_path / "data/peer-demos"


def test_manifest_points_at_the_publishers_repositories_at_a_commit():
    manifest = json.loads(fetch.MANIFEST.read_text())
    files = fetch.public_files()
    assert len(files) == len({f.path for f in files}) == 40
    assert {f.group for f in files} == set(manifest["sources"])
    for item in files:
        source = manifest["sources"][item.group]
        repo = source["repository"].removeprefix("https://github.com/")
        rest = item.path.split("/", 1)[1]
        assert item.url == (
            f"https://raw.githubusercontent.com/{repo}/{source['commit']}/"
            f"{source['folder']}{rest}"
        )
        assert re.fullmatch(r"[0-9a-f]{64}", item.sha256)
        assert 0 < item.size < 5_000_000


def test_the_public_files_here_match_the_recorded_hashes(peer_demos):
    for item in fetch.public_files():
        path = peer_demos / item.path
        assert path.stat().st_size == item.size, item.path
        assert fetch.sha256_of(path) == item.sha256, item.path


def test_tests_needing_absent_data_are_skipped_naming_the_command(tmp_path):
    """A clone without the public files: the tests that read them skip, saying how."""
    env = {**os.environ, "PCAIL_PEER_DEMOS": str(tmp_path / "absent")}
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "-rs",
            "tests/pcail/data/test_importers.py",
            "tests/pcail/data/test_stats.py",
            "tests/pcail/data/test_fetch.py::test_folders_follow_the_environment",
            "tests/pcail/bench/test_peer.py::test_cells_are_stored_once_with_their_curves",
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    summary = out.strip().splitlines()[-1]
    assert re.fullmatch(r"=* ?\d+ passed, \d+ skipped in [\d.]+s.*", summary), summary
    assert "SKIPPED" in out and "run `pcail data fetch`" in out
