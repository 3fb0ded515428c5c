"""Absorbing states at episode ends: the encoding, PPO's terminal value, and
where GAIL's discriminator puts the absorbing state (DAC, Kostrikov et al.)."""

from __future__ import annotations

import math

import pytest
import torch

from pcail.algorithms.demos import PolicyBatch
from pcail.algorithms.networks import FixedNormalizer
from pcail.config import AlgoParams, TrainConfig
from pcail.trainer.absorbing import (
    demos_with_absorbing,
    terminal_rewards,
    transitions_with_absorbing,
)
from tests.pcail.algorithms.toy import demo_tensors, prepared


def test_a_terminal_step_leads_to_the_absorbing_state():
    obs = torch.arange(12.0).reshape(4, 3)
    acts = torch.ones(4, 2)
    terminated = torch.tensor([0.0, 1.0, 0.0, 1.0])
    rows = transitions_with_absorbing(obs, acts, obs + 100, terminated)
    s_a = torch.tensor([0.0, 0.0, 0.0, 1.0])
    assert rows["obs"].shape == (6, 4) and rows["acts"].shape == (6, 2)
    assert torch.equal(rows["obs"][:4, :3], obs) and not rows["obs"][:4, 3].any()
    assert torch.equal(rows["next_obs"][0], torch.tensor([100.0, 101, 102, 0]))
    for i in (1, 3, 4, 5):  # the two terminal steps, then the two s_a rows
        assert torch.equal(rows["next_obs"][i], s_a)
    assert torch.equal(rows["obs"][4], s_a) and not rows["acts"][4:].any()
    assert not rows["dones"].any()  # s_a is a state like any other


def test_the_terminating_step_is_worth_staying_absorbed_forever():
    terminated = torch.tensor([0.0, 1.0, 0.0, 1.0])
    rews = torch.tensor([0.5, 0.6, 0.7, 0.8, 2.0, 3.0])  # real rows, then two s_a
    out = terminal_rewards(rews, terminated, gamma=0.9)
    assert out.tolist() == pytest.approx([0.5, 0.6 + 9 * 2.0, 0.7, 0.8 + 9 * 3.0])


def test_demonstrations_gain_one_labeled_absorbing_row_per_terminal_step():
    obs = torch.randn(5, 2)
    demos = demo_tensors(obs, torch.zeros(5, 1), torch.tensor([1.0, 0, 0, 1, 0]))
    demos.dones = torch.tensor([0.0, 1.0, 0.0, 0.0, 1.0])
    out = demos_with_absorbing(demos)
    assert len(out) == 7 and out.n_steps == 5 and out.n_absorbing == 2
    assert out.labels[5:].tolist() == [0.0, 0.0]  # the labels of steps 1 and 4
    assert out.obs[5:].tolist() == [[0.0, 0.0, 1.0]] * 2
    assert out.next_obs is not None and out.next_obs[1].tolist() == [0.0, 0.0, 1.0]
    assert not out.dones.any()


def test_by_end_each_terminal_state_has_an_absorbing_state_of_its_own():
    obs = torch.arange(12.0).reshape(4, 3)
    terminated = torch.tensor([0.0, 1.0, 0.0, 1.0])
    rows = transitions_with_absorbing(
        obs, torch.ones(4, 2), obs + 100, terminated, True
    )
    ends = [[3.0, 4, 5, 1], [9.0, 10, 11, 1]]  # steps 1 and 3, flag set
    assert rows["obs"][4:].tolist() == ends and not rows["acts"][4:].any()
    assert rows["next_obs"][[1, 3]].tolist() == ends  # where each terminal step leads
    assert rows["next_obs"][4:].tolist() == ends  # and each stays there


def test_by_end_the_demonstrations_ends_keep_their_states():
    obs = torch.randn(5, 2)
    demos = demo_tensors(obs, torch.zeros(5, 1))
    demos.dones = torch.tensor([0.0, 1.0, 0.0, 0.0, 1.0])
    out = demos_with_absorbing(demos, by_end=True)
    assert out.n_absorbing == 2
    assert torch.equal(out.obs[5:, :2], obs[[1, 4]]) and out.obs[5:, 2].tolist() == [
        1,
        1,
    ]


def _ending_d(by_end: bool) -> tuple[float, float]:
    """GAIL trained on 200 demonstration steps that end 20 times near x = +2 (the
    target) against 200 policy steps that end 20 times near x = -2 (a crash);
    D on the policy's and on the demonstrations' absorbing rows."""
    gen = torch.Generator().manual_seed(0)
    obs, acts = torch.randn(200, 2, generator=gen), torch.randn(200, 1, generator=gen)
    goal, crash = obs.clone(), obs.clone()
    goal[:20, 0] += 2.0
    crash[:20, 0] -= 2.0
    demos = demo_tensors(goal, acts)
    demos.dones = torch.zeros(200)
    demos.dones[:20] = 1.0
    demo_rows = demos_with_absorbing(demos, by_end)
    params = AlgoParams(disc_lr=3e-3, disc_updates=400, disc_batch_size=512)
    method = prepared("gail", demo_rows, params)
    rows = transitions_with_absorbing(crash, acts, crash, demos.dones, by_end)
    method.update(PolicyBatch(**rows, rews=torch.zeros(len(rows["obs"]))), None)

    def d(states: torch.Tensor) -> float:
        zeros = torch.zeros(len(states))
        logit = method.disc_logits(states, torch.zeros(len(states), 1), states, zeros)
        return float(torch.sigmoid(logit).mean().detach())

    return d(rows["obs"][200:]), d(demo_rows.obs[200:])


def test_by_end_a_crash_the_demonstrators_never_make_costs():
    crash, goal = _ending_d(by_end=True)
    assert (
        crash > 0.8 and goal < 0.2
    )  # -log D: about 0 for a crash, over 1.6 at the target
    single_crash, single_goal = _ending_d(by_end=False)
    assert single_crash == pytest.approx(0.5, abs=0.1)  # DAC's one s_a: any end alike
    assert single_crash == pytest.approx(single_goal)


def test_the_absorbing_flag_passes_the_normaliser_unscaled():
    flagless = torch.cat([torch.randn(100, 2) * 5 + 3, torch.zeros(100, 1)], 1)
    norm = FixedNormalizer(flagless)
    out = norm(torch.tensor([[3.0, 3.0, 1.0]]))
    assert out[0, 2].item() == 1.0  # not 1 / 1e-3
    assert norm.std[:2].min() > 1.0  # real columns still scaled


def _absorbing_d(demo_ends: int, policy_ends: int) -> float:
    """GAIL trained on 200 demonstration steps with ``demo_ends`` terminal steps
    against 200 policy steps with ``policy_ends`` terminations (same states)."""
    gen = torch.Generator().manual_seed(0)
    obs, acts = torch.randn(200, 2, generator=gen), torch.randn(200, 1, generator=gen)
    demos = demo_tensors(obs, acts)
    demos.dones = torch.zeros(200)
    demos.dones[:demo_ends] = 1.0
    params = AlgoParams(disc_lr=3e-3, disc_updates=400, disc_batch_size=512)
    method = prepared("gail", demos_with_absorbing(demos), params)
    ended = torch.zeros(200)
    ended[:policy_ends] = 1.0
    rows = transitions_with_absorbing(obs, acts, obs, ended)
    method.update(PolicyBatch(**rows, rews=torch.zeros(len(rows["obs"]))), None)
    s_a = rows["next_obs"][-1:] if policy_ends else demos_with_absorbing(demos).obs[-1:]
    logit = method.disc_logits(s_a, torch.zeros(1, 1), s_a, torch.zeros(1))
    return float(torch.sigmoid(logit).detach())


def test_the_absorbing_state_pays_where_demonstrators_end_more_often():
    # GAIL's optimum on s_a: D = p_pi(s_a) / (p_pi(s_a) + p_E(s_a)), with the
    # share of absorbing rows on each side: 40 / 240 and 10 / 210
    expected = (10 / 210) / (10 / 210 + 40 / 240)
    d = _absorbing_d(demo_ends=40, policy_ends=10)
    assert d == pytest.approx(expected, abs=0.05)
    assert -math.log(d) > math.log(2)  # ending pays more than a neutral step


def test_the_absorbing_state_costs_where_the_policy_ends_more_often():
    d = _absorbing_d(demo_ends=10, policy_ends=40)
    assert d == pytest.approx((40 / 240) / (40 / 240 + 10 / 210), abs=0.05)


def test_absorbing_states_only_where_a_task_can_terminate():
    def absorbing(env_id: str, **kw) -> bool:
        return TrainConfig(algo="gail", env_id=env_id, dataset="x", **kw).absorbing

    assert absorbing("pcail/USVRecon-v0") and absorbing("Hopper-v5")
    assert not absorbing("Pendulum-v1") and not absorbing("Swimmer-v5")
    assert not absorbing("Hopper-v5", episode_ends="zero")
    assert absorbing("Hopper-v5", episode_ends="absorbing-by-end")
    by_end = TrainConfig(
        algo="gail", env_id="Pendulum-v1", dataset="x", episode_ends="absorbing-by-end"
    )
    assert not by_end.absorbing and not by_end.absorbing_by_end
