"""The ``imitation`` library's GAIL under our evaluation protocol; run in its venv.

Not imported by ``pcail``: :mod:`pcail.bench.peer` runs this file with the
peer environment's python (``imitation`` 1.0.1, gymnasium 0.29, SB3 2.2) as
``python imitation_gail.py JOB.json``. The job gives the task, the
demonstrations (an ``.npz`` of ``obs``, ``acts``, ``next_obs``, ``dones``
written from our loaded dataset, so both sides read the same arrays), the
budget, the PPO settings and the discriminator budget of our GAIL. The
library's own recipe is kept: ``BasicRewardNet`` with a ``RunningNorm``
input layer, the policy's observations normalised by the library's
``NormalizeFeaturesExtractor`` (also ``RunningNorm``), reward
``-log sigmoid(-logit)``, no reward scaling. Every ``eval_every`` rounds
(one round = one PPO rollout of ``n_envs * n_steps``), ``eval_episodes``
deterministic and as many stochastic episodes on a separate env, episode
``i`` seeded ``seed + 100000 + i`` (our protocol). Writes one JSON file.
"""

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
from imitation.policies.base import NormalizeFeaturesExtractor
from imitation.rewards.reward_nets import BasicRewardNet
from imitation.util.networks import RunningNorm
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv

EVAL_SEED_OFFSET = 100_000
OLD_IDS = {
    "Hopper-v5": "Hopper-v4",
    "HalfCheetah-v5": "HalfCheetah-v4",
    "Walker2d-v5": "Walker2d-v4",
    "Swimmer-v5": "Swimmer-v4",
}


def episodes(env_id, policy, n, seed, deterministic):
    returns = []
    for i in range(n):
        env = gym.make(env_id)
        ob, _ = env.reset(seed=seed + EVAL_SEED_OFFSET + i)
        total, done = 0.0, False
        while not done:
            act, _ = policy.predict(ob, deterministic=deterministic)
            ob, rew, terminated, truncated, _ = env.step(act)
            total, done = total + float(rew), terminated or truncated
        env.close()
        returns.append(total)
    return returns


def main(job_path):
    with open(job_path) as f:
        job = json.load(f)
    torch.set_num_threads(1)
    env_id = OLD_IDS.get(job["env_id"], job["env_id"])
    seed, ppo = job["seed"], job["ppo"]
    data = np.load(job["data"])
    demos = Transitions(
        obs=data["obs"].astype(np.float32),
        acts=data["acts"].astype(np.float32),
        infos=np.array([{}] * len(data["obs"])),
        next_obs=data["next_obs"].astype(np.float32),
        dones=data["dones"].astype(bool),
    )
    venv = DummyVecEnv([lambda: RolloutInfoWrapper(gym.make(env_id))] * ppo["n_envs"])
    venv.seed(seed)
    hidden = job["hidden"]
    learner = PPO(
        "MlpPolicy",
        venv,
        n_steps=ppo["n_steps"],
        batch_size=ppo["batch_size"],
        n_epochs=ppo["n_epochs"],
        learning_rate=ppo["learning_rate"],
        gamma=ppo["gamma"],
        gae_lambda=ppo["gae_lambda"],
        clip_range=ppo["clip_range"],
        ent_coef=ppo["ent_coef"],
        vf_coef=ppo["vf_coef"],
        max_grad_norm=ppo["max_grad_norm"],
        use_sde=ppo["use_sde"],
        sde_sample_freq=ppo["sde_sample_freq"],
        target_kl=ppo["target_kl"] or None,
        policy_kwargs={
            "net_arch": {"pi": hidden, "vf": hidden},
            "activation_fn": torch.nn.Tanh,
            "features_extractor_class": NormalizeFeaturesExtractor,
            "features_extractor_kwargs": {"normalize_class": RunningNorm},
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
    disc = job["disc"]
    trainer = GAIL(
        demonstrations=demos,
        demo_batch_size=disc["batch_size"],
        n_disc_updates_per_round=disc["updates"],
        disc_opt_kwargs={"lr": disc["lr"]},
        venv=venv,
        gen_algo=learner,
        reward_net=reward_net,
        allow_variable_horizon=True,
    )
    curve: list = []
    start = time.perf_counter()
    eval_s = [0.0]

    def on_round(r):
        values = learner.logger.name_to_value
        row = {"round": r, "time/timesteps": int(learner.num_timesteps)}
        for key, value in values.items():
            for name in ("approx_kl", "std"):
                if key.endswith(f"train/{name}"):
                    row[f"gen/{name}"] = float(value)
        samples = trainer._gen_replay_buffer.sample(
            min(2048, trainer._gen_replay_buffer.size())
        )
        with torch.no_grad():
            logits = trainer.logits_expert_is_high(
                *trainer.reward_train.preprocess(
                    samples.obs, samples.acts, samples.next_obs, samples.dones
                )
            )
        # our convention: D near 1 is policy-like
        row["disc/policy_median"] = float(torch.sigmoid(-logits).median())
        if (r + 1) % job["eval_every"] == 0 or r + 1 == n_rounds:
            t = time.perf_counter()
            det = episodes(env_id, learner, job["eval_episodes"], seed, True)
            sto = episodes(env_id, learner, job["eval_episodes"], seed, False)
            eval_s[0] += time.perf_counter() - t
            row["eval/return_mean"] = float(np.mean(det))
            row["eval/return_stochastic_mean"] = float(np.mean(sto))
        curve.append(row)

    n_rounds = job["timesteps"] // trainer.gen_train_timesteps
    trainer.train(job["timesteps"], callback=on_round)
    wall = time.perf_counter() - start
    evals = [r["eval/return_mean"] for r in curve if "eval/return_mean" in r]
    result = {
        "status": "ok",
        "score": float(np.mean(evals[-5:])),
        "timesteps": int(learner.num_timesteps),
        "iterations": len(curve),
        "wall_s": wall,
        "eval_s": eval_s[0],
        "env_id": env_id,
        "versions": {
            "imitation": imitation.__version__,
            "gymnasium": gym.__version__,
            "sb3": stable_baselines3.__version__,
            "torch": torch.__version__,
        },
        "curve": curve,
    }
    with open(job["out"], "w") as f:
        json.dump(result, f)


if __name__ == "__main__":
    main(sys.argv[1])
