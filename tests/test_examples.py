"""The scripts in examples/ run, at tiny budgets, and say what they did."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _script(name: str, *args: str) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout


def test_own_task_then_plot_run(tmp_path) -> None:
    out = tmp_path / "point-mass"
    printed = _script("own_task.py", "--timesteps", "512", "--out", str(out))
    assert "1000 demonstration steps in 10 episodes" in printed
    assert "trained 512 timesteps" in printed
    assert "return: learned policy" in printed and "random actions" in printed
    config = json.loads((out / "config.json").read_text())
    assert config["env_id"] == "point_mass:PointMass-v0"
    assert (out / "reward.pt2").is_file() and (out / "demos.npz").is_file()
    demos = np.load(out / "demos.npz")
    assert sorted(np.unique(demos["confidence"])) == [np.float32(0.2), 1.0]

    printed = _script("plot_run.py", str(out))
    assert "gail on point_mass:PointMass-v0: score" in printed
    image = (out / "metrics.png").read_bytes()
    assert image[:8] == b"\x89PNG\r\n\x1a\n" and len(image) > 10_000


def test_service_sweep_submits_a_field_sweep(tmp_path) -> None:
    from pcail_service.testing import make_settings, serving, start_api

    rng = np.random.default_rng(0)
    dataset = tmp_path / "demos.npz"
    np.savez(dataset, obs=rng.normal(size=(50, 3)), acts=rng.normal(size=(50, 1)))
    api = start_api(make_settings(tmp_path, f"sqlite:///{tmp_path / 'db.sqlite'}"))
    with serving(api.client.app) as url:
        printed = _script(
            "service_sweep.py",
            url,
            *("--email", "researcher@x.org", "--password", "password-1"),
            *("--dataset", str(dataset), "--algo", "gail", "--algo", "bc"),
            *("--field", "params.disc_lr=0.0001,0.0003", "--timesteps", "4096"),
        )
    assert "sweep 1: 4 runs" in printed
    assert "params.disc_lr=0.0003 (pending)" in printed
    with api.client:  # the list holds summaries; a run's own endpoint its config
        listed = api.call("GET", "/runs").json()["data"]
        runs = [api.call("GET", f"/runs/{r['id']}").json() for r in listed]
    assert sorted((r["algo"], r["config"]["params"]["disc_lr"]) for r in runs) == [
        ("bc", 1e-4),
        ("bc", 3e-4),
        ("gail", 1e-4),
        ("gail", 3e-4),
    ]
    assert {r["config"]["env_id"] for r in runs} == {"Pendulum-v1"}
