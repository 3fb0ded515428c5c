"""The report's "Trust diagnostics" section: can each cell's result be trusted?

Per dataset and method, over the seeds finished, the median of each run's
second-half median of ``gen/approx_kl`` (the generator's trust region: at
most 0.05), of ``disc/policy_median`` (median D on policy samples) and of
the median D on the labeled sub-optimal and optimal demonstrations
(``disc/labeled_*_median``), and the policy's final ``gen/std``
(exploration left). The discriminator-health bar depends on the method:

- methods that weight every demonstration alike (gail, airl, 2iwil, icgail):
  D(policy) at most 0.95, else the learned reward has vanished;
- confidence-weighted methods (pngail, pcail-d, pcail, pcail-s, wgail): their
  losses' optimum ``D* = (p_pi + (1 - c) p_E) / (p_pi + p_E) >= 1 - c`` puts
  the demonstrations they rate low (confidence c) near 1 by design, so
  D(policy) is read against D on their own sub-optimal class: above it, the
  discriminator rates the policy below every demonstration it was given.
  WGAIL reads no labels and has no such class; its D(policy) is shown as it
  is, beside its weights' effective share in the run's metrics.

Cells past their bar are marked.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pcail.bench.store import SuiteStore, read_run_metrics
from pcail.bench.suites import Suite

KL_LIMIT = 0.05
POLICY_MEDIAN_LIMIT = 0.95
UNIFORM = frozenset({"gail", "airl", "2iwil", "icgail"})
"""Methods that weight every demonstration alike: the 0.95 bar is theirs."""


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


def policy_cell(method: str, pm: list[float], sub: list[float]) -> str:
    """D(policy) against the method's bar (module docstring)."""
    if method in UNIFORM:
        return _cell(pm, POLICY_MEDIAN_LIMIT, 3)
    shown = _cell(pm, None, 3)
    pol = [v for v in pm if np.isfinite(v)]
    low = [v for v in sub if np.isfinite(v)]
    if shown != "-" and low and float(np.median(pol)) > float(np.median(low)):
        return f"{shown} (above its sub-optimal class)"
    return shown


def diagnostics_section(suite: Suite, store: SuiteStore) -> list[str]:
    """One table row per (dataset, method) with finished runs."""
    lines = [
        "Medians over seeds of each run's second-half median. approx_kl is "
        "PPO's estimate of how far one update moves the policy (the KL "
        f"divergence between the policy before and after it); over {KL_LIMIT} "
        "the generator left its trust region. D is the discriminator's output "
        "(1: rated as policy, 0: rated as demonstration); D(policy) its "
        "median on the policy's samples, held to "
        f"{POLICY_MEDIAN_LIMIT} for the methods that weight every "
        "demonstration alike (gail, airl, 2iwil, icgail): over it, the "
        "discriminator has won and the learned reward vanished. The "
        "confidence-weighted methods' optimum, D* = (p_pi + (1 - c) p_E) / "
        "(p_pi + p_E) >= 1 - c, puts the demonstrations they rate low near 1 "
        "by design, so their D(policy) is read against D on their own labeled "
        "sub-optimal class and marked where it lies above it; wgail reads no "
        "labels. final std is the policy's action standard deviation at the "
        "end (the exploration left).",
        "",
        "| dataset | method | runs | approx_kl | D(policy) | D(labeled sub-optimal) "
        "| D(labeled optimal) | final std |",
        "|---|---|---|---|---|---|---|---|",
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
            sub = [
                second_half_median(r, "disc/labeled_suboptimal_median") for r in rows
            ]
            opt = [second_half_median(r, "disc/labeled_optimal_median") for r in rows]
            std = [
                next((x["gen/std"] for x in reversed(r) if "gen/std" in x), np.nan)
                for r in rows
            ]
            lines.append(
                f"| {key} | {method} | {len(rows)} | {_cell(kl, KL_LIMIT, 3)} "
                f"| {policy_cell(method, pm, sub)} | {_cell(sub, None, 3)} "
                f"| {_cell(opt, None, 3)} | {_cell(std, None, 2)} |"
            )
    return lines if found else ["No finished adversarial runs yet."]
