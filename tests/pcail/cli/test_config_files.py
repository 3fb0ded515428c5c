"""Config files: pcail config show -> file -> pcail train --config with overrides."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from pcail.cli.main import main
from pcail.config import ConfigError
from pcail.config_files import complete_ppo, dump_config, parse_config_text

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _demos(path: Path) -> Path:
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, size=(100, 2))
    np.savez(path, obs=obs, acts=np.clip(-2 * obs[:, :1], -1, 1))
    return path


def test_show_prints_a_method_file_that_trains_with_overrides(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.syspath_prepend(str(EXAMPLES))
    assert main(["config", "show", "--algo", "gail", "--env", "Pendulum-v1"]) == 0
    shown = yaml.safe_load(capsys.readouterr().out)
    assert shown["algo"] == "gail" and shown["ppo"]["n_envs"] == 4
    assert set(shown["params"]) == {
        "disc_lr",
        "disc_updates",
        "disc_batch_size",
        "disc_grad_penalty",
        "disc_entropy_bonus",
    }
    shown.update(
        env_id="point_mass:PointMass-v0",
        dataset=str(_demos(tmp_path / "demos.npz")),
        total_timesteps=256,
        eval_every=1,
        eval_episodes=1,
        checkpoint_every=0,
    )
    shown["ppo"].update(n_envs=1, n_steps=128, batch_size=64, n_epochs=1)
    del shown["params"]["disc_grad_penalty"]  # left to the task's default
    path = tmp_path / "run.yaml"
    path.write_text(yaml.safe_dump(shown))
    out = tmp_path / "run"
    argv = ["train", "--config", str(path), "--out", str(out), "--seed", "7"]
    assert main([*argv, "--n-epochs", "2", "--disc-updates", "3"]) == 0
    resolved = json.loads((out / "config.json").read_text())
    assert resolved["seed"] == 7  # the flag overrides the file
    assert resolved["ppo"]["n_epochs"] == 2 and resolved["ppo"]["n_steps"] == 128
    assert resolved["params"]["disc_updates"] == 3
    assert resolved["params"]["disc_grad_penalty"] == 0.0
    assert yaml.safe_load((out / "config.yaml").read_text()) == {
        k: v for k, v in resolved.items() if v is not None and k != "tags"
    } | {"tags": []}


def test_toml_round_trip_and_partial_ppo_keeps_the_task_defaults():
    data = complete_ppo(
        {"algo": "gail", "env_id": "Hopper-v5", "ppo": {"learning_rate": 1e-4}}
    )
    assert data["ppo"]["n_envs"] == 8 and data["ppo"]["learning_rate"] == 1e-4
    data["tags"] = ["a", "b"]
    text = dump_config(data, "toml")
    assert parse_config_text(text, "toml") == data


def test_malformed_files_name_the_file_and_the_field(tmp_path, capsys):
    bad = tmp_path / "run.toml"
    bad.write_text("algo = \n")
    assert main(["train", "--config", str(bad)]) == 2
    assert "malformed toml" in capsys.readouterr().err
    typo = tmp_path / "run.yaml"
    typo.write_text(
        "algo: gail\nenv_id: Pendulum-v1\ndataset: x.npz\nppo: {n_stpes: 3}\n"
    )
    assert main(["train", "--config", str(typo)]) == 2
    assert "ppo.n_stpes: unknown field" in capsys.readouterr().err
    assert main(["train", "--config", str(tmp_path / "run.ini")]) == 2
    assert "ends in .yaml" in capsys.readouterr().err
    with pytest.raises(ConfigError, match="must hold a mapping"):
        parse_config_text("- 1\n- 2\n", "yaml")
    missing = tmp_path / "m.yaml"
    missing.write_text("algo: gail\n")
    assert main(["train", "--config", str(missing)]) == 2
    assert "env_id: required field is missing" in capsys.readouterr().err
