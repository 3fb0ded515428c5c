"""The report's tables and verdicts: pure functions of :class:`RunRecord` lists.

A *cell* is (dataset, method, label fraction); its statistics come from
:func:`pcail.bench.stats.cell_stats` over the seeds that finished. A method
that reads no labels has one cell per dataset that stands for every label
fraction. A claim is judged per dataset by comparing cell means:

- *reproduced*: the claim holds on the means over seeds;
- *not reproduced*: it fails on them;
- *not yet measured*: a cell it needs has no finished run (a claim that
  already fails on the cells measured is *not reproduced*);
- *not testable here*: none of the methods it compares learns the task
  (:meth:`pcail.bench.references.Reference.learns`: an IQM at least a tenth
  of the way from the random policy to the best demonstrator), so which of
  them ends higher says nothing about the methods.

Means over 3 seeds decide; the IQM intervals beside them say how firm the
decision is. Nothing here reads files.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Literal

import numpy as np

from pcail.bench.records import RunRecord
from pcail.bench.references import LEARNS_AT, Reference
from pcail.bench.stats import FIRM_SEEDS, CellStats, cell_stats

Verdict = Literal[
    "reproduced", "not reproduced", "not yet measured", "not testable here"
]
Table = dict[tuple[str, str], CellStats]
"""(dataset, method) -> statistics of the cell at the dataset's main fraction."""

ABLATIONS = ("pcail", "pcail-d", "pcail-s")
"""PCAIL and its two ablations (Table I)."""
PAPER_BAR = 0.9
"""The share of the paper's figure at which our mean counts as reproducing it."""


@dataclasses.dataclass(frozen=True)
class ClaimRow:
    """One claim on one dataset, with its verdict and the numbers behind it."""

    claim: str
    dataset: str
    verdict: Verdict
    evidence: str


def select(
    records: Sequence[RunRecord],
    dataset: str,
    method: str,
    label_fraction: float | None,
) -> list[RunRecord]:
    """The runs of one cell; a label-free method's runs fit every fraction."""
    return [
        r
        for r in records
        if r.dataset == dataset
        and r.method == method
        and (r.label_fraction is None or r.label_fraction == label_fraction)
    ]


def score_table(
    records: Sequence[RunRecord],
    main_fraction: Mapping[str, float],
    methods: Sequence[str],
) -> Table:
    """Statistics of the final scores per (dataset, method) at the main fraction."""
    table: Table = {}
    for dataset, fraction in main_fraction.items():
        for method in methods:
            runs = select(records, dataset, method, fraction)
            if runs:
                table[(dataset, method)] = cell_stats([r.score for r in runs])
    return table


def peak_table(
    records: Sequence[RunRecord],
    main_fraction: Mapping[str, float],
    methods: Sequence[str],
) -> Table:
    """Statistics of each run's best evaluation (not its score) per cell.

    Shows what a method reached on the way, e.g. BC before it overfits; the
    score (last 5 evaluations) stays the measure the claims use.
    """
    table: Table = {}
    for dataset, fraction in main_fraction.items():
        for method in methods:
            runs = [r for r in select(records, dataset, method, fraction) if r.curve]
            if runs:
                table[(dataset, method)] = cell_stats(
                    [max(ret for _, ret in r.curve) for r in runs]
                )
    return table


def robustness_table(
    records: Sequence[RunRecord], dataset: str, methods: Sequence[str]
) -> dict[str, dict[float | None, CellStats]]:
    """Per method, statistics by label fraction (``None``: a label-free method)."""
    out: dict[str, dict[float | None, CellStats]] = {}
    for method in methods:
        runs = [r for r in records if r.dataset == dataset and r.method == method]
        fractions = sorted(
            {r.label_fraction for r in runs}, key=lambda f: -1.0 if f is None else f
        )
        if fractions:
            out[method] = {
                f: cell_stats([r.score for r in runs if r.label_fraction == f])
                for f in fractions
            }
    return out


def metric_table(
    records: Sequence[RunRecord],
    dataset: str,
    fraction: float,
    methods: Sequence[str],
    metrics: Sequence[str],
) -> dict[str, dict[str, CellStats]]:
    """Per method and task metric, statistics over the seeds where it is defined."""
    out: dict[str, dict[str, CellStats]] = {}
    for method in methods:
        runs = select(records, dataset, method, fraction)
        row = {}
        for name in metrics:
            values = [
                r.task_metrics[name]
                for r in runs
                if not math.isnan(r.task_metrics.get(name, math.nan))
            ]
            if values:
                row[name] = cell_stats(values)
        if row:
            out[method] = row
    return out


def _fmt(x: float) -> str:
    return f"{x:.1f}"


def firmness(a: CellStats, b: CellStats) -> str:
    """How sure a comparison of two cells is, from their IQM intervals."""
    if a.ci is None or b.ci is None:
        return "too few seeds for an interval"
    if min(a.n, b.n) < FIRM_SEEDS:
        return "too few seeds to tell: a two-seed interval is the two scores' span"
    if a.clearly_above(b) or b.clearly_above(a):
        return "firm: the IQM intervals are apart"
    return "not resolved: the IQM intervals overlap"


def best_method_claim(
    table: Table,
    datasets: Sequence[str],
    candidate: str,
    rivals: Sequence[str],
    claim: str,
    references: Mapping[str, Reference] | None = None,
) -> list[ClaimRow]:
    """``candidate``'s mean is above every rival's, per dataset.

    Where ``references`` holds the dataset and no measured method learns it,
    the verdict is *not testable here* (*not yet measured* while a rival
    that might learn it has no runs).
    """
    rows = []
    for dataset in datasets:
        mine = table.get((dataset, candidate))
        theirs = {m: table[(dataset, m)] for m in rivals if (dataset, m) in table}
        missing = [m for m in rivals if m not in theirs]
        if mine is None or not theirs:
            why = (
                f"{candidate}: no runs yet" if mine is None else "no rival has runs yet"
            )
            rows.append(ClaimRow(claim, dataset, "not yet measured", why))
            continue
        best = max(theirs, key=lambda m: theirs[m].mean)
        holds = mine.mean > theirs[best].mean
        evidence = (
            f"{candidate} {_fmt(mine.mean)} vs best other {best} "
            f"{_fmt(theirs[best].mean)}; {firmness(mine, theirs[best])}"
        )
        verdict: Verdict = "reproduced" if holds else "not reproduced"
        reference = (references or {}).get(dataset)
        if reference is not None and not any(
            reference.learns(s.iqm) for s in (mine, *theirs.values())
        ):
            evidence = f"{no_learner(reference, mine, theirs[best])}; {evidence}"
            verdict = "not testable here"
        if missing:
            evidence += f"; not yet measured: {', '.join(missing)}"
            verdict = "not yet measured" if verdict != "not reproduced" else verdict
        rows.append(ClaimRow(claim, dataset, verdict, evidence))
    return rows


def no_learner(reference: Reference, *cells: CellStats) -> str:
    """Why a comparison says nothing: the best IQM among ``cells`` against the
    bar of :meth:`Reference.learns`."""
    top = max(c.iqm for c in cells)
    bar = reference.random + LEARNS_AT * (reference.best - reference.random)
    return (
        f"no method compared learns the task: the best IQM, {_fmt(top)}, is "
        f"under {_fmt(bar)} (random policy {_fmt(reference.random)}, best "
        f"demonstrator {_fmt(reference.best)})"
    )


def robustness_claim(
    records: Sequence[RunRecord],
    datasets: Sequence[str],
    methods: Sequence[str],
    candidate: str = "pcail",
    references: Mapping[str, Reference] | None = None,
) -> list[ClaimRow]:
    """At the smallest label fraction of a sweep, ``candidate`` is above the rest
    (judged as :func:`best_method_claim` judges)."""
    claim = "PCAIL holds up with few labels (Fig. 6/8)"
    if not datasets:
        return [ClaimRow(claim, "-", "not yet measured", "no label-fraction sweep")]
    rows = []
    for dataset in datasets:
        fractions = sorted(
            {
                r.label_fraction
                for r in records
                if r.dataset == dataset and r.label_fraction is not None
            }
        )
        if len(fractions) < 2:
            rows.append(
                ClaimRow(
                    claim,
                    dataset,
                    "not yet measured",
                    "fewer than two label fractions finished",
                )
            )
            continue
        smallest = fractions[0]
        table = score_table(records, {dataset: smallest}, methods)
        (row,) = best_method_claim(
            table,
            [dataset],
            candidate,
            [m for m in methods if m != candidate],
            claim,
            references,
        )
        rows.append(
            dataclasses.replace(
                row, evidence=f"at {100 * smallest:g} % labeled: {row.evidence}"
            )
        )
    return rows


def paper_claim(
    table: Table,
    timesteps: Mapping[str, int],
    paper: Mapping[tuple[str, str], float],
    budget: int,
) -> list[ClaimRow]:
    """Our cell against the paper's number; judged only at the paper's budget.

    Reproduced when our mean reaches ``PAPER_BAR`` of the paper's figure.
    """
    rows = []
    for (dataset, method), theirs in paper.items():
        claim = f"{method} reaches the paper's {theirs:g}"
        mine = table.get((dataset, method))
        if mine is None:
            rows.append(ClaimRow(claim, dataset, "not yet measured", "no runs yet"))
        elif timesteps.get(dataset, 0) < budget:
            rows.append(
                ClaimRow(
                    claim,
                    dataset,
                    "not yet measured",
                    f"ours {_fmt(mine.mean)} after {timesteps[dataset]} timesteps; "
                    f"the paper's figure is after {budget}",
                )
            )
        else:
            verdict: Verdict = (
                "reproduced" if mine.mean >= PAPER_BAR * theirs else "not reproduced"
            )
            share = 100 * mine.mean / theirs
            evidence = (
                f"ours {_fmt(mine.mean)}, {share:.0f} % of it; "
                f"the bar is {100 * PAPER_BAR:.0f} %"
            )
            rows.append(ClaimRow(claim, dataset, verdict, evidence))
    return rows


def metric_claim(
    table: Mapping[str, Mapping[str, CellStats]],
    dataset: str,
    reference: Mapping[str, float],
    candidate: str = "pcail",
    rivals: Sequence[str] = (),
) -> list[ClaimRow]:
    """USV (Fig. 7): ``candidate`` has the best success, path efficiency and
    safety among the methods, and is at least as good as the demonstrators.

    Path efficiency is better when lower (path length over straight line).
    While one of ``rivals`` has no runs the claim is *not yet measured*
    unless the measured ones already refute it (as in
    :func:`best_method_claim`).
    """
    rows = []
    for name in ("success_rate", "path_efficiency", "safety_rate"):
        claim = f"PCAIL has the best USV {name.replace('_', ' ')} (Fig. 7)"
        mine = table.get(candidate, {}).get(name)
        others = {
            m: row[name] for m, row in table.items() if m != candidate and name in row
        }
        if mine is None or not others:
            rows.append(ClaimRow(claim, dataset, "not yet measured", "no runs yet"))
            continue
        sign = -1.0 if name == "path_efficiency" else 1.0
        best = max(others, key=lambda m: sign * others[m].mean)
        demo = reference.get(name, math.nan)
        holds = sign * mine.mean > sign * others[best].mean and not (
            sign * mine.mean < sign * demo
        )
        verdict: Verdict = "reproduced" if holds else "not reproduced"
        evidence = (
            f"{candidate} {mine.mean:.2f} vs best other {best} "
            f"{others[best].mean:.2f}, demonstrators {demo:.2f}"
        )
        missing = [m for m in rivals if m not in others]
        if missing:
            evidence += f"; not yet measured: {', '.join(missing)}"
            verdict = "not yet measured" if holds else verdict
        rows.append(ClaimRow(claim, dataset, verdict, evidence))
    return rows


@dataclasses.dataclass(frozen=True)
class Versus:
    """One method against ``bc-conf`` over the datasets where both have runs.

    Attributes:
        measured: datasets with both cells.
        higher: datasets where the method's mean is above bc-conf's.
        clearly: datasets where its IQM interval lies wholly above bc-conf's
            (:meth:`CellStats.clearly_above`).
    """

    measured: tuple[str, ...]
    higher: tuple[str, ...]
    clearly: tuple[str, ...]


def versus_bc_conf(
    table: Table, datasets: Sequence[str], methods: Sequence[str]
) -> dict[str, Versus]:
    """Every method (but bc-conf) against bc-conf, per dataset."""
    out = {}
    for method in methods:
        if method == "bc-conf":
            continue
        pairs = [
            (d, table[(d, method)], table[(d, "bc-conf")])
            for d in datasets
            if (d, method) in table and (d, "bc-conf") in table
        ]
        out[method] = Versus(
            measured=tuple(d for d, _, _ in pairs),
            higher=tuple(d for d, a, b in pairs if a.mean > b.mean),
            clearly=tuple(d for d, a, b in pairs if a.clearly_above(b)),
        )
    return out


def overall(rows: Sequence[ClaimRow]) -> Verdict:
    """A claim over datasets: not reproduced if it fails on one dataset where it
    was tested, reproduced if it holds on all of them; where it was tested on
    none, not yet measured while a dataset waits for runs, else not testable
    here."""
    tested = [r for r in rows if r.verdict in ("reproduced", "not reproduced")]
    if any(r.verdict == "not reproduced" for r in tested):
        return "not reproduced"
    if tested:
        return "reproduced"
    if any(r.verdict == "not yet measured" for r in rows) or not rows:
        return "not yet measured"
    return "not testable here"


@dataclasses.dataclass(frozen=True)
class Normalised:
    """Normalised scores across tasks, one matrix per method (rliable's layout).

    Attributes:
        datasets: the tasks aggregated: those with a reference and a run.
        scores: method -> array (seeds, datasets) of normalised scores over the
            seeds the method finished on every one of ``datasets``.
        missing: method -> the datasets where it has no runs (left out; empty
            when it has runs everywhere but no seed finished on every task).
    """

    datasets: tuple[str, ...]
    scores: dict[str, np.ndarray]
    missing: dict[str, tuple[str, ...]]


def normalised_scores(
    records: Sequence[RunRecord],
    main_fraction: Mapping[str, float],
    methods: Sequence[str],
    references: Mapping[str, Reference],
) -> Normalised:
    """Each run's score on its task's scale (:meth:`Reference.normalise`), for
    the methods with runs on every task that has any; the seeds kept are those
    finished on every task, so each column has as many runs."""
    datasets = tuple(
        d
        for d in main_fraction
        if d in references and any(r.dataset == d for r in records)
    )
    scores: dict[str, np.ndarray] = {}
    missing: dict[str, tuple[str, ...]] = {}
    for method in methods if datasets else ():
        cells = {
            d: {r.seed: r.score for r in select(records, d, method, main_fraction[d])}
            for d in datasets
        }
        absent = tuple(d for d in datasets if not cells[d])
        seeds = sorted(set.intersection(*(set(c) for c in cells.values())))
        if absent or not seeds:
            missing[method] = absent
            continue
        scores[method] = np.array(
            [[references[d].normalise(cells[d][s]) for d in datasets] for s in seeds]
        )
    return Normalised(datasets, scores, missing)
