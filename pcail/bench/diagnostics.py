"""The report's "Trust diagnostics" section: can each cell's result be trusted?

Per dataset and method, over the seeds finished, the median of each run's
second-half median of ``gen/approx_kl`` (the generator's trust region: at
most 0.05) and of ``disc/policy_median`` (median D on policy samples: at most
0.95, else the learned reward has vanished, or, for the methods that move
the demonstrations they rate low to the policy's side, the policy acts
like those), and the policy's final ``gen/std`` (exploration left). Cells
over a limit are marked.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pcail.bench.store import SuiteStore, read_run_metrics
from pcail.bench.suites import Suite

KL_LIMIT = 0.05
POLICY_MEDIAN_LIMIT = 0.95


def second_half_median(rows: list[dict[str, Any]], key: str) -> float:
    values = [r[key] for r in rows[len(rows) // 2 :] if key in r]
    return float(np.median(values)) if values else float("nan")


def _cell(values: list[float], limit: float | None, digits: int) -> str:
    kept = [v for v in values if np.isfinite(v)]
    if not kept:
        return "-"
    x = float(np.median(kept))
    flag = " (over)" if limit is not None and x > limit else ""
    return f"{x:.{digits}f}{flag}"


def diagnostics_section(suite: Suite, store: SuiteStore) -> list[str]:
    """One table row per (dataset, method) with finished runs."""
    lines = [
        "Medians over seeds of each run's second-half median. approx_kl over "
        f"{KL_LIMIT} means the generator left its trust region; D(policy) over "
        f"{POLICY_MEDIAN_LIMIT} that the discriminator has won and the learned "
        "reward vanished, except under pngail and pcail-d, whose loss puts "
        "the demonstrations they rate sub-optimal there too (compare "
        "`disc/labeled_suboptimal_median`); std is the policy's final action std.",
        "",
        "| dataset | method | runs | approx_kl | D(policy) | final std |",
        "|---|---|---|---|---|---|",
    ]
    found = False
    for task in suite.tasks:
        key, main = task.dataset.key, task.label_fractions[0]
        for method in suite.methods:
            rows = [
                read_run_metrics(store.run_dir(spec.run_id))
                for spec in suite.runs()
                if spec.task.dataset.key == key
                and spec.method == method
                and spec.label_fraction in (None, main)
                and store.state(spec.run_id, suite.config(spec, "-")) == "done"
            ]
            rows = [r for r in rows if any("gen/approx_kl" in x for x in r)]
            if not rows:
                continue
            found = True
            kl = [second_half_median(r, "gen/approx_kl") for r in rows]
            pm = [second_half_median(r, "disc/policy_median") for r in rows]
            std = [
                next((x["gen/std"] for x in reversed(r) if "gen/std" in x), np.nan)
                for r in rows
            ]
            lines.append(
                f"| {key} | {method} | {len(rows)} | {_cell(kl, KL_LIMIT, 3)} "
                f"| {_cell(pm, POLICY_MEDIAN_LIMIT, 3)} | {_cell(std, None, 2)} |"
            )
    return lines if found else ["No finished adversarial runs yet."]
