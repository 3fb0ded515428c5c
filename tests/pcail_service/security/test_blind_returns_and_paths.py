"""Labelers see neither demonstrations' returns nor server paths (issue 40, item 8).

The leak: a trajectory's return is the ground-truth quality labelers are
meant to judge, yet labelers read it as ``ret``, ``meta.return``, the
dataset's ``return_*`` figures, the per-step ``rews`` and the timeline's
"Return so far"; and run configs and dataset records showed absolute
server paths. Absent for labelers (not null); researchers keep everything.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

BUNDLED = str(Path("pcail/data/bundled/pendulum_mixture.npz").resolve())
RETURN_KEYS = {"ret", "return", "return_mean", "return_std", "return_min", "return_max"}


def _absolute_paths(value: Any) -> list[str]:
    """Every string inside ``value`` that is an absolute path on this machine
    (its folder exists: scene node names such as ``/main/arm`` do not count)."""
    if isinstance(value, str):
        return [value] if value.startswith("/") and Path(value).parent.is_dir() else []
    if isinstance(value, dict):
        return [p for v in value.values() for p in _absolute_paths(v)]
    if isinstance(value, list):
        return [p for v in value for p in _absolute_paths(v)]
    return []


def _returns(value: Any) -> list[str]:
    """Every key inside ``value`` that names a return."""
    if isinstance(value, dict):
        found = [k for k in value if k in RETURN_KEYS]
        return found + [k for v in value.values() for k in _returns(v)]
    if isinstance(value, list):
        return [k for v in value for k in _returns(v)]
    return []


def _setup(api) -> tuple[int, int, int]:
    ds = api.call("POST", "/datasets", json={"name": "p", "path": BUNDLED}).json()
    run = api.call(
        "POST",
        "/runs",
        json={
            "config": {"algo": "bc", "env_id": "Pendulum-v1"},
            "dataset_id": ds["id"],
        },
    ).json()
    sweep = api.call(
        "POST",
        "/sweeps",
        json={
            "name": "s",
            "algos": ["bc"],
            "envs": ["Pendulum-v1"],
            "seeds": [0],
            "base": {"total_timesteps": 1000},
            "datasets": {"Pendulum-v1": BUNDLED},
        },
    )
    assert sweep.status_code in (201, 202), sweep.text
    return ds["id"], run["id"], sweep.json()["id"]


def _answers(api, role: str, ids: tuple[int, int, int]) -> dict[str, Any]:
    ds, run, sweep = ids
    paths = [
        f"/datasets/{ds}",
        "/datasets",
        f"/datasets/{ds}/summary",
        f"/datasets/{ds}/trajectories",
        f"/datasets/{ds}/trajectories/0",
        f"/datasets/{ds}/trajectories/0/timeline",
        f"/runs/{run}",
        "/runs",
        f"/sweeps/{sweep}",
        "/sweeps",
    ]
    out = {}
    for path in paths:
        r = api.call("GET", path, role)
        assert r.status_code == 200, (path, r.text)
        out[path] = r.json()
    return out


def test_labelers_get_no_returns_and_no_server_paths(api) -> None:
    ids = _setup(api)
    for path, body in _answers(api, "labeler", ids).items():
        assert _returns(body) == [], (path, _returns(body))
        assert _absolute_paths(body) == [], (path, _absolute_paths(body))
    ds = ids[0]
    arrays = api.call("GET", f"/datasets/{ds}/trajectories/0", "labeler").json()
    assert "rews" not in arrays and len(arrays["obs"]) == 200
    line = api.call("GET", f"/datasets/{ds}/trajectories/0/timeline", "labeler").json()
    assert {s["key"] for s in line["series"]} & {"return", "rews"} == set()
    record = api.call("GET", f"/datasets/{ds}", "labeler").json()
    assert "path" not in record and record["n_trajectories"] == 5


def test_researchers_still_see_returns_and_paths(api) -> None:
    ids = _setup(api)
    seen = _answers(api, "researcher", ids)
    ds, run, _ = ids
    assert seen[f"/datasets/{ds}"]["path"] == BUNDLED
    assert "return_mean" in seen[f"/datasets/{ds}"]["stats"]
    summary = seen[f"/datasets/{ds}/summary"]
    assert summary["return_min"] <= summary["return_mean"] <= summary["return_max"]
    first = seen[f"/datasets/{ds}/trajectories"]["data"][0]
    assert first["ret"] == first["meta"]["return"]
    assert len(seen[f"/datasets/{ds}/trajectories/0"]["rews"]) == 200
    line = seen[f"/datasets/{ds}/trajectories/0/timeline"]
    assert "return" in {s["key"] for s in line["series"]}
    assert seen[f"/runs/{run}"]["config"]["dataset"] == BUNDLED
