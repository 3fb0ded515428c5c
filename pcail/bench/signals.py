"""The report's "PCAIL's signals" section: does each part of PCAIL do its job?

For every dataset, PCAIL's runs at the main label fraction, read from the
store (:func:`pcail.bench.store.read_run_metrics`): a table of the iteration
count, the final alpha, the first iteration it left 1 (the phase change) and
on how many seeds it did, the share of iterations with alpha under 0.5,
the promise head's held-out R^2 (median over the run, then over seeds; under
0.05 means the promise predicts nothing), and the mean demonstration target
while alpha >= 0.9 overall and per label group (labeled optimal, labeled
sub-optimal, unlabeled), with a figure per dataset of alpha, the smoothed
return Rbar, the promise R^2 and the targets per group over iterations
(mean over seeds).
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import numpy as np

from pcail.bench.store import SuiteStore, read_run_metrics
from pcail.bench.suites import Suite

GROUPS = ("optimal", "suboptimal", "unlabeled")
R2_AXIS = 1.0
"""The promise R^2 panel's axis bound (values beyond it are drawn at it)."""


def _median(values: list[float]) -> float:
    kept = [v for v in values if np.isfinite(v)]
    return float(np.median(kept)) if kept else float("nan")


def run_signals(rows: list[dict[str, Any]]) -> dict[str, float]:
    """One run's summary (see the module docstring)."""
    alphas = [r.get("schedule/alpha", np.nan) for r in rows]
    left = next((i for i, a in enumerate(alphas) if a < 1.0), None)
    high = [r for r in rows if r.get("schedule/alpha", 0.0) >= 0.9]
    finite = [a for a in alphas if np.isfinite(a)]
    out = {
        "iterations": float(len(rows)),
        "alpha_end": float(alphas[-1]) if alphas else float("nan"),
        "phase_change": float("nan") if left is None else float(left),
        "below_half": (
            float(np.mean([a < 0.5 for a in finite])) if finite else float("nan")
        ),
        "promise_r2": _median(
            [r["assess/promise_r2"] for r in rows if "assess/promise_r2" in r]
        ),
        "target_high_alpha": _median(
            [r["assess/target_mean"] for r in high if "assess/target_mean" in r]
        ),
    }
    for g in GROUPS:
        key = f"assess/target_mean_{g}"
        out[f"target_{g}"] = _median([r[key] for r in high if key in r])
    return out


def _fmt(x: float, digits: int = 2) -> str:
    return "-" if not np.isfinite(x) else f"{x:.{digits}f}"


def _figure(key: str, runs: list[list[dict[str, Any]]], path: Path) -> Path:
    from pcail.bench.figures import _pyplot, _save
    from pcail.bench.style import OKABE_ITO as C

    plt = _pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    n = min(len(r) for r in runs)

    def mean_of(k: str) -> np.ndarray:
        values = [[row.get(k, np.nan) for row in r[:n]] for r in runs]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # an all-NaN column
            return np.nanmean(values, axis=0)

    x = np.arange(n)
    axes[0].plot(x, mean_of("schedule/alpha"), color=C["blue"], label="alpha")
    axes[0].set_ylim(-0.05, 1.05)
    rbar = axes[0].twinx()  # the return on its own scale (raw by default)
    rbar.plot(x, mean_of("schedule/rbar"), color=C["orange"], linestyle="--")
    rbar.set_ylabel("smoothed return (dashed)", fontsize=8)
    axes[0].set_title("schedule")
    # The first target after H iterations of the prior meets a head still at
    # the prior (R^2 far below 0): the axis shows [-1, 1], where it is read.
    r2 = np.clip(mean_of("assess/promise_r2"), -R2_AXIS, R2_AXIS)
    axes[1].plot(x, r2, color=C["bluish green"])
    axes[1].axhline(0.05, color="grey", linestyle=":")
    axes[1].set_ylim(-R2_AXIS - 0.05, R2_AXIS + 0.05)
    axes[1].set_title("promise R^2 (held-out anchors, clipped to [-1, 1])")
    for g, color, dash in zip(
        GROUPS, (C["blue"], C["vermillion"], C["black"]), ("-", "--", ":"), strict=True
    ):
        axes[2].plot(
            x,
            mean_of(f"assess/target_mean_{g}"),
            color=color,
            linestyle=dash,
            label=g,
        )
    axes[2].set_title("mean demonstration target")
    for ax in axes:
        ax.set_xlabel("iteration")
        ax.legend(fontsize=7) if ax.get_legend_handles_labels()[0] else None
    fig.suptitle(f"PCAIL on {key} (mean over seeds)")
    return _save(fig, path)


def signals_section(
    suite: Suite, store: SuiteStore, fig_dir: Path, rel: str
) -> list[str]:
    """The section's lines; figures written under ``fig_dir``."""
    lines = [
        "| dataset | runs | iterations | alpha at the end | alpha left 1 at "
        "| left 1 (seeds) | iterations with alpha < 0.5 "
        "| promise R^2 | target (alpha >= 0.9) | optimal | sub-optimal "
        "| unlabeled |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    figures = []
    for task in suite.tasks:
        key, lf = task.dataset.key, task.label_fractions[0]
        runs = []
        for spec in suite.runs():
            if (spec.task.dataset.key, spec.method, spec.label_fraction) != (
                key,
                "pcail",
                lf,
            ):
                continue
            if store.state(spec.run_id, suite.config(spec, "-")) == "done":
                runs.append(read_run_metrics(store.run_dir(spec.run_id)))
        if not runs:
            lines.append(f"| {key} | 0 |" + " - |" * 10)
            continue
        s = [run_signals(r) for r in runs]

        def med(k: str, s: list = s) -> float:
            return _median([x[k] for x in s])

        lines.append(
            f"| {key} | {len(runs)} | {med('iterations'):.0f} "
            f"| {_fmt(med('alpha_end'))} | {_fmt(med('phase_change'), 0)} "
            f"| {sum(np.isfinite(x['phase_change']) for x in s)} of {len(s)} "
            f"| {_fmt(100 * med('below_half'), 0)} % "
            f"| {_fmt(med('promise_r2'), 3)} | {_fmt(med('target_high_alpha'))} | "
            + " | ".join(_fmt(med(f"target_{g}")) for g in GROUPS)
            + " |"
        )
        path = _figure(key, runs, fig_dir / f"signals_{key}.png")
        figures += [f"![{key}]({rel}/{path.name})", ""]
    return [
        "Medians over PCAIL's seeds at the main label fraction. PCAIL's "
        "discriminator target for a demonstration is alpha (1 - promise) + "
        "(1 - alpha) (1 - confidence) (the paper's Eq. 12): alpha is the "
        "schedule's weight, 1 at the start (promise alone), lowered while the "
        f"smoothed return rises over {suite.params.window} iterations and "
        "raised while it falls. 'alpha left 1 at' is the first iteration with "
        "alpha < 1 (the phase change; '-' if never). The promise R^2 is how "
        "well the promise head predicts its target on demonstrations held out "
        "from its training; under 0.05 it predicts nothing. A target near 0 "
        "treats a demonstration as expert-like.",
        "",
        *lines,
        "",
        *figures,
    ]
