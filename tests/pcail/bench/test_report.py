"""What a report says: which claims can be tested, what could not run, in words
a reader knows, with an aggregate figure across tasks."""

from __future__ import annotations

import json
import re

import pytest

from pcail.bench.references import REFERENCES
from pcail.bench.report import cannot_run_cells, write_report
from pcail.bench.store import SuiteStore
from pcail.bench.suites import PAPER_CORE, Suite, algorithm_of
from pcail.config import METHOD_VERSIONS

METHODS = ["pcail", "pcail-d", "pcail-s", "gail", "airl", "bc-conf"]


def store_cells(suite: Suite, root, scores: dict[tuple[str, str], float]) -> None:
    """Done cells of ``suite`` under ``root``, each seed's score ``x + seed``
    and a two-point learning curve."""
    store = SuiteStore(root, suite.name)
    for spec in suite.runs():
        base = scores[(spec.task.dataset.key, spec.method)]
        score = base + spec.seed
        folder = store.run_dir(spec.run_id)
        folder.mkdir(parents=True)
        config = suite.config(spec, "-")
        (folder / "config.json").write_text(json.dumps(config.to_dict()))
        (folder / "result.json").write_text(
            json.dumps(
                {
                    "score": score,
                    "iterations": 10,
                    "timesteps": 1000,
                    "wall_s": 1.0,
                    "method_version": METHOD_VERSIONS.get(algorithm_of(spec.method), 1),
                }
            )
        )
        rows = [
            {"step": i, "time/timesteps": 500.0 * i, "eval/return_mean": score}
            for i in (1, 2)
        ]
        (folder / "metrics.jsonl").write_text(
            "".join(json.dumps(r) + "\n" for r in rows)
        )
        store.record(spec.run_id, "done")


def swimmer_report(tmp_path, pcail_s: float) -> str:
    suite = PAPER_CORE.subset(METHODS, ["swimmer-2iwil"], [0, 1, 2])
    d = "swimmer-2iwil"
    scores = {
        (d, "pcail"): 0.3,
        (d, "pcail-d"): -4.3,
        (d, "pcail-s"): pcail_s,
        (d, "gail"): 3.0,
        (d, "bc-conf"): 276.0,
    }
    store_cells(suite, tmp_path / "store", scores)
    out = tmp_path / "out"
    return write_report(suite, tmp_path / "store", out_dir=out).read_text()


def verdict(text: str, claim: str, dataset: str) -> str:
    block = text[text.index(f"**{claim}") :]
    line = next(x for x in block.splitlines() if x.startswith(f"  - {dataset}: "))
    return line.removeprefix(f"  - {dataset}: ")


ABLATION_CLAIM = "Both parts of PCAIL matter"
BEATS_ALL = "PCAIL beats every baseline"


def test_a_comparison_among_methods_that_do_not_learn_is_not_testable(tmp_path):
    # Swimmer: random policy -1.6, expert 324.9, so learning starts at 31.0;
    # pcail 1.3 (IQM of 0.3, 1.3, 2.3) is above pcail-d and pcail-s, none learns
    text = swimmer_report(tmp_path, pcail_s=-2.2)
    table_i = verdict(text, ABLATION_CLAIM, "swimmer-2iwil")
    assert table_i.startswith("not testable here (no method compared learns")
    assert "the best IQM, 1.3, is under 31.0" in table_i
    assert (
        f"**{ABLATION_CLAIM}: PCAIL beats PCAIL\\D and PCAIL\\S (Table I)**: "
        "not testable here." in text
    )
    # bc-conf learns the task, so PCAIL's loss to it is a verdict
    assert verdict(text, BEATS_ALL, "swimmer-2iwil").startswith("not reproduced")
    assert (
        "learns it when its IQM over seeds lies above the random policy's "
        "return by at least 10 % of the way" in text
    )


def test_one_method_that_learns_makes_the_comparison_testable(tmp_path):
    # pcail-s at 40-42 is above the bar of 31.0: Table I fails on it
    text = swimmer_report(tmp_path, pcail_s=40.0)
    assert verdict(text, ABLATION_CLAIM, "swimmer-2iwil").startswith(
        "not reproduced (pcail 1.3 vs best other pcail-s 41.0"
    )


def test_methods_that_cannot_run_are_named_with_why(tmp_path):
    text = swimmer_report(tmp_path, pcail_s=-2.2)
    setup = text[text.index("## Set-up") : text.index("## Claims")]
    assert "every method" not in setup
    assert (
        "The suite has 15 runs: each method on each dataset it can run on, at "
        "each seed and labeled fraction (1 method-dataset pair cannot run, "
        "listed below). 15 of the 15 are measured"
    ) in setup
    assert (
        "- airl cannot run on swimmer-2iwil: it learns from each step's next "
        "observation, which these state-action pairs do not carry."
    ) in setup
    baselines = text[text.index("## Baselines") : text.index("## Ablation")]
    assert "| airl | cannot run |" in baselines
    assert "| - |" not in baselines
    absent = cannot_run_cells(PAPER_CORE)
    assert set(absent) == {
        (f"{task}-2iwil", "airl")
        for task in ("hopper", "walker2d", "halfcheetah", "swimmer")
    }
    assert len(set(absent.values())) == 1


def test_the_aggregate_pools_tasks_on_the_normalised_scale(tmp_path):
    text = swimmer_report(tmp_path, pcail_s=-2.2)
    across = text[text.index("## Across tasks") : text.index("## Learning curves")]
    assert "![Every method across tasks](figures/aggregate.png)" in across
    assert (tmp_path / "out" / "figures" / "aggregate.png").stat().st_size < 60_000
    ref = REFERENCES["swimmer-2iwil"]
    # bc-conf's seeds 276, 277, 278: one task, so its IQM is the middle one
    iqm = ref.normalise(277.0)
    row = next(x for x in across.splitlines() if x.startswith("| bc-conf |"))
    assert row.startswith(f"| bc-conf | 3 | {iqm:.2f} [")
    assert "- airl: cannot run on swimmer-2iwil." in across
    assert "| swimmer-2iwil | -1.6 | 324.9 | 31.0 |" in across


def test_report_text_has_no_internal_references(tmp_path):
    text = swimmer_report(tmp_path, pcail_s=-2.2)
    fresh = write_report(PAPER_CORE, tmp_path / "fresh").read_text()
    for body in (text, fresh):
        assert not re.search(r"\bissue \d", body)
        assert "`window`" not in body and "success_rate" not in body
        assert "Rbar" not in body
    assert (
        "| airl | no runs yet | cannot run | cannot run | cannot run | cannot run "
        "| no runs yet | no runs yet |"
    ) in fresh


@pytest.mark.parametrize("suite", [PAPER_CORE])
def test_every_suite_dataset_has_references(suite):
    assert {t.dataset.key for t in suite.tasks} <= set(REFERENCES)
