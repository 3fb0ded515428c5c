"""A run's config downloaded as YAML or TOML trains again with ``pcail train
--config``, as the file is."""

from __future__ import annotations

import json
from collections.abc import Iterator

import numpy as np
import pytest

from pcail.cli.main import main
from pcail.config import TrainConfig
from pcail.config_files import read_config_file
from pcail.data.bundle import BUNDLED_DIR
from pcail_service.testing import Api, make_settings, start_api

TINY = {
    "algo": "gail",
    "env_id": "Pendulum-v1",
    "total_timesteps": 128,
    "eval_every": 1,
    "eval_episodes": 1,
    "checkpoint_every": 0,
    "ppo": {"n_envs": 1, "n_steps": 64, "batch_size": 64, "n_epochs": 1},
    "params": {"disc_lr": 0.0007},
}


@pytest.fixture
def bundled_api(tmp_path, sqlite_url) -> Iterator[Api]:
    """The service with the package's bundled datasets registered."""
    service = start_api(
        make_settings(tmp_path, sqlite_url, bundled_datasets_dir=BUNDLED_DIR)
    )
    with service.client:
        yield service


def _download(api: Api, run_id: int, name: str) -> tuple[str, str]:
    answer = api.call("GET", f"/runs/{run_id}/files/{name}", "labeler")
    assert answer.status_code == 200, answer.text
    filename = answer.headers["content-disposition"].split('filename="')[1][:-1]
    return filename, answer.text


@pytest.mark.parametrize("fmt", ["yaml", "toml"])
def test_downloaded_config_trains_as_is(bundled_api, tmp_path, fmt) -> None:
    body = {"config": {**TINY, "dataset": "bundled/pendulum_mixture"}}
    submitted = bundled_api.call("POST", "/runs", json=body)
    assert submitted.status_code == 202, submitted.text
    run = submitted.json()
    filename, text = _download(bundled_api, run["id"], f"config.{fmt}")
    assert filename == f"run-{run['id']}-config.{fmt}"
    assert text.startswith(f"# Run {run['id']} (gail on Pendulum-v1)")
    assert f"pcail train --config {filename}" in text
    path = tmp_path / filename
    path.write_text(text)

    out = tmp_path / "again"
    assert main(["train", "--config", str(path), "--out", str(out)]) == 0
    trained = json.loads((out / "config.json").read_text())
    assert trained["dataset"] == "bundled/pendulum_mixture"  # shipped: found here
    assert {**trained, "dataset": None} == {**run["config"], "dataset": None}
    assert trained["params"]["disc_lr"] == 0.0007
    assert json.loads((out / "result.json").read_text())["iterations"] == 2


def test_a_dataset_of_the_service_is_named_by_content(bundled_api, tmp_path) -> None:
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(50, 3))
    np.savez(tmp_path / "mine.npz", obs=obs, acts=rng.normal(size=(50, 1)))
    body = {"config": {**TINY, "dataset": str(tmp_path / "mine.npz")}}
    run = bundled_api.call("POST", "/runs", json=body).json()
    portable = _download(bundled_api, run["id"], "config")[1]
    for fmt in ("yaml", "toml"):
        _, text = _download(bundled_api, run["id"], f"config.{fmt}")
        assert str(tmp_path) not in text  # never a server path
        assert "give the path of your copy here" in text
        path = tmp_path / f"c.{fmt}"
        path.write_text(text)
        fields = read_config_file(path)
        assert fields["dataset"] == json.loads(portable)["dataset"]
        assert fields["dataset"].startswith("sha256:")
        assert TrainConfig.from_dict(fields) == TrainConfig.from_dict(
            {**run["config"], "dataset": fields["dataset"]}
        )
