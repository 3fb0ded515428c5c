"""The report's numbers from a fixed set of hand-made results."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pcail.bench import tables
from pcail.bench.diagnostics import policy_cell
from pcail.bench.records import RunRecord
from pcail.bench.references import Reference
from pcail.bench.stats import aggregate_iqm, cell_stats, iqm, iqm_ci

SCORES = {
    ("hop", "pcail"): [10.0, 20.0, 30.0, 100.0],
    ("hop", "pcail-d"): [5.0, 6.0, 7.0, 8.0],
    ("hop", "pcail-s"): [40.0, 40.0, 40.0, 40.0],
    ("hop", "gail"): [1.0, 2.0, 3.0, 4.0],
    ("hop", "bc-conf"): [20.0, 21.0, 22.0, 23.0],
    ("pen", "pcail"): [-100.0, -110.0],
    ("pen", "gail"): [-300.0, -200.0],
    ("pen", "bc-conf"): [-120.0, -130.0],
}
LABEL_FREE = {"gail"}


def record(dataset: str, method: str, seed: int, score: float, lf=0.2, **kw):
    return RunRecord(
        run_id=f"{dataset}/{method}/{lf}/s{seed}",
        dataset=dataset,
        env_id="Hopper-v5",
        method=method,
        label_fraction=None if method in LABEL_FREE else lf,
        seed=seed,
        score=score,
        iterations=10,
        timesteps=1000,
        wall_s=1.0,
        **kw,
    )


@pytest.fixture(scope="module")
def records() -> list[RunRecord]:
    out = [
        record(d, m, s, x) for (d, m), xs in SCORES.items() for s, x in enumerate(xs)
    ]
    # a sweep on "pen": pcail and bc-conf at 1 %
    out += [record("pen", "pcail", s, x, lf=0.01) for s, x in enumerate([-150, -160])]
    out += [record("pen", "bc-conf", s, x, lf=0.01) for s, x in enumerate([-140, -90])]
    return out


@pytest.fixture(scope="module")
def table(records) -> tables.Table:
    return tables.score_table(
        records,
        {"hop": 0.2, "pen": 0.2},
        ["pcail", "pcail-d", "pcail-s", "gail", "bc-conf"],
    )


def test_mean_std_and_iqm_by_hand(table):
    s = table[("hop", "pcail")]
    assert s.n == 4
    assert s.mean == pytest.approx(40.0)
    assert s.std == pytest.approx(math.sqrt((900 + 400 + 100 + 3600) / 3))
    assert s.iqm == pytest.approx(25.0)  # one cut from each end: mean(20, 30)
    assert table[("pen", "gail")].std == pytest.approx(math.sqrt(5000))
    assert table[("pen", "pcail")].iqm == pytest.approx(-105.0)  # n < 4: nothing cut


def test_iqm_interval_is_deterministic_and_brackets_the_iqm():
    values = [10.0, 20.0, 30.0, 100.0]
    low, high = iqm_ci(values)
    assert (low, high) == iqm_ci(values)
    assert 10.0 <= low <= iqm(values) <= high <= 100.0
    assert iqm_ci([5.0]) is None
    assert cell_stats([5.0]).ci is None
    # rliable resamples from numpy's global generator: the interval must not
    # depend on what ran before (seen: two report runs, two intervals)
    scores = [-507.0, -667.0, -412.0, -393.0, -465.0]
    first = iqm_ci(scores)
    np.random.seed(12345)
    marker = np.random.random()
    np.random.seed(12345)
    assert iqm_ci(scores) == first == iqm_ci(scores)
    assert np.random.random() == marker  # the caller's generator is left alone
    constant = cell_stats([40.0] * 4)
    assert (constant.ci, constant.std) == ((40.0, 40.0), 0.0)


def test_label_free_methods_fill_every_fraction(records):
    at_one = tables.select(records, "pen", "gail", 0.01)
    assert [r.score for r in at_one] == [-300.0, -200.0]
    assert len(tables.select(records, "pen", "pcail", 0.01)) == 2
    sweep = tables.robustness_table(records, "pen", ["pcail", "gail"])
    assert set(sweep["pcail"]) == {0.01, 0.2}
    assert set(sweep["gail"]) == {None}
    assert sweep["pcail"][0.01].mean == pytest.approx(-155.0)


def test_claims(records, table):
    rows = tables.best_method_claim(
        table, ["hop", "pen", "nowhere"], "pcail", ["gail", "bc-conf"], "best"
    )
    assert [r.verdict for r in rows] == [
        "reproduced",
        "reproduced",
        "not yet measured",
    ]
    assert rows[2].evidence == "pcail: no runs yet"
    ablation = tables.best_method_claim(
        table, ["hop"], "pcail", ["pcail-d", "pcail-s"], "ablation"
    )
    assert ablation[0].verdict == "not reproduced"  # equal means do not beat
    assert "pcail-s 40.0" in ablation[0].evidence
    assert tables.overall(rows) == "reproduced"
    sweep = tables.robustness_claim(
        records, ["pen", "hop"], ["pcail", "gail", "bc-conf"]
    )
    assert [r.verdict for r in sweep] == ["not reproduced", "not yet measured"]
    assert "1 % labeled" in sweep[0].evidence and "bc-conf -115.0" in sweep[0].evidence
    assert tables.overall(sweep) == "not reproduced"
    (none,) = tables.robustness_claim(records, [], ["pcail"])
    assert none.verdict == "not yet measured"
    assert tables.overall(rows[2:]) == "not yet measured"


def test_a_lead_over_some_rivals_is_not_yet_a_verdict(table):
    rows = tables.best_method_claim(table, ["pen"], "pcail", ["gail", "pcail-s"], "c")
    assert rows[0].verdict == "not yet measured"
    assert "not yet measured: pcail-s" in rows[0].evidence
    rows = tables.best_method_claim(table, ["hop"], "gail", ["pcail", "nope"], "c")
    assert rows[0].verdict == "not reproduced"  # already behind pcail


def test_each_verdict_says_how_sure_it_is():
    high = cell_stats([100.0, 101.0, 102.0, 103.0, 104.0])
    low = cell_stats([0.0, 1.0, 2.0, 3.0, 4.0])
    near = cell_stats([-50.0, 90.0, 101.0, 110.0, 250.0])
    table = {("d", "a"): high, ("d", "b"): low, ("e", "a"): high, ("e", "b"): near}
    firm, loose = tables.best_method_claim(table, ["d", "e"], "a", ["b"], "c")
    assert firm.verdict == "reproduced" and firm.evidence.endswith(
        "firm: the IQM intervals are apart"
    )
    assert loose.evidence.endswith("not resolved: the IQM intervals overlap")
    one = {("d", "a"): cell_stats([1.0]), ("d", "b"): low}
    (row,) = tables.best_method_claim(one, ["d"], "a", ["b"], "c")
    assert row.evidence.endswith("too few seeds for an interval")


def test_equal_means_do_not_count_as_beating():
    table = {("d", "a"): cell_stats([1.0]), ("d", "b"): cell_stats([1.0])}
    (row,) = tables.best_method_claim(table, ["d"], "a", ["b"], "c")
    assert row.verdict == "not reproduced"


def test_versus_bc_conf(table):
    versus = tables.versus_bc_conf(
        table, ["hop", "pen"], ["pcail", "pcail-s", "gail", "bc-conf"]
    )
    assert "bc-conf" not in versus
    assert versus["pcail"].measured == ("hop", "pen")
    assert versus["pcail"].higher == ("hop", "pen")
    assert versus["pcail-s"].higher == versus["pcail-s"].clearly == ("hop",)
    # hop: its IQM interval overlaps; pen: apart, but two seeds are never firm
    assert versus["pcail"].clearly == ()
    assert versus["gail"].higher == ()


def test_one_seed_is_never_clearly_above_bc_conf():
    table = {
        ("d", "pcail"): cell_stats([10.0]),
        ("d", "bc-conf"): cell_stats([1.0, 2.0]),
        ("e", "pcail"): cell_stats([10.0, 11.0]),
        ("e", "bc-conf"): cell_stats([1.0]),
    }
    versus = tables.versus_bc_conf(table, ["d", "e"], ["pcail", "bc-conf"])
    assert versus["pcail"].higher == ("d", "e")
    assert versus["pcail"].clearly == ()


def test_two_seeds_are_never_firm():
    """Two seeds' interval is just their span: intervals apart prove nothing."""
    two_high, two_low = cell_stats([100.0, 101.0]), cell_stats([0.0, 1.0])
    assert two_high.ci is not None and two_high.ci[0] > two_low.ci[1]
    assert not two_high.clearly_above(two_low)
    table = {("d", "a"): two_high, ("d", "b"): two_low}
    (row,) = tables.best_method_claim(table, ["d"], "a", ["b"], "c")
    assert row.verdict == "reproduced"
    assert row.evidence.endswith(
        "too few seeds to tell: a two-seed interval is the two scores' span"
    )
    three = cell_stats([100.0, 101.0, 102.0])
    assert not three.clearly_above(two_low)
    assert three.clearly_above(cell_stats([0.0, 1.0, 2.0]))


def test_paper_numbers_only_at_the_paper_budget(table):
    paper = {("hop", "pcail"): 44.0, ("pen", "pcail-d"): 1.0}
    short = tables.paper_claim(table, {"hop": 1000}, paper, budget=10**6)
    assert [r.verdict for r in short] == ["not yet measured", "not yet measured"]
    full = tables.paper_claim(table, {"hop": 10**6}, paper, budget=10**6)
    assert full[0].verdict == "reproduced"  # 40 >= 0.9 * 44
    assert full[0].evidence == "ours 40.0, 91 % of it; the bar is 90 %"
    low = tables.paper_claim(table, {"hop": 10**6}, {("hop", "pcail"): 50.0}, 10**6)
    assert low[0].verdict == "not reproduced"


def test_usv_metrics_skip_undefined_seeds_and_lower_path_is_better():
    metrics = [
        {"success_rate": 0.8, "path_efficiency": 1.2, "safety_rate": 0.9},
        {"success_rate": 0.6, "path_efficiency": math.nan, "safety_rate": 1.0},
    ]
    rivals = [{"success_rate": 0.5, "path_efficiency": 1.1, "safety_rate": 0.7}]
    records = [
        record("usv", "pcail", s, 0.0, task_metrics=m) for s, m in enumerate(metrics)
    ] + [record("usv", "gail", 0, 0.0, task_metrics=rivals[0])]
    names = ("success_rate", "path_efficiency", "safety_rate")
    table = tables.metric_table(records, "usv", 0.2, ["pcail", "gail"], names)
    assert table["pcail"]["success_rate"].mean == pytest.approx(0.7)
    assert table["pcail"]["path_efficiency"].n == 1
    demo = {"success_rate": 0.62, "path_efficiency": 1.48, "safety_rate": 0.82}
    rows = tables.metric_claim(table, "usv", demo)
    assert [r.verdict for r in rows] == ["reproduced", "not reproduced", "reproduced"]
    # a rival without runs leaves a win open, never a loss
    rows = tables.metric_claim(table, "usv", demo, rivals=["gail", "bc"])
    assert [r.verdict for r in rows] == [
        "not yet measured",
        "not reproduced",
        "not yet measured",
    ]
    assert rows[0].evidence.endswith("not yet measured: bc")


def test_peak_is_the_best_evaluation_of_each_run():
    curves = [((0.0, 5.0), (0.0, 9.0), (0.0, 1.0)), ((0.0, 3.0), (0.0, 7.0))]
    records = [
        record("hop", "bc-conf", s, c[-1][1], curve=c) for s, c in enumerate(curves)
    ]
    peaks = tables.peak_table(records, {"hop": 0.2}, ["bc-conf"])
    assert peaks[("hop", "bc-conf")].mean == pytest.approx(8.0)


def test_the_health_bar_depends_on_how_a_method_weights_its_demonstrations():
    # weighting every demonstration alike: the 0.95 bar
    assert policy_cell("gail", [0.97, 0.96, 0.99], []) == "0.970 (over)"
    assert policy_cell("2iwil", [0.9], [0.99]) == "0.900"
    # confidence-weighted: read against its own sub-optimal class
    assert policy_cell("pngail", [0.98], [0.99]) == "0.980"
    assert policy_cell("pcail-d", [0.98], [0.90]) == (
        "0.980 (above its sub-optimal class)"
    )
    assert policy_cell("wgail", [0.99], []) == "0.990"  # no labels, no class


def test_a_claim_is_not_testable_where_no_method_compared_learns():
    ref = {"d": Reference(random=0.0, best=100.0, best_source="hand")}
    low, high = cell_stats([4.0, 5.0, 6.0]), cell_stats([8.0, 9.0, 10.0])
    # the bar is 10 (a tenth of the way): IQMs 5 and 9 are under it
    (row,) = tables.best_method_claim(
        {("d", "a"): high, ("d", "b"): low}, ["d"], "a", ["b"], "c", ref
    )
    assert row.verdict == "not testable here"
    assert row.evidence.startswith(
        "no method compared learns the task: the best IQM, 9.0, is under 10.0"
    )
    # without references the same cells give a verdict
    (plain,) = tables.best_method_claim(
        {("d", "a"): high, ("d", "b"): low}, ["d"], "a", ["b"], "c"
    )
    assert plain.verdict == "reproduced"
    # a rival at the bar learns: the candidate's loss to it counts
    at_bar = cell_stats([9.0, 10.0, 11.0])
    (lost,) = tables.best_method_claim(
        {("d", "a"): high, ("d", "b"): at_bar}, ["d"], "a", ["b"], "c", ref
    )
    assert lost.verdict == "not reproduced"
    # nobody learns yet, but a rival has no runs: it might
    (waiting,) = tables.best_method_claim(
        {("d", "a"): high, ("d", "b"): low}, ["d"], "a", ["b", "e"], "c", ref
    )
    assert waiting.verdict == "not yet measured"
    rows = [row, lost]
    assert tables.overall(rows) == "not reproduced"
    assert tables.overall([row]) == "not testable here"
    assert tables.overall([row, waiting]) == "not yet measured"


def test_normalised_scores_keep_the_seeds_finished_on_every_task():
    refs = {
        "hop": Reference(0.0, 100.0, "hand"),
        "pen": Reference(-400.0, -100.0, "hand"),
    }
    records = [
        record("hop", "gail", 0, 50.0),
        record("hop", "gail", 1, 100.0),
        record("hop", "gail", 2, 0.0),
        record("pen", "gail", 0, -250.0),
        record("pen", "gail", 1, -100.0),
        record("hop", "pcail", 0, 10.0),
    ]
    norm = tables.normalised_scores(
        records, {"hop": 0.2, "pen": 0.2, "ant": 0.2}, ["gail", "pcail"], refs
    )
    assert norm.datasets == ("hop", "pen")  # ant has no reference and no run
    assert norm.scores["gail"].tolist() == [[0.5, 0.5], [1.0, 1.0]]  # seeds 0, 1
    assert norm.missing == {"pcail": ("pen",)}
    (point, low, high) = aggregate_iqm(norm.scores)["gail"]
    assert point == pytest.approx(0.75)  # four values, one cut at each end
    assert 0.5 <= low <= point <= high <= 1.0
    assert aggregate_iqm({"x": np.full((3, 2), 0.4)})["x"] == pytest.approx(
        (0.4, 0.4, 0.4)
    )
