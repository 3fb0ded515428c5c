"""Eval return after 200k timesteps on Pendulum-v1 (PN-GAIL file, 20 % labeled).

Runs gail, 2iwil and pcail with 3 seeds each, two runs at a time (one torch
thread each), skipping finished runs and resuming interrupted ones from their
checkpoints, then prints and writes the table to
``benchmarks/results/pendulum_200k.md``.

    .venv/bin/python benchmarks/pendulum_quality.py [--timesteps 200000] [--jobs 2]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import statistics
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATASET = ROOT.parent / "shared/data/peer-demos/pn-gail/Pendulum-v1_mixture.npy"
ALGOS = ("gail", "2iwil", "pcail")
SEEDS = (0, 1, 2)


def _one(job: tuple[str, int, int, str]) -> dict:
    algo, seed, timesteps, out = job
    from pcail.config import TrainConfig
    from pcail.train import run

    config = TrainConfig(
        algo=algo,
        env_id="Pendulum-v1",
        dataset=str(DATASET),
        label_fraction=0.2,
        seed=seed,
        total_timesteps=timesteps,
    )
    return run(config, out_dir=out, resume=True).to_dict()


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
        for algo in ALGOS:
            run_dir = out / f"{algo}-s{seed}"
            done = run_dir / "result.json"
            if (
                done.exists()
                and json.loads(done.read_text())["timesteps"] >= args.timesteps
            ):
                results[(algo, seed)] = json.loads(done.read_text())
            else:
                jobs.append((algo, seed, args.timesteps, str(run_dir)))
    if args.report_only:
        jobs = []
    print(f"{len(results)} runs done, {len(jobs)} to run", flush=True)
    with mp.get_context("spawn").Pool(args.jobs) as pool:
        for res in pool.imap_unordered(_one, jobs):
            results[(res["algo"], res["seed"])] = res
            print(
                f"{res['algo']} seed {res['seed']}: {res['score']:.1f} "
                f"({res['iterations']} iterations, {res['wall_s']:.0f} s)",
                flush=True,
            )
    lines = [
        f"# Pendulum-v1, PN-GAIL 1:4 mixture, 20 % labeled, {args.timesteps} timesteps",
        "",
        "Score: mean eval return of the last 5 evaluations (5 deterministic "
        "episodes each).",
        "",
        "| method | seed 0 | seed 1 | seed 2 | mean +- std | "
        "iterations | wall s (mean) |",
        "|---|---|---|---|---|---|---|",
    ]
    for algo in ALGOS:
        rs = [results[(algo, s)] for s in SEEDS if (algo, s) in results]
        scores = [r["score"] for r in rs]
        std = statistics.stdev(scores) if len(scores) > 1 else 0.0
        cells = " | ".join(
            f"{results[(algo, s)]['score']:.1f}"
            if (algo, s) in results
            else "not yet run"
            for s in SEEDS
        )
        lines.append(
            f"| {algo} | {cells} | {statistics.mean(scores):.1f} +- {std:.1f} | "
            f"{rs[0]['iterations']} | {statistics.mean(r['wall_s'] for r in rs):.0f} |"
        )
    lines += ["", "Reproduce: `.venv/bin/python benchmarks/pendulum_quality.py`"]
    report = ROOT / "benchmarks/results/pendulum_200k.md"
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
