"""Any gymnasium task with Box spaces: ids, user modules, generic PPO defaults."""

from __future__ import annotations

from pathlib import Path

import pytest

from pcail.config import ENV_IDS, GENERIC_PPO, PPO_DEFAULTS, ConfigError, TrainConfig
from pcail.envs.factory import make_env
from pcail.envs.ids import check_env_id
from pcail.tasks import describe_task, ppo_defaults

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_gymnasium_box_task_outside_the_seven_gets_generic_ppo_defaults():
    config = TrainConfig(algo="gail", env_id="InvertedPendulum-v5", dataset="x.npz")
    assert config.env_id not in ENV_IDS
    assert config.ppo == GENERIC_PPO
    assert config.steps_per_iteration == 2048
    assert config.params.disc_grad_penalty == 0.0
    assert ppo_defaults("InvertedPendulum-v5") == (GENERIC_PPO, "generic")
    assert ppo_defaults("Hopper-v5") == (PPO_DEFAULTS["Hopper-v5"], "tuned")


def test_unknown_id_is_refused_naming_the_field_and_the_syntax():
    with pytest.raises(ConfigError) as err:
        TrainConfig(algo="gail", env_id="NoSuchTask-v9", dataset="x.npz")
    assert err.value.field == "env_id"
    assert "module:EnvId" in str(err.value) and "NoSuchTask-v9" in str(err.value)
    for bad in ("not a module:X-v0", "a..b:X-v0", ":X-v0", "m:"):
        with pytest.raises(ConfigError, match="module:EnvId"):
            check_env_id(bad)


def test_module_id_is_checked_without_importing_the_module():
    # A module that does not exist passes the config check (no code runs) and
    # fails when the run builds the task, naming the module.
    config = TrainConfig(algo="gail", env_id="no_such_pkg:Robot-v0", dataset="x")
    assert config.ppo == GENERIC_PPO
    with pytest.raises(ConfigError, match=r"cannot import the module.*no_such_pkg"):
        describe_task(config.env_id)


def test_user_module_registers_its_task(monkeypatch):
    monkeypatch.syspath_prepend(str(EXAMPLES))
    task = describe_task("point_mass:PointMass-v0")
    assert task.obs_shape == (2,) and task.act_shape == (1,)
    assert (task.act_low, task.act_high) == ([-1.0], [1.0])
    assert task.max_episode_steps == 100
    assert task.can_terminate is True  # the class says so
    assert task.ppo_defaults == "generic"
    env = make_env("point_mass:PointMass-v0", record=True)
    obs, info = env.reset(seed=0)
    assert obs.shape == (2,) and "state" in info
    env.close()


def test_non_box_spaces_are_refused_naming_the_space():
    with pytest.raises(ConfigError, match="Discrete action space"):
        describe_task("CartPole-v1")
    with pytest.raises(ConfigError, match="Discrete observation space"):
        describe_task("FrozenLake-v1")


def test_the_seven_keep_their_tuned_defaults():
    for env_id in ENV_IDS:
        config = TrainConfig(algo="gail", env_id=env_id, dataset="x.npz")
        assert config.ppo == PPO_DEFAULTS[env_id]


def test_episode_limit_and_termination_of_known_tasks():
    facts = {
        env_id: (task.max_episode_steps, task.can_terminate)
        for env_id in ("Pendulum-v1", "Hopper-v5", "pcail/USVRecon-v0", "Reacher-v5")
        for task in [describe_task(env_id)]
    }
    assert facts == {
        "Pendulum-v1": (200, False),
        "Hopper-v5": (1000, True),  # gymnasium's terminate_when_unhealthy
        "pcail/USVRecon-v0": (400, True),  # the task truncates by itself
        "Reacher-v5": (50, False),
    }
    assert describe_task("HalfCheetah-v5").can_terminate is False
