"""The ``pcail`` command line: train/eval/algos/demo and its error messages."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pcail.cli.config_flags import config_from_args
from pcail.cli.main import build_parser, main

ROOT = Path(__file__).resolve().parents[3]


def test_every_config_field_is_a_flag():
    args = build_parser().parse_args(
        [
            "train",
            "--algo",
            "pcail",
            "--env",
            "Hopper-v5",
            "--dataset",
            "d.npy",
            "--total-timesteps",
            "1000000",
            "--seed",
            "3",
            "--n-steps",
            "1024",
            "--alpha0",
            "0.5",
            "--progress-signal",
            "disc_reward",
            "--use-sde",
            "--tags",
            "a",
            "b",
            "--label-fraction",
            "0.1",
            "--device",
            "cpu",
        ]
    )
    config = config_from_args(args)
    assert (config.algo, config.env_id, config.seed) == ("pcail", "Hopper-v5", 3)
    assert config.total_timesteps == 1_000_000 and config.label_fraction == 0.1
    assert config.ppo_params.n_steps == 1024 and config.ppo_params.use_sde
    assert config.ppo_params.batch_size == 256  # the rest keep the env's defaults
    assert config.ppo_params.target_kl == 0.02
    assert (
        config.params.alpha0 == 0.5 and config.params.progress_signal == "disc_reward"
    )
    assert config.tags == ("a", "b") and config.device == "cpu"


def test_train_then_eval(peer_demos, tmp_path, capsys):
    out = tmp_path / "run"
    code = main(
        [
            "train",
            "--algo",
            "gail",
            "--env",
            "Pendulum-v1",
            "--dataset",
            str(peer_demos / "pn-gail/Pendulum-v1_mixture.npy"),
            "--total-timesteps",
            "1024",
            "--n-steps",
            "128",
            "--eval-every",
            "1",
            "--eval-episodes",
            "1",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    assert "score" in capsys.readouterr().out
    assert json.loads((out / "result.json").read_text())["timesteps"] == 1024
    assert (
        main(["eval", str(out), "--episodes", "2", "--json", str(tmp_path / "e.json")])
        == 0
    )
    metrics = json.loads((tmp_path / "e.json").read_text())
    assert (
        -2000 < metrics["eval/return_mean"] < 0 and metrics["eval/length_mean"] == 200
    )


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--algo", "nope"], "algo: unknown algorithm 'nope'"),
        (["--algo", "gail", "--env", "Hopper-v9"], "env_id: unknown environment"),
        (["--algo", "gail", "--alpha0", "3"], "params.alpha0: must lie in [0, 1]"),
        (["--algo", "gail", "--dataset", "/no/such/file.npy"], "/no/such/file.npy"),
    ],
)
def test_bad_input_exits_2_naming_the_field(argv, message, capsys):
    base = {"--env": "Pendulum-v1", "--dataset": "x.npy"}
    full = ["train", *argv]
    for flag, value in base.items():
        if flag not in argv:
            full += [flag, value]
    assert main(full) == 2
    assert message in capsys.readouterr().err


def test_algos_lists_every_method_with_its_parameters(capsys):
    assert main(["algos"]) == 0
    out = capsys.readouterr().out
    for algo in (
        "pcail:",
        "pcail-d:",
        "pcail-s:",
        "gail:",
        "airl:",
        "2iwil:",
        "icgail:",
        "wgail:",
        "pngail:",
        "bc:",
    ):
        assert algo in out
    assert "--alpha0" in out and "--wgail-beta" in out and "--bc-steps" in out


def test_demo_runs_pcail_on_the_bundled_set(tmp_path, capsys):
    assert main(["demo", "--timesteps", "1024", "--out", str(tmp_path / "demo")]) == 0
    assert "results in" in capsys.readouterr().out
    assert (tmp_path / "demo/metrics.jsonl").exists()


def test_module_entry_point_prints_help():
    out = subprocess.run(
        [sys.executable, "-m", "pcail", "--help"],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    ).stdout
    assert "train" in out and "algos" in out and "data" in out


@pytest.mark.parametrize(
    "command",
    [["train"], ["eval"], ["algos"], ["data", "label"], ["bench", "run"], ["remote"]],
)
def test_subcommand_help_prints(command, capsys):
    """Field docs with a percent sign ("20 %") once crashed argparse's help."""
    with pytest.raises(SystemExit) as stop:
        main([*command, "--help"])
    assert stop.value.code == 0
    assert "usage:" in capsys.readouterr().out
