"""The report's PNG figures (matplotlib, Agg backend).

- :func:`learning_curves`: eval return against timesteps for one dataset,
  the mean over seeds as a line and mean +- std as a band per method (Fig. 3's
  shape); BC methods, which never step the environment, as dashed lines at
  their mean score.
- :func:`robustness`: final score against labeled fraction (log axis), mean
  +- std per label-using method; label-free methods as dashed lines (Fig. 6/8).
- :func:`usv_bars`: success rate, path efficiency and safety rate per method
  with the demonstrators' own figures as a grey bar (Fig. 7).
- :func:`aggregate`: every method's normalised score across tasks, its IQM
  with a 95 % stratified-bootstrap interval (rliable's interval plot).

Every method keeps one colour, line style and marker in all of them
(:mod:`pcail.bench.style`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pcail.bench.records import RunRecord
from pcail.bench.stats import CellStats
from pcail.bench.style import GREY, OKABE_ITO, styles


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path) -> Path:
    """Lay out, write a PNG at ``path`` and release the figure."""
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90, pil_kwargs={"optimize": True})
    _pyplot().close(fig)
    return path


def learning_curves(
    records: Sequence[RunRecord],
    methods: Sequence[str],
    title: str,
    path: Path,
) -> Path:
    """Eval return vs timesteps per method (records of one dataset and fraction)."""
    plt = _pyplot()
    style = styles(list(methods))
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for method in methods:
        runs = [r for r in records if r.method == method and r.curve]
        if not runs:
            continue
        if all(t == 0 for r in runs for t, _ in r.curve):
            ax.axhline(
                float(np.mean([r.score for r in runs])),
                **style[method].kwargs(),
                label=f"{method} (no env steps)",
            )
            continue
        grid = np.array(sorted({t for r in runs for t, _ in r.curve}))
        ys = np.array(
            [np.interp(grid, *np.array(r.curve).T) for r in runs], dtype=float
        )
        mean, std = ys.mean(0), ys.std(0)
        ax.plot(grid, mean, **style[method].kwargs(len(grid)), label=method)
        ax.fill_between(
            grid, mean - std, mean + std, color=style[method].color, alpha=0.1
        )
    ax.set_xlabel("timesteps")
    ax.set_ylabel("eval return")
    ax.set_title(title)
    ax.legend(fontsize=7, bbox_to_anchor=(1.01, 1), loc="upper left")
    return _save(fig, path)


def robustness(
    table: Mapping[str, Mapping[float | None, CellStats]],
    title: str,
    path: Path,
    seeds: Mapping[str, Mapping[float, Sequence[float]]] | None = None,
) -> Path:
    """Final score vs labeled fraction per method (see module docstring), with
    each seed's score as a dot where ``seeds`` gives them."""
    plt = _pyplot()
    style = styles(list(table))
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for method, by_fraction in (seeds or {}).items():
        for f, scores in by_fraction.items():
            ax.scatter(
                [100 * f] * len(scores),
                scores,
                s=9,
                alpha=0.5,
                color=style[method].color,
            )
    for method, cells in table.items():
        if None in cells:
            ax.axhline(cells[None].mean, **style[method].kwargs(), label=method)
            continue
        xs = sorted(f for f in cells if f is not None)
        mean = np.array([cells[f].mean for f in xs])
        std = np.array([cells[f].std for f in xs])
        ax.errorbar(
            [100 * f for f in xs],
            mean,
            yerr=std,
            capsize=3,
            **{"marker": "o", **style[method].kwargs()},
            label=method,
        )
    ax.set_xscale("log")
    ticks = sorted({100 * f for c in table.values() for f in c if f is not None})
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel("labeled transitions (%)")
    ax.set_ylabel("final eval return")
    ax.set_title(title)
    ax.legend(fontsize=7, bbox_to_anchor=(1.01, 1), loc="upper left")
    return _save(fig, path)


_HATCH = {
    "pcail-d": "//",
    "pcail-s": "..",
    "pcail+demo-range": "\\\\",
    "pcail+likelihood": "xx",
}
"""Bars of PCAIL's ablations and variants, hatched to tell them apart in grey."""


def usv_bars(
    table: Mapping[str, Mapping[str, CellStats]],
    demonstrators: Mapping[str, float],
    path: Path,
) -> Path:
    """USV task metrics per method beside the demonstrators' (Fig. 7's shape)."""
    plt = _pyplot()
    names = ("success_rate", "path_efficiency", "safety_rate")
    methods = list(table)
    style = styles(methods)
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    for ax, name in zip(axes, names, strict=True):
        labels = ["demonstrators", *methods]
        values = [demonstrators.get(name, np.nan)] + [
            table[m][name].mean if name in table[m] else np.nan for m in methods
        ]
        errors = [0.0] + [
            table[m][name].std if name in table[m] else 0.0 for m in methods
        ]
        bars = ax.bar(
            range(len(labels)),
            values,
            yerr=errors,
            color=["0.85"] + [style[m].color for m in methods],
            edgecolor="black",
            linewidth=0.5,
            capsize=2,
        )
        for bar, method in zip(bars[1:], methods, strict=True):
            bar.set_hatch(_HATCH.get(method, ""))
        ax.set_xticks(range(len(labels)), labels, rotation=60, fontsize=7, ha="right")
        ax.set_title(
            name.replace("_", " ")
            + (" (lower is better)" if name == "path_efficiency" else ""),
            fontsize=9,
        )
    return _save(fig, path)


OUTCOMES = (
    ("success_rate", "success", OKABE_ITO["bluish green"]),
    ("collision_rate", "collision", OKABE_ITO["vermillion"]),
    ("timeout_rate", "timeout", GREY),
)
"""The USV episode outcomes, in the order the stacked bars draw them."""


def usv_outcomes(
    table: Mapping[str, Mapping[str, CellStats]],
    demonstrators: Mapping[str, float],
    path: Path,
) -> Path:
    """How each method's evaluation episodes end (success / collision / timeout,
    seed means), beside the demonstrators': a policy that runs out the clock
    shows as a long grey bar."""
    plt = _pyplot()
    rows = [("demonstrators", dict(demonstrators))] + [
        (m, {k: v.mean for k, v in table[m].items()}) for m in table
    ]
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(rows) + 1.2))
    for y, (_, shares) in enumerate(rows):
        left = 0.0
        for key, name, color in OUTCOMES:
            width = float(shares.get(key, np.nan))
            if not np.isfinite(width):
                continue
            ax.barh(y, width, left=left, color=color, label=name if y == 0 else None)
            left += width
    ax.set_yticks(range(len(rows)), [label for label, _ in rows], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("share of evaluation episodes (last 5 evaluations)")
    ax.legend(loc="lower right", fontsize=7, ncols=3)
    return _save(fig, path)


def aggregate(
    intervals: Mapping[str, tuple[float, float, float]],
    tasks: int,
    seeds: Mapping[str, int],
    path: Path,
) -> Path:
    """IQM of the normalised score across tasks with its 95 % interval, one row
    per method (rliable's interval plot), 0 (random policy) and 1 (best
    demonstrator) marked."""
    plt = _pyplot()
    methods = list(intervals)
    style = styles(methods)
    fig, ax = plt.subplots(figsize=(6.4, 0.32 * len(methods) + 1.3))
    for y, method in enumerate(methods):
        point, low, high = intervals[method]
        kw = style[method]
        ax.plot(
            [low, high], [y, y], color=kw.color, linestyle=kw.linestyle, linewidth=5
        )
        ax.plot([point], [y], marker=kw.marker or "|", color="black", markersize=9)
    ax.set_yticks(
        range(len(methods)), [f"{m} ({seeds[m]} seeds)" for m in methods], fontsize=8
    )
    ax.invert_yaxis()
    for x, name in ((0.0, "random policy"), (1.0, "best demonstrator")):
        ax.axvline(x, color=GREY, linestyle=":", linewidth=1)
        ax.annotate(
            name,
            (x, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=7,
            color="0.4",
            ha="center",
            va="bottom",
        )
    ax.set_xlabel(
        f"normalised score, IQM over runs and {tasks} tasks (95 % stratified "
        "bootstrap interval)",
        fontsize=8,
    )
    return _save(fig, path)
