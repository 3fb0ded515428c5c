"""Bodies, files, numbers and ids are bounded before they are read or expanded."""

from __future__ import annotations

import io
import json
import resource
import zipfile

import numpy as np

from pcail.data.bundle import BUNDLED_DIR

BUNDLED = str(BUNDLED_DIR / "pendulum_mixture.npz")


def _config(**changes) -> dict:
    return {"algo": "bc", "env_id": "Pendulum-v1", "dataset": BUNDLED, **changes}


class _Body:
    """A chunked body that counts how much of it the server pulled."""

    def __init__(self, chunks: int, size: int = 2**20) -> None:
        self.chunks, self.size, self.sent = chunks, size, 0

    def __iter__(self):
        yield b'{"config": {"algo": "' + b"x" * (self.size - 21)
        self.sent += 1
        for _ in range(self.chunks - 1):
            self.sent += 1
            yield b"x" * self.size


def test_anonymous_chunked_body_is_refused_before_it_is_read(api) -> None:
    body = _Body(300)
    r = api.client.post(
        "/api/v1/runs", content=iter(body), headers={"Content-Type": "application/json"}
    )
    assert r.status_code == 401
    assert body.sent <= 2, body.sent


def test_chunked_json_body_over_the_limit_is_413(api) -> None:
    body = _Body(8)
    r = api.call(
        "POST",
        "/runs",
        content=iter(body),
        headers={"Content-Type": "application/json"},
    )
    assert r.status_code == 413, r.text
    assert "limit" in r.json()["detail"]


def test_chunked_upload_over_the_limit_is_413(api) -> None:
    api.settings.max_upload_mb = 1

    def multipart():
        yield (
            b'--b\r\nContent-Disposition: form-data; name="name"\r\n\r\nbig\r\n'
            b'--b\r\nContent-Disposition: form-data; name="file"; '
            b'filename="a.npz"\r\nContent-Type: application/octet-stream\r\n\r\n'
        )
        for _ in range(4):
            yield b"\0" * 2**20
        yield b"\r\n--b--\r\n"

    headers = {"Content-Type": "multipart/form-data; boundary=b"}
    r = api.call("POST", "/datasets/upload", content=multipart(), headers=headers)
    assert r.status_code == 413, r.text
    r = api.client.post("/api/v1/datasets/upload", content=multipart(), headers=headers)
    assert r.status_code == 401


def _npz(**arrays) -> bytes:
    out = io.BytesIO()
    np.savez_compressed(out, **arrays)
    return out.getvalue()


def _valid_arrays() -> dict:
    meta = {"format_version": 1, "env_id": "Pendulum-v1", "structured": True}
    return {
        "meta": np.array(json.dumps(meta)),
        "obs": np.zeros((10, 3), np.float32),
        "acts": np.zeros((10, 1), np.float32),
        "episode_starts": np.zeros(1, np.int64),
    }


def _upload(api, data: bytes, name: str = "x"):
    return api.call(
        "POST",
        "/datasets/upload",
        files={"file": ("bomb.npz", data)},
        data={"name": name},
    )


def test_decompression_bomb_is_4xx_without_expanding(api) -> None:
    bomb = _npz(**_valid_arrays(), junk=np.zeros(10**8))
    assert len(bomb) < 2**20
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    r = _upload(api, bomb)
    grown_mib = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert r.status_code == 422, r.text
    assert "junk" in r.json()["detail"]
    assert grown_mib < 50, grown_mib
    big = _npz(**{**_valid_arrays(), "rews": np.zeros(2 * 10**8, np.float64)})
    api.settings.max_dataset_mb = 100
    r = _upload(api, big)
    assert r.status_code == 422 and "MiB" in r.json()["detail"], r.text


def test_malformed_dataset_files_are_422_and_name_no_server_path(api) -> None:
    no_env = _valid_arrays()
    no_env["meta"] = np.array(json.dumps({"format_version": 1}))
    pickled = io.BytesIO()
    with zipfile.ZipFile(pickled, "w") as zf:
        zf.writestr("meta.npy", b"not an array")
    for data in (_npz(**no_env), pickled.getvalue(), b"plain text"):
        r = _upload(api, data)
        assert r.status_code == 422, r.text
        assert "/tmp" not in r.json()["detail"], r.text
    assert api.call("GET", "/datasets").json()["count"] == 0


def test_numbers_in_configs_are_bounded_and_finite(api) -> None:
    cases = [
        (_config(total_timesteps=10**12), "total_timesteps"),
        (_config(total_timesteps=10**40), "total_timesteps"),
        (_config(params={"bc_steps": 10**9}), "params.bc_steps"),
        (_config(seed=10**30), "seed"),
    ]
    for config, field in cases:
        r = api.call("POST", "/runs", json={"config": config})
        assert r.status_code == 422, (field, r.text)
        assert r.json()["field"] == field
    bc = api.call("GET", "/algorithms/bc").json()
    fields = {f["name"]: f for f in bc["fields"]}
    assert fields["total_timesteps"]["maximum"] == 10**8
    assert fields["ppo.n_envs"]["maximum"] == 256
    for raw in (
        b'{"config": {"algo": "bc", "env_id": "Pendulum-v1", "dataset": "%s", '
        b'"params": {"bc_lr": NaN}}}',
        b'{"config": {"algo": "bc", "env_id": "Pendulum-v1", "dataset": "%s", '
        b'"label_fraction": Infinity}}',
    ):
        r = api.call(
            "POST",
            "/runs",
            content=raw.replace(b"%s", BUNDLED.encode()),
            headers={"Content-Type": "application/json"},
        )
        assert r.status_code == 422, r.text
    assert api.call("GET", "/runs").json()["count"] == 0


def test_active_runs_per_user_are_capped(api) -> None:
    api.settings.max_active_runs = 2
    for _ in range(2):
        r = api.call("POST", "/runs", json={"config": _config()})
        assert r.status_code == 202, r.text
    r = api.call("POST", "/runs", json={"config": _config()})
    assert r.status_code == 429 and "PCAIL_MAX_ACTIVE_RUNS" in r.json()["detail"]
    assert api.call(
        "POST", "/runs", "admin", json={"config": _config()}
    ).status_code == (202)


def test_huge_ids_and_nul_bytes_are_4xx(api) -> None:
    for path in (
        f"/runs/{2**63}",
        f"/runs/{2**70}/metrics",
        f"/datasets/{2**64}",
        f"/labels/sets/{2**63}",
    ):
        r = api.call("GET", path)
        assert 400 <= r.status_code < 500, (path, r.status_code)
    r = api.call("POST", f"/runs/{2**63}/clone", json={})
    assert r.status_code == 422
    r = api.call("GET", "/runs", params={"q": "a\x00b"})
    assert r.status_code == 400
    r = api.client.post(
        "/api/v1/auth/login", data={"username": "a\x00@x.org", "password": "x"}
    )
    assert r.status_code in (401, 422)


def test_security_headers_on_every_response(api) -> None:
    for r in (
        api.client.get("/api/v1/health"),
        api.client.get("/api/v1/runs"),
        api.client.get("/api/v1/viewer/"),
    ):
        assert r.headers["x-content-type-options"] == "nosniff"
        assert r.headers["referrer-policy"] == "same-origin"
        assert r.headers["x-frame-options"] == "SAMEORIGIN"
        assert "frame-ancestors 'self'" in r.headers["content-security-policy"]


def test_postgresql_refuses_nothing_with_a_500(tmp_path, pg_url) -> None:
    from pcail_service.testing import make_settings, start_api

    api = start_api(make_settings(tmp_path, pg_url))
    with api.client:
        for path in (f"/runs/{2**31}", f"/datasets/{2**31 + 5}", f"/runs/{2**63}"):
            r = api.call("GET", path)
            assert 400 <= r.status_code < 500, (path, r.status_code)
        assert api.call("GET", "/runs", params={"q": "a\x00"}).status_code == 400
        assert api.call("GET", "/runs", params={"tag": "\x00"}).status_code == 400
        r = api.client.post(
            "/api/v1/auth/login", data={"username": "a\x00@x.org", "password": "p"}
        )
        assert r.status_code == 401, r.text
        r = api.call(
            "POST",
            "/labels/sets",
            json={"dataset_id": 2**31 + 1, "name": "x"},
        )
        assert 400 <= r.status_code < 500, r.text
