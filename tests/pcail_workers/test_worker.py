"""Runs submitted over HTTP and executed by a real Celery worker process."""

from __future__ import annotations

import importlib.metadata
import json
import time

import pytest

import pcail

TINY_PCAIL = {
    "algo": "pcail",
    "env_id": "Pendulum-v1",
    "total_timesteps": 4096,  # two iterations of Pendulum's 4 x 512
    "eval_every": 1,
    "eval_episodes": 1,
    "checkpoint_every": 1,
    "device": "cpu",
    "params": {"assess_pretrain_steps": 20, "assess_updates": 2},
}


def _submit(stack, config: dict) -> dict:
    r = stack.api.call("POST", "/runs", json={"config": config})
    assert r.status_code == 202, r.text
    return r.json()


def _points(stack, run_id: int) -> dict[str, list]:
    body = stack.api.call(
        "GET", f"/runs/{run_id}/metrics", params={"max_points": 100_000}
    ).json()
    return {
        s["key"]: list(zip(s["steps"], s["values"], strict=True))
        for s in body["series"]
    }


def _events(stack, run_id: int) -> list[tuple[str, dict]]:
    """The run's server-sent events until the stream ends (at a final status)."""
    events = []
    started = time.monotonic()
    token = stack.api.tokens["labeler"]
    with stack.api.client.stream(
        "GET", f"/api/v1/runs/{run_id}/events", params={"access_token": token}
    ) as stream:
        name = None
        for line in stream.iter_lines():
            if line.startswith("event: "):
                name = line.removeprefix("event: ")
            elif line.startswith("data: "):
                events.append((name, json.loads(line.removeprefix("data: "))))
            assert time.monotonic() - started < 120
    return events


@pytest.mark.parametrize("which", ["embedded", "distributed"])
def test_submitted_run_comes_back_with_metrics_alpha_and_score(
    request, which, pendulum_file
) -> None:
    stack = request.getfixturevalue(which)
    stack.start_worker()
    run = _submit(stack, {**TINY_PCAIL, "dataset": pendulum_file})
    events = _events(stack, run["id"])
    statuses = [e["status"] for name, e in events if name == "status"]
    assert statuses[0] in ("pending", "running") and statuses[-1] == "succeeded"
    streamed = {
        s["key"]: s["steps"] for n, e in events if n == "metrics" for s in e["series"]
    }
    assert streamed["time/iteration"][-1] == 1
    done = stack.wait_status(run["id"], "succeeded", "failed", "errored")
    assert done["status"] == "succeeded", done["traceback"]
    assert done["iterations"] == 2
    assert done["timesteps"] == 4096
    assert done["score"] is not None
    assert done["worker"]
    points = _points(stack, run["id"])
    assert [s for s, _ in points["time/iteration"]] == [0, 1]
    assert "eval/return_mean" in points
    alpha = stack.api.call("GET", f"/runs/{run['id']}/alpha").json()
    keys = {s["key"] for s in alpha["series"]}
    assert {"schedule/alpha", "schedule/rho", "schedule/rbar"} <= keys
    assert [v for _, v in points["schedule/alpha"]] == [1.0, 1.0]
    rollouts = stack.api.call("GET", f"/runs/{run['id']}/rollouts").json()
    assert len(rollouts) == 2
    recording = stack.api.call(
        "GET", f"/runs/{run['id']}/rollouts/{rollouts[0]['id']}/recording"
    ).json()
    assert recording["env_id"] == "Pendulum-v1"
    log = stack.api.call("GET", f"/runs/{run['id']}/log").json()["text"]
    assert log.count(": eval return ") == 2, log  # one line per evaluation
    health = stack.api.call("GET", "/health").json()
    assert health["status"] == "ok"
    assert any(w["alive"] for w in health["workers"])


def test_cancel_mid_run_keeps_metrics(embedded, pendulum_file) -> None:
    embedded.start_worker()
    config = {
        **TINY_PCAIL,
        "algo": "gail",
        "dataset": pendulum_file,
        "total_timesteps": 400_000,
        "eval_every": 50,
    }
    run = _submit(embedded, config)
    embedded.wait(run["id"], lambda r: r["progress_done"] >= 2 * 2048)
    r = embedded.api.call("POST", f"/runs/{run['id']}/cancel")
    assert r.status_code == 200 and r.json()["cancel_requested"]
    done = embedded.wait_status(
        run["id"], "cancelled", "succeeded", "errored", timeout=60
    )
    assert done["status"] == "cancelled", done
    assert 2 <= done["iterations"] < 390
    steps = [s for s, _ in _points(embedded, run["id"])["time/iteration"]]
    assert steps == list(range(len(steps))) and len(steps) >= 2


def test_kill9_is_lost_keeps_metrics_and_retry_resumes(
    distributed, pendulum_file
) -> None:
    worker = distributed.start_worker()
    config = {
        **TINY_PCAIL,
        "algo": "gail",
        "dataset": pendulum_file,
        "total_timesteps": 7 * 2048,
        "eval_every": 100,
    }
    run = _submit(distributed, config)
    distributed.wait(run["id"], lambda r: r["progress_done"] >= 3 * 2048)
    worker.kill9()
    lost = distributed.wait_status(run["id"], "lost", timeout=30)
    assert "heartbeat" in lost["error"]
    before = _points(distributed, run["id"])["time/wall_s"]
    assert len(before) >= 2

    distributed.start_worker()
    r = distributed.api.call("POST", f"/runs/{run['id']}/retry")
    assert r.status_code == 202 and r.json()["resume"] and r.json()["attempt"] == 2
    done = distributed.wait_status(run["id"], "succeeded", "failed", "errored")
    assert done["status"] == "succeeded", done["traceback"]
    assert done["iterations"] == 7
    after = dict(_points(distributed, run["id"])["time/wall_s"])
    assert sorted(after) == list(range(7))
    log = (
        distributed.api.settings.artifacts_root / f"runs/{run['id']}/run.log"
    ).read_text()
    assert "resumed at iteration " in log, log
    resumed_at = int(log.split("resumed at iteration ")[1].split()[0])
    assert resumed_at >= 1
    kept = [(s, v) for s, v in before if s < resumed_at]
    assert kept and all(after[s] == v for s, v in kept)


def test_s3_artifacts_uploaded_dataset_outputs_and_recordings(
    embedded_s3, pendulum_file
) -> None:
    import boto3

    stack = embedded_s3
    stack.start_worker()
    with open(pendulum_file, "rb") as fh:
        up = stack.api.call(
            "POST",
            "/datasets/upload",
            files={"file": ("Pendulum-v1_mixture.npy", fh.read())},
            data={"name": "pendulum-up", "env_id": "Pendulum-v1"},
        )
    assert up.status_code == 201, up.text
    assert up.json()["path"].startswith("artifact:datasets/")
    config = {
        **TINY_PCAIL,
        "algo": "bc",
        "params": {"bc_steps": 50, "bc_eval_every": 25},
    }
    r = stack.api.call(
        "POST", "/runs", json={"config": config, "dataset_id": up.json()["id"]}
    )
    assert r.status_code == 202, r.text
    done = stack.wait_status(r.json()["id"], "succeeded", "failed", "errored")
    assert done["status"] == "succeeded", done["traceback"]
    s3 = boto3.client(
        "s3", endpoint_url=stack.api.settings.s3_endpoint_url, region_name="us-east-1"
    )
    keys = [
        o["Key"]
        for o in s3.list_objects_v2(Bucket="pcail", Prefix="pcail/")["Contents"]
    ]
    run_id = done["id"]
    assert f"pcail/runs/{run_id}/result.json" in keys
    versions = stack.api.call("GET", f"/runs/{run_id}/files/versions")
    assert versions.status_code == 200, versions.text
    assert versions.json()["pcail"] == pcail.__version__
    assert versions.json()["torch"] == importlib.metadata.version("torch")
    assert any(k.startswith(f"pcail/runs/{run_id}/checkpoints/") for k in keys)
    rollouts = stack.api.call("GET", f"/runs/{run_id}/rollouts").json()
    recording = stack.api.call(
        "GET", f"/runs/{run_id}/rollouts/{rollouts[0]['id']}/recording"
    )
    assert recording.status_code == 200 and recording.json()["env_id"] == "Pendulum-v1"
