"""Timesteps per second of gail and pcail on Hopper-v5, side by side.

Both train on the 2IWIL Hopper pairs (20 % labeled) for the same number of
timesteps, in the order gail, pcail, pcail, gail (ABBA, so that a drift in
the machine's load hits both alike), one torch thread, in this process.
Reports the training loop's rate (collection, reward, discriminator and
assessor updates, PPO; without set-up), the one-time set-up (PCAIL's
confidence pre-training), and PCAIL's overhead over GAIL. Writes
``benchmarks/results/hopper_speed.md``.

    .venv/bin/python benchmarks/hopper_speed.py [--timesteps 20480]
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from pcail.config import TrainConfig
from pcail.data.fetch import peer_demos_root
from pcail.training import run

ROOT = Path(__file__).resolve().parents[1]
DATASET = peer_demos_root() / "2iwil/Hopper-v2_mixture.npy"  # pcail data fetch


def measure(algo: str, timesteps: int, seed: int) -> tuple[float, float]:
    """(loop timesteps/s, set-up seconds) of one run."""
    config = TrainConfig(
        algo=algo,
        env_id="Hopper-v5",
        dataset=str(DATASET),
        seed=seed,
        total_timesteps=timesteps,
        eval_every=10_000,
        eval_episodes=1,
        checkpoint_every=0,
        device="cpu",
    )
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        result = run(config, out_dir=out)
        total = time.perf_counter() - start
    return result.timesteps / result.wall_s, total - result.wall_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=20_480)
    args = parser.parse_args()
    rates: dict[str, list[float]] = {"gail": [], "pcail": []}
    setup: dict[str, list[float]] = {"gail": [], "pcail": []}
    for i, algo in enumerate(("gail", "pcail", "pcail", "gail")):
        rate, prep = measure(algo, args.timesteps, seed=i)
        rates[algo].append(rate)
        setup[algo].append(prep)
        print(
            f"{algo:6s} {rate:7.0f} timesteps/s in the loop, set-up {prep:5.1f} s",
            flush=True,
        )
    gail, pcail = statistics.mean(rates["gail"]), statistics.mean(rates["pcail"])
    overhead = gail / pcail - 1
    lines = [
        f"# Hopper-v5 training speed, {args.timesteps} timesteps per run (ABBA order)",
        "",
        f"Machine load average at the end: {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} cores (absolute rates scale with it; the ratio is the "
        "figure of merit).",
        "",
        "| method | loop timesteps/s (runs) | mean | set-up s |",
        "|---|---|---|---|",
        *(
            f"| {a} | {', '.join(f'{r:.0f}' for r in rates[a])} | "
            f"{statistics.mean(rates[a]):.0f} | {statistics.mean(setup[a]):.1f} |"
            for a in rates
        ),
        "",
        f"PCAIL overhead over GAIL at equal timesteps (loop wall time): "
        f"{100 * overhead:+.1f} % (budget: 15 %).",
        "",
        "Set-up is one-time: env and model construction, and for PCAIL the "
        "confidence pre-training (assess_pretrain_steps = 2000).",
        "",
        "Reproduce: `.venv/bin/python benchmarks/hopper_speed.py`",
    ]
    report = ROOT / "benchmarks/results/hopper_speed.md"
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
