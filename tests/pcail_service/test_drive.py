"""Driving the USV over the websocket: episodes recorded into a dataset.

Each test drives real episodes on the real simulator, 10 times faster than
the task's control rate. Layout seed 27 is a lake whose straight course to
the target runs into a rock (the "aim at the target" operator collides)
while the planned route reaches the target.
"""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from starlette.testclient import WebSocketDenialResponse

from pcail.config import AlgoParams, TrainConfig
from pcail.data import load_dataset
from pcail.envs.usv.layout import Layout
from pcail.envs.usv.planner import plan_route
from pcail.training import run as train
from pcail_service.drive.mixing import mix_thrusters
from pcail_service.testing import (
    DRIVE_FAST,
    DRIVE_SEED,
    aim_at_target,
    connect,
    drive,
    open_session,
    steer_to,
)

CASES = Path(__file__).parents[2] / "frontend/src/pages/drive/mixing-cases.json"


class RouteFollower:
    """Steers along the planned route, one waypoint after the other."""

    def __init__(self, layout: dict) -> None:
        self.route = list(plan_route(Layout.from_dict(layout), inflation=6.0))

    def __call__(self, state: dict) -> tuple[float, float]:
        pose = np.asarray(state["pose"])
        while len(self.route) > 1 and np.hypot(*(self.route[0] - pose[:2])) < 6:
            self.route.pop(0)
        return steer_to(state["pose"], self.route[0])


@pytest.fixture
def recording(api) -> dict:
    r = api.call(
        "POST",
        "/drive/datasets",
        json={"name": "drives", "env_id": "pcail/USVRecon-v0"},
    )
    assert r.status_code == 201, r.text
    assert r.json()["n_trajectories"] == 0 and r.json()["source"] == "drive"
    return r.json()


def trajectories(api, dataset_id: int) -> list[dict]:
    r = api.call("GET", f"/datasets/{dataset_id}/trajectories", "labeler")
    assert r.status_code == 200, r.text
    return r.json()["data"]


def wait_for_episodes(api, n: int, role: str = "labeler") -> dict:
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        summary = api.call("GET", "/drive/practice", role).json()
        if len(summary["episodes"]) >= n:
            return summary
        time.sleep(0.05)
    raise AssertionError(f"fewer than {n} episodes stored")


def test_mixing_matches_the_shared_cases() -> None:
    for case in json.loads(CASES.read_text()):
        left, right = mix_thrusters(case["throttle"], case["steering"])
        assert left == pytest.approx(case["left"]) and right == pytest.approx(
            case["right"]
        )


def test_collision_then_target_are_stored_with_outcomes_and_metrics(
    api, recording, tmp_path
) -> None:
    ds_id = recording["id"]
    session = open_session(api, ds_id, layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST)
    with connect(api, session) as ws:
        first, states, crash = drive(ws, aim_at_target)
        second, states2, arrival = drive(ws, RouteFollower)
    assert first["layout"] == second["layout"]  # the fixed layout
    assert first["control_period"] == 0.5 and first["time_scale"] == DRIVE_FAST
    assert crash["outcome"] == "collision" and crash["trajectory"] == 0
    assert crash["metrics"]["collision"] and not crash["metrics"]["success"]
    assert crash["metrics"]["min_clearance"] < 0
    assert states[-1]["clearance"] < 0 and states[-1]["outcome"] == "collision"
    assert [s["step"] for s in states] == list(range(len(states)))
    assert arrival["outcome"] == "success" and arrival["trajectory"] == 1
    metrics = arrival["metrics"]
    assert states2[-1]["distance"] <= 5.0
    assert 0.9 < metrics["path_efficiency"] < 1.4
    assert metrics["path_efficiency"] == pytest.approx(
        metrics["path_length"] / metrics["straight_line_distance"]
    )
    assert metrics["min_clearance"] > 0

    rows = trajectories(api, ds_id)
    assert [t["meta"]["outcome"] for t in rows] == ["collision", "success"]
    assert [t["length"] for t in rows] == [len(states) - 1, len(states2) - 1]
    assert rows[1]["start"] == rows[0]["length"]
    meta = rows[1]["meta"]
    assert meta["operator"] == "labeler@x.org" and meta["session"] == session["id"]
    assert meta["episode"] == 1 and meta["devices"] == ["keyboard"]
    assert meta["layout_seed"] == DRIVE_SEED and meta["end_reason"] == "done"
    assert meta["path_efficiency"] == pytest.approx(metrics["path_efficiency"])
    assert "ret" not in rows[1]  # a labeler sees no return (docs/api.md)

    dataset = api.call("GET", f"/datasets/{ds_id}").json()
    assert dataset["n_trajectories"] == 2
    assert dataset["n_transitions"] == rows[0]["length"] + rows[1]["length"]
    assert dataset["content_hash"] != recording["content_hash"]
    data = load_dataset(dataset["path"])
    assert data.content_hash() == dataset["content_hash"]
    assert data.obs.shape == (dataset["n_transitions"], 32)
    assert data.terminals[rows[0]["length"] - 1] and data.terminals.sum() == 2
    assert np.allclose(data.qpos[rows[1]["start"]], second["layout"]["start"])
    assert data.traj_meta[0]["outcome"] == "collision"

    replay = api.call("GET", f"/datasets/{ds_id}/trajectories/1/replay", "labeler")
    assert replay.status_code == 200 and len(replay.content) > 1000
    timeline = api.call("GET", f"/datasets/{ds_id}/trajectories/1/timeline", "labeler")
    assert timeline.status_code == 200, timeline.text
    labels = api.call("POST", "/labels/sets", json={"dataset_id": ds_id, "name": "h"})
    assert labels.status_code == 201, labels.text

    run = api.call(
        "POST",
        "/runs",
        json={
            "config": {"algo": "bc", "env_id": "pcail/USVRecon-v0"},
            "dataset_id": ds_id,
        },
    )
    assert run.status_code == 202, run.text
    assert run.json()["config"]["dataset"] == dataset["path"]
    trained = train(
        TrainConfig(
            algo="bc",
            env_id="pcail/USVRecon-v0",
            dataset=dataset["path"],
            eval_episodes=1,
            params=AlgoParams(bc_steps=20, bc_eval_every=20),
        ),
        out_dir=tmp_path / "bc",
    )
    assert trained.iterations >= 1 and np.isfinite(trained.score)


def test_closed_connection_leaves_a_truncated_trajectory(api, recording) -> None:
    session = open_session(
        api, recording["id"], layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST
    )
    with connect(api, session) as ws:
        ws.send_json({"type": "start"})
        assert ws.receive_json()["type"] == "episode"
        ws.send_json({"type": "input", "throttle": 1.0, "steering": 0.0, "seq": 1})
        for _ in range(5):
            assert ws.receive_json()["type"] == "state"
    summary = wait_for_episodes(api, 1)
    (episode,) = summary["episodes"]
    assert episode["outcome"] == "truncated" and episode["steps"] >= 5
    assert summary["finished"] == 0 and summary["success_rate"] is None
    (row,) = trajectories(api, recording["id"])
    assert row["meta"]["outcome"] == "truncated"
    assert row["meta"]["end_reason"] == "disconnect"
    assert row["length"] == episode["steps"]
    data = load_dataset(api.call("GET", f"/datasets/{recording['id']}").json()["path"])
    assert not data.terminals.any() and data.acts[-1].tolist() == [1.0, 1.0]
    r = api.call("GET", f"/drive/practice?user_id={summary['user_id']}", "admin")
    assert r.json()["episodes"] == summary["episodes"]
    with pytest.raises(WebSocketDenialResponse) as refused, connect(api, session):
        pass
    assert refused.value.status_code == 409


def test_stop_and_practice_summary(api, recording) -> None:
    session = open_session(
        api,
        recording["id"],
        "researcher",
        layout_seed=DRIVE_SEED,
        time_scale=DRIVE_FAST,
    )
    with connect(api, session, "researcher") as ws:
        drive(ws, aim_at_target)
        drive(ws, RouteFollower)
        ws.send_json({"type": "start"})
        assert ws.receive_json()["type"] == "episode"
        ws.send_json({"type": "stop"})
        while (end := ws.receive_json())["type"] != "end":
            pass
        assert end["outcome"] == "truncated" and end["end_reason"] == "stop"
    summary = wait_for_episodes(api, 3, "researcher")
    assert [e["outcome"] for e in summary["episodes"]] == [
        "collision",
        "success",
        "truncated",
    ]
    assert [e["episode"] for e in summary["episodes"]] == [0, 1, 2]
    assert [e["safe"] for e in summary["episodes"]] == [False, True, True]
    crash, arrival, _ = summary["episodes"]
    assert crash["path_efficiency"] is None
    assert summary["finished"] == 2
    assert summary["success_rate"] == 0.5 and summary["safety_rate"] == 0.5
    assert summary["path_efficiency"] == pytest.approx(arrival["path_efficiency"])
    mine = api.call("GET", "/drive/practice", "labeler").json()
    assert mine["episodes"] == [] and mine["finished"] == 0
    forbidden = api.call(
        "GET", f"/drive/practice?user_id={summary['user_id']}", "labeler"
    )
    assert forbidden.status_code == 403 and "user_id" in forbidden.json()["detail"]


def test_malformed_messages_are_refused_and_lose_nothing(api, recording) -> None:
    session = open_session(
        api, recording["id"], layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST
    )
    with connect(api, session) as ws:
        for bad, field in (
            ("not json", "message"),
            (json.dumps([1]), "message"),
            (json.dumps({"type": "fly"}), "type"),
            (json.dumps({"type": "input", "throttle": 2, "steering": 0}), "throttle"),
            (json.dumps({"type": "input", "throttle": 0, "steering": "x"}), "steering"),
            (
                json.dumps({"type": "input", "throttle": 0, "steering": 0, "seq": -1}),
                "seq",
            ),
            (json.dumps({"type": "stop"}), "type"),
        ):
            ws.send_text(bad)
            error = ws.receive_json()
            assert error["type"] == "error" and error["field"] == field, error
            assert error["status"] in (409, 422)
        ws.send_json({"type": "start"})
        assert ws.receive_json()["type"] == "episode"
        ws.send_json({"type": "start"})
        while (message := ws.receive_json())["type"] == "state":
            pass
        assert message["type"] == "error" and message["status"] == 409
        for _ in range(3):
            assert ws.receive_json()["type"] == "state"
        ws.send_json({"type": "stop"})
        while (message := ws.receive_json())["type"] != "end":
            pass
    (row,) = trajectories(api, recording["id"])
    assert row["meta"]["end_reason"] == "stop" and row["length"] >= 3


def test_bad_requests_are_refused_with_the_field(api, recording, pendulum_file) -> None:
    r = api.call(
        "POST",
        "/drive/sessions",
        json={"env_id": "Hopper-v5", "dataset_id": recording["id"]},
    )
    assert r.status_code == 422 and r.json()["field"] == "env_id"
    r = api.call(
        "POST",
        "/drive/sessions",
        json={"env_id": "pcail/USVRecon-v0", "dataset_id": 999},
    )
    assert r.status_code == 422 and r.json()["field"] == "dataset_id"
    pendulum = api.call(
        "POST", "/datasets", json={"name": "pendulum", "path": pendulum_file}
    ).json()
    r = api.call(
        "POST",
        "/drive/sessions",
        "admin",
        json={"env_id": "pcail/USVRecon-v0", "dataset_id": pendulum["id"]},
    )
    assert r.status_code == 403 and "not a recording dataset" in r.json()["detail"]
    r = api.call(
        "POST",
        "/drive/sessions",
        json={
            "env_id": "pcail/USVRecon-v0",
            "dataset_id": recording["id"],
            "time_scale": 100,
        },
    )
    assert r.status_code == 422 and "time_scale" in r.text
    r = api.call(
        "POST",
        "/drive/datasets",
        "labeler",
        json={"name": "mine", "env_id": "pcail/USVRecon-v0"},
    )
    assert r.status_code == 403
    r = api.call("POST", "/drive/datasets", json={"name": "x", "env_id": "Ant-v5"})
    assert r.status_code == 422 and r.json()["field"] == "env_id"
    r = api.call(
        "POST",
        "/drive/datasets",
        json={"name": "drives", "env_id": "pcail/USVRecon-v0"},
    )
    assert r.status_code == 409
    assert api.call("GET", "/datasets").json()["count"] == 2

    session = open_session(api, recording["id"])
    for token, status in (("wrong", 401), (api.tokens["researcher"], 403)):
        with (
            pytest.raises(WebSocketDenialResponse) as refused,
            api.client.websocket_connect(
                f"{session['websocket']}?access_token={token}"
            ),
        ):
            pass
        assert refused.value.status_code == status
    with (
        pytest.raises(WebSocketDenialResponse) as refused,
        api.client.websocket_connect(
            f"/api/v1/drive/sessions/999/ws?access_token={api.tokens['labeler']}"
        ),
    ):
        pass
    assert refused.value.status_code == 404
    assert trajectories(api, recording["id"]) == []


def test_server_shutdown_stores_the_running_episode(tmp_path, sqlite_url) -> None:
    """A real uvicorn server stopped mid-episode (uvicorn closes with 1012)."""
    import uvicorn
    from websockets.sync.client import connect as ws_connect

    from pcail_service.main import create_app
    from pcail_service.testing import make_settings, start_api

    settings = make_settings(tmp_path, sqlite_url)
    api = start_api(settings)
    ds = api.call(
        "POST", "/drive/datasets", json={"name": "d", "env_id": "pcail/USVRecon-v0"}
    ).json()
    session = open_session(api, ds["id"], layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST)
    server = uvicorn.Server(
        uvicorn.Config(
            create_app(settings), host="127.0.0.1", port=0, log_level="warning"
        )
    )
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.02)
    port = server.servers[0].sockets[0].getsockname()[1]
    url = f"ws://127.0.0.1:{port}{session['websocket']}?access_token={api.tokens['labeler']}"
    with ws_connect(url) as ws:
        ws.send(json.dumps({"type": "start"}))
        for _ in range(4):
            json.loads(ws.recv(timeout=5))
        server.should_exit = True
        thread.join(timeout=15)
    assert not thread.is_alive()
    (row,) = trajectories(api, ds["id"])
    assert row["meta"]["outcome"] == "truncated"
    assert row["meta"]["end_reason"] == "shutdown" and row["length"] >= 3


def test_an_episode_that_cannot_be_stored_is_reported_and_the_session_goes_on(
    api, recording
) -> None:
    Path(recording["path"]).unlink()  # the dataset's file is lost
    session = open_session(
        api, recording["id"], layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST
    )
    with connect(api, session) as ws:
        ws.send_json({"type": "start"})
        assert ws.receive_json()["type"] == "episode"
        assert ws.receive_json()["type"] == "state"
        ws.send_json({"type": "stop"})
        while (message := ws.receive_json())["type"] == "state":
            pass
        assert message["type"] == "error" and message["field"] == "episode"
        assert "could not be stored" in message["detail"]
        ws.send_json({"type": "start"})
        assert ws.receive_json()["type"] == "episode"
    # The lost episode 0 is in no summary; episode 1, cut by the closing socket
    # after 0 steps, may or may not be summarised yet (a race with the close),
    # but never as a stored trajectory.
    episodes = api.call("GET", "/drive/practice", "labeler").json()["episodes"]
    assert [e["episode"] for e in episodes] in ([], [1])
    assert all(e["trajectory"] is None for e in episodes)


def test_old_recording_versions_are_pruned_unless_a_run_uses_them(
    api, recording
) -> None:
    def versions() -> list:
        return sorted((api.settings.artifacts_root / "datasets").rglob("*.npz"))

    ds_id = recording["id"]
    session = open_session(api, ds_id, layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST)
    with connect(api, session) as ws:
        for _ in range(3):
            drive(ws, aim_at_target)
    assert len(versions()) == 1, versions()
    dataset = api.call("GET", f"/datasets/{ds_id}").json()
    assert dataset["stats"]["file_bytes"] == versions()[0].stat().st_size
    run = api.call(
        "POST",
        "/runs",
        json={
            "config": {"algo": "bc", "env_id": "pcail/USVRecon-v0"},
            "dataset_id": ds_id,
        },
    )
    assert run.status_code == 202, run.text
    session = open_session(api, ds_id, layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST)
    with connect(api, session) as ws:
        drive(ws, aim_at_target)
        drive(ws, aim_at_target)
    kept = versions()
    assert len(kept) == 2, kept  # the run's version and the newest
    assert (
        str(kept[0]) == run.json()["config"]["dataset"]
        or str(kept[1]) == (run.json()["config"]["dataset"])
    )
