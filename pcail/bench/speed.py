"""``pcail bench speed``: training timesteps per second of every method.

On Hopper-v5 (the 2IWIL pairs, 20 % labeled) and on the USV task (the
simulated operators), each method trains for the same fixed budget with the
task's default PPO settings, one torch thread, one after another in this
process; the rate is ``timesteps / training-loop wall time`` (collection,
learned reward, discriminator and score updates, PPO; set-up such as the
confidence pre-training is reported apart). ``gail`` and ``pcail`` run twice,
first and last (ABBA), so that a drift of the machine's load hits both alike;
their rate is the mean of the two. The raw environment step rate (random
actions through the same vectorised env, no learning) is the ceiling. BC
methods take no environment steps; their gradient steps per second are shown.

PCAIL's overhead over GAIL is ``rate_gail / rate_pcail - 1`` (budget: 15 %).

Whole-process rates (:func:`whole_process`): ``pcail train`` as a fresh
process on Hopper-v5 (2IWIL pairs, :data:`WHOLE_TIMESTEPS` timesteps, task
defaults, evaluations included), timesteps over the process's wall time, for
``gail`` and ``pcail`` in the order gail, pcail, pcail, gail, set against raw
Hopper-v5 stepping (one env, random actions, no learning) measured before and
after in the same call: the target is ``gail >= 0.4 raw`` and
``pcail >= 0.85 gail``.
The ``imitation`` library's GAIL runs on the same pairs and budget in a
virtual environment of its own (:mod:`pcail.bench.imitation_peer`), between
two runs of our GAIL. The environment's rate is measured before and after
each task's runs, and the machine's load average is recorded.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pcail.bench.datasets import dataset_path
from pcail.bench.suites import USV_OPERATORS, DatasetSpec, pairs_dataset
from pcail.config import ALGORITHMS, PPO_DEFAULTS, AlgoParams, TrainConfig

HOPPER = pairs_dataset("hopper", "Hopper-v5")
TASKS: tuple[DatasetSpec, ...] = (HOPPER, USV_OPERATORS)
BC_STEPS = 2000
"""Gradient steps of the BC methods in a speed run."""
WHOLE_TIMESTEPS = 61_440
"""Budget of a whole-process run (30 iterations of 2048)."""


def env_step_rate(env_id: str, steps: int, seed: int = 0) -> float:
    """Transitions per second of the task's training vec env under random actions."""
    import gymnasium as gym

    from pcail.trainer.setup import make_vec_env

    n_envs = PPO_DEFAULTS[env_id].n_envs
    venv = make_vec_env(env_id, n_envs, seed)
    rng = np.random.default_rng(seed)
    space = venv.action_space
    assert isinstance(space, gym.spaces.Box)
    low, high = space.low, space.high
    venv.reset()
    calls = max(1, steps // n_envs)
    start = time.perf_counter()
    for _ in range(calls):
        venv.step(rng.uniform(low, high, (n_envs, *low.shape)).astype(np.float32))
    elapsed = time.perf_counter() - start
    venv.close()
    return calls * n_envs / elapsed


def raw_env_rate(env_id: str, steps: int, seed: int = 0) -> float:
    """Steps per second of one plain env under random actions (no learning)."""
    from pcail.envs.factory import make_env

    env = make_env(env_id)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    elapsed = time.perf_counter() - start
    env.close()
    return steps / elapsed


def process_rate(algo: str, env_id: str, dataset: Path, timesteps: int) -> float:
    """Timesteps per second of a whole ``pcail train`` process, start to exit."""
    import subprocess
    import sys

    with tempfile.TemporaryDirectory() as out:
        cmd = [
            sys.executable,
            "-m",
            "pcail.cli.main",
            "train",
            "--algo",
            algo,
            "--env",
            env_id,
            "--dataset",
            str(dataset),
            "--total-timesteps",
            str(timesteps),
            "--device",
            "cpu",
            "--out",
            out,
        ]
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        return timesteps / (time.perf_counter() - start)


def whole_process(
    root: Path, timesteps: int = WHOLE_TIMESTEPS, log: Any = print
) -> dict[str, Any]:
    """Raw stepping, then gail, pcail, pcail, gail as processes, then raw again."""
    env_id, path = HOPPER.env_id, dataset_path(HOPPER, root)
    raw = [raw_env_rate(env_id, 20_000)]
    runs: dict[str, list[float]] = {"gail": [], "pcail": []}
    for algo in ("gail", "pcail", "pcail", "gail"):
        runs[algo].append(process_rate(algo, env_id, path, timesteps))
        log(f"whole process {algo}: {runs[algo][-1]:.0f} timesteps/s")
    raw.append(raw_env_rate(env_id, 20_000))
    rate = {algo: float(np.mean(v)) for algo, v in runs.items()}
    return {
        "env_id": env_id,
        "timesteps": timesteps,
        "raw_env": float(np.mean(raw)),
        "raw_env_runs": raw,
        "runs": runs,
        **rate,
        "gail_vs_raw": rate["gail"] / float(np.mean(raw)),
        "pcail_vs_gail": rate["pcail"] / rate["gail"],
    }


def method_rate(
    algo: str, env_id: str, dataset: Path, timesteps: int
) -> dict[str, Any]:
    """One speed run: loop rate, set-up seconds, or the error that stopped it."""
    from pcail.algorithms.base import MethodError
    from pcail.training import run

    config = TrainConfig(
        algo=algo,
        env_id=env_id,
        dataset=str(dataset),
        total_timesteps=timesteps,
        eval_every=10_000,
        eval_episodes=1,
        checkpoint_every=0,
        device="cpu",
        params=AlgoParams(bc_steps=BC_STEPS, bc_eval_every=BC_STEPS),
    )
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        try:
            result = run(config, out_dir=out)
        except MethodError as exc:
            return {"error": str(exc)}
        total = time.perf_counter() - start
    if result.timesteps == 0:
        return {"grad_steps_per_s": BC_STEPS / result.wall_s, "setup_s": total}
    return {
        "steps_per_s": result.timesteps / result.wall_s,
        "setup_s": total - result.wall_s,
        "timesteps": result.timesteps,
        "iterations": result.iterations,
        "score": result.score,
    }


def _order(methods: Sequence[str]) -> list[str]:
    middle = [m for m in methods if m not in ("gail", "pcail")]
    return ["gail", "pcail", *middle, "pcail", "gail"]


def _merge(runs: list[dict[str, Any]]) -> dict[str, Any]:
    if len(runs) == 1 or "steps_per_s" not in runs[0]:
        return runs[0]
    return {
        **runs[-1],
        "steps_per_s": float(np.mean([r["steps_per_s"] for r in runs])),
        "runs": [r["steps_per_s"] for r in runs],
    }


def measure(
    root: str | Path,
    *,
    timesteps: int = 20_480,
    methods: Sequence[str] = ALGORITHMS,
    imitation: bool = True,
    log: Any = print,
) -> dict[str, Any]:
    """Measure everything (module docstring); write ``speed.json`` and ``speed.md``."""
    root = Path(root)
    out: dict[str, Any] = {
        "measured_at": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "timesteps": timesteps,
        "env_rate": {},
        "env_rate_runs": {},
        "methods": {},
        "pcail_overhead": {},
    }
    loads = [os.getloadavg()[0]]
    for spec in TASKS:
        env_id, path = spec.env_id, dataset_path(spec, root)
        ceiling = [env_step_rate(env_id, timesteps)]
        runs: dict[str, list[dict[str, Any]]] = {}
        for algo in _order(methods):
            res = method_rate(algo, env_id, path, timesteps)
            runs.setdefault(algo, []).append(res)
            loads.append(os.getloadavg()[0])
            log(f"{env_id} {algo}: {json.dumps(res)}")
        ceiling.append(env_step_rate(env_id, timesteps))
        out["env_rate"][env_id] = float(np.mean(ceiling))
        out["env_rate_runs"][env_id] = ceiling
        log(f"{env_id}: environment alone {ceiling} steps/s")
        merged = {m: _merge(runs[m]) for m in methods if m in runs}
        out["methods"][env_id] = merged
        gail, pcail = merged.get("gail", {}), merged.get("pcail", {})
        if "steps_per_s" in gail and "steps_per_s" in pcail:
            out["pcail_overhead"][env_id] = (
                gail["steps_per_s"] / pcail["steps_per_s"] - 1
            )
    out["whole_process"] = whole_process(root, log=log)
    loads.append(os.getloadavg()[0])
    if imitation:
        out["imitation"] = _versus_imitation(root, timesteps, log)
        loads.append(os.getloadavg()[0])
    out["load_range"] = [min(loads), max(loads)]
    out["cpus"] = os.cpu_count()
    root.mkdir(parents=True, exist_ok=True)
    (root / "speed.json").write_text(json.dumps(out, indent=1))
    (root / "speed.md").write_text("\n".join(speed_markdown(out)) + "\n")
    return out


def _versus_imitation(root: Path, timesteps: int, log: Any) -> dict[str, Any]:
    """Our GAIL, the library's, ours again (so a load drift hits both alike)."""
    from pcail.bench.imitation_peer import compare

    pairs = dataset_path(HOPPER, root)
    before = method_rate("gail", HOPPER.env_id, pairs, timesteps)
    peer = compare(root / "imitation-venv", pairs, timesteps, {}, log=log)
    after = method_rate("gail", HOPPER.env_id, pairs, timesteps)
    return {**peer, "ours": _merge([before, after])}


def _num(x: Any, digits: int = 0) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def speed_markdown(data: dict[str, Any]) -> list[str]:
    """The speed results as report lines."""
    envs = list(data["methods"])
    lines = [
        f"Measured {data['measured_at']}, {data['timesteps']} timesteps per run, "
        "one torch thread, runs one after another; timesteps/s of the training "
        "loop (set-up apart). BC: gradient steps/s (it takes no environment steps)."
        + (
            f" 1-minute load average during the runs: {data['load_range'][0]:.1f}"
            f"-{data['load_range'][1]:.1f} on {data['cpus']} cores: with other "
            "work on the machine, compare figures of one invocation only."
            if "load_range" in data
            else ""
        ),
        "",
        "| method | " + " | ".join(f"{e} steps/s | set-up s" for e in envs) + " |",
        "|---|" + "---|---|" * len(envs),
        "| environment alone (ceiling) | "
        + " | ".join(f"{_num(data['env_rate'][e])} | -" for e in envs)
        + " |",
    ]
    methods = list(dict.fromkeys(m for e in envs for m in data["methods"][e]))
    for m in methods:
        cells = []
        for e in envs:
            r = data["methods"][e].get(m, {})
            if "error" in r:
                cells += ["not applicable", "-"]
            elif "grad_steps_per_s" in r:
                cells += [
                    f"{_num(r['grad_steps_per_s'])} grad/s",
                    _num(r["setup_s"], 1),
                ]
            else:
                rate = _num(r.get("steps_per_s"))
                if "runs" in r:
                    rate += f" ({', '.join(_num(x) for x in r['runs'])})"
                cells += [rate, _num(r.get("setup_s"), 1)]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    lines.append("")
    for e, o in data["pcail_overhead"].items():
        lines.append(
            f"- PCAIL overhead over GAIL on {e}: {100 * o:+.1f} % (budget +15 %)."
        )
    whole = data.get("whole_process")
    if whole is not None:
        lines += ["", *whole_process_lines(whole)]
    peer = data.get("imitation")
    if peer is not None:
        lines += ["", *imitation_lines(peer)]
    return lines


def imitation_lines(peer: dict[str, Any]) -> list[str]:
    """The ``imitation`` comparison in words."""
    if peer.get("status") != "ok":
        return [
            "- `imitation` library's GAIL: not measured: "
            f"{peer.get('error', 'unknown error')}"
        ]
    ours = peer.get("ours", {})
    runs = ", ".join(_num(x) for x in ours.get("runs", ()))
    return [
        f"- `imitation` {peer['version']} GAIL ({peer['env_id']}, "
        f"gymnasium {peer['gymnasium']}, SB3 {peer['sb3']}) on the same pairs and "
        f"budget: {peer['steps_per_s']:.0f} timesteps/s, eval return "
        f"{peer['eval_return']:.1f}; ours (Hopper-v5): "
        f"{_num(ours.get('steps_per_s'))} timesteps/s"
        + (f" (runs: {runs})" if runs else "")
        + f", eval return {_num(ours.get('score'), 1)}.",
    ]


def whole_process_lines(whole: dict[str, Any]) -> list[str]:
    """The whole-process rates against raw stepping, in words."""
    gail, pcail = whole["gail_vs_raw"], whole["pcail_vs_gail"]
    return [
        f"- Whole `pcail train` processes on {whole['env_id']} "
        f"({whole['timesteps']} timesteps, set-up and evaluations included): "
        f"gail {whole['gail']:.0f} timesteps/s "
        f"({', '.join(_num(x) for x in whole['runs']['gail'])}), pcail "
        f"{whole['pcail']:.0f} ({', '.join(_num(x) for x in whole['runs']['pcail'])});"
        f" raw {whole['env_id']} stepping with random actions "
        f"{whole['raw_env']:.0f} steps/s.",
        f"- gail reaches {gail:.2f} of raw stepping (target 0.40: "
        f"{'met' if gail >= 0.4 else 'NOT met'}); pcail runs at {pcail:.2f} of "
        f"gail's rate (target 0.85: {'met' if pcail >= 0.85 else 'NOT met'}).",
    ]
