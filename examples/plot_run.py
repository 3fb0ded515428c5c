"""Read a finished run's metrics and plot them.

Draws the evaluation return (mean +- std) and, for adversarial methods, the
discriminator's mean output on policy and demonstration samples against
environment steps, into ``<run>/metrics.png``, and prints the run's result::

    python examples/plot_run.py runs/point-mass
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from pcail.reporting import read_metrics


def series(rows: list[dict], key: str) -> tuple[np.ndarray, np.ndarray]:
    """(timesteps, values) of the rows that logged ``key``."""
    kept = [r for r in rows if key in r]
    steps = [r.get("time/timesteps", r["step"]) for r in kept]
    return np.asarray(steps, dtype=float), np.asarray([r[key] for r in kept])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--out", type=Path, help="image (default <run>/metrics.png)")
    args = parser.parse_args(argv)

    rows = read_metrics(args.run_dir / "metrics.jsonl")
    # evaluations are logged on their own line; carry the iteration's timesteps
    timesteps = 0.0
    for row in rows:
        timesteps = row.get("time/timesteps", timesteps)
        row.setdefault("time/timesteps", timesteps)
    result = json.loads((args.run_dir / "result.json").read_text())
    x, ret = series(rows, "eval/return_mean")
    _, std = series(rows, "eval/return_std")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    axes[0].plot(x, ret, marker="o")
    axes[0].fill_between(x, ret - std, ret + std, alpha=0.3)
    axes[0].set(xlabel="timesteps", ylabel="evaluation return", title="return")
    for key, label in (("disc/policy_mean", "policy"), ("disc/expert_mean", "demos")):
        xd, d = series(rows, key)
        if len(d):
            axes[1].plot(xd, d, label=label)
    axes[1].set(xlabel="timesteps", ylabel="mean D", title="discriminator")
    axes[1].legend()
    fig.tight_layout()
    out = args.out or args.run_dir / "metrics.png"
    fig.savefig(out, dpi=100)
    print(
        f"{result['algo']} on {result['env_id']}: score {result['score']:.2f} after "
        f"{result['iterations']} iterations, {len(ret)} evaluations"
    )
    print(f"last evaluation return {ret[-1]:.2f} at {x[-1]:.0f} timesteps")
    print(f"plot: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
