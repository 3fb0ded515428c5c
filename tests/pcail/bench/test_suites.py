"""Suite declarations: the project's variants of PCAIL run as methods of their
own, the episode-ends suite's variants, and the few-label suite's matrix
(Fig. 6 and 8)."""

from __future__ import annotations

from collections import Counter

from pcail.bench.store import comparable
from pcail.bench.suites import ABLATION, EPISODE_ENDS, FEW_LABELS, uses_labels


def test_a_variant_runs_its_algorithm_with_its_overrides_under_its_own_name():
    spec = next(r for r in ABLATION.runs() if r.method == "pcail+demo-range")
    config = ABLATION.config(spec, "data.npz")
    assert config.algo == "pcail" and config.params.progress_scale == "demo_range"
    assert spec.run_id.split("/")[1] == "pcail+demo-range"
    literal = next(r for r in ABLATION.runs() if r.method == "pcail")
    assert ABLATION.config(literal, "data.npz").params.progress_scale == "raw"
    likelihood = next(r for r in ABLATION.runs() if r.method == "pcail+likelihood")
    params = ABLATION.config(likelihood, "data.npz").params
    assert params.promise_target == "likelihood_gain"
    assert uses_labels("pcail+likelihood")


def test_few_labels_sweeps_pcail_and_runs_the_references_at_one_percent():
    runs = FEW_LABELS.runs()
    tasks = {r.task.dataset.key for r in runs}
    assert len(tasks) == 6 and "usv-operators" not in tasks
    fractions = Counter((r.method, r.label_fraction) for r in runs)
    for lf in (0.15, 0.10, 0.05, 0.03, 0.01):
        assert fractions["pcail", lf] == 6 * 5
    assert fractions["pcail-d", 0.01] == fractions["2iwil", 0.01] == 6 * 5
    assert len(runs) == len({r.run_id for r in runs}) == 7 * 30


def test_the_by_end_variants_change_only_how_episode_ends_are_treated():
    runs = {(r.method, r.task.dataset.key, r.seed): r for r in EPISODE_ENDS.runs()}
    assert len(runs) == 4 * 2 * 5
    for algo in ("gail", "pcail"):
        plain = EPISODE_ENDS.config(runs[algo, "usv-operators", 0], "d.npz").to_dict()
        by_end = EPISODE_ENDS.config(
            runs[f"{algo}+by-end", "usv-operators", 0], "d.npz"
        )
        assert by_end.algo == algo and by_end.absorbing_by_end
        assert plain["episode_ends"] == "absorbing"
        changed = {
            k
            for k, v in comparable(by_end.to_dict()).items()
            if comparable(plain)[k] != v
        }
        assert changed == {"episode_ends"}  # so the store tells the cells apart
