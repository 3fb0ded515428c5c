"""``pcail bench peer``: our trainer beside the ``imitation`` library, same job.

A cell is (task, side, seed). Every side gets the same demonstrations (the
arrays our loader produces, actions clipped to the action space), budget,
PPO settings (the task's :data:`~pcail.config.PPO_DEFAULTS`), network size
(3 x 64 tanh) and evaluation protocol (every ``eval_every`` iterations,
``eval_episodes`` deterministic and as many stochastic episodes, episode
``i`` seeded ``seed + 100_000 + i``; score = mean deterministic return of
the last 5 evaluations). Sides:

- ``ours``: :func:`pcail.training.run` with ``algo="gail"``;
- ``imitation``: the library's GAIL (``peer_scripts/imitation_gail.py`` in
  its own virtual environment, :func:`pcail.bench.imitation_peer.ensure_venv`)
  with our discriminator budget (``disc_updates`` steps of
  ``disc_batch_size`` per class per iteration, Adam at ``disc_lr``);
- ``ppo``: the generator alone on the true reward (our PPO settings), and
  ``ppo-legacy`` the same under :data:`LEGACY_PPO`, the settings before the
  trust-region guard, for the before/after curves; ``ppo-zoo`` the same
  under :data:`ZOO_PPO`, rl-baselines3-zoo's recipe for the task, on our
  code (its time-feature wrapper left out: demonstrations carry no time).

Each finished cell is one small JSON file ``<root>/<task>/<side>/s<seed>.json``
(config, score, wall time and the per-iteration curve of the keys the report
reads; :class:`pcail.bench.store.CellRecords`), committed so that any clone
resumes; run folders and the peer venv stay under ``runs/`` (ignored). The
cells run in the suites' worker pool (:func:`pcail.bench.runner.run_parallel`).
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pcail.bench.datasets import dataset_path
from pcail.bench.runner import run_parallel
from pcail.bench.store import CellRecords, comparable
from pcail.bench.suites import PENDULUM_PNGAIL, DatasetSpec, pairs_dataset
from pcail.config import PPO_DEFAULTS, AlgoParams, PPOParams, TrainConfig

CURVE_KEYS = (
    "time/timesteps",
    "eval/return_mean",
    "eval/return_stochastic_mean",
    "gen/approx_kl",
    "gen/std",
    "disc/policy_median",
)
"""The per-iteration keys a cell keeps."""
SIDES = ("ours", "imitation", "ppo", "ppo-legacy", "ppo-zoo")
RUN_ROOT = Path("runs/bench/peer")
"""Run folders, generated datasets and the peer venv (not committed)."""

LEGACY_PPO: dict[str, PPOParams] = {
    "Pendulum-v1": PPOParams(
        n_envs=4,
        n_steps=256,
        learning_rate=1e-3,
        gamma=0.9,
        use_sde=True,
        sde_sample_freq=4,
    ),
    "Hopper-v5": PPOParams(),
    "HalfCheetah-v5": PPOParams(),
}
"""PPO defaults before the trust-region guard (1 x 2048, minibatch 64, no KL
limit on MuJoCo): the 'before' of the true-reward curves."""

ZOO_PPO: dict[str, PPOParams] = {
    "Swimmer-v5": PPOParams(gamma=0.9999, norm_reward=False),
}
"""rl-baselines3-zoo's PPO recipe (``hyperparams/ppo.yml``, Swimmer-v3: SB3's
defaults, 1 x 2048, minibatch 64, gamma 0.9999, observations normalised and
the reward not; its model card reports 282 +- 12 at 1M)."""


@dataclasses.dataclass(frozen=True)
class PeerTask:
    """One dataset on its task with a budget and the sides that run on it."""

    dataset: DatasetSpec
    total_timesteps: int
    sides: tuple[str, ...]
    expert_return: float | None = None

    @property
    def key(self) -> str:
        return self.dataset.key


def expert_dataset(task: str, env_id: str) -> DatasetSpec:
    """Ten clean episodes of the project's committed expert."""
    return DatasetSpec(
        f"{task}-expert",
        env_id,
        "generated",
        f"{task}-noise",
        "10 episodes of the project's expert, no noise",
        options=(("n_per_level", 10), ("noise_stds", (0.0,))),
    )


def _expert_return(env_id: str) -> float:
    from pcail.experts.policy import load_records

    return float(load_records()[env_id]["return_mean"])


def peer_tasks() -> tuple[PeerTask, ...]:
    """The benchmark's tasks (issue 14): parity on two tasks, the expert check."""
    return (
        PeerTask(PENDULUM_PNGAIL, 200_000, SIDES),
        PeerTask(pairs_dataset("hopper", "Hopper-v5"), 1_000_000, SIDES),
        PeerTask(
            expert_dataset("hopper", "Hopper-v5"),
            1_000_000,
            ("ours", "imitation"),
            _expert_return("Hopper-v5"),
        ),
        PeerTask(
            expert_dataset("halfcheetah", "HalfCheetah-v5"),
            1_000_000,
            ("ours",),
            _expert_return("HalfCheetah-v5"),
        ),
        PeerTask(
            expert_dataset("swimmer", "Swimmer-v5"),
            1_000_000,
            ("ours", "ppo", "ppo-zoo"),
            _expert_return("Swimmer-v5"),
        ),
    )


@dataclasses.dataclass(frozen=True)
class Cell:
    task: PeerTask
    side: str
    seed: int

    @property
    def cell_id(self) -> str:
        return f"{self.task.key}/{self.side}/s{self.seed}"

    def path(self, root: Path) -> Path:
        return CellRecords(root).path(self.cell_id)


def cells(
    tasks: Sequence[PeerTask], sides: Sequence[str], seeds: Sequence[int]
) -> list[Cell]:
    """Seed-major: every task and side at seed 0 first."""
    return [
        Cell(task, side, seed)
        for seed in seeds
        for task in tasks
        for side in task.sides
        if side in sides
    ]


def train_config(cell: Cell, data: Path) -> TrainConfig:
    """Our GAIL's config of a cell (the imitation side reads the same fields).

    On a task with an ``imitation`` side ours runs without a gradient penalty,
    whatever the task's default (:data:`~pcail.config.DISC_GRAD_PENALTY`):
    the library's GAIL has none, so both sides run the same method."""
    beside_library = "imitation" in cell.task.sides
    return TrainConfig(
        algo="gail",
        params=AlgoParams(disc_grad_penalty=0.0) if beside_library else AlgoParams(),
        env_id=cell.task.dataset.env_id,
        dataset=str(data),
        seed=cell.seed,
        total_timesteps=cell.task.total_timesteps,
        eval_stochastic=True,
        record_all_episodes=False,
        device="cpu",
        tags=("bench", "peer", cell.cell_id),
    )


def _curve(rows: list[dict[str, float]]) -> list[dict[str, float]]:
    return [{k: r[k] for k in CURVE_KEYS if k in r} for r in rows]


def run_ours(cell: Cell, data: Path, run_dir: Path) -> dict[str, Any]:
    from pcail.training import run

    config = train_config(cell, data)
    result = run(config, out_dir=run_dir, resume=True)
    rows = [json.loads(line) for line in (run_dir / "metrics.jsonl").open()]
    return {
        "config": config.to_dict(),
        "score": result.score,
        "iterations": result.iterations,
        "timesteps": result.timesteps,
        "wall_s": result.wall_s,
        "curve": _curve(rows),
    }


def run_imitation(cell: Cell, data: Path, run_dir: Path) -> dict[str, Any]:
    from pcail.bench.imitation_peer import ensure_venv, imitation_job, run_job

    python = ensure_venv(RUN_ROOT / "imitation-venv")
    job = imitation_job(train_config(cell, data), run_dir)
    result = run_job(python, job, run_dir)
    return {"config": job, **{k: v for k, v in result.items() if k != "status"}}


def run_ppo(cell: Cell, run_dir: Path) -> dict[str, Any]:
    """The generator alone on the true reward, evaluated like every side.

    The true reward is scaled (VecNormalize), whatever ``norm_reward`` says of
    the learned one (unscaled, Hopper's true-reward PPO, seed 0, ended at 719
    against 3550 scaled), except on the ``ppo-zoo`` side, whose recipe says."""
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    from pcail.trainer.evaluation import Evaluator, run_score
    from pcail.trainer.setup import make_ppo, make_vec_env, seed_everything

    env_id = cell.task.dataset.env_id
    ppo = ppo_of(cell)
    seed_everything(cell.seed)
    cfg = TrainConfig(
        algo="gail",
        env_id=env_id,
        dataset="-",
        seed=cell.seed,
        total_timesteps=cell.task.total_timesteps,
        ppo=ppo,
    )
    norm_reward = ppo.norm_reward if cell.side == "ppo-zoo" else True
    venv = VecNormalize(
        make_vec_env(env_id, ppo.n_envs, cell.seed),
        norm_reward=norm_reward,
        gamma=ppo.gamma,
    )
    model = make_ppo(venv, ppo, cell.seed, torch.device("cpu"))
    evaluator = Evaluator(env_id, cfg.eval_episodes, cell.seed)
    rows, evals, wall = [], [], 0.0
    try:
        for k in range(cfg.n_iterations):
            start = time.perf_counter()
            model.learn(cfg.steps_per_iteration, reset_num_timesteps=False)
            wall += time.perf_counter() - start
            values = model.logger.name_to_value
            row = {
                "time/timesteps": float(model.num_timesteps),
                "gen/approx_kl": float(values.get("train/approx_kl", np.nan)),
                "gen/std": float(values.get("train/std", np.nan)),
            }
            if (k + 1) % cfg.eval_every == 0 or k + 1 == cfg.n_iterations:

                def policy(obs: np.ndarray, det: bool = True) -> np.ndarray:
                    return model.predict(obs, deterministic=det)[0]

                def normalize(obs: np.ndarray) -> np.ndarray:
                    return np.asarray(venv.normalize_obs(obs))

                result = evaluator(policy, normalize)
                sampled = evaluator(lambda o: policy(o, False), normalize)
                evals.append(float(np.mean(result.returns)))
                row["eval/return_mean"] = evals[-1]
                row["eval/return_stochastic_mean"] = float(np.mean(sampled.returns))
            rows.append(row)
    finally:
        evaluator.close()
    return {
        "config": {
            "env_id": env_id,
            "ppo": {**dataclasses.asdict(ppo), "norm_reward": norm_reward},
            "true_reward": 1,
        },
        "score": run_score(evals),
        "iterations": cfg.n_iterations,
        "timesteps": int(model.num_timesteps),
        "wall_s": wall,
        "curve": rows,
    }


def ppo_of(cell: Cell) -> PPOParams:
    """The PPO settings a cell runs with."""
    env_id = cell.task.dataset.env_id
    if cell.side == "ppo-zoo":
        return ZOO_PPO[env_id]
    return LEGACY_PPO[env_id] if cell.side == "ppo-legacy" else PPO_DEFAULTS[env_id]


def cell_settings(cell: Cell) -> dict[str, Any]:
    """What a cell's result depends on besides its seed and budget: its PPO
    settings (``norm_reward`` on our side only), (the GAIL sides) the
    discriminator budget and (ours) the discriminator's gradient penalty and
    how terminations are treated (``episode_ends``; ``"zero"`` where the task
    never terminates)."""
    from pcail.bench.imitation_peer import disc_budget, without_reward_scale

    out: dict[str, Any] = {"ppo": dataclasses.asdict(ppo_of(cell))}
    if cell.side != "ours":  # norm_reward is the scale of our learned reward
        out["ppo"] = without_reward_scale(out["ppo"])
    if cell.side in ("ours", "imitation"):
        params = train_config(cell, Path("-")).params
        out["disc"] = disc_budget(dataclasses.asdict(params))
        if cell.side == "ours":
            out["grad_penalty"] = params.disc_grad_penalty
            config = train_config(cell, Path("-"))
            out["episode_ends"] = config.episode_ends if config.absorbing else "zero"
    return out


def stored_settings(record: dict[str, Any]) -> dict[str, Any]:
    """:func:`cell_settings` as a stored cell recorded them."""
    from pcail.bench.imitation_peer import disc_budget, without_reward_scale

    config = comparable(record.get("config", {}))  # fields added since: filled
    out: dict[str, Any] = {"ppo": config.get("ppo")}
    if "params" not in config and isinstance(out["ppo"], dict):  # not ours
        out["ppo"] = without_reward_scale(out["ppo"])
    if "disc" in config:  # the imitation side's job
        out["disc"] = config["disc"]
    elif "params" in config:  # our TrainConfig
        out["disc"] = disc_budget(config["params"])
        out["grad_penalty"] = config["params"]["disc_grad_penalty"]
        out["episode_ends"] = config.get("episode_ends", "zero")  # dropped: "zero"
    return out


def is_current(cell: Cell, record: dict[str, Any] | None) -> bool:
    """Whether ``record`` (a cell's stored record, None if there is none) was
    measured under the settings the cell would run with now."""
    return record is not None and stored_settings(record) == cell_settings(cell)


def stored_record(cell: Cell, root: Path) -> dict[str, Any] | None:
    """A cell's stored record, or None."""
    return CellRecords(root).read(cell.cell_id)


def run_cell(job: tuple[Cell, str, str]) -> tuple[str, dict[str, Any] | str]:
    """One cell in a worker process: its record, or the error text."""
    cell, root, run_root = job
    run_dir = Path(run_root) / cell.cell_id
    try:
        data = dataset_path(cell.task.dataset, Path(run_root))
        if cell.side == "ours":
            record = run_ours(cell, data, run_dir)
        elif cell.side == "imitation":
            record = run_imitation(cell, data, run_dir)
        else:
            record = run_ppo(cell, run_dir)
    except Exception as exc:  # a failed cell is reported and the rest go on
        return cell.cell_id, f"{type(exc).__name__}: {exc}"
    CellRecords(root).write(cell.cell_id, record)
    return cell.cell_id, record


def run_cells(
    todo: Sequence[Cell],
    root: Path,
    *,
    jobs: int = 2,
    run_root: Path = RUN_ROOT,
    log: Callable[[str], None] = print,
) -> dict[str, str]:
    """Run the cells not stored yet, or stored under other settings (their run
    folders are removed first, so nothing resumes from a stale checkpoint), in
    ``jobs`` processes; returns the failures."""
    missing = [c for c in todo if not is_current(c, stored_record(c, root))]
    stale = [c for c in missing if c.path(root).is_file()]
    for cell in stale:
        shutil.rmtree(Path(run_root) / cell.cell_id, ignore_errors=True)
    done = len(todo) - len(missing)
    log(
        f"{done} of {len(todo)} cells stored; running {len(missing)}"
        + (f" ({len(stale)} stored under earlier settings)" if stale else "")
    )
    failures: dict[str, str] = {}
    if not missing:
        return failures
    from tqdm import tqdm

    args = [(c, str(root), str(run_root)) for c in missing]
    with tqdm(total=len(missing), desc="peer cells", unit="cell") as bar:
        for cell_id, out in run_parallel(run_cell, args, jobs, bar):
            if isinstance(out, str):
                failures[cell_id] = out
                log(f"{cell_id}: failed: {out}")
            else:
                log(f"{cell_id}: score {out['score']:.1f} in {out['wall_s']:.0f} s")
    return failures


def run_score_of(curve: Sequence[dict[str, float]], key: str) -> float:
    """The mean of the last 5 values of ``key`` in a curve (NaN if none)."""
    values = [r[key] for r in curve if key in r]
    return float(np.mean(values[-5:])) if values else float("nan")


def load_cells(
    root: Path, tasks: Sequence[PeerTask]
) -> tuple[dict[str, dict[str, Any]], list[str]]:
    """The stored records of ``tasks`` by cell id that match today's settings,
    and the ids of those stored under earlier settings (left out)."""
    by_key = {t.key: t for t in tasks}
    store = CellRecords(root)
    records: dict[str, dict[str, Any]] = {}
    stale: list[str] = []
    for cell_id in store.cell_ids("*/*/s*"):
        task_key, side, seed = cell_id.split("/")
        task = by_key.get(task_key)
        if task is None or side not in task.sides:
            continue
        cell = Cell(task, side, int(seed.removeprefix("s")))
        record = store.read(cell_id)
        if record is not None and is_current(cell, record):
            records[cell.cell_id] = record
        else:
            stale.append(cell.cell_id)
    return records, stale
