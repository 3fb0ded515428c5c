"""The ``imitation`` library's GAIL on our Hopper pairs, in a virtual env of its own.

``imitation`` pins old gymnasium (0.29) and stable-baselines3 (2.2)
versions, so it cannot share this project's environment. :func:`ensure_venv`
creates one with ``python -m venv`` and pip, and lets it see this
environment's torch (a ``.pth`` file pointing at a folder of links to torch
alone) instead of downloading another; :func:`compare` writes a small script
(:data:`SCRIPT`) into that folder and runs it there on the same pairs,
budget and PPO settings as our GAIL speed run. Gymnasium 0.29 has no
``Hopper-v5``; the script uses ``Hopper-v4`` (same observation layout and
model). Any failure (no network, a resolver conflict, a crash) comes back as
``{"status": "failed", "error": ...}`` for the report, never as an exception.
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = (
    "imitation==1.0.1",
    "gymnasium[mujoco]==0.29.1",
    "mujoco==2.3.7",
    "numpy<2",
)
"""What the peer environment installs (torch comes from this environment)."""
INSTALL_TIMEOUT_S = 1800
RUN_TIMEOUT_S = 1800

SCRIPT = '''"""imitation's GAIL on the 2IWIL Hopper pairs; prints one JSON line."""
import json
import sys
import time

import gymnasium as gym
import imitation
import numpy as np
import stable_baselines3
import torch
from imitation.algorithms.adversarial.gail import GAIL
from imitation.data.types import Transitions
from imitation.data.wrappers import RolloutInfoWrapper
from imitation.rewards.reward_nets import BasicRewardNet
from imitation.util.networks import RunningNorm
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv

path, timesteps, seed, n_steps = sys.argv[1], *map(int, sys.argv[2:5])
torch.set_num_threads(1)
env_id = "Hopper-v4"
rows = np.load(path).astype(np.float32)
obs, acts = rows[:, :11], np.clip(rows[:, 11:], -1.0, 1.0)
demos = Transitions(
    obs=obs,
    acts=acts,
    infos=np.array([{}] * len(obs)),
    next_obs=obs,
    dones=np.zeros(len(obs), dtype=bool),
)
venv = DummyVecEnv([lambda: RolloutInfoWrapper(gym.make(env_id))])
venv.seed(seed)
hidden = [64, 64, 64]
learner = PPO(
    "MlpPolicy",
    venv,
    n_steps=n_steps,
    batch_size=64,
    n_epochs=10,
    learning_rate=3e-4,
    gamma=0.99,
    gae_lambda=0.95,
    policy_kwargs={
        "net_arch": {"pi": hidden, "vf": hidden},
        "activation_fn": torch.nn.Tanh,
    },
    seed=seed,
    device="cpu",
)
reward_net = BasicRewardNet(
    venv.observation_space,
    venv.action_space,
    hid_sizes=hidden,
    normalize_input_layer=RunningNorm,
)
trainer = GAIL(
    demonstrations=demos,
    demo_batch_size=256,
    gen_replay_buffer_capacity=n_steps,
    n_disc_updates_per_round=10,
    venv=venv,
    gen_algo=learner,
    reward_net=reward_net,
    allow_variable_horizon=True,
)
start = time.perf_counter()
trainer.train(timesteps)
wall = time.perf_counter() - start
env = gym.make(env_id)
ob, _ = env.reset(seed=seed + 100_000)
total, done = 0.0, False
while not done:
    act, _ = learner.predict(ob, deterministic=True)
    ob, rew, terminated, truncated, _ = env.step(act)
    total, done = total + float(rew), terminated or truncated
print(json.dumps({
    "status": "ok",
    "steps_per_s": learner.num_timesteps / wall,
    "timesteps": learner.num_timesteps,
    "wall_s": wall,
    "eval_return": total,
    "env_id": env_id,
    "version": imitation.__version__,
    "gymnasium": gym.__version__,
    "sb3": stable_baselines3.__version__,
}))
'''
"""The peer script; arguments: pairs file, timesteps, seed, PPO n_steps."""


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


def compare(
    venv: Path,
    pairs: Path,
    timesteps: int,
    ours: dict[str, Any],
    *,
    n_steps: int = 2048,
    seed: int = 0,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Run the peer script; its JSON result with ``ours`` beside it, or the error."""
    try:
        python = ensure_venv(venv, log)
    except PeerUnavailable as exc:
        return {"status": "failed", "error": f"install: {exc}", "ours": ours}
    script = venv / "imitation_gail.py"
    script.write_text(SCRIPT)
    cmd = [
        str(python),
        str(script),
        str(pairs),
        str(timesteps),
        str(seed),
        str(n_steps),
    ]
    try:
        proc = subprocess.run(
            cmd, capture_output=True, text=True, timeout=RUN_TIMEOUT_S
        )
    except subprocess.TimeoutExpired:
        return {"status": "failed", "error": "timed out", "ours": ours}
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        tail = " ".join(proc.stderr.strip().splitlines()[-3:])
        return {"status": "failed", "error": f"script: {tail}", "ours": ours}
    result = json.loads(lines[-1])
    log(f"imitation GAIL: {result['steps_per_s']:.0f} timesteps/s")
    return {**result, "ours": ours}
