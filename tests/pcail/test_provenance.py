"""Every run records the code that made it; `pcail --version` and `eval` show it."""

from __future__ import annotations

import importlib.metadata
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pcail
from pcail.cli.main import main
from pcail.config import TrainConfig
from pcail.data.bundle import bundled_dataset_path
from pcail.provenance import describe, read_versions, versions

ROOT = Path(__file__).resolve().parents[2]


def test_versions_name_the_project_its_commit_and_the_key_packages():
    found = versions()
    assert found["pcail"] == pcail.__version__
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    assert found["git_commit"] == head and isinstance(found["git_dirty"], bool)
    for name in ("torch", "stable-baselines3", "gymnasium", "mujoco"):
        assert found[name] == importlib.metadata.version(name)
    assert describe(found).startswith(f"pcail {pcail.__version__} (git {head[:8]}")


def test_outside_a_checkout_there_is_no_commit(tmp_path):
    package = tmp_path / "pcail"
    package.mkdir()
    for name in ("__init__.py", "provenance.py"):
        shutil.copy(ROOT / "pcail" / name, package / name)
    code = "import json, pcail.provenance as p; print(json.dumps(p.versions()))"
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    found = json.loads(out)
    assert found["git_commit"] is None and found["git_dirty"] is None
    assert found["pcail"] == pcail.__version__


def test_changelog_has_the_current_version_on_top():
    changelog = (ROOT / "CHANGELOG.md").read_text()
    releases = re.findall(
        r"^## \[(\d+\.\d+\.\d+)\] - \d{4}-\d\d-\d\d$", changelog, re.M
    )
    assert releases and releases[0] == pcail.__version__
    assert "## [Unreleased]" in changelog


def test_cli_version(capsys):
    try:
        main(["--version"])
    except SystemExit as exc:
        assert exc.code == 0
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"pcail {pcail.__version__}")
    assert f"torch {importlib.metadata.version('torch')}" in out


def test_a_cli_run_records_its_versions_and_eval_shows_them(tmp_path, capsys):
    out = tmp_path / "run"
    dataset = bundled_dataset_path("pendulum_mixture")
    argv = ["train", "--algo", "bc", "--env", "Pendulum-v1", "--dataset", str(dataset)]
    argv += ["--bc-steps", "20", "--eval-episodes", "1", "--out", str(out)]
    assert main(argv) == 0
    recorded = json.loads((out / "versions.json").read_text())
    assert recorded == versions()
    assert json.loads((out / "result.json").read_text())["versions"] == recorded
    config = json.loads((out / "config.json").read_text())
    assert "versions" not in config
    assert config == json.loads(TrainConfig.from_json(json.dumps(config)).to_json())
    assert f"code: {describe(recorded)}" in (out / "run.log").read_text()
    capsys.readouterr()

    assert main(["eval", str(out), "--episodes", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split(None, 2)[2] == describe(recorded)
    assert lines[1].startswith("evaluated with")

    (out / "versions.json").unlink()
    assert read_versions(out) == recorded  # from result.json
    (out / "result.json").unlink()
    assert read_versions(out) is None
    assert main(["eval", str(out), "--episodes", "1"]) == 0
    assert "not recorded (made before 0.2.0)" in capsys.readouterr().out
