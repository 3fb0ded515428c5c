"""The ``pcail bench peer`` report: parity table, diagnostics, curves, verdicts.

Per task and side, over seeds: mean +- std, IQM with its 95 % bootstrap
interval (:mod:`pcail.bench.stats`) of the score (deterministic) and of the
stochastic evaluations' last-5 mean; the deterministic mean over each run's
second half of evaluations (a steadier figure than the last 5, which one
fall of the hopper moves by hundreds), and the diagnostics that say whether a
run can be trusted, each the median over seeds of a per-run median over the
second half of the run: ``gen/approx_kl`` (trust region: at most 0.05),
``disc/policy_median`` (learned reward alive: at most 0.95), and the
policy's final ``gen/std``. The verdicts are the issue's acceptance lines.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pcail.bench.diagnostics import KL_LIMIT, POLICY_MEDIAN_LIMIT, second_half_median
from pcail.bench.peer import PeerTask, run_score_of
from pcail.bench.stats import CellStats, cell_stats

PENDULUM_TARGET = -561.0
"""imitation 1.0.1's GAIL on the PN-GAIL file at 200k (issue 14's measurement)."""
EXPERT_SHARE = 0.85


def _fmt(x: float, digits: int = 0) -> str:
    return "-" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def _stats_text(s: CellStats | None) -> tuple[str, str]:
    if s is None:
        return "-", "-"
    ci = "one seed: no interval" if s.ci is None else f"[{s.ci[0]:.0f}, {s.ci[1]:.0f}]"
    return f"{s.mean:.0f} +- {s.std:.0f}", f"{s.iqm:.0f} {ci}"


def side_summary(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Scores, stochastic scores and diagnostics of one (task, side)."""
    with warnings.catch_warnings():  # a side without a discriminator: all NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        return _side_summary(records)


def _side_summary(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    scores = [r["score"] for r in records]
    stoch = [run_score_of(r["curve"], "eval/return_stochastic_mean") for r in records]
    late = [second_half_mean(r["curve"], "eval/return_mean") for r in records]
    med = {
        key: float(np.nanmedian([second_half_median(r["curve"], key) for r in records]))
        for key in ("gen/approx_kl", "disc/policy_median")
    }
    std_end = [
        next((x["gen/std"] for x in reversed(r["curve"]) if "gen/std" in x), np.nan)
        for r in records
    ]
    rate = [r["timesteps"] / r["wall_s"] for r in records if r.get("wall_s")]
    return {
        "n": len(records),
        "score": cell_stats(scores),
        "stochastic": cell_stats([s for s in stoch if np.isfinite(s)])
        if any(np.isfinite(s) for s in stoch)
        else None,
        "second_half": cell_stats(late),
        "approx_kl": med["gen/approx_kl"],
        "policy_median": med["disc/policy_median"],
        "std_end": float(np.nanmedian(std_end)) if std_end else float("nan"),
        "steps_per_s": float(np.mean(rate)) if rate else float("nan"),
        "iterations": records[0]["iterations"],
    }


def verdicts(task: PeerTask, summary: dict[str, dict[str, Any]]) -> list[str]:
    """The issue's acceptance lines for one task, in words."""
    out = []
    ours, peer = summary.get("ours"), summary.get("imitation")
    if ours is None:
        return ["- our GAIL: not measured yet."]
    kl_ok = ours["approx_kl"] <= KL_LIMIT
    pm_ok = ours["policy_median"] <= POLICY_MEDIAN_LIMIT
    out.append(
        f"- trust region: median approx_kl {ours['approx_kl']:.3f} "
        f"({'within' if kl_ok else 'OVER'} {KL_LIMIT}); discriminator: median D on "
        f"policy samples {ours['policy_median']:.3f} "
        f"({'within' if pm_ok else 'OVER'} {POLICY_MEDIAN_LIMIT})."
    )
    mean = ours["score"].mean
    if peer is not None:
        ahead = mean >= peer["score"].mean
        out.append(
            f"- ours {mean:.0f} against imitation's {peer['score'].mean:.0f} "
            f"({ours['n']} and {peer['n']} seeds): "
            + ("at least as good." if ahead else "BEHIND.")
            + (
                " IQM intervals overlap: the difference is not resolved."
                if _overlap(ours["score"], peer["score"])
                else ""
            )
        )
        out.append(
            f"- over the second half of the evaluations: ours "
            f"{ours['second_half'].mean:.0f} against imitation's "
            f"{peer['second_half'].mean:.0f}."
        )
    if task.dataset.env_id == "Pendulum-v1":
        ok = mean >= PENDULUM_TARGET
        out.append(
            f"- Pendulum target: {mean:.0f} against -561 (imitation's mean in the "
            f"issue's measurement): {'met' if ok else 'NOT met'}."
        )
    if task.expert_return is not None:
        share = mean / task.expert_return
        line = (
            f"- expert check: {100 * share:.0f} % of the expert's return "
            f"({task.expert_return:.0f})"
        )
        if task.dataset.env_id == "Hopper-v5":
            ok = share >= EXPERT_SHARE
            line += f": {'passes' if ok else 'FAILS'} the 85 % bar."
        out.append(line + ("" if line.endswith(".") else "."))
    return out


def second_half_mean(curve: Sequence[dict[str, float]], key: str) -> float:
    """Mean of ``key`` over the second half of the rows that carry it."""
    values = [x[key] for x in curve if key in x]
    return float(np.mean(values[len(values) // 2 :])) if values else float("nan")


def _overlap(a: CellStats, b: CellStats) -> bool:
    if a.ci is None or b.ci is None:
        return True
    return not (a.ci[0] > b.ci[1] or b.ci[0] > a.ci[1])


def _series(curve: Sequence[dict[str, float]], key: str) -> np.ndarray:
    return np.array([(x["time/timesteps"], x[key]) for x in curve if key in x])


def curves_figure(
    task: PeerTask, by_side: dict[str, list[dict[str, Any]]], path: Path
) -> Path:
    """Deterministic (solid) and stochastic (dashed) eval return, mean +- std."""
    from pcail.bench.figures import _pyplot, _save

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for i, (side, records) in enumerate(by_side.items()):
        color = plt.get_cmap("tab10")(i)
        for key, style in (
            ("eval/return_mean", "-"),
            ("eval/return_stochastic_mean", "--"),
        ):
            runs = [_series(r["curve"], key) for r in records]
            runs = [x for x in runs if len(x)]
            if not runs:
                continue
            grid = np.array(sorted({t for x in runs for t in x[:, 0]}))
            ys = np.array([np.interp(grid, x[:, 0], x[:, 1]) for x in runs])
            mean, std = ys.mean(0), ys.std(0)
            label = f"{side} ({'deterministic' if style == '-' else 'stochastic'})"
            ax.plot(grid, mean, style, color=color, label=label)
            if style == "-":
                ax.fill_between(grid, mean - std, mean + std, color=color, alpha=0.15)
    if task.expert_return is not None:
        ax.axhline(task.expert_return, color="grey", linestyle=":", label="expert")
    ax.set_xlabel("timesteps")
    ax.set_ylabel("eval return")
    ax.set_title(f"{task.key}: {task.dataset.title}")
    ax.legend(fontsize=7, bbox_to_anchor=(1.01, 1), loc="upper left")
    return _save(fig, path)


def write_report(
    tasks: Sequence[PeerTask],
    records: dict[str, dict[str, Any]],
    out_dir: Path,
    stale: Sequence[str] = (),
) -> Path:
    """``report.md`` and one curve figure per task under ``out_dir``; ``stale``
    names stored cells measured under earlier settings, left out."""
    lines = [
        "# Our GAIL beside `imitation`'s: same data, budget, network, evaluation",
        "",
        "Written by `pcail bench peer` (see `docs/benchmarks.md`). Score = mean "
        "deterministic eval return of the last 5 evaluations (5 episodes every 10 "
        "iterations); 'second half' = the deterministic mean over the second half "
        "of a run's evaluations; 'stochastic' = the last 5 with sampled actions. "
        "IQM with its "
        "95 % bootstrap interval over seeds. approx_kl and D(policy) are medians "
        "over the second half of each run, then over seeds; std is the policy's "
        "final action std. `ppo` = the generator alone on the true reward "
        "(current PPO settings), `ppo-legacy` = the settings before this change.",
        "",
    ]
    if stale:
        lines += [
            f"{len(stale)} stored cells were measured under earlier PPO or "
            "discriminator settings and are left out until `pcail bench peer` "
            f"reruns them: {', '.join(stale)}.",
            "",
        ]
    for task in tasks:
        by_side: dict[str, list[dict[str, Any]]] = {}
        for side in task.sides:
            found = [
                r
                for cid, r in records.items()
                if cid.startswith(f"{task.key}/{side}/s")
            ]
            if found:
                by_side[side] = found
        lines += [
            f"## {task.key} ({task.dataset.env_id}, {task.total_timesteps} timesteps)",
            "",
        ]
        if not by_side:
            lines += ["Not measured yet.", ""]
            continue
        summary = {side: side_summary(rs) for side, rs in by_side.items()}
        lines += [
            "| side | seeds | iterations | score mean +- std | score IQM [95 % CI] "
            "| second half mean +- std | stochastic mean +- std | approx_kl "
            "| D(policy) | final std | timesteps/s |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for side, s in summary.items():
            mean, iqm = _stats_text(s["score"])
            stoch, _ = _stats_text(s["stochastic"])
            late, _ = _stats_text(s["second_half"])
            lines.append(
                f"| {side} | {s['n']} | {s['iterations']} | {mean} | {iqm} | {late} "
                f"| {stoch} "
                f"| {_fmt(s['approx_kl'], 3)} | {_fmt(s['policy_median'], 3)} "
                f"| {_fmt(s['std_end'], 2)} | {_fmt(s['steps_per_s'])} |"
            )
        figure = curves_figure(task, by_side, out_dir / "figures" / f"{task.key}.png")
        lines += [
            "",
            *verdicts(task, summary),
            "",
            f"![{task.key}](figures/{figure.name})",
            "",
        ]
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
