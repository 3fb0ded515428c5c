"""Suite `paper-core`: its matrix, the Ant UID progression, cells shared."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.bench.cli import COMMITTED_ROOTS
from pcail.bench.datasets import dataset_path
from pcail.bench.store import comparable
from pcail.bench.suites import ABLATION, ANT_UID, PAPER, PAPER_CORE, SUITES, get_suite
from pcail.config import ALGORITHMS
from pcail.data.dataset import Dataset


def test_matrix_is_every_method_on_seven_tasks_at_20_percent_and_5_seeds():
    runs = PAPER_CORE.runs()
    tasks = {t.dataset.key: t for t in PAPER_CORE.tasks}
    assert list(tasks) == [
        "pendulum-pngail",
        "hopper-2iwil",
        "walker2d-2iwil",
        "halfcheetah-2iwil",
        "swimmer-2iwil",
        "ant-uid",
        "usv-operators",
    ]
    # at least 300 iterations where PCAIL's schedule matters (issue 15)
    assert tasks["pendulum-pngail"].total_timesteps == 614_400
    assert {t.total_timesteps for k, t in tasks.items() if k != "pendulum-pngail"} == {
        1_000_000
    }
    assert {r.seed for r in runs} == {0, 1, 2, 3, 4}
    assert {r.label_fraction for r in runs} <= {0.2, None}
    # AIRL needs next states: not on the four 2IWIL pair files
    assert len(runs) == 5 * (7 * len(ALGORITHMS) - 4)
    assert tasks["hopper-2iwil"].iterations == 489


def test_paper_shares_the_20_percent_cells_and_the_store():
    core = {r.run_id: r for r in PAPER_CORE.runs()}
    paper = {r.run_id: r for r in PAPER.runs()}
    assert set(core) < set(paper)
    spec = core["hopper-2iwil/pcail/lf200/s3"]
    a = PAPER_CORE.config(spec, "x.npy").to_dict()
    b = PAPER.config(paper["hopper-2iwil/pcail/lf200/s3"], "x.npy").to_dict()
    assert a["tags"] != b["tags"] and comparable(a) == comparable(b)
    assert COMMITTED_ROOTS["paper"] == COMMITTED_ROOTS["paper-core"]


def test_episode_ends_stale_only_the_cells_of_methods_that_see_them():
    core = {r.run_id: r for r in PAPER_CORE.runs()}
    for run_id, stale in (
        ("usv-operators/bc/nolabels/s0", False),  # BC never sees terminations
        ("usv-operators/bc-conf/lf200/s0", False),
        ("usv-operators/gail/nolabels/s0", True),
        ("pendulum-pngail/gail/nolabels/s0", False),  # Pendulum never terminates
    ):
        today = PAPER_CORE.config(core[run_id], "d").to_dict()
        before = {k: v for k, v in today.items() if k != "episode_ends"}
        assert (comparable(before) != comparable(today)) is stale, run_id


def test_ant_progression_from_the_uid_files(tmp_path, peer_demos, monkeypatch):
    monkeypatch.setenv("PCAIL_PEER_DEMOS", str(peer_demos))
    path = dataset_path(ANT_UID, tmp_path)
    data = Dataset.load(path)
    assert data.env_id == "Ant-v5" and data.obs.shape[1] == 27
    returns = data.provenance["file_mean_returns"]
    assert returns == sorted(returns) and returns[0] < 0 < 1700 < returns[-1]
    assert sorted(set(np.round(data.confidence, 2))) == pytest.approx(
        [0.0, 0.6, 0.87, 1.0]
    )
    assert dataset_path(ANT_UID, tmp_path) == path  # cached


def test_a_subset_keeps_the_configs_and_refuses_unknown_values():
    part = PAPER_CORE.subset(["gail"], ["swimmer-2iwil", "usv-operators"], [3])
    assert [r.run_id for r in part.runs()] == [
        "swimmer-2iwil/gail/nolabels/s3",
        "usv-operators/gail/nolabels/s3",
    ]
    whole = {r.run_id: r for r in PAPER_CORE.runs()}
    for spec in part.runs():  # same config as in the whole suite: shared cells
        assert part.config(spec, "d") == PAPER_CORE.config(whole[spec.run_id], "d")
    assert len(PAPER_CORE.subset().runs()) == len(PAPER_CORE.runs())
    with pytest.raises(ValueError, match="--methods: paper-core has no dagger"):
        PAPER_CORE.subset(["dagger"])
    with pytest.raises(ValueError, match="--seeds: paper-core has no 9"):
        PAPER_CORE.subset(seeds=[9])


def test_every_paper_core_budget_gives_300_iterations_for_the_schedule():
    for spec in {r.task.dataset.key: r for r in PAPER_CORE.runs()}.values():
        config = PAPER_CORE.config(spec, "d")
        assert config.n_iterations >= 300, spec.run_id


def test_ablation_is_issue_15s_matrix_and_shares_paper_core_cells():
    runs = ABLATION.runs()
    assert {r.method for r in runs} == {
        "pcail",
        "pcail+demo-range",
        "pcail+likelihood",
        "pcail-d",
        "pcail-s",
        "gail",
        "2iwil",
        "bc-conf",
    }
    assert len({r.seed for r in runs}) == 5
    core = {r.run_id: r for r in PAPER_CORE.runs()}
    shared = [r for r in runs if r.run_id in core]
    own = [r for r in runs if r.run_id not in core]
    assert {r.task.dataset.key for r in own if "+" not in r.method} == {
        "pendulum-bundled"
    }  # and the project's variants of PCAIL, on every dataset
    for spec in shared:
        mine = comparable(ABLATION.config(spec, "d").to_dict())
        assert mine == comparable(PAPER_CORE.config(core[spec.run_id], "d").to_dict())
    assert COMMITTED_ROOTS["ablation"] == COMMITTED_ROOTS["paper-core"]


def test_cpu_report_says_paper_core_supersedes_it_on_the_shared_data(tmp_path):
    from pcail.bench.report import write_report

    cpu = write_report(get_suite("cpu"), tmp_path / "cpu").read_text()
    assert (
        "**Superseded** on hopper-2iwil, pendulum-pngail by suite `paper-core`: "
        "the same data at the paper's budgets with 5 seeds "
        "(`docs/results/paper-core/report.md`)"
    ) in cpu
    core = write_report(get_suite("paper-core"), tmp_path / "core").read_text()
    assert "Superseded" not in core
    assert all(
        not s.superseded_by or s.superseded_by in SUITES for s in SUITES.values()
    )


def test_usv_table_reads_the_demonstrators_from_a_fresh_store(tmp_path):
    from pcail.bench.report import write_report

    text = write_report(get_suite("paper-core"), tmp_path).read_text()
    row = next(x for x in text.splitlines() if x.startswith("| demonstrators"))
    cells = [float(c) for c in row.strip("|").split("|")[1:]]
    success, efficiency, safety, collision, timeout, length = cells
    # the simulated operators sit near the paper's human ones (62 %, 1.48, 82 %)
    assert 0.4 < success < 0.8 and 1.2 < efficiency < 1.8 and 0.6 < safety < 1.0
    assert success + collision + timeout == pytest.approx(1.0, abs=0.011)
    assert 50 < length <= 400  # steps; 400 is the task's limit


def test_label_draw_stales_only_the_cells_that_read_labels():
    by_method = {spec.method: spec for spec in ABLATION.runs() if spec.seed == 0}
    for method, stale in (("pcail", True), ("2iwil", True), ("gail", False)):
        config = ABLATION.config(by_method[method], "d").to_dict()
        stored = dict(config)
        del stored["stratified_labels"]  # written before the field existed
        assert (comparable(stored) != comparable(config)) is stale, method
    gail = ABLATION.config(by_method["gail"], "d").to_dict()
    assert comparable({**gail, "label_fraction": 0.05}) == comparable(gail)


def test_a_promise_default_stales_only_the_cells_that_read_the_promise():
    by_method = {spec.method: spec for spec in ABLATION.runs() if spec.seed == 0}
    for method in ABLATION.methods:
        config = ABLATION.config(by_method[method], "d").to_dict()
        old = {**config, "params": {**config["params"], "promise_horizon": 3}}
        stale = method.startswith("pcail") and method != "pcail-d"
        assert (comparable(old) != comparable(config)) is stale, method
    pcail_d = ABLATION.config(by_method["pcail-d"], "d").to_dict()
    changed = {**pcail_d, "params": {**pcail_d["params"], "lambda_cons": 9.0}}
    assert comparable(changed) != comparable(pcail_d)  # a field pcail-d reads
