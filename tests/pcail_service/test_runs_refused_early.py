"""Runs that cannot succeed are refused at submission (422), in the form's terms."""

from __future__ import annotations

import numpy as np

from pcail.data.dataset import Dataset


def _demos(tmp_path, name: str, *, confidence: bool, pairs: bool = False) -> str:
    rng = np.random.default_rng(0)
    n = 40
    data = Dataset(
        obs=rng.normal(size=(n, 3)).astype(np.float32),
        acts=rng.uniform(-1, 1, size=(n, 1)).astype(np.float32),
        episode_starts=np.array([0, 20]),
        env_id="Pendulum-v1",
        structured=not pairs,
        confidence=rng.uniform(size=n).astype(np.float32) if confidence else None,
    )
    return str(data.save(tmp_path / name))


def _post(api, algo: str, dataset: str, **changes):
    config = {"algo": algo, "env_id": "Pendulum-v1", "dataset": dataset, **changes}
    return api.call("POST", "/runs", json={"config": config})


def test_label_methods_without_confidence_or_labels_are_422(api, tmp_path) -> None:
    bare = _demos(tmp_path, "bare.npz", confidence=False)
    for algo in ("pcail", "2iwil", "bc-conf"):
        r = _post(api, algo, bare)
        assert r.status_code == 422, r.text
        body = r.json()
        assert body["field"] == "label_set_id"
        assert "no ground-truth confidence" in body["detail"]
        assert "choose a label set" in body["detail"]
        assert str(tmp_path) not in body["detail"]
    assert api.call("GET", "/runs").json()["count"] == 0
    assert _post(api, "gail", bare).status_code == 202


def test_label_fraction_zero_without_a_label_set_is_422(api, tmp_path) -> None:
    scored = _demos(tmp_path, "scored.npz", confidence=True)
    r = _post(api, "pcail", scored, label_fraction=0.0)
    assert r.status_code == 422 and r.json()["field"] == "label_fraction", r.text
    assert _post(api, "pcail", scored, label_fraction=0.2).status_code == 202


def test_airl_on_bare_pairs_is_422(api, tmp_path) -> None:
    pairs = _demos(tmp_path, "pairs.npz", confidence=True, pairs=True)
    r = _post(api, "airl", pairs)
    assert r.status_code == 422, r.text
    assert r.json()["field"] == "dataset"
    assert "needs next states" in r.json()["detail"]
    assert str(tmp_path) not in r.json()["detail"]


def test_downloaded_config_names_the_dataset_by_content_and_reruns(
    api, tmp_path
) -> None:
    scored = _demos(tmp_path, "scored.npz", confidence=True)
    made = _post(api, "gail", scored, total_timesteps=512)
    assert made.status_code == 202, made.text
    run_id = made.json()["id"]
    config = api.call("GET", f"/runs/{run_id}/files/config").json()
    assert config["dataset"].startswith("sha256:")
    assert str(tmp_path) not in str(config)
    again = api.call("POST", "/runs", json={"config": config})
    assert again.status_code == 202, again.text
    assert again.json()["dataset_id"] == made.json()["dataset_id"]
    unknown = {**config, "dataset": "sha256:" + "0" * 64}
    refused = api.call("POST", "/runs", json={"config": unknown})
    assert refused.status_code == 422
    assert "upload that file first" in refused.json()["detail"]


def test_a_failed_run_says_it_has_no_policy(api, tmp_path) -> None:
    from pcail_service.db import session_factory
    from pcail_service.models import Run

    scored = _demos(tmp_path, "scored.npz", confidence=True)
    run_id = _post(api, "gail", scored).json()["id"]
    with session_factory(api.settings.sqlalchemy_url)() as session:
        session.get(Run, run_id).status = "failed"
        session.commit()
    answer = api.call("GET", f"/runs/{run_id}/files/policy")
    assert answer.status_code == 404
    assert answer.json()["detail"] == (
        f"Run {run_id} ended failed before writing a final policy, so it has none."
    )


def test_a_failed_run_is_not_retried_but_an_errored_one_is(api, tmp_path) -> None:
    from pcail_service.db import session_factory
    from pcail_service.models import Run

    scored = _demos(tmp_path, "scored.npz", confidence=True)
    ids = [_post(api, "gail", scored).json()["id"] for _ in range(2)]
    with session_factory(api.settings.sqlalchemy_url)() as session:
        session.get(Run, ids[0]).status = "failed"
        session.get(Run, ids[1]).status = "errored"
        session.commit()
    refused = api.call("POST", f"/runs/{ids[0]}/retry")
    assert refused.status_code == 409
    assert "clone it with a change" in refused.json()["detail"]
    assert api.call("POST", f"/runs/{ids[1]}/retry").status_code == 202
