"""Turn a training run into committed weights and an ``experts.json`` entry.

Usage::

    python -m pcail.experts.publish RUN_DIR [--n-progression 6]

The expert is the run's best checkpoint by its in-training evaluation (the
later one on a tie). The progression is up to ``--n-progression`` checkpoints
of rising quality from the first to the expert, in training order
(:func:`pick_progression`); each is evaluated on 10 fresh episodes (reset
seeds 0-9) and only those whose return rises strictly towards the expert's
are kept. The expert under Gaussian action noise and a uniformly random
policy are evaluated the same way. The kept weights are copied to
``pcail/experts/weights/<env_id>/`` and the record is merged into
``experts.json``.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from pcail.experts.policy import (
    EXPERTS_JSON,
    ExpertPolicy,
    load_records,
    weights_dir,
)
from pcail.experts.rollout import Policy, evaluate

N_EVAL = 10
"""Evaluation episodes per policy."""
NOISE_STDS = (0.25, 0.4, 0.6)
"""Action-noise levels whose returns are recorded (noise 0 is the expert)."""
ZOO_TARGETS = {
    "Hopper-v5": 2400.0,
    "Walker2d-v5": 3400.0,
    "HalfCheetah-v5": 5800.0,
    "Swimmer-v5": 280.0,
    "Ant-v5": 1300.0,
}
"""Returns of rl-baselines3-zoo's PPO at 1M steps (its benchmark table)."""


def pick_progression(records: list[dict[str, Any]], n: int) -> list[dict[str, Any]]:
    """Up to ``n`` checkpoints of rising quality, in training order.

    The candidates are the checkpoints that beat every earlier one in the
    in-training evaluation, up to the best (the later one on a tie); ``n`` of
    them are taken evenly spread over that list, its first and last included.
    """
    best = max(range(len(records)), key=lambda i: (records[i]["eval_mean"], i))
    candidates = [
        i
        for i in range(best + 1)
        if all(records[i]["eval_mean"] > records[j]["eval_mean"] for j in range(i))
    ]
    picks = np.linspace(0, len(candidates) - 1, min(n, len(candidates)))
    return [records[candidates[int(k)]] for k in np.unique(picks.round())]


def rising(checkpoints: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The checkpoints whose measured return rises strictly up to the last."""
    kept = [checkpoints[-1]]
    for record in reversed(checkpoints[:-1]):
        if record["return_mean"] < kept[-1]["return_mean"]:
            kept.append(record)
    return kept[::-1]


def _measure(env_id: str, policy: Policy | None, noise_std: float = 0.0) -> dict:
    returns = evaluate(
        env_id,
        policy,
        n_episodes=N_EVAL,
        seed=0,
        rng=np.random.default_rng(0),
        noise_std=noise_std,
    )
    return {"return_mean": float(returns.mean()), "return_std": float(returns.std())}


def publish(run_dir: Path, n_progression: int = 6) -> dict[str, Any]:
    """Copy a run's progression into the weights folder and record it."""
    summary = json.loads((run_dir / "summary.json").read_text())
    env_id = summary["env_id"]
    progression = pick_progression(summary["checkpoints"], n_progression)
    measured = []
    for record in progression:
        policy = ExpertPolicy.from_file(
            run_dir / "checkpoints" / f"{record['name']}.npz"
        )
        measured.append(
            {"name": record["name"], "step": record["step"], **_measure(env_id, policy)}
        )
        print(f"[{env_id}] {measured[-1]}")
    checkpoints = rising(measured)
    target = weights_dir(env_id)
    if target.exists():
        shutil.rmtree(target)
    target.mkdir(parents=True)
    for record in checkpoints:
        name = f"{record['name']}.npz"
        shutil.copyfile(run_dir / "checkpoints" / name, target / name)
    expert = ExpertPolicy.from_file(target / f"{checkpoints[-1]['name']}.npz")
    entry = {
        "algorithm": summary["algorithm"],
        "timesteps": summary["timesteps"],
        "seed": summary["seed"],
        "command": summary["command"],
        "wall_time_s": summary["wall_time_s"],
        "config": summary["config"],
        "expert": checkpoints[-1]["name"],
        "return_mean": checkpoints[-1]["return_mean"],
        "return_std": checkpoints[-1]["return_std"],
        "n_eval_episodes": N_EVAL,
        "zoo_ppo_1m_target": ZOO_TARGETS.get(env_id),
        "random_return": _measure(env_id, None)["return_mean"],
        "noise_returns": {
            str(std): _measure(env_id, expert, std)["return_mean"] for std in NOISE_STDS
        },
        "checkpoints": checkpoints,
        "training_evaluations": summary["checkpoints"],
    }
    records = load_records()
    records[env_id] = entry
    EXPERTS_JSON.write_text(json.dumps(dict(sorted(records.items())), indent=2) + "\n")
    return entry


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--n-progression", type=int, default=6)
    args = parser.parse_args(argv)
    entry = publish(args.run_dir, args.n_progression)
    print(json.dumps({k: entry[k] for k in ("expert", "return_mean", "return_std")}))


if __name__ == "__main__":
    main()
