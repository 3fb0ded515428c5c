"""``pcail data`` subcommands on temporary paths."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest

from pcail.cli.data import main, register
from pcail.data import Dataset, load_dataset
from pcail.data.label_sets import LabelSet


def test_import_writes_npz(peer_demos: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "hopper.npz"
    assert (
        main(
            [
                "import",
                str(peer_demos / "2iwil/Hopper-v2_mixture.npy"),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    dataset = Dataset.load(out)
    assert (dataset.env_id, len(dataset), dataset.structured) == (
        "Hopper-v5",
        11014,
        False,
    )
    assert "11014 transitions" in capsys.readouterr().out


def test_export_and_import_minari(peer_demos: Path, tmp_path: Path) -> None:
    root = tmp_path / "minari"
    src = str(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    assert (
        main(
            [
                "export",
                src,
                "--format",
                "minari",
                "--id",
                "pm-v0",
                "--minari-path",
                str(root),
            ]
        )
        == 0
    )
    assert (root / "pm-v0/data/main_data.hdf5").is_file()
    out = tmp_path / "back.npz"
    assert (
        main(
            [
                "import",
                "pm-v0",
                "--format",
                "minari",
                "--minari-path",
                str(root),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert load_dataset(out).content_hash() == load_dataset(src).content_hash()


def test_generate_info_label(tmp_path: Path, capsys) -> None:
    data = tmp_path / "mix.npz"
    assert (
        main(
            [
                "generate",
                "pendulum-mixture",
                "--out",
                str(data),
                "--seed",
                "2",
                "--param",
                "n_suboptimal=2",
            ]
        )
        == 0
    )
    dataset = load_dataset(data)
    assert dataset.n_trajectories == 3
    assert dataset.provenance["generated_by"]["options"] == {"n_suboptimal": 2}
    labels_path = tmp_path / "labels.json"
    assert (
        main(
            [
                "label",
                str(data),
                "--fraction",
                "0.25",
                "--seed",
                "1",
                "--out",
                str(labels_path),
            ]
        )
        == 0
    )
    labels = LabelSet.load(labels_path)
    assert labels.coverage(dataset) == pytest.approx(0.25)
    assert labels.meta["seed"] == 1
    both = tmp_path / "both.json"
    args = ["label", str(data), "--fraction", "0.25", "--stratified", "--out"]
    assert main([*args, str(both)]) == 0
    steps = LabelSet.load(both).to_step_labels(dataset)
    optimal = dataset.confidence >= 0.9
    assert np.sum(steps[optimal] == 1) == round(0.25 * optimal.sum())
    assert LabelSet.load(both).meta["stratified"] is True
    capsys.readouterr()
    assert main(["info", str(data), "--labels", str(labels_path)]) == 0
    text = capsys.readouterr().out
    assert "trajectories                   3" in text
    assert "label coverage                 0.250" in text
    assert "demonstrator sub-optimal" in text
    assert main(["info", str(data), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (
        summary["transitions"] == 600
        and summary["groups"][0]["name"] == "demonstrator optimal"
    )


def test_generate_list_includes_registered(tmp_path: Path, capsys) -> None:
    def tiny(seed: int) -> Dataset:
        rng = np.random.default_rng(seed)
        return Dataset(
            obs=rng.normal(size=(4, 3)).astype(np.float32),
            acts=np.zeros((4, 1), np.float32),
            episode_starts=np.array([0]),
            env_id="Pendulum-v1",
        )

    parser = argparse.ArgumentParser(prog="pcail")
    register(parser.add_subparsers(dest="command"), {"tiny": tiny})
    args = parser.parse_args(["data", "generate", "--list"])
    assert args.func(args) == 0
    listed = capsys.readouterr().out.split()
    assert {"tiny", "pendulum-mixture", "usv-operators", "hopper-progression"} <= set(
        listed
    )
    out = tmp_path / "tiny.npz"
    args = parser.parse_args(
        ["data", "generate", "tiny", "--out", str(out), "--seed", "4"]
    )
    assert args.func(args) == 0
    assert load_dataset(out).provenance["generated_by"]["seed"] == 4


def test_missing_file_is_exit_2_naming_it(tmp_path: Path, capsys) -> None:
    missing = tmp_path / "absent.npz"
    assert main(["info", str(missing)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pcail data info: error:")
    assert f"{missing}: no such file" in err


def test_input_errors_name_the_flag_or_file(
    peer_demos: Path, tmp_path: Path, capsys
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["label", "x.npz", "--fraction", "1.5", "--out", "l.json"])
    assert exit_info.value.code == 2
    assert "argument --fraction: must lie in [0, 1], got 1.5" in capsys.readouterr().err
    src = peer_demos / "wgail/Hopper-v2_stage2.npy"
    assert main(["label", str(src), "--out", str(tmp_path / "l.json")]) == 2
    err = capsys.readouterr().err
    assert (
        f"{src}: cannot simulate labels" in err and "no ground-truth confidence" in err
    )
    assert main(["generate", "nope", "--out", str(tmp_path / "n.npz")]) == 2
    assert "generator 'nope' is unknown" in capsys.readouterr().err
    pairs = str(peer_demos / "2iwil/Swimmer-v2_mixture.npy")
    assert (
        main(
            [
                "export",
                pairs,
                "--format",
                "minari",
                "--id",
                "s-v0",
                "--minari-path",
                str(tmp_path),
            ]
        )
        == 2
    )
    assert "no trajectories" in capsys.readouterr().err
