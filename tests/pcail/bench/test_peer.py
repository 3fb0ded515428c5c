"""`pcail bench peer`: cells, their store and resume, the report's verdicts."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from pcail.bench.cli import register
from pcail.bench.imitation_peer import DISC_BUDGET, demo_arrays, imitation_job
from pcail.bench.peer import (
    CURVE_KEYS,
    Cell,
    PeerTask,
    cell_settings,
    cells,
    is_current,
    load_cells,
    peer_tasks,
    ppo_of,
    run_cells,
    run_score_of,
    stored_record,
    train_config,
)
from pcail.bench.peer_report import side_summary, verdicts, write_report
from pcail.bench.suites import PENDULUM_PNGAIL, pairs_dataset
from pcail.config import TrainConfig

TINY = PeerTask(PENDULUM_PNGAIL, 2048, ("ours", "ppo"))


def test_tasks_cover_the_issue_and_cells_are_seed_major():
    keys = [t.key for t in peer_tasks()]
    assert keys == [
        "pendulum-pngail",
        "hopper-2iwil",
        "hopper-expert",
        "halfcheetah-expert",
        "swimmer-expert",
    ]
    expert = peer_tasks()[2]
    assert expert.expert_return is not None and expert.expert_return > 2000
    todo = cells(peer_tasks()[:2], ("ours", "imitation"), (0, 1))
    assert [c.cell_id for c in todo[:4]] == [
        "pendulum-pngail/ours/s0",
        "pendulum-pngail/imitation/s0",
        "hopper-2iwil/ours/s0",
        "hopper-2iwil/imitation/s0",
    ]
    assert len(todo) == 8 and all(c.seed == 1 for c in todo[4:])


def test_demo_arrays_are_what_our_loader_reads(tmp_path, peer_demos):
    path = demo_arrays(
        peer_demos / "pn-gail/Pendulum-v1_mixture.npy",
        "Pendulum-v1",
        tmp_path / "d.npz",
    )
    data = np.load(path)
    assert data["obs"].shape == (1000, 3) and data["acts"].shape == (1000, 1)
    assert data["next_obs"].shape == (1000, 3) and np.isfinite(data["next_obs"]).all()
    # PN-GAIL stores half the torque; our loader doubles it, clipped to [-2, 2]
    assert np.abs(data["acts"]).max() <= 2.0 and np.abs(data["acts"]).max() > 1.0


def test_a_gradient_penalty_is_no_peer_job(tmp_path, peer_demos):
    """The library's GAIL has no gradient penalty: such a job would not be the
    same method on both sides, so it is refused by name."""
    config = TrainConfig(
        algo="gail",
        env_id="Swimmer-v5",
        dataset=str(peer_demos / "2iwil/Swimmer-v2_mixture.npy"),
    )
    assert config.params.disc_grad_penalty > 0
    with pytest.raises(ValueError, match=r"params\.disc_grad_penalty"):
        imitation_job(config, tmp_path)


def test_beside_the_library_ours_runs_without_the_tasks_gradient_penalty(
    tmp_path, peer_demos
):
    """Swimmer's default penalty (10) would make a parity job two methods: on a
    task with an imitation side ours drops it; alone it keeps the default."""
    swimmer = pairs_dataset("swimmer", "Swimmer-v5")
    data = peer_demos / "2iwil/Swimmer-v2_mixture.npy"
    paired = Cell(PeerTask(swimmer, 2048, ("ours", "imitation")), "ours", 0)
    alone = Cell(PeerTask(swimmer, 2048, ("ours",)), "ours", 0)
    assert train_config(paired, data).params.disc_grad_penalty == 0.0
    assert train_config(alone, data).params.disc_grad_penalty == 10.0
    assert cell_settings(paired)["grad_penalty"] == 0.0
    job = imitation_job(train_config(paired, data), tmp_path)
    assert job["env_id"] == "Swimmer-v5"


@pytest.mark.slow
def test_cells_are_stored_once_with_their_curves(tmp_path, peer_demos):
    root, runs = tmp_path / "store", tmp_path / "runs"
    todo = cells((TINY,), ("ours", "ppo"), (0,))
    assert run_cells(todo, root, jobs=1, run_root=runs, log=lambda _: None) == {}
    stored, stale = load_cells(root, (TINY,))
    assert stale == []
    assert set(stored) == {"pendulum-pngail/ours/s0", "pendulum-pngail/ppo/s0"}
    ours = stored["pendulum-pngail/ours/s0"]
    assert ours["timesteps"] == 2048 and np.isfinite(ours["score"])
    assert set(ours["curve"][-1]) == set(CURVE_KEYS)
    assert ours["config"]["eval_stochastic"] is True
    ppo = stored["pendulum-pngail/ppo/s0"]
    assert "eval/return_stochastic_mean" in ppo["curve"][-1]
    assert ppo["score"] == run_score_of(ppo["curve"], "eval/return_mean")
    before = Cell(TINY, "ours", 0).path(root).stat().st_mtime_ns
    lines: list[str] = []
    assert run_cells(todo, root, jobs=1, run_root=runs, log=lines.append) == {}
    assert lines == ["2 of 2 cells stored; running 0"]
    assert Cell(TINY, "ours", 0).path(root).stat().st_mtime_ns == before
    # settings changed since: the cell reruns from scratch, not from its checkpoint
    cell = Cell(TINY, "ours", 0)
    record = json.loads(cell.path(root).read_text())
    record["config"]["ppo"]["gamma"] = 0.5
    cell.path(root).write_text(json.dumps(record))
    marker = runs / cell.cell_id / "stale-marker"
    marker.write_text("from the earlier settings")
    lines.clear()
    assert run_cells(todo, root, jobs=1, run_root=runs, log=lines.append) == {}
    assert (
        lines[0] == "1 of 2 cells stored; running 1 (1 stored under earlier settings)"
    )
    assert not marker.exists() and is_current(cell, stored_record(cell, root))


def _record(score: float, kl: float, pmed: float, n: int = 20) -> dict:
    curve = [
        {
            "time/timesteps": 1000.0 * (i + 1),
            "gen/approx_kl": kl,
            "gen/std": 0.5,
            "disc/policy_median": pmed,
            "eval/return_mean": score,
            "eval/return_stochastic_mean": score - 10,
        }
        for i in range(n)
    ]
    return {
        "score": score,
        "iterations": n,
        "timesteps": 1000 * n,
        "wall_s": 10.0,
        "curve": curve,
    }


def test_verdicts_name_what_fails():
    task = peer_tasks()[0]
    ours = side_summary([_record(-600, 0.08, 0.97), _record(-620, 0.08, 0.97)])
    peer = side_summary([_record(-500, 0.02, 0.6), _record(-520, 0.02, 0.6)])
    text = "\n".join(verdicts(task, {"ours": ours, "imitation": peer}))
    assert "OVER 0.05" in text and "OVER 0.95" in text
    assert "BEHIND" in text and "NOT met" in text
    assert ours["stochastic"].mean == pytest.approx(-620)
    good = side_summary([_record(-400, 0.02, 0.6), _record(-450, 0.02, 0.6)])
    text = "\n".join(verdicts(task, {"ours": good, "imitation": peer}))
    assert "OVER" not in text and "at least as good" in text and "met" in text


def test_second_half_mean_reads_the_late_evaluations_only():
    early_low = _record(-400, 0.02, 0.6)
    for row in early_low["curve"][:10]:  # the first half of 20 evaluations
        row["eval/return_mean"] = -1000.0
    ours = side_summary([early_low])
    assert ours["second_half"].mean == pytest.approx(-400)
    peer = side_summary([_record(-500, 0.02, 0.6)])
    text = "\n".join(verdicts(peer_tasks()[0], {"ours": ours, "imitation": peer}))
    assert "second half of the evaluations: ours -400 against imitation's -500" in text


def test_expert_check_against_85_percent():
    hopper = peer_tasks()[2]
    assert hopper.expert_return is not None
    low = side_summary([_record(0.5 * hopper.expert_return, 0.02, 0.6)])
    high = side_summary([_record(0.9 * hopper.expert_return, 0.02, 0.6)])
    assert "FAILS the 85 % bar" in "\n".join(verdicts(hopper, {"ours": low}))
    assert "passes the 85 % bar" in "\n".join(verdicts(hopper, {"ours": high}))


def test_report_has_a_table_and_a_figure_per_measured_task(tmp_path):
    records = {
        "pendulum-pngail/ours/s0": _record(-500, 0.02, 0.6),
        "pendulum-pngail/ours/s1": _record(-550, 0.02, 0.6),
        "pendulum-pngail/imitation/s0": _record(-600, 0.02, 0.6),
    }
    path = write_report(peer_tasks(), records, tmp_path)
    text = path.read_text()
    assert "| ours | 2 | 20 | -525 +- 35 | -525 [" in text
    assert "| -525 +- 35 | -535 +- 35 |" in text  # second half, then stochastic
    assert "| imitation | 1 | 20 | -600 +- 0 | -600 one seed: no interval |" in text
    assert (tmp_path / "figures" / "pendulum-pngail.png").stat().st_size > 5000
    assert text.count("Not measured yet.") == 4


def test_cli_refuses_an_unknown_task_by_name(capsys):
    import argparse

    parser = argparse.ArgumentParser()
    register(parser.add_subparsers())
    args = parser.parse_args(["bench", "peer", "--tasks", "walker", "--report-only"])
    assert args.func(args) == 2
    assert "--tasks: no task 'walker'" in capsys.readouterr().out


def _store(root, cell: Cell, settings: dict) -> None:
    path = cell.path(root)
    path.parent.mkdir(parents=True, exist_ok=True)
    config = {"ppo": settings["ppo"]}
    if cell.side == "ours":  # our TrainConfig, as a run stores it
        config["params"] = {
            field: settings["disc"][key] for key, field in DISC_BUDGET.items()
        }
        if "grad_penalty" in settings:
            config["params"]["disc_grad_penalty"] = settings["grad_penalty"]
    elif "disc" in settings:  # the imitation side's job
        config["disc"] = settings["disc"]
    record = {"cell": cell.cell_id, "config": config, **_record(-1, 0.01, 0.5)}
    path.write_text(json.dumps(record))


def test_stored_cell_is_plain_json(tmp_path):
    cell = Cell(TINY, "ours", 3)
    _store(tmp_path, cell, cell_settings(cell))
    assert is_current(cell, stored_record(cell, tmp_path))
    assert list(load_cells(tmp_path, (TINY,))[0]) == ["pendulum-pngail/ours/s3"]


def test_cells_stored_under_other_settings_are_stale(tmp_path):
    """A change of PPO or discriminator settings must not leave old results in
    the report as if they were today's: such cells rerun, from scratch."""
    ours, ppo = Cell(TINY, "ours", 0), Cell(TINY, "ppo", 0)
    changed = cell_settings(ours)
    changed["ppo"] = {**changed["ppo"], "gamma": 0.5}
    _store(tmp_path, ours, changed)
    older_disc = cell_settings(ppo) | {"disc": {"batch_size": 1, "updates": 1, "lr": 1}}
    _store(tmp_path, ppo, older_disc)
    assert not is_current(ours, stored_record(ours, tmp_path))
    assert not is_current(ppo, stored_record(ppo, tmp_path))
    assert not is_current(Cell(TINY, "ours", 9), None)
    # Ours stored before the gradient penalty existed ran without one: current
    # where the cell runs without one (beside the library, whatever the task's).
    before = Cell(PeerTask(PENDULUM_PNGAIL, 2048, ("ours", "imitation")), "ours", 1)
    older = {k: v for k, v in cell_settings(before).items() if k != "grad_penalty"}
    older["ppo"] = {k: v for k, v in older["ppo"].items() if k != "norm_reward"}
    _store(tmp_path, before, older)
    assert is_current(before, stored_record(before, tmp_path))
    _store(tmp_path, before, cell_settings(before) | {"grad_penalty": 1.0})
    assert not is_current(before, stored_record(before, tmp_path))
    before.path(tmp_path).unlink()
    records, stale = load_cells(tmp_path, (TINY,))
    assert records == {} and sorted(stale) == [ours.cell_id, ppo.cell_id]
    path = write_report((TINY,), records, tmp_path / "report", stale=stale)
    assert "2 stored cells were measured under earlier" in path.read_text()


def test_reward_scaling_is_a_setting_of_our_side_only(tmp_path):
    """``norm_reward`` scales our learned reward: the library never scales
    its reward and true-reward PPO always does, so flipping it (Hopper's
    default went off) must stale our cells only."""
    ours = Cell(TINY, "ours", 0)
    others = (Cell(TINY, "imitation", 0), Cell(TINY, "ppo", 0))
    for cell in (ours, *others):
        assert ("norm_reward" in cell_settings(cell)["ppo"]) == (cell is ours)
        settings = cell_settings(cell)
        flipped = not dataclasses.asdict(ppo_of(cell))["norm_reward"]
        settings["ppo"] = {**settings["ppo"], "norm_reward": flipped}
        _store(tmp_path, cell, settings)
    assert not is_current(ours, stored_record(ours, tmp_path))
    for cell in others:
        assert is_current(cell, stored_record(cell, tmp_path))


def test_a_failing_peer_script_comes_back_as_an_error_not_an_exception(
    tmp_path, peer_demos
):
    """`bench speed` must finish its report when the peer library breaks."""
    from pcail.bench.imitation_peer import PACKAGES, compare

    venv = tmp_path / "venv"
    (venv / "bin").mkdir(parents=True)
    (venv / "pcail-installed.txt").write_text("\n".join(PACKAGES))
    python = venv / "bin" / "python"
    python.write_text("#!/bin/sh\necho 'ModuleNotFoundError: imitation' >&2\nexit 3\n")
    python.chmod(0o755)
    pairs = peer_demos / "2iwil/Hopper-v2_mixture.npy"
    out = compare(venv, pairs, 2048, {"steps_per_s": 1.0}, log=lambda _: None)
    assert out["status"] == "failed" and out["ours"] == {"steps_per_s": 1.0}
    assert "imitation script failed: ModuleNotFoundError: imitation" in out["error"]
    job = json.loads((venv / "speed-run" / "job.json").read_text())
    assert job["env_id"] == "Hopper-v5" and job["ppo"]["n_envs"] == 8
    assert "norm_reward" not in job["ppo"]  # the library never scales it
    assert job["eval_every"] == 1  # one 2048-step iteration: the final evaluation


def test_swimmer_ppo_runs_our_settings_beside_rl_zoos_recipe():
    swimmer = next(t for t in peer_tasks() if t.key == "swimmer-expert")
    assert swimmer.sides == ("ours", "ppo", "ppo-zoo")
    ours, zoo = (Cell(swimmer, side, 0) for side in ("ppo", "ppo-zoo"))
    zoo_ppo = cell_settings(zoo)["ppo"]
    assert (zoo_ppo["n_envs"], zoo_ppo["n_steps"], zoo_ppo["batch_size"]) == (
        1,
        2048,
        64,
    )
    assert zoo_ppo["gamma"] == 0.9999 and zoo_ppo["target_kl"] == 0.0
    assert ppo_of(zoo).norm_reward is False  # rl-zoo normalises observations only
    assert cell_settings(ours) != cell_settings(zoo)
