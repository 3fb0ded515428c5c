"""What a researcher expects of the API: tag search, downloads, notes, presets."""

from __future__ import annotations

import csv
import io
import json
import zipfile
from pathlib import Path

import pytest

from pcail_service import metrics
from pcail_service.db import session_factory
from pcail_service.models import Run, RunTag


def _me(api, role: str) -> int:
    return api.call("GET", "/auth/me", role).json()["id"]


def _run(api, *, tags=(), owner: int | None = None, name: str = "r") -> int:
    with session_factory(api.settings.sqlalchemy_url)() as session:
        run = Run(
            name=name,
            algo="pcail",
            env_id="Pendulum-v1",
            config={"algo": "pcail", "seed": 3},
            status="succeeded",
            created_by_id=owner,
            tags=[RunTag(tag=t) for t in tags],
        )
        session.add(run)
        session.flush()
        metrics.write_points(
            session,
            run.id,
            [
                (0, "eval/return_mean", -1500.0),
                (0, "time/timesteps", 1024.0),
                (1, "time/timesteps", 2048.0),
            ],
        )
        session.commit()
        return run.id


def _names(api, **params) -> set[str]:
    answer = api.call("GET", "/runs", "labeler", params=params)
    assert answer.status_code == 200, answer.text
    return {r["name"] for r in answer.json()["data"]}


def test_tags_match_by_part_and_several_tags_all_apply(api) -> None:
    _run(api, tags=["ablation-lr", "Hopper"], name="a")
    _run(api, tags=["ablation-eps"], name="b")
    _run(api, tags=["baseline", "hopper-long"], name="c")
    assert _names(api, tag="ablation") == {"a", "b"}
    assert _names(api, tag="HOPPER") == {"a", "c"}  # either case
    assert _names(api, tag=["ablation", "hopper"]) == {"a"}
    assert _names(api, tag="%") == set()  # wildcards are literal


def test_downloads_of_config_metrics_policy_and_checkpoint(api) -> None:
    run_id = _run(api)
    config = api.call("GET", f"/runs/{run_id}/files/config", "labeler")
    assert config.status_code == 200
    assert json.loads(config.content) == {"algo": "pcail", "seed": 3}
    assert "attachment" in config.headers["content-disposition"]
    table = api.call("GET", f"/runs/{run_id}/files/metrics.csv", "labeler")
    rows = list(csv.reader(io.StringIO(table.text)))
    assert rows == [
        ["step", "eval/return_mean", "time/timesteps"],
        ["0", "-1500.0", "1024.0"],
        ["1", "", "2048.0"],
    ]
    missing = api.call("GET", f"/runs/{run_id}/files/policy", "labeler")
    assert missing.status_code == 404
    assert "no final policy yet" in missing.json()["detail"]
    out = api.settings.artifacts_root / f"runs/{run_id}"
    (out / "checkpoints" / "latest").mkdir(parents=True)
    (out / "policy.zip").write_bytes(b"policy")
    (out / "vecnormalize.pkl").write_bytes(b"norm")
    (out / "checkpoints" / "latest" / "ppo.zip").write_bytes(b"ckpt")
    (out / "checkpoints" / "latest" / "state.pt").write_bytes(b"state")
    policy = api.call("GET", f"/runs/{run_id}/files/policy", "labeler")
    assert policy.status_code == 200
    assert sorted(zipfile.ZipFile(io.BytesIO(policy.content)).namelist()) == [
        "policy.zip",
        "vecnormalize.pkl",
    ]
    ckpt = api.call("GET", f"/runs/{run_id}/files/checkpoint", "labeler")
    assert sorted(zipfile.ZipFile(io.BytesIO(ckpt.content)).namelist()) == [
        "ppo.zip",
        "state.pt",
    ]
    assert api.call("GET", "/runs/999/files/config").status_code == 404
    assert api.call("GET", f"/runs/{run_id}/files/secrets").status_code == 422


def test_versions_download_is_the_runs_versions_json(api) -> None:
    run_id = _run(api)
    missing = api.call("GET", f"/runs/{run_id}/files/versions", "labeler")
    assert missing.status_code == 404
    assert "no recorded versions yet" in missing.json()["detail"]
    out = api.settings.artifacts_root / f"runs/{run_id}"
    out.mkdir(parents=True, exist_ok=True)
    recorded = {"pcail": "0.2.0", "git_commit": None, "torch": "2.13.0"}
    (out / "versions.json").write_text(json.dumps(recorded))
    answer = api.call("GET", f"/runs/{run_id}/files/versions", "labeler")
    assert answer.status_code == 200
    assert json.loads(answer.content) == recorded
    assert f"run-{run_id}-versions.json" in answer.headers["content-disposition"]


def test_notes_are_written_by_the_owner_or_an_admin(api) -> None:
    run_id = _run(api, owner=_me(api, "researcher"))
    answer = api.call(
        "PUT", f"/runs/{run_id}/notes", json={"notes": "lr too high; see run 4"}
    )
    assert answer.status_code == 200, answer.text
    assert answer.json()["notes"] == "lr too high; see run 4"
    assert (
        api.call("GET", f"/runs/{run_id}", "labeler")
        .json()["notes"]
        .startswith("lr too high")
    )
    assert (
        api.call("PUT", f"/runs/{run_id}/notes", "labeler", json={"notes": "x"})
    ).status_code == 403
    other = _run(api, owner=_me(api, "admin"))
    refused = api.call("PUT", f"/runs/{other}/notes", json={"notes": "mine now"})
    assert refused.status_code == 403
    assert "launched run" in refused.json()["detail"]
    assert (
        api.call("PUT", f"/runs/{run_id}/notes", "admin", json={"notes": ""})
    ).json()["notes"] == ""


def test_presets_give_budgets_with_expected_time(api) -> None:
    tasks = {t["env_id"]: t for t in api.call("GET", "/presets", "labeler").json()}
    hopper = tasks["Hopper-v5"]
    assert hopper["speed_source"].startswith("measured")
    assert [p["name"] for p in hopper["presets"]] == ["quick", "standard", "paper"]
    quick, standard, paper = hopper["presets"]
    assert quick["expected_s"] < 300  # a few minutes
    assert quick["total_timesteps"] % hopper["steps_per_iteration"] == 0
    assert quick["iterations"] // quick["eval_every"] >= 5  # it gets evaluations
    assert standard["iterations"] == 2 * hopper["schedule_window"]
    assert paper["total_timesteps"] >= 1_000_000
    for task in tasks.values():
        quick, standard, paper = task["presets"]
        assert quick["total_timesteps"] < standard["total_timesteps"]
        assert standard["total_timesteps"] < paper["total_timesteps"]
        assert quick["iterations"] <= task["schedule_window"] < standard["iterations"]
        assert "paper-core" in task["speed_source"], task
    pendulum = tasks["Pendulum-v1"]["presets"]
    assert pendulum[2]["total_timesteps"] == 614_400
    assert pendulum[2]["label"] == "Paper budget"


def _upload(api, name: str, filename: str, data: bytes, role: str = "researcher"):
    return api.call(
        "POST",
        "/datasets/upload",
        role,
        files={"file": (filename, data)},
        data={"name": name, "env_id": "Pendulum-v1"},
    )


def test_upload_refusals_are_sentences_without_paths_or_internals(
    api, pendulum_file
) -> None:
    import numpy as np

    text = _upload(api, "t", "notes.txt", b"hello").json()["detail"]
    assert text.startswith("notes.txt was not added: unrecognised demonstration")
    assert "/tmp" not in text and "tmp" not in text.split(":")[0]
    broken = _upload(api, "z", "fake.npz", b"PK\x03\x04junk")
    assert broken.status_code == 422
    assert broken.json()["detail"] == (
        "fake.npz was not added: it is not a readable file of that format "
        "(damaged, or not what its name says)."
    )
    buf = io.BytesIO()
    np.savez(buf, meta=np.array([{"a": 1}], dtype=object))
    pickled = _upload(api, "p", "objects.npz", buf.getvalue()).json()["detail"]
    assert "pickle" not in pickled.lower() or "never loads" in pickled
    assert "allow_pickle" not in pickled
    raw = Path(pendulum_file).read_bytes()
    first = _upload(api, "mine", "Pendulum-v1_mixture.npy", raw)
    assert first.status_code == 201, first.text
    again = _upload(api, "mine", "Pendulum-v1_mixture.npy", raw)
    assert again.status_code == 409
    assert again.json()["detail"].startswith("A dataset named 'mine' already exists")
    assert "choose another name" in again.json()["detail"]


def test_a_dataset_is_deleted_by_its_owner_when_no_run_uses_it(
    api, pendulum_file
) -> None:
    raw = Path(pendulum_file).read_bytes()
    mine = _upload(api, "mine", "Pendulum-v1_mixture.npy", raw).json()
    used = _upload(api, "used", "Pendulum-v1_mixture.npy", raw).json()
    with session_factory(api.settings.sqlalchemy_url)() as session:
        run = Run(algo="bc", env_id="Pendulum-v1", config={}, dataset_id=used["id"])
        session.add(run)
        session.commit()
        run_id = run.id
    refused = api.call("DELETE", f"/datasets/{used['id']}")
    assert refused.status_code == 409
    assert f"runs {run_id} use dataset 'used'" in refused.json()["detail"]
    other = api.call("DELETE", f"/datasets/{mine['id']}", "labeler")
    assert other.status_code == 403
    assert api.call("DELETE", f"/datasets/{mine['id']}").status_code == 204
    assert api.call("GET", f"/datasets/{mine['id']}").status_code == 404
    assert api.call("DELETE", "/datasets/9999").status_code == 404


def test_the_last_recorded_episode_can_be_deleted(api) -> None:
    import numpy as np

    from pcail_service.drive import recording_datasets
    from pcail_service.models import Dataset, Trajectory

    made = api.call(
        "POST",
        "/drive/datasets",
        json={"name": "my drives", "env_id": "pcail/USVRecon-v0"},
    )
    assert made.status_code == 201, made.text
    dataset_id = made.json()["id"]
    store = api.client.app.state.artifacts
    with session_factory(api.settings.sqlalchemy_url)() as session:
        row = session.get(Dataset, dataset_id)
        data = recording_datasets.empty_dataset(row.env_id, "researcher@x.org")
        obs_dim, act_dim = data.obs_dim, data.act_dim
        n = 5
        grown = data.replace(
            obs=np.zeros((2 * n, obs_dim), np.float32),
            next_obs=np.zeros((2 * n, obs_dim), np.float32),
            acts=np.zeros((2 * n, act_dim), np.float32),
            rews=np.zeros(2 * n, np.float32),
            terminals=np.zeros(2 * n, bool),
            qpos=np.zeros((2 * n, 3)),
            episode_starts=np.array([0, n]),
            traj_meta=({"k": 0}, {"k": 1}),
        )
        for k, v in recording_datasets._store_version(store, row.name, grown).items():
            setattr(row, k, v)
        for i in (0, 1):
            session.add(
                Trajectory(dataset_id=row.id, index=i, start=i * n, length=n, meta={})
            )
        session.commit()
    first = api.call("DELETE", f"/datasets/{dataset_id}/trajectories/0")
    assert first.status_code == 409
    assert "Only the last recorded episode (trajectory 1)" in first.json()["detail"]
    assert (
        api.call("DELETE", f"/datasets/{dataset_id}/trajectories/1")
    ).status_code == 204
    after = api.call("GET", f"/datasets/{dataset_id}").json()
    assert after["n_trajectories"] == 1 and after["n_transitions"] == n
    listed = api.call("GET", f"/datasets/{dataset_id}/trajectories").json()
    assert [t["index"] for t in listed["data"]] == [0]


def test_a_new_run_with_a_deleted_runs_id_lists_its_metrics(api) -> None:
    first = _run(api, name="deleted")  # no owner: an admin deletes it
    assert api.call("DELETE", f"/runs/{first}", "admin").status_code == 204
    second = _run(api, name="new")
    assert second == first  # SQLite hands the id on
    keys = api.call("GET", f"/runs/{second}/metrics/keys", "labeler").json()
    assert keys == ["eval/return_mean", "time/timesteps"]


def test_presets_follow_this_services_finished_runs_of_the_task() -> None:
    from pcail_service.presets import presets_for, speed_of

    speed = speed_of("Pendulum-v1", [(81920, 45.0), (163840, 85.0), (2048, 30.0)])
    assert speed.source == (
        "measured on this service's 2 finished runs of PCAIL on this task"
    )
    assert speed.steps_per_s == pytest.approx(81920 / 40.0)  # not the 2,048 run
    assert speed.setup_s == pytest.approx(5.0)
    quick = presets_for("Pendulum-v1", speed)[0]
    expected = 5.0 + quick.total_timesteps / speed.steps_per_s
    assert quick.expected_s == pytest.approx(expected, abs=0.1)


def test_presets_measure_speed_on_sizeable_pcail_runs_only(api) -> None:
    """A 2,048-step run (mostly set-up) and a GAIL run would skew the estimate."""
    import datetime as dt

    start = dt.datetime(2026, 12, 1, tzinfo=dt.UTC)
    with session_factory(api.settings.sqlalchemy_url)() as session:
        for algo, steps, wall in [
            ("pcail", 2048, 30.0),
            ("gail", 100_000, 10.0),
            ("pcail", 100_000, 50.0),
        ]:
            session.add(
                Run(
                    algo=algo,
                    env_id="Pendulum-v1",
                    config={"algo": algo},
                    status="succeeded",
                    progress_done=steps,
                    started_at=start,
                    finished_at=start + dt.timedelta(seconds=wall),
                )
            )
        session.commit()
    tasks = {t["env_id"]: t for t in api.call("GET", "/presets", "labeler").json()}
    pendulum = tasks["Pendulum-v1"]
    assert pendulum["speed_source"] == (
        "measured on this service's 1 finished run of PCAIL on this task"
    )
    assert pendulum["steps_per_s"] == pytest.approx(2000.0)


def test_the_paper_preset_is_the_suites_configured_budget() -> None:
    from pcail.bench.suites import PAPER_CORE
    from pcail_service.paper_cells import paper_cells
    from pcail_service.presets import presets_for, speed_of

    cells = {c["env_id"]: c for c in paper_cells({})}
    for task in PAPER_CORE.tasks:
        env_id = task.dataset.env_id
        paper = presets_for(env_id, speed_of(env_id))[2]
        assert paper.total_timesteps == task.total_timesteps
        assert paper.total_timesteps == cells[env_id]["config"]["total_timesteps"]
        assert paper.iterations == task.iterations
    hopper = presets_for("Hopper-v5", speed_of("Hopper-v5"))[2]
    assert hopper.total_timesteps == 1_000_000
    assert "whole iterations of 2,048 steps, so it ends at 1,001,472" in (
        hopper.explanation
    )
