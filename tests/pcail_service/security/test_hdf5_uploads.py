"""HDF5 uploads may not read anything outside the uploaded file (issue 40, item 2).

The attack: a UID-format file whose ``expert_states`` is stored in (or links
to, or maps virtually onto) a file on the server, here the service's own
SQLite database; before the fix it uploaded with 201 and any role read the
database's bytes back through ``/datasets/{id}/trajectories/0``.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

ROWS = 64
"""Steps of the forged trajectory (Pendulum: 3 observations, 1 action)."""


def _uid_arrays(h5: h5py.File, *, skip_states: bool = False) -> None:
    if not skip_states:
        h5["expert_states"] = np.zeros((ROWS, 3), np.float32)
    h5["expert_actions"] = np.zeros((ROWS, 1), np.float32)
    h5["expert_rewards"] = np.zeros(ROWS, np.float32)
    masks = np.ones(ROWS, np.float32)
    masks[-1] = 0
    h5["expert_masks"] = masks


def _upload(api, path: Path, name: str):
    with path.open("rb") as fh:
        return api.call(
            "POST",
            "/datasets/upload",
            files={"file": ("Pendulum-v1_probe.h5", fh.read())},
            data={"name": name, "env_id": "Pendulum-v1"},
        )


def _database(api) -> Path:
    return Path(api.settings.sqlalchemy_url.removeprefix("sqlite:///"))


def _external_storage(tmp: Path, target: Path) -> Path:
    path = tmp / "external.h5"
    with h5py.File(path, "w") as h5:
        _uid_arrays(h5, skip_states=True)
        h5.create_dataset(
            "expert_states",
            shape=(ROWS, 3),
            dtype=np.float32,
            external=[(str(target), 0, ROWS * 3 * 4)],
        )
    return path


def _external_link(tmp: Path, target: Path) -> Path:
    other = tmp / "other.h5"
    with h5py.File(other, "w") as h5:
        h5["states"] = np.full((ROWS, 3), 7.0, np.float32)
    path = tmp / "linked.h5"
    with h5py.File(path, "w") as h5:
        _uid_arrays(h5, skip_states=True)
        h5["expert_states"] = h5py.ExternalLink(str(other), "/states")
    return path


def _virtual(tmp: Path, target: Path) -> Path:
    other = tmp / "source.h5"
    with h5py.File(other, "w") as h5:
        h5["states"] = np.full((ROWS, 3), 7.0, np.float32)
    layout = h5py.VirtualLayout(shape=(ROWS, 3), dtype=np.float32)
    layout[:] = h5py.VirtualSource(str(other), "states", shape=(ROWS, 3))
    path = tmp / "virtual.h5"
    with h5py.File(path, "w") as h5:
        _uid_arrays(h5, skip_states=True)
        h5.create_virtual_dataset("expert_states", layout)
    return path


def _unknown_filter(tmp: Path, target: Path) -> Path:
    path = tmp / "plugin.h5"
    with h5py.File(path, "w") as h5:
        _uid_arrays(h5, skip_states=True)
        # A filter id HDF5 would look for as a plugin library on the server.
        h5.create_dataset(
            "expert_states",
            data=np.zeros((ROWS, 3), np.float32),
            chunks=(ROWS, 3),
            compression=31999,
            allow_unknown_filter=True,
        )
    return path


FORGERIES = {
    "external storage": (_external_storage, "external storage"),
    "external link": (_external_link, "external link"),
    "virtual dataset": (_virtual, "virtual dataset"),
    "filter plugin": (_unknown_filter, "filter"),
}


@pytest.mark.parametrize("kind", list(FORGERIES))
def test_hdf5_reading_outside_the_file_is_422(api, tmp_path, kind) -> None:
    make, words = FORGERIES[kind]
    forged = make(tmp_path, _database(api))
    r = _upload(api, forged, f"probe {kind}")
    assert r.status_code == 422, (r.status_code, r.text[:300])
    detail = r.json()["detail"]
    assert words in detail and "expert_states" in detail, detail
    assert str(tmp_path) not in detail, detail
    assert api.call("GET", "/datasets").json()["count"] == 0


def test_a_plain_uid_file_still_uploads(api, tmp_path) -> None:
    path = tmp_path / "plain.h5"
    with h5py.File(path, "w") as h5:
        _uid_arrays(h5)
        h5["expert_source_path"] = b"policies/pendulum.pt"
    r = _upload(api, path, "plain uid")
    assert r.status_code == 201, r.text
    arrays = api.call("GET", f"/datasets/{r.json()['id']}/trajectories/0").json()
    assert len(arrays["obs"]) == ROWS and arrays["obs"][0] == [0.0, 0.0, 0.0]


def test_registering_a_server_path_gets_the_same_check(api, tmp_path) -> None:
    forged = _external_storage(tmp_path, _database(api))
    r = api.call(
        "POST",
        "/datasets",
        json={"name": "by path", "path": str(forged), "env_id": "Pendulum-v1"},
    )
    assert r.status_code == 422, r.text
    assert "external storage" in r.json()["detail"]
