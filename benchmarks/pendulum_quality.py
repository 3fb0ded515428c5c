"""Eval return after 200k timesteps on Pendulum-v1 (PN-GAIL file, 20 % labeled).

Runs gail, 2iwil, pcail and pcail with soft labels (``pcail-soft``: a
labeled segment carries its mean confidence instead of Eq. 5's 0/1) with 5
seeds each at the library's defaults, two runs at a time (one torch thread
each), skipping runs finished with the same config and resuming interrupted
ones from their checkpoints, then prints and writes the table, with the
diagnostics that say whether a run can be trusted (median ``gen/approx_kl``
and ``disc/policy_median`` over the second half, final ``gen/std``, PCAIL's
alpha at the end, its median ``assess/promise_r2`` and its mean
demonstration targets while alpha >= 0.9, overall and of the labeled
sub-optimal segments), to ``benchmarks/results/pendulum_200k.md``.

    .venv/bin/python benchmarks/pendulum_quality.py [--timesteps 200000] [--jobs 2]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
from pathlib import Path

import numpy as np

from pcail.data.fetch import peer_demos_root

ROOT = Path(__file__).resolve().parents[1]
DATASET = peer_demos_root() / "pn-gail/Pendulum-v1_mixture.npy"  # pcail data fetch
VARIANTS: dict[str, tuple[str, bool]] = {
    "gail": ("gail", False),
    "2iwil": ("2iwil", False),
    "pcail": ("pcail", False),
    "pcail-soft": ("pcail", True),
}
"""Row name -> (algorithm, soft labels)."""
SEEDS = (0, 1, 2, 3, 4)


def _config(name: str, seed: int, timesteps: int):
    from pcail.config import TrainConfig

    algo, soft = VARIANTS[name]
    return TrainConfig(
        algo=algo,
        soft_labels=soft,
        env_id="Pendulum-v1",
        dataset=str(DATASET),
        label_fraction=0.2,
        seed=seed,
        total_timesteps=timesteps,
        device="cpu",
    )


def _one(job: tuple[str, int, int, str]) -> tuple[str, dict]:
    name, seed, timesteps, out = job
    from pcail.training import run

    config = _config(name, seed, timesteps)
    return name, run(config, out_dir=out, resume=True).to_dict()


def _done(run_dir: Path, name: str, seed: int, timesteps: int) -> bool:
    config, result = run_dir / "config.json", run_dir / "result.json"
    if not (config.exists() and result.exists()):
        return False
    from pcail.config import TrainConfig

    stored = TrainConfig.from_json(config.read_text())  # later fields: defaults
    return stored == _config(name, seed, timesteps)


def diagnostics(run_dir: Path) -> dict[str, float]:
    """Second-half medians of the trust-region and discriminator keys, and more."""
    from pcail.bench.diagnostics import second_half_median

    rows = [json.loads(line) for line in (run_dir / "metrics.jsonl").open()]
    high_alpha = [r for r in rows if r.get("schedule/alpha", 0) >= 0.9]

    def med(key: str, among: list[dict]) -> float:
        values = [r[key] for r in among if key in r]
        return float(np.median(values)) if values else float("nan")

    return {
        "approx_kl": second_half_median(rows, "gen/approx_kl"),
        "policy_median": second_half_median(rows, "disc/policy_median"),
        "std": rows[-1].get("gen/std", float("nan")),
        "alpha_end": rows[-1].get("schedule/alpha", float("nan")),
        "promise_r2": med("assess/promise_r2", rows),
        "target_high_alpha": med("assess/target_mean", high_alpha),
        "target_suboptimal": med("assess/target_mean_suboptimal", high_alpha),
    }


def _fmt(x: float, digits: int = 3) -> str:
    return "-" if not np.isfinite(x) else f"{x:.{digits}f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=200_000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument(
        "--out", default=str(ROOT / "benchmarks/results/pendulum_200k_runs")
    )
    parser.add_argument(
        "--report-only",
        action="store_true",
        help="tabulate the finished runs without running the rest",
    )
    args = parser.parse_args()
    out = Path(args.out)
    jobs, results = [], {}
    for seed in SEEDS:  # seed-major: every method gets its first seeds early
        for name in VARIANTS:
            run_dir = out / f"{name}-s{seed}"
            if _done(run_dir, name, seed, args.timesteps):
                results[(name, seed)] = json.loads(
                    (run_dir / "result.json").read_text()
                )
            else:
                jobs.append((name, seed, args.timesteps, str(run_dir)))
    if args.report_only:
        jobs = []
    print(f"{len(results)} runs done, {len(jobs)} to run", flush=True)
    with mp.get_context("spawn").Pool(args.jobs) as pool:
        for name, res in pool.imap_unordered(_one, jobs):
            results[(name, res["seed"])] = res
            print(
                f"{name} seed {res['seed']}: {res['score']:.1f} "
                f"({res['iterations']} iterations, {res['wall_s']:.0f} s)",
                flush=True,
            )
    write_report(out, results, args.timesteps)


def write_report(out: Path, results: dict, timesteps: int) -> None:
    from pcail.bench.stats import cell_stats

    lines = [
        f"# Pendulum-v1, PN-GAIL 1:4 mixture, 20 % labeled, {timesteps} timesteps",
        "",
        "Library defaults (PPO 4 x 512 per iteration, minibatch 256, target_kl "
        "0.02). Score: mean eval return of the last 5 evaluations (5 "
        "deterministic episodes each). IQM with its 95 % bootstrap interval over "
        "seeds. Diagnostics are medians over seeds of: approx_kl and D(policy) "
        "over each run's second half, the final policy std, PCAIL's final alpha, "
        "its promise head's held-out R^2 and its mean demonstration target while "
        "alpha >= 0.9, overall and of the labeled sub-optimal segments. "
        "pcail-soft: PCAIL with soft labels (a labeled segment's mean "
        "confidence instead of 0/1).",
        "",
        "| method | "
        + " | ".join(f"seed {s}" for s in SEEDS)
        + " | mean +- std | IQM [95 % CI] | iterations | approx_kl | D(policy) "
        "| std | alpha end | promise R^2 | target (alpha >= 0.9) "
        "| target, labeled sub-optimal | wall s |",
        "|---|" + "---|" * (len(SEEDS) + 11),
    ]
    for name in VARIANTS:
        seeds = [s for s in SEEDS if (name, s) in results]
        if not seeds:
            continue
        rs = [results[(name, s)] for s in seeds]
        stats = cell_stats([r["score"] for r in rs])
        diag = [diagnostics(out / f"{name}-s{s}") for s in seeds]

        def med(key: str, diag: list = diag) -> float:
            return float(np.nanmedian([d[key] for d in diag]))

        ci = (
            "one seed"
            if stats.ci is None
            else f"[{stats.ci[0]:.0f}, {stats.ci[1]:.0f}]"
        )
        cells = " | ".join(
            f"{results[(name, s)]['score']:.0f}" if (name, s) in results else "-"
            for s in SEEDS
        )
        lines.append(
            f"| {name} | {cells} | {stats.mean:.0f} +- {stats.std:.0f} | "
            f"{stats.iqm:.0f} {ci} | {rs[0]['iterations']} | {_fmt(med('approx_kl'))} "
            f"| {_fmt(med('policy_median'))} | {_fmt(med('std'), 2)} "
            f"| {_fmt(med('alpha_end'), 2)} | {_fmt(med('promise_r2'))} "
            f"| {_fmt(med('target_high_alpha'))} "
            f"| {_fmt(med('target_suboptimal'))} "
            f"| {np.mean([r['wall_s'] for r in rs]):.0f} |"
        )
    lines += ["", "Reproduce: `.venv/bin/python benchmarks/pendulum_quality.py`"]
    report = ROOT / "benchmarks/results/pendulum_200k.md"
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    with np.errstate(all="ignore"):
        main()
