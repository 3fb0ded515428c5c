"""Steps per second of the USV task: one gymnasium env, and 64 boats batched.

Run: ``python benchmarks/usv_speed.py [--seconds 5] [--boats 64]``. Actions are
random (forward-biased, so episodes end and resets are part of the cost). The
batched figure counts the steps of all boats, through the SB3 VecEnv
(``USVVecEnv``) with auto-reset and per-boat info dicts, and through the bare
simulator (``BatchedUSV.step``) for the physics and sensing alone.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from pcail.envs.usv import BatchedUSV, LayoutParams, USVReconEnv, sample_layout
from pcail.envs.usv.vec_env import USVVecEnv


def rate(step: Callable[[int], None], boats: int, seconds: float) -> float:
    """Boat-steps per second of ``step(t)`` called for about ``seconds``."""
    step(0)  # warm-up
    calls, start = 0, time.perf_counter()
    while (elapsed := time.perf_counter() - start) < seconds:
        for _ in range(50):
            step(calls)
            calls += 1
    return calls * boats / elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--boats", type=int, default=64)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    acts = np.clip(rng.uniform(-1, 1, (1000, args.boats, 2)) + 0.5, -1, 1)
    acts = acts.astype(np.float32)

    env = USVReconEnv()
    env.reset(seed=0)

    def single(t: int) -> None:
        *_, terminated, truncated, _ = env.step(acts[t % 1000, 0])
        if terminated or truncated:
            env.reset()

    venv = USVVecEnv(args.boats, seed=0)
    venv.reset()

    def vectorised(t: int) -> None:
        venv.step(acts[t % 1000])

    sim = BatchedUSV(args.boats)
    layouts = [sample_layout(rng, LayoutParams()) for _ in range(args.boats)]
    sim.reset(np.arange(args.boats), layouts)

    def bare(t: int) -> None:
        sim.step(acts[t % 1000])
        if t % 400 == 399:
            sim.reset(np.arange(args.boats), layouts)

    rows = [
        ("single env, USVReconEnv", rate(single, 1, args.seconds), "steps/s"),
        (
            f"{args.boats} boats, USVVecEnv",
            rate(vectorised, args.boats, args.seconds),
            "boat-steps/s",
        ),
        (
            f"{args.boats} boats, BatchedUSV.step",
            rate(bare, args.boats, args.seconds),
            "boat-steps/s",
        ),
    ]
    for name, value, unit in rows:
        print(f"{name:<28} {value:12,.0f} {unit}")


if __name__ == "__main__":
    main()
