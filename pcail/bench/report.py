"""``report.md`` and its figures from a suite's stored runs (and speed results).

Sections: set-up (datasets, budgets, iterations, runs done, the methods that
cannot run on a dataset and why), claims in plain words (reproduced / not
reproduced / not yet measured / not testable here), every method across
tasks on a normalised scale (:mod:`pcail.bench.references`), learning curves,
the baseline table with the paper's numbers beside ours, the ablation table
(Table I's shape), which methods beat confidence-weighted BC, label-fraction
robustness, the USV task metrics against the demonstrators, training speed,
and the runs that failed or could not run. Numbers come from
:mod:`pcail.bench.tables`; this module only lays them out.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import json
from collections.abc import Mapping, Sequence
from pathlib import Path

from pcail.bench import figures, tables
from pcail.bench.datasets import DatasetUnavailable, dataset_path
from pcail.bench.diagnostics import diagnostics_section
from pcail.bench.paper import (
    IMITATION_REFERENCES,
    PAPER_BUDGET,
    PAPER_SCORES,
    PAPER_USV_OPERATORS,
    PAPER_USV_PCAIL,
)
from pcail.bench.records import TASK_METRICS, RunRecord, load_records
from pcail.bench.references import LEARNS_AT, REFERENCES
from pcail.bench.signals import signals_section
from pcail.bench.stats import FIRM_SEEDS, CellStats, aggregate_iqm
from pcail.bench.store import SuiteStore
from pcail.bench.suites import Suite, TaskSpec, applies, cannot_run, get_suite
from pcail.envs import USV_ENV_ID

NA = "not available here"
CANNOT_RUN = "cannot run"
NOT_YET = "no runs yet"
METRIC_NAMES = {
    "success_rate": "success rate",
    "path_efficiency": "path efficiency",
    "safety_rate": "safety rate",
    "collision_rate": "collision rate",
    "timeout_rate": "timeout rate",
    "length_mean": "episode length",
}
"""The USV table's column names for :data:`TASK_METRICS`."""


def _cell(s: CellStats | None, blank: str = NOT_YET) -> str:
    return blank if s is None else f"{s.mean:.1f} ± {s.std:.1f} (n={s.n})"


def _iqm(s: CellStats | None, blank: str = NOT_YET) -> str:
    if s is None:
        return blank
    if s.ci is None:
        return f"{s.iqm:.1f} (one seed: no interval)"
    return f"{s.iqm:.1f} [{s.ci[0]:.1f}, {s.ci[1]:.1f}]"


def cannot_run_cells(suite: Suite) -> dict[tuple[str, str], str]:
    """(dataset, method) -> why the method cannot run on that dataset."""
    return {
        (task.dataset.key, m): why
        for task in suite.tasks
        for m in suite.methods
        if (why := cannot_run(m, task)) is not None
    }


def _blank(absent: Mapping[tuple[str, str], str], dataset: str, method: str) -> str:
    """What an empty cell says: that the method cannot run there, or not yet."""
    return CANNOT_RUN if (dataset, method) in absent else NOT_YET


def _absent_lines(absent: Mapping[tuple[str, str], str]) -> list[str]:
    """One line per method and reason naming the datasets it cannot run on."""
    by_reason: dict[tuple[str, str], list[str]] = {}
    for (dataset, method), why in absent.items():
        by_reason.setdefault((method, why), []).append(dataset)
    return [
        f"- {method} cannot run on {', '.join(datasets)}: {why}."
        for (method, why), datasets in by_reason.items()
    ]


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(cells) + " |"


def _header(cells: Sequence[str]) -> list[str]:
    return [_row(cells), _row(["---"] * len(cells))]


def demonstrator_metrics(path: Path) -> dict[str, float]:
    """The USV metrics of the demonstrations themselves (their ``traj_meta``)
    and their mean episode length."""
    from pcail.data.loading import load_dataset
    from pcail.envs.usv import usv_metrics

    data = load_dataset(path)
    return {
        **usv_metrics(data.traj_meta),
        "length_mean": len(data) / data.n_trajectories,
    }


def _setup(suite: Suite, store: SuiteStore, records: Sequence[RunRecord]) -> list[str]:
    total = len(suite.runs())
    absent = cannot_run_cells(suite)
    stale = _stale(suite, store, records)
    lines = [
        f"Suite `{suite.name}`: {suite.description}.",
        "",
        f"Methods: {', '.join(suite.methods)}; seeds {list(suite.seeds)}. "
        f"The suite has {total} runs: each method on each dataset it can run "
        "on, at each seed and labeled fraction"
        + (
            f" ({len(absent)} method-dataset "
            f"{'pair' if len(absent) == 1 else 'pairs'} cannot run, listed below). "
            if absent
            else ". "
        )
        + f"{len(records)} of the {total} are measured under the current code and "
        "settings and make this report"
        + (
            f"; {stale} more hold a result from earlier settings, which is left "
            "out (they rerun with the command below)"
            if stale
            else ""
        )
        + (
            f"; {unrun} have not run yet."
            if (unrun := total - len(records) - stale)
            else "."
        ),
        "",
        *(
            ["Method-dataset pairs that cannot run:", "", *_absent_lines(absent), ""]
            if absent
            else []
        ),
        "A run's score is the mean return of its last 5 evaluations "
        f"({suite.eval_episodes} deterministic episodes every "
        f"{suite.eval_every} training iterations).",
        "",
        *_header(
            [
                "dataset",
                "task",
                "data",
                "timesteps",
                "iterations",
                "labeled",
                "runs measured",
            ]
        ),
    ]
    for task in suite.tasks:
        key = task.dataset.key
        done = sum(r.dataset == key for r in records)
        cells = sum(s.task.dataset.key == key for s in suite.runs())
        lines.append(
            _row(
                [
                    key,
                    task.dataset.env_id,
                    task.dataset.title,
                    str(task.total_timesteps),
                    str(task.iterations),
                    ", ".join(f"{100 * f:g} %" for f in task.label_fractions),
                    f"{done} of {cells}",
                ]
            )
        )
    lines += [
        "",
        "PCAIL's phase-aware scheduler moves its weight alpha (between the "
        "promise and the confidence of each demonstration) only after a window "
        f"of {suite.params.window} iterations; a task with fewer iterations "
        "measures PCAIL on the promise alone.",
        "",
        f"Reproduce: `pcail bench run --suite {suite.name}` then "
        f"`pcail bench report --suite {suite.name}`. The runs are stored in "
        f"`{store.root}` (one folder per run: its config, result and metrics).",
        *_superseded(suite),
    ]
    return lines


def _stale(suite: Suite, store: SuiteStore, records: Sequence[RunRecord]) -> int:
    """Runs of the suite whose folder holds a result the report does not count
    (made under other settings or an earlier version of the method)."""
    current = {r.run_id for r in records}
    return sum(
        s.run_id not in current and store.result(s.run_id) is not None
        for s in suite.runs()
    )


def _superseded(suite: Suite) -> list[str]:
    """The note that a larger suite measures this one's datasets at scale."""
    if not suite.superseded_by:
        return []
    other = get_suite(suite.superseded_by)
    keys = {t.dataset.key for t in other.tasks}
    shared = [t.dataset.key for t in suite.tasks if t.dataset.key in keys]
    if not shared:
        return []
    return [
        "",
        f"**Superseded** on {', '.join(shared)} by suite `{other.name}`: the same "
        f"data at the paper's budgets with {len(other.seeds)} seeds "
        f"(`docs/results/{other.name}/report.md`). Read this suite's figures "
        "there as a quick look at a smaller budget, not as the result.",
    ]


def _claims(suite: Suite, rows: Sequence[tables.ClaimRow]) -> list[str]:
    lines = [
        f"Each verdict compares means over the seeds finished (the suite has "
        f"{len(suite.seeds)}) at this suite's budgets; the IQM intervals below "
        "say how firm it is (firm: the intervals lie apart, with at least "
        f"{FIRM_SEEDS} seeds in each cell). A suite far below the paper's budget "
        "(1M timesteps) tests the claims at that budget only.",
        "",
        "A claim is *not testable here* on a dataset where none of the methods "
        "it compares learns the task: a method learns it when its IQM over "
        f"seeds lies above the random policy's return by at least "
        f"{100 * LEARNS_AT:g} % of the way from the random policy to the best "
        'demonstrator (the references are listed under "Across tasks"). '
        "Which of several policies that do not learn ends higher says nothing "
        "about the methods.",
        "",
    ]
    by_claim: dict[str, list[tables.ClaimRow]] = {}
    for row in rows:
        by_claim.setdefault(row.claim, []).append(row)
    for claim, group in by_claim.items():
        lines.append(f"- **{claim}**: {tables.overall(group)}.")
        lines += [f"  - {r.dataset}: {r.verdict} ({r.evidence})" for r in group]
    return lines


def _baselines(
    table: tables.Table,
    datasets: Sequence[str],
    methods: Sequence[str],
    absent: Mapping[tuple[str, str], str],
) -> list[str]:
    lines = ["Final return, mean ± std over seeds (n seeds):", ""]
    lines += _header(["method", *datasets])
    for m in methods:
        lines.append(
            _row(
                [
                    m,
                    *(_cell(table.get((d, m)), _blank(absent, d, m)) for d in datasets),
                ]
            )
        )
    lines.append(
        _row(
            [
                "paper (pcail)",
                *(
                    f"{PAPER_SCORES[(d, 'pcail')]:g}"
                    if (d, "pcail") in PAPER_SCORES
                    else NA
                    for d in datasets
                ),
            ]
        )
    )
    lines += ["", "Interquartile mean over seeds [95 % bootstrap CI] (rliable):", ""]
    lines += _header(["method", *datasets])
    for m in methods:
        lines.append(
            _row(
                [
                    m,
                    *(_iqm(table.get((d, m)), _blank(absent, d, m)) for d in datasets),
                ]
            )
        )
    lines += [
        "",
        *(
            [f"{CANNOT_RUN}: see the set-up for why.", ""]
            if any(d in datasets for d, _ in absent)
            else []
        ),
        f"The paper's numbers for the baselines and for the other tasks: {NA}. "
        "The paper's MuJoCo figures are after 1M timesteps.",
    ]
    return lines


def _ablation(table: tables.Table, datasets: Sequence[str]) -> list[str]:
    lines = _header(
        ["dataset", *tables.ABLATIONS, *(f"paper {m}" for m in tables.ABLATIONS)]
    )
    for d in datasets:
        paper = [
            f"{PAPER_SCORES[(d, m)]:g}" if (d, m) in PAPER_SCORES else NA
            for m in tables.ABLATIONS
        ]
        lines.append(
            _row([d, *(_cell(table.get((d, m))) for m in tables.ABLATIONS), *paper])
        )
    return lines


def _versus(
    table: tables.Table,
    peaks: tables.Table,
    datasets: Sequence[str],
    methods: Sequence[str],
) -> list[str]:
    versus = tables.versus_bc_conf(table, datasets, methods)
    lines = _header(
        [
            "method",
            "measured",
            "mean above bc-conf",
            f"IQM CI above ({FIRM_SEEDS}+ seeds)",
        ]
    )
    for m, v in versus.items():
        lines.append(
            _row(
                [
                    m,
                    str(len(v.measured)),
                    ", ".join(v.higher) or "none",
                    ", ".join(v.clearly) or "none",
                ]
            )
        )
    winners = [m for m, v in versus.items() if v.measured and v.higher == v.measured]
    lines += [
        "",
        "Methods above confidence-weighted BC on every dataset measured: "
        + (", ".join(winners) if winners else "none")
        + ".",
        "",
        "For reference, measured earlier with the `imitation` library on the "
        "same Hopper pairs (not with this project's trainer): "
        + "; ".join(IMITATION_REFERENCES)
        + ".",
        "",
        "BC methods: final score (mean of the last 5 evaluations) / best "
        "evaluation during training, mean ± std over seeds; a best far above "
        "the score means the policy got worse with more gradient steps:",
        "",
        *_header(["method", *datasets]),
    ]
    for m in (m for m in ("bc", "bc-conf") if m in methods):
        cells = [
            f"{_cell(table.get((d, m)))} / {_cell(peaks.get((d, m)))}" for d in datasets
        ]
        lines.append(_row([m, *cells]))
    return lines


def _robustness(
    suite: Suite, records: Sequence[RunRecord], fig_dir: Path, rel: str
) -> tuple[list[str], list[str]]:
    lines: list[str] = []
    swept = [t.dataset.key for t in suite.tasks if len(t.label_fractions) > 1]
    for key in swept:
        cells = tables.robustness_table(records, key, suite.methods)
        if not cells:
            lines.append(f"{key}: not yet measured.")
            continue
        runs = [r for r in records if r.dataset == key and r.label_fraction]
        seeds: dict[str, dict[float, list[float]]] = {}
        for r in runs:
            assert r.label_fraction is not None
            seeds.setdefault(r.method, {}).setdefault(r.label_fraction, [])
            seeds[r.method][r.label_fraction].append(r.score)
        figures.robustness(cells, key, fig_dir / f"robustness_{key}.png", seeds)
        lines += [f"![{key}]({rel}/robustness_{key}.png)", ""]
        curves = [
            dataclasses.replace(r, method=f"{r.method} {100 * r.label_fraction:g} %")
            for r in runs
            if r.method == "pcail" and r.label_fraction is not None
        ]
        if curves:
            names = sorted({r.method for r in curves}, key=_fraction_order)
            figures.learning_curves(
                curves,
                names,
                f"{key}: pcail per labeled fraction",
                fig_dir / f"fractions_{key}.png",
            )
            lines += [f"![{key} per fraction]({rel}/fractions_{key}.png)", ""]
        kept = _kept_share(cells.get("pcail", {}))
        if kept:
            lines += [kept, ""]
        fractions = sorted({f for c in cells.values() for f in c if f is not None})
        lines += _header(["method", *(f"{100 * f:g} %" for f in fractions)])
        for m, c in cells.items():
            row = (
                [_cell(c[None])] * len(fractions)
                if None in c
                else [_cell(c.get(f)) for f in fractions]
            )
            lines.append(_row([m + (" (no labels)" if None in c else ""), *row]))
        lines.append("")
    if not swept:
        lines.append("Not yet measured: this suite has no label-fraction sweep.")
    return lines, swept


def _fraction_order(name: str) -> float:
    """``"pcail 15 %"`` sorts by its fraction, largest first."""
    return -float(name.split()[-2])


def _kept_share(cells: Mapping[float | None, CellStats]) -> str:
    """PCAIL's mean at its smallest labeled fraction as a share of its mean at
    the largest (the paper, Fig. 6/8: over 85 % kept at 1 % on Ant and Hopper)."""
    fractions = sorted(f for f in cells if f is not None)
    if len(fractions) < 2:
        return ""
    low, high = cells[fractions[0]], cells[fractions[-1]]
    if not high.mean:
        return ""
    share = 100 * low.mean / high.mean
    return (
        f"pcail keeps {share:.0f} % of its {100 * fractions[-1]:g} % score at "
        f"{100 * fractions[0]:g} % labeled ({low.mean:.0f} against {high.mean:.0f}; "
        f"{low.n} and {high.n} seeds; the paper: over 85 % at 1 % on Ant and "
        "Hopper)."
    )


def _usv(
    suite: Suite,
    store: SuiteStore,
    records: Sequence[RunRecord],
    fig_dir: Path,
    rel: str,
) -> tuple[list[str], list[tables.ClaimRow]]:
    usv = [t for t in suite.tasks if t.dataset.env_id == USV_ENV_ID]
    if not usv:
        return ["Not yet measured: this suite has no USV task."], []
    task: TaskSpec = usv[0]
    key = task.dataset.key
    table = tables.metric_table(
        records, key, task.label_fractions[0], suite.methods, TASK_METRICS
    )
    lines = _header(["method", *(METRIC_NAMES[n] for n in TASK_METRICS)])
    try:  # made (seconds) where a fresh clone's store does not hold it yet
        demo = demonstrator_metrics(dataset_path(task.dataset, store.root))
        lines.append(
            _row(
                [
                    "demonstrators (this data)",
                    *(f"{demo[n]:.2f}" if n in demo else "-" for n in TASK_METRICS),
                ]
            )
        )
    except DatasetUnavailable as exc:
        demo = {}
        lines.append(
            _row([f"demonstrators (not available: {exc})", *["-"] * len(TASK_METRICS)])
        )
    for name, figures_of in (
        ("paper's human operators", PAPER_USV_OPERATORS),
        ("paper's PCAIL", PAPER_USV_PCAIL),
    ):
        lines.append(
            _row(
                [
                    name,
                    *(
                        f"{figures_of[n]:.2f}" if n in figures_of else "-"
                        for n in TASK_METRICS
                    ),
                ]
            )
        )
    for m, row in table.items():
        lines.append(
            _row(
                [
                    m,
                    *(
                        f"{row[n].mean:.2f} ± {row[n].std:.2f}" if n in row else "-"
                        for n in TASK_METRICS
                    ),
                ]
            )
        )
    if table:
        figures.usv_bars(table, demo, fig_dir / "usv.png")
        figures.usv_outcomes(table, demo, fig_dir / "usv_outcomes.png")
        lines += [
            "",
            f"![USV]({rel}/usv.png)",
            "",
            f"![How USV episodes end]({rel}/usv_outcomes.png)",
        ]
    lines += [
        "",
        "Success, safety and the outcome shares (success / collision / "
        "timeout, adding up to 1): fraction of evaluation episodes; path "
        "efficiency: path length over the straight line, successful episodes "
        "only, lower is better; length: mean evaluation episode length in "
        "steps (400 at most), where a policy that runs out the clock shows "
        "first. The paper's figures for the other methods: "
        f"{NA}. The paper's USV return (356) is on its own task's reward scale "
        "(a Unity lake), not this simulation's, so returns are not compared.",
    ]
    rivals = [m for m in suite.methods if m != "pcail" and applies(m, task)]
    return lines, tables.metric_claim(table, key, demo, rivals=rivals)


def _across(
    records: Sequence[RunRecord],
    main: Mapping[str, float],
    methods: Sequence[str],
    absent: Mapping[tuple[str, str], str],
    fig_dir: Path,
    rel: str,
) -> list[str]:
    """Every method across tasks on the normalised scale, and its references."""
    norm = tables.normalised_scores(records, main, methods, REFERENCES)
    lines = [
        "Each run's score is put on its task's scale, 0 at the random policy "
        "(the mean return of uniformly random actions over the evaluation "
        "protocol's first 10 episodes) and 1 at the best demonstrator (the "
        "mean return of the best policy or operator behind the data, or a "
        "stand-in where the data record none), so that tasks can be pooled. "
        "A method learns a task when its IQM reaches "
        f"{LEARNS_AT:g} on this scale.",
        "",
        *_header(
            [
                "dataset",
                "random policy",
                "best demonstrator",
                f"learned at ({LEARNS_AT:g})",
                "source",
            ]
        ),
    ]
    for d in main:
        ref = REFERENCES.get(d)
        if ref is None:
            lines.append(_row([d, "-", "-", "-", "no reference: not pooled"]))
            continue
        bar = ref.random + LEARNS_AT * (ref.best - ref.random)
        lines.append(
            _row(
                [
                    d,
                    f"{ref.random:.1f}",
                    f"{ref.best:.1f}",
                    f"{bar:.1f}",
                    ref.best_source,
                ]
            )
        )
    lines.append("")
    if not norm.datasets:
        return [*lines, "No task with reference returns has runs yet: none pooled."]
    if not norm.scores:
        return [*lines, "Not yet measured: no method has runs on every task."]
    intervals = aggregate_iqm(norm.scores)
    seeds = {m: len(x) for m, x in norm.scores.items()}
    figures.aggregate(intervals, len(norm.datasets), seeds, fig_dir / "aggregate.png")
    lines += [
        f"Over {len(norm.datasets)} tasks ({', '.join(norm.datasets)}): the IQM "
        "of every run's normalised score, all tasks pooled, with the 95 % "
        "interval of a stratified bootstrap (seeds resampled within each task; "
        "rliable). A method counts only the seeds it finished on every one of "
        "these tasks.",
        "",
        f"![Every method across tasks]({rel}/aggregate.png)",
        "",
        *_header(["method", "seeds", "normalised IQM [95 % CI]"]),
        *(
            _row([m, str(seeds[m]), f"{x:.2f} [{lo:.2f}, {hi:.2f}]"])
            for m, (x, lo, hi) in intervals.items()
        ),
    ]
    if norm.missing:
        lines += ["", "Left out:", ""]
        for m, where in norm.missing.items():
            cannot = [d for d in where if (d, m) in absent]
            later = [d for d in where if (d, m) not in absent]
            why = [
                *([f"{CANNOT_RUN} on {', '.join(cannot)}"] if cannot else []),
                *([f"no runs yet on {', '.join(later)}"] if later else []),
            ] or ["no seed finished on every task"]
            lines.append(f"- {m}: {'; '.join(why)}.")
    return lines


def _speed(path: Path | None) -> list[str]:
    if path is None or not path.is_file():
        return ["Not yet measured: run `pcail bench speed`."]
    from pcail.bench.speed import speed_markdown

    return speed_markdown(json.loads(path.read_text()))


def _problems(suite: Suite, store: SuiteStore) -> list[str]:
    index = store.index()
    ids = {s.run_id for s in suite.runs()}
    bad = {k: v for k, v in index.items() if k in ids and v["status"] != "done"}
    if not bad:
        return ["None."]
    return [
        f"- `{k}`: {v['status']}: {v.get('error') or v.get('reason', '')}"
        for k, v in sorted(bad.items())
    ]


def write_report(
    suite: Suite,
    root: str | Path,
    *,
    out_dir: str | Path | None = None,
    speed_path: str | Path | None = None,
) -> Path:
    """Write ``report.md`` and ``figures/`` into ``out_dir`` (default ``root``)."""
    store = SuiteStore(root, suite.name)
    out = Path(out_dir) if out_dir is not None else store.root
    fig_dir, rel = out / "figures", "figures"
    records = load_records(suite, store.root)
    main = {t.dataset.key: t.label_fractions[0] for t in suite.tasks}
    datasets = list(main)
    table = tables.score_table(records, main, suite.methods)
    baselines = [m for m in suite.methods if m not in tables.ABLATIONS]
    absent = cannot_run_cells(suite)
    timesteps = {t.dataset.key: t.total_timesteps for t in suite.tasks}

    curves: list[str] = []
    for task in suite.tasks:
        key = task.dataset.key
        runs = [
            r
            for r in records
            if r.dataset == key and r.label_fraction in (None, main[key])
        ]
        if not runs:
            curves += [f"{key}: not yet measured.", ""]
            continue
        figures.learning_curves(
            runs,
            suite.methods,
            f"{key} ({task.dataset.env_id})",
            fig_dir / f"curves_{key}.png",
        )
        curves += [f"![{key}]({rel}/curves_{key}.png)", ""]

    robustness, swept = _robustness(suite, records, fig_dir, rel)
    usv, usv_claims = _usv(suite, store, records, fig_dir, rel)
    claims = [
        *(
            row
            for task in suite.tasks
            for row in tables.best_method_claim(
                table,
                [task.dataset.key],
                "pcail",
                [m for m in baselines if applies(m, task)],
                "PCAIL beats every baseline (Fig. 3, 7)",
                REFERENCES,
            )
        ),
        *tables.best_method_claim(
            table,
            datasets,
            "pcail",
            ["pcail-d", "pcail-s"],
            "Both parts of PCAIL matter: PCAIL beats PCAIL\\D and PCAIL\\S (Table I)",
            REFERENCES,
        ),
        *(
            row
            for task in suite.tasks
            if task.dataset.key in swept
            for row in tables.robustness_claim(
                records,
                [task.dataset.key],
                [m for m in suite.methods if applies(m, task)],
                references=REFERENCES,
            )
        ),
        *([] if swept else tables.robustness_claim(records, [], suite.methods)),
        *usv_claims,
        *tables.best_method_claim(
            table,
            datasets,
            "pcail",
            ["bc-conf"],
            "PCAIL beats confidence-weighted BC (a baseline this project adds)",
            REFERENCES,
        ),
        *tables.paper_claim(table, timesteps, PAPER_SCORES, PAPER_BUDGET),
    ]
    now = dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    sections: list[tuple[str, list[str]]] = [
        ("Set-up", _setup(suite, store, records)),
        ("Claims", _claims(suite, claims)),
        (
            "Across tasks",
            _across(records, main, suite.methods, absent, fig_dir, rel),
        ),
        ("Learning curves", curves),
        ("Baselines", _baselines(table, datasets, suite.methods, absent)),
        ("Ablation (Table I)", _ablation(table, datasets)),
        ("PCAIL's signals", signals_section(suite, store, fig_dir, rel)),
        ("Trust diagnostics", diagnostics_section(suite, store)),
        (
            "Against confidence-weighted BC",
            _versus(
                table,
                tables.peak_table(records, main, suite.methods),
                datasets,
                suite.methods,
            ),
        ),
        ("Label-fraction robustness (Fig. 6/8)", robustness),
        ("USV task (Fig. 7)", usv),
        ("Training speed", _speed(Path(speed_path) if speed_path else None)),
        ("Runs that failed or could not run", _problems(suite, store)),
    ]
    text = [f"# pcail bench: suite `{suite.name}`", "", f"Written {now}.", ""]
    for title, body in sections:
        text += [f"## {title}", "", *body, ""]
    out.mkdir(parents=True, exist_ok=True)
    report = out / "report.md"
    report.write_text("\n".join(text))
    return report
