"""The ``imitation`` library's GAIL, in a virtual environment of its own.

``imitation`` pins old gymnasium (0.29) and stable-baselines3 (2.2)
versions, so it cannot share this project's environment. :func:`ensure_venv`
creates one with ``python -m venv`` and pip, and lets it see this
environment's torch (a ``.pth`` file pointing at a folder of links to torch
alone) instead of downloading another. :func:`imitation_job` describes a run
as our GAIL would make it (the same arrays, budget, PPO settings, network
and discriminator budget) and :func:`run_job` runs the one peer script,
``peer_scripts/imitation_gail.py``, on it: ``pcail bench peer`` for learning,
:func:`compare` (``pcail bench speed``) for timesteps/s. Gymnasium 0.29 has
no v5 MuJoCo tasks; the script uses v4 (same observation layout and model).
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from collections.abc import Callable, Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from pcail.config import TrainConfig

PACKAGES = (
    "imitation==1.0.1",
    "gymnasium[mujoco]==0.29.1",
    "mujoco==2.3.7",
    "numpy<2",
)
"""What the peer environment installs (torch comes from this environment)."""
INSTALL_TIMEOUT_S = 1800
RUN_TIMEOUT_S = 4 * 3600

SCRIPT = Path(__file__).parent / "peer_scripts" / "imitation_gail.py"
"""The peer script: ``python imitation_gail.py JOB.json`` in the peer venv."""


class PeerUnavailable(RuntimeError):
    """The peer environment could not be made; the message says why."""


def _share_torch(venv: Path) -> None:
    """Make this environment's torch (and only it) importable in ``venv``."""
    dist = metadata.distribution("torch")
    shared = venv / "shared-torch"
    shared.mkdir(exist_ok=True)
    site = Path(str(dist.locate_file("")))
    tops = {Path(str(f)).parts[0] for f in dist.files or ()}
    for top in tops:
        source, link = site / top, shared / top
        if top != ".." and source.exists() and not link.exists():
            link.symlink_to(source)
    site_packages = next((venv / "lib").glob("python*/site-packages"))
    (site_packages / "pcail_shared_torch.pth").write_text(f"{shared}\n")


def ensure_venv(venv: Path, log: Callable[[str], None] = print) -> Path:
    """The peer environment's python, creating and installing it if needed.

    Raises:
        PeerUnavailable: When venv creation or pip fails (pip's last lines).
    """
    python = venv / "bin" / "python"
    marker = venv / "pcail-installed.txt"
    if marker.is_file() and marker.read_text().split() == list(PACKAGES):
        return python
    log(f"creating {venv} and installing {' '.join(PACKAGES)} (minutes)")
    steps = [
        [sys.executable, "-m", "venv", str(venv)],
        [str(python), "-m", "pip", "install", "-q", *PACKAGES],
    ]
    for i, cmd in enumerate(steps):
        try:
            proc = subprocess.run(
                cmd, capture_output=True, text=True, timeout=INSTALL_TIMEOUT_S
            )
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise PeerUnavailable(f"{' '.join(cmd[:4])}: {exc}") from exc
        (venv / "install.log").open("a").write(proc.stdout + proc.stderr)
        if proc.returncode != 0:
            tail = " ".join((proc.stderr or proc.stdout).strip().splitlines()[-3:])
            raise PeerUnavailable(f"{' '.join(cmd[:4])} failed: {tail}")
        if i == 0:
            _share_torch(venv)
    marker.write_text("\n".join(PACKAGES))
    return python


def demo_arrays(data: Path, env_id: str, out: Path) -> Path:
    """Our loaded demonstrations as a plain ``.npz`` for the peer script."""
    from pcail.data.loading import load_dataset
    from pcail.trainer.setup import spaces_of

    dataset = load_dataset(str(data), env_id=env_id)
    _, act_space = spaces_of(env_id)
    obs = np.asarray(dataset.obs, dtype=np.float32)
    nxt = obs if dataset.next_obs is None else np.asarray(dataset.next_obs)
    nxt = np.where(np.isfinite(nxt), nxt, obs)
    dones = (
        np.zeros(len(obs)) if dataset.terminals is None else dataset.terminals
    ).astype(bool)
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(
        out,
        obs=obs,
        acts=np.clip(dataset.acts, act_space.low, act_space.high),
        next_obs=nxt,
        dones=dones,
    )
    return out


DISC_BUDGET = {
    "batch_size": "disc_batch_size",
    "updates": "disc_updates",
    "lr": "disc_lr",
}
"""The peer script's discriminator budget keys and the AlgoParams they read."""


def disc_budget(params: Mapping[str, Any]) -> dict[str, Any]:
    """The discriminator budget of method parameters (an AlgoParams as a dict,
    or one stored in a run's config)."""
    return {key: params.get(field) for key, field in DISC_BUDGET.items()}


def without_reward_scale(ppo: Mapping[str, Any]) -> dict[str, Any]:
    """PPO settings without ``norm_reward``, the scale of our learned reward:
    the library feeds PPO its raw reward, true-reward PPO always scales it, so
    neither side's job depends on that field."""
    return {k: v for k, v in ppo.items() if k != "norm_reward"}


def imitation_job(config: TrainConfig, run_dir: Path) -> dict[str, Any]:
    """The peer script's job for the run our GAIL makes of ``config``.

    Raises:
        ValueError: ``config`` has a gradient penalty, which the library's GAIL
            has not, so the two sides would not run the same method.
    """
    from pcail.algorithms.networks import HIDDEN

    if config.params.disc_grad_penalty:
        raise ValueError(
            "params.disc_grad_penalty: the imitation library's GAIL has no "
            f"gradient penalty, so {config.env_id} with "
            f"{config.params.disc_grad_penalty} is not a like-for-like peer job"
        )

    return {
        "env_id": config.env_id,
        "data": str(
            demo_arrays(Path(config.dataset), config.env_id, run_dir / "demos.npz")
        ),
        # whole iterations, as ours rounds up (the library rounds down)
        "timesteps": config.n_iterations * config.steps_per_iteration,
        "seed": config.seed,
        "hidden": list(HIDDEN),
        "ppo": without_reward_scale(dataclasses.asdict(config.ppo_params)),
        "disc": disc_budget(dataclasses.asdict(config.params)),
        "eval_every": config.eval_every,
        "eval_episodes": config.eval_episodes,
        "out": str(run_dir / "result.json"),
    }


def run_job(python: Path, job: dict[str, Any], run_dir: Path) -> dict[str, Any]:
    """Run the peer script on ``job`` in ``run_dir``; its result.

    Raises:
        RuntimeError: the script failed or timed out (its last lines).
    """
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "job.json").write_text(json.dumps(job, indent=1))
    with (run_dir / "log.txt").open("w") as log:
        try:
            proc = subprocess.run(
                [str(python), str(SCRIPT), str(run_dir / "job.json")],
                stdout=log,
                stderr=subprocess.STDOUT,
                timeout=RUN_TIMEOUT_S,
            )
        except subprocess.TimeoutExpired as exc:
            raise RuntimeError(
                f"imitation script timed out after {exc.timeout} s"
            ) from exc
    if proc.returncode != 0:
        tail = (run_dir / "log.txt").read_text().strip().splitlines()[-3:]
        raise RuntimeError(f"imitation script failed: {' '.join(tail)}")
    return json.loads(Path(job["out"]).read_text())


def compare(
    venv: Path,
    pairs: Path,
    timesteps: int,
    ours: dict[str, Any],
    *,
    seed: int = 0,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """The library's GAIL on the Hopper pairs at our Hopper settings, one
    evaluation at the end; its rate with ``ours`` beside it, or the error.
    Never raises: a failure is ``{"status": "failed", "error": ...}``."""
    try:
        python = ensure_venv(venv, log)
        config = TrainConfig(
            algo="gail",
            env_id="Hopper-v5",
            dataset=str(pairs),
            seed=seed,
            total_timesteps=timesteps,
            device="cpu",
        )
        config = dataclasses.replace(config, eval_every=config.n_iterations)
        result = run_job(
            python, imitation_job(config, venv / "speed-run"), venv / "speed-run"
        )
    except (PeerUnavailable, RuntimeError, OSError) as exc:
        return {"status": "failed", "error": str(exc), "ours": ours}
    versions = result["versions"]
    out = {
        "status": "ok",
        "steps_per_s": result["timesteps"] / (result["wall_s"] - result["eval_s"]),
        "timesteps": result["timesteps"],
        "wall_s": result["wall_s"],
        "eval_return": result["score"],
        "env_id": result["env_id"],
        "version": versions["imitation"],
        "gymnasium": versions["gymnasium"],
        "sb3": versions["sb3"],
        "ours": ours,
    }
    log(f"imitation GAIL: {out['steps_per_s']:.0f} timesteps/s")
    return out
