"""The smoke suite end to end: runs, skips what is done, resumes, reports."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import pcail
from pcail.bench.runner import plan, run_suite
from pcail.bench.store import KEEP_FILES, SuiteStore, read_run_metrics
from pcail.bench.suites import SMOKE, uses_labels
from pcail.cli.main import main
from pcail.config import ALGORITHMS, DISC_GRAD_PENALTY, METHOD_VERSIONS

SECTIONS = (
    "Set-up",
    "Claims",
    "Across tasks",
    "Learning curves",
    "Baselines",
    "Ablation (Table I)",
    "PCAIL's signals",
    "Trust diagnostics",
    "Against confidence-weighted BC",
    "Label-fraction robustness (Fig. 6/8)",
    "USV task (Fig. 7)",
    "Training speed",
    "Runs that failed or could not run",
)


def sections(text: str) -> dict[str, str]:
    out: dict[str, list[str]] = {}
    title = None
    for line in text.splitlines():
        if line.startswith("## "):
            title = line[3:]
            out[title] = []
        elif title is not None:
            out[title].append(line)
    return {k: "\n".join(v).strip() for k, v in out.items()}


SPEED = {
    "measured_at": "2026-01-01T00:00:00+00:00",
    "timesteps": 2048,
    "env_rate": {"Hopper-v5": 5000.0},
    "methods": {
        "Hopper-v5": {
            "gail": {"steps_per_s": 500.0, "setup_s": 1.0, "score": 10.0},
            "pcail": {"steps_per_s": 450.0, "setup_s": 3.0},
            "airl": {"error": "needs next states"},
            "bc": {"grad_steps_per_s": 900.0, "setup_s": 2.0},
        }
    },
    "pcail_overhead": {"Hopper-v5": 500 / 450 - 1},
    "imitation": {"status": "failed", "error": "install: no network"},
}


@pytest.fixture(scope="module")
def suite_dir(tmp_path_factory, peer_demos) -> Path:
    root = tmp_path_factory.mktemp("bench") / "smoke"
    outcome = run_suite(SMOKE, root, jobs=2, progress=False)
    assert (outcome.ran, outcome.failed, outcome.unavailable) == (28, 0, 0)
    return root


def test_matrix_covers_every_method_once_per_label_fraction():
    runs = SMOKE.runs()
    assert {r.method for r in runs} == set(ALGORITHMS)
    assert len({r.run_id for r in runs}) == len(runs) == 28
    pendulum = [r for r in runs if r.task.dataset.key == "pendulum-pngail"]
    for method in ALGORITHMS:
        fractions = {r.label_fraction for r in pendulum if r.method == method}
        assert fractions == ({0.2, 0.05} if uses_labels(method) else {None})
    hopper = {r.method for r in runs if r.task.dataset.key == "hopper-2iwil"}
    assert "airl" not in hopper  # the 2IWIL pairs have no next states


def test_every_run_is_stored_and_indexed(suite_dir):
    store = SuiteStore(suite_dir, "smoke")
    index = store.index()
    assert len(index) == 28 and {e["status"] for e in index.values()} == {"done"}
    for spec in SMOKE.runs():
        result = json.loads((store.run_dir(spec.run_id) / "result.json").read_text())
        assert result["algo"] == spec.method and result["iterations"] == 2
        assert result["versions"]["pcail"] == pcail.__version__  # survives compaction


def test_done_runs_are_compacted_to_what_reports_read(suite_dir):
    folder = SuiteStore(suite_dir, "smoke").run_dir("pendulum-pngail/pcail/lf200/s0")
    assert sorted(p.name for p in folder.iterdir()) == sorted(KEEP_FILES)
    rows = read_run_metrics(folder)
    assert len(rows) == 2 and "eval/return_mean" in rows[-1]
    assert "schedule/alpha" in rows[-1] and "assess/target_mean_unlabeled" in rows[-1]
    assert "gen/value_loss" not in rows[-1] and "perf/steps_per_s" not in rows[-1]


def test_second_invocation_runs_nothing(suite_dir, capsys):
    assert main(["bench", "run", "--suite", "smoke", "--out", str(suite_dir)]) == 0
    assert "28 of 28 were done, ran 0" in capsys.readouterr().out


def test_interrupted_run_resumes_and_changed_config_starts_fresh(suite_dir):
    store = SuiteStore(suite_dir, "smoke")
    run_id = "pendulum-pngail/pcail/lf200/s0"
    folder = store.run_dir(run_id)

    def evals() -> list[float]:
        rows = read_run_metrics(folder)
        return [r["eval/return_mean"] for r in rows if "eval/return_mean" in r]

    before = evals()
    (folder / "result.json").unlink()  # as if killed before its result
    todo = plan(SMOKE, store)
    assert [(j.run_id, j.resume) for j in todo.jobs] == [(run_id, True)]
    outcome = run_suite(SMOKE, suite_dir, jobs=1, progress=False)
    assert (outcome.done_before, outcome.ran, outcome.failed) == (27, 1, 0)
    assert evals() == before and len(before) == 2
    config = json.loads((folder / "config.json").read_text())
    config["total_timesteps"] = 8192
    (folder / "config.json").write_text(json.dumps(config))
    assert [(j.run_id, j.resume) for j in plan(SMOKE, store).jobs] == [(run_id, False)]
    config["total_timesteps"] = 4096
    (folder / "config.json").write_text(json.dumps(config))
    assert plan(SMOKE, store).jobs == []
    # A cell stored before the gradient penalty existed ran without one: done
    # where the task's default is none (Hopper), stale under Pendulum's 0.1,
    # like one stored with another weight.
    hopper = store.run_dir("hopper-2iwil/gail/nolabels/s0") / "config.json"
    hopper_config = json.loads(hopper.read_text())
    assert hopper_config["params"].pop("disc_grad_penalty") == 0.0
    hopper.write_text(json.dumps(hopper_config))
    assert plan(SMOKE, store).jobs == []
    assert DISC_GRAD_PENALTY["Pendulum-v1"] > 0
    del config["params"]["disc_grad_penalty"]
    (folder / "config.json").write_text(json.dumps(config))
    assert [(j.run_id, j.resume) for j in plan(SMOKE, store).jobs] == [(run_id, False)]
    config["params"]["disc_grad_penalty"] = 1.0
    (folder / "config.json").write_text(json.dumps(config))
    assert [(j.run_id, j.resume) for j in plan(SMOKE, store).jobs] == [(run_id, False)]
    config["params"]["disc_grad_penalty"] = DISC_GRAD_PENALTY["Pendulum-v1"]
    (folder / "config.json").write_text(json.dumps(config))
    assert plan(SMOKE, store).jobs == []
    # ... and one stored before reward scaling could be turned off scaled it.
    del config["ppo"]["norm_reward"]
    (folder / "config.json").write_text(json.dumps(config))
    assert plan(SMOKE, store).jobs == []
    config["ppo"]["norm_reward"] = False
    (folder / "config.json").write_text(json.dumps(config))
    assert [(j.run_id, j.resume) for j in plan(SMOKE, store).jobs] == [(run_id, False)]
    config["ppo"]["norm_reward"] = True
    (folder / "config.json").write_text(json.dumps(config))
    assert plan(SMOKE, store).jobs == []
    # A cell stored before episode ends were treated gave them value 0: the
    # same where a task never terminates (Pendulum), stale where one can.
    del config["episode_ends"]
    (folder / "config.json").write_text(json.dumps(config))
    assert plan(SMOKE, store).jobs == []
    del hopper_config["episode_ends"]
    hopper.write_text(json.dumps(hopper_config))
    assert [j.run_id for j in plan(SMOKE, store).jobs] == [
        "hopper-2iwil/gail/nolabels/s0"
    ]
    hopper_config["episode_ends"] = "absorbing"
    hopper.write_text(json.dumps(hopper_config))
    assert plan(SMOKE, store).jobs == []
    # ... and one made by an earlier implementation of its method is rerun.
    result_path = folder / "result.json"
    result = json.loads(result_path.read_text())
    assert result["method_version"] == METHOD_VERSIONS["pcail"] == 2
    result_path.write_text(json.dumps({**result, "method_version": 1}))
    assert [j.run_id for j in plan(SMOKE, store).jobs] == [run_id]
    result_path.write_text(json.dumps(result))
    assert plan(SMOKE, store).jobs == []


def test_changed_labels_stale_the_cells_that_read_them(suite_dir, monkeypatch):
    """A new label draw under an unchanged config (how the USV cells went
    stale unnoticed before runs recorded their inputs) stales the cells that
    read labels, and only those."""
    import numpy as np

    import pcail.data.label_sets as labels

    store = SuiteStore(suite_dir, "smoke")
    result_path = store.run_dir("pendulum-pngail/pcail/lf200/s0") / "result.json"
    stored = result_path.read_text()
    assert len(json.loads(stored)["inputs_hash"]) == 64
    assert plan(SMOKE, store).jobs == []
    draw = labels.simulate_labels

    def other_draw(*args, **kwargs):
        return draw(*args, **{**kwargs, "rng": np.random.default_rng(12345)})

    monkeypatch.setattr(labels, "simulate_labels", other_draw)
    stale = {j.run_id for j in plan(SMOKE, store).jobs}
    assert {"pendulum-pngail/pcail/lf200/s0", "hopper-2iwil/pcail-d/lf200/s0"} <= stale
    assert {run_id.split("/")[1] for run_id in stale} <= {
        m for m in ALGORITHMS if uses_labels(m)
    }
    # A cell stored before runs recorded their inputs is trusted as before.
    result_path.write_text(json.dumps({**json.loads(stored), "inputs_hash": None}))
    try:
        assert "pendulum-pngail/pcail/lf200/s0" not in {
            j.run_id for j in plan(SMOKE, store).jobs
        }
    finally:
        result_path.write_text(stored)


def test_report_fills_every_section_from_the_runs(suite_dir, tmp_path):
    speed = tmp_path / "speed.json"
    speed.write_text(json.dumps(SPEED))
    out = tmp_path / "report"
    assert (
        main(
            [
                "bench",
                "report",
                "--suite",
                "smoke",
                "--root",
                str(suite_dir),
                "--out",
                str(out),
                "--speed",
                str(speed),
            ]
        )
        == 0
    )
    text = (out / "report.md").read_text()
    parts = sections(text)
    assert tuple(parts) == SECTIONS
    assert "28 of the 28 are measured" in parts["Set-up"]
    assert "airl cannot run on hopper-2iwil: it learns from" in parts["Set-up"]
    assert "figures/aggregate.png" in parts["Across tasks"]
    for claim in ("every baseline", "Table I", "few labels", "confidence-weighted BC"):
        assert claim in parts["Claims"]
    assert "at 5 % labeled" in parts["Claims"]  # the Pendulum sweep only
    sweep = parts["Label-fraction robustness (Fig. 6/8)"]
    assert "pcail keeps" in sweep and "% score at 5 % labeled" in sweep
    assert (out / "figures" / "fractions_pendulum-pngail.png").stat().st_size > 1000
    for key in ("pendulum-pngail", "hopper-2iwil"):
        assert (out / "figures" / f"curves_{key}.png").stat().st_size > 1000
        assert f"figures/curves_{key}.png" in parts["Learning curves"]
        assert (out / "figures" / f"signals_{key}.png").stat().st_size > 1000
    # one PCAIL run per dataset, two iterations each, alpha at alpha0 = 1
    signals = parts["PCAIL's signals"]
    assert "| pendulum-pngail | 1 | 2 | 1.00 | - | 0 of 1 | 0 % |" in signals
    assert "| hopper-2iwil | 1 | 2 | 1.00 | - | 0 of 1 | 0 % |" in signals
    table = [line for line in signals.splitlines() if line.startswith("|")]
    assert {line.count("|") for line in table} == {13}  # every row, every column
    trust = parts["Trust diagnostics"]
    assert "| pendulum-pngail | gail | 1 |" in trust
    assert (
        "| hopper-2iwil | airl |" not in trust and "| hopper-2iwil | bc |" not in trust
    )
    table = parts["Baselines"]
    for method in ALGORITHMS:
        assert f"| {method} | " in table
    assert "| paper (pcail) | not available here | 3150 |" in table
    assert "(one seed: no interval)" in table and " [" not in table.split("rliable")[1]
    assert "(n=1)" in parts["Ablation (Table I)"]
    assert (
        "Methods above confidence-weighted BC"
        in parts["Against confidence-weighted BC"]
    )
    assert (out / "figures" / "robustness_pendulum-pngail.png").is_file()
    assert "| 5 % | 20 % |" in parts["Label-fraction robustness (Fig. 6/8)"]
    assert "no USV task" in parts["USV task (Fig. 7)"]
    assert "+11.1 %" in parts["Training speed"]
    assert "not measured: install: no network" in parts["Training speed"]
    assert parts["Runs that failed or could not run"] == "None."
