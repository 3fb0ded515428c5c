"""A user's own suite file: pcail bench run --suite-file, then bench report."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pcail.bench.suite_file import load_suite_file
from pcail.cli.main import main
from pcail.config import ConfigError

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
SUITE = """
name: my-point-mass
description: GAIL and BC on a user's point mass
tasks:
  - key: pm-mine
    env_id: point_mass:PointMass-v0
    dataset: demos.npz
    total_timesteps: 256
    label_fractions: [0.2]
    ppo: {n_envs: 1, n_steps: 128, batch_size: 64, n_epochs: 1}
methods: [gail, bc]
seeds: [0]
eval_every: 1
eval_episodes: 1
checkpoint_every: 0
params: {bc_steps: 40, bc_eval_every: 20, disc_updates: 2}
"""


def _files(tmp_path: Path, text: str = SUITE) -> Path:
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, size=(100, 2))
    np.savez(tmp_path / "demos.npz", obs=obs, acts=np.clip(-2 * obs[:, :1], -1, 1))
    path = tmp_path / "my.yaml"
    path.write_text(text)
    return path


def test_suite_file_runs_and_reports(tmp_path, monkeypatch) -> None:
    monkeypatch.syspath_prepend(str(EXAMPLES))
    path = _files(tmp_path)
    suite = load_suite_file(path)
    assert [r.run_id for r in suite.runs()] == [
        "pm-mine/gail/nolabels/s0",
        "pm-mine/bc/nolabels/s0",
    ]
    task = suite.tasks[0]
    assert task.dataset.ref == str(tmp_path / "demos.npz")
    assert task.ppo is not None and task.ppo.n_steps == 128 and task.ppo.gamma == 0.99
    assert task.iterations == 2
    store = tmp_path / "store"
    argv = ["bench", "run", "--suite-file", str(path), "--jobs", "1", "--out"]
    assert main([*argv, str(store)]) == 0
    assert (store / "runs" / "pm-mine" / "gail" / "nolabels" / "s0").is_dir()
    assert (
        main(["bench", "report", "--suite-file", str(path), "--root", str(store)]) == 0
    )
    report = (store / "report.md").read_text()
    assert "suite `my-point-mass`" in report and "2 of the 2 are measured" in report
    # a user's task has no reference returns: not pooled, claims judged as they are
    assert "| pm-mine | - | - | - | no reference: not pooled |" in report
    assert "| pm-mine | point_mass:PointMass-v0 |" in report
    # resumable: a second run finds both cells done
    assert main([*argv, str(store)]) == 0


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (("name: my-point-mass", "name: smoke"), "name"),
        (("methods: [gail, bc]", "methods: [gail, gial]"), "methods"),
        (("    label_fractions", "    labelfractions"), "tasks[0].labelfractions"),
        (("params: {bc_steps: 40", "params: {bc_stepz: 40"), "params"),
        (("total_timesteps: 256", "total_timesteps: -1"), "total_timesteps"),
    ],
)
def test_suite_file_errors_name_the_key(tmp_path, change, field) -> None:
    path = _files(tmp_path, SUITE.replace(*change))
    with pytest.raises(ConfigError) as err:
        load_suite_file(path)
    assert err.value.field == field
