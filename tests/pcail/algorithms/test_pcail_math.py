"""PCAIL's equations against values worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from pcail.algorithms.assessor import consistency_loss
from pcail.algorithms.base import reward_from_logits
from pcail.algorithms.confidence import semi_conf_risk
from pcail.algorithms.demos import PolicyBatch
from pcail.algorithms.pcail import (
    PhaseAwareScheduler,
    dynamic_targets,
    least_squares_loss,
)
from pcail.algorithms.promise import (
    DiscRewardPromise,
    FixedDiscPromise,
    LikelihoodGainPromise,
    PromiseInputs,
    knn_mean,
    r_squared,
    standardise_clip,
)
from pcail.data.dataset import Dataset


def test_scheduler_defaults_first_call_and_constant_returns():
    s = PhaseAwareScheduler()
    assert s.update(5.0) == 1.0
    assert (s.k, s.rbar, s.rho, s.alpha) == (0, 5.0, 0.0, 1.0)
    for _ in range(149):
        assert s.update(5.0) == 1.0
    assert s.k == 149 and s.rho == 0.0 and s.rbar == pytest.approx(5.0)


def test_scheduler_linear_returns_cross_the_window_at_k_100():
    # R_k = k gives Rbar(k) = k - 19 (1 - 0.95^k) with ema = 0.95, so
    # rho(100) = Rbar(100) / 100 = 0.8111 > eps: alpha falls by 0.05 per
    # iteration from k = 100 and is clipped at 0 from k = 119 on.
    s = PhaseAwareScheduler()
    alphas = [s.update(float(k)) for k in range(130)]
    assert alphas[:100] == [1.0] * 100
    assert s.rbar == pytest.approx(129 - 19 * (1 - 0.95**129))
    for k in range(100, 130):
        assert alphas[k] == pytest.approx(max(0.0, 1.0 - 0.05 * (k - 99)))
    rbar_100 = 100 - 19 * (1 - 0.95**100)
    s2 = PhaseAwareScheduler()
    for k in range(101):
        s2.update(float(k))
    assert s2.rho == pytest.approx(rbar_100 / 100)


def test_scheduler_both_thresholds_and_clipping():
    # ema = 0 makes Rbar(k) = R_k, window 2: rho(k) = (R_k - R_{k-2}) / 2.
    s = PhaseAwareScheduler(
        alpha0=0.5, ema=0.0, window=2, eps=0.1, step_up=0.2, step_down=0.3
    )
    returns = [0, 10, 10, 10, 20, 0, 0, 0, 0.1]
    expected_rho = [0, 0, 5, 0, 5, -5, -10, 0, 0.05]
    expected_alpha = [0.5, 0.5, 0.2, 0.2, 0.0, 0.2, 0.4, 0.4, 0.4]
    for ret, rho, alpha in zip(returns, expected_rho, expected_alpha, strict=True):
        assert s.update(ret) == pytest.approx(alpha)
        assert s.rho == pytest.approx(rho)
    up = PhaseAwareScheduler(alpha0=0.9, ema=0.0, window=1, eps=0.0, step_up=0.2)
    assert [up.update(r) for r in (3, 2, 1)] == pytest.approx([0.9, 1.0, 1.0])


def test_scheduler_state_round_trip():
    s = PhaseAwareScheduler(window=3)
    for r in (1, 2, 3, 4):
        s.update(r)
    t = PhaseAwareScheduler(window=3)
    t.load_state_dict(s.state_dict())
    assert t.update(10) == s.update(10) and t.rho == s.rho and t.k == s.k == 4


def test_dynamic_targets_on_arrays_and_tensors():
    p = np.array([0.0, 1.0, 0.5])
    c = np.array([1.0, 0.0, 0.25])
    np.testing.assert_allclose(
        dynamic_targets(0.25, p, c), [0.25, 0.75, 0.125 + 0.5625]
    )
    np.testing.assert_allclose(dynamic_targets(1.0, p, c), 1 - p)
    np.testing.assert_allclose(dynamic_targets(0.0, p, c), 1 - c)
    t = dynamic_targets(0.5, torch.tensor([0.2]), torch.tensor([0.6]))
    assert torch.allclose(t, torch.tensor([0.5 * 0.8 + 0.5 * 0.4]))


def test_least_squares_loss():
    loss = least_squares_loss(
        torch.tensor([0.5, 1.0]), torch.tensor([0.2, 0.4]), torch.tensor([0.0, 0.5])
    )
    assert loss.item() == pytest.approx(0.125 + 0.025)


def test_reward_is_minus_log_d_with_clipping():
    r = reward_from_logits(torch.tensor([0.0, 50.0, -50.0]))
    assert r[0].item() == pytest.approx(math.log(2))
    assert r[1].item() == pytest.approx(1e-6, rel=0.05)  # float32 of 1 - 1e-6
    assert r[2].item() == pytest.approx(-math.log(1e-6), rel=1e-6)


def test_consistency_loss_on_two_trajectories():
    ds = Dataset(
        obs=np.zeros((5, 2), np.float32),
        acts=np.zeros((5, 1), np.float32),
        episode_starts=np.array([0, 3]),
        env_id="Pendulum-v1",
    )
    first, second = ds.consecutive_pairs()
    pairs = torch.as_tensor(np.stack([first, second], 1))
    assert pairs.tolist() == [[0, 1], [1, 2], [3, 4]]  # never across trajectories
    conf = torch.tensor([0.1, 0.3, 0.6, 0.9, 0.5])
    assert consistency_loss(conf, pairs).item() == pytest.approx(
        (0.04 + 0.09 + 0.16) / 3
    )
    assert consistency_loss(conf, pairs[:0]).item() == 0.0


def test_semi_conf_risk_values_and_non_negative_correction():
    zeros = torch.zeros(4)
    conf = torch.tensor([0.9, 0.8, 1.0, 0.7])
    assert semi_conf_risk(zeros, conf, zeros, 0.8, True).item() == pytest.approx(
        math.log(2)
    )
    # Confidence below the prior makes the corrected part negative: it is clamped.
    low = torch.full((4,), 0.2)
    risk = semi_conf_risk(zeros, low, torch.full((4,), 10.0), 0.8, True)
    assert risk.item() == pytest.approx(0.8 * math.log(2))


def test_knn_mean_and_standardise():
    anchors = torch.tensor([[0.0, 0.0], [10.0, 10.0]])
    states = torch.tensor([[0.1, 0.0], [0.0, 0.2], [5.0, 5.0], [10.0, 9.0]])
    rews = torch.tensor([1.0, 3.0, 100.0, 7.0])
    m = knn_mean(anchors, states, rews, k=2)
    assert m.tolist() == pytest.approx([2.0, (100.0 + 7.0) / 2])
    z = standardise_clip(torch.tensor([1.0, 3.0]))
    assert z.tolist() == pytest.approx([-1 / math.sqrt(2), 1 / math.sqrt(2)])
    assert standardise_clip(torch.tensor([2.0, 2.0])).tolist() == [0.0, 0.0]
    assert standardise_clip(torch.tensor([0.0] * 19 + [100.0])).max().item() == 3.0


def _batch(states: list[list[float]], rews: list[float]) -> PolicyBatch:
    obs = torch.tensor(states)
    n = len(states)
    return PolicyBatch(
        obs=obs,
        acts=torch.zeros(n, 1),
        next_obs=obs,
        dones=torch.zeros(n),
        rews=torch.tensor(rews),
    )


def _inputs(anchors: torch.Tensor, acts: torch.Tensor, **fns) -> PromiseInputs:
    d = anchors.shape[1]
    return PromiseInputs(
        anchor_obs=anchors,
        anchor_acts=acts,
        obs_mean=torch.zeros(d),
        obs_std=torch.ones(d),
        act_mean=torch.zeros(acts.shape[1]),
        act_std=torch.ones(acts.shape[1]),
        neighbours=1,
        horizon=2,
        prior=0.8,
        policy_log_prob=fns.get("log_prob", lambda o, a: torch.zeros(len(o))),
        reward=fns.get("reward", lambda o, a: torch.zeros(len(o))),
    )


def test_first_promise_target_rises_where_the_policy_improves():
    # Anchor A at the origin, anchor B far away. The policy's reward near A
    # rises by 1 per iteration; near B it stays at 5. H = 2, K = 1.
    anchors = torch.tensor([[0.0, 0.0], [10.0, 10.0]])
    promise = DiscRewardPromise(_inputs(anchors, torch.zeros(2, 1)))
    deltas = [
        promise.update(_batch([[0.0, 0.1], [10.0, 10.1]], [float(k), 5.0]))
        for k in range(4)
    ]
    assert deltas[0] is None and deltas[1] is None  # k < H: no evidence yet
    for delta in deltas[2:]:
        assert delta.tolist() == pytest.approx([1 / math.sqrt(2), -1 / math.sqrt(2)])
    # The raw increase is (m_k - m_{k-H}) / H = 1 at A and 0 at B.
    raw = (promise.history[-1] - promise.history[0]) / 2
    assert raw.tolist() == pytest.approx([1.0, 0.0])


PRIOR_LOGIT = math.log(0.8 / 0.2)


def test_likelihood_gain_keeps_sign_and_scale_around_the_prior():
    # Two anchors in the same state with different actions: the policy takes
    # up the first (log-likelihood +1 per iteration) and drops the second
    # (-0.5 per iteration). H = 2.
    anchors = torch.zeros(2, 3)
    acts = torch.tensor([[1.0], [-1.0]])
    k = {"now": 0}

    def log_prob(obs, a):
        return torch.tensor([1.0, -0.5]) * k["now"]

    promise = LikelihoodGainPromise(_inputs(anchors, acts, log_prob=log_prob))
    targets = []
    for step in range(4):
        k["now"] = step
        targets.append(promise.update(_batch([[0.0, 0.0, 0.0]], [0.0])))
    # before H iterations of evidence: no target (the head stays at p0)
    assert targets[0] is None and targets[1] is None
    # Delta = (1, -0.5); tau = RMS = sqrt((1 + 0.25) / 2)
    tau = math.sqrt(0.625)
    assert targets[2].tolist() == pytest.approx(
        [PRIOR_LOGIT + 1 / tau, PRIOR_LOGIT - 0.5 / tau]
    )
    p = torch.sigmoid(targets[3])
    assert p[0] > 0.8 > p[1] and float(p.mean()) != pytest.approx(0.5)


def test_fixed_disc_scores_both_horizons_with_the_current_discriminator():
    # The policy moves its action toward anchor A's (0 -> 1) over two
    # iterations while D changes every iteration. Both horizons are scored by
    # the current D, so D's drift (a constant added to every reward) cancels.
    anchors = torch.zeros(2, 1)
    acts = torch.tensor([[1.0], [-5.0]])
    drift = {"d": 0.0}

    def reward(obs, a):
        return -((a[:, 0] - 1.0) ** 2) + drift["d"]

    promise = FixedDiscPromise(_inputs(anchors, acts, reward=reward))
    for step, act in enumerate([0.0, 0.5, 1.0]):
        drift["d"] = 100.0 * step
        batch = PolicyBatch(
            obs=torch.zeros(1, 1),
            acts=torch.tensor([[act]]),
            next_obs=torch.zeros(1, 1),
            dones=torch.zeros(1),
            rews=torch.zeros(1),
        )
        target = promise.update(batch)
    # Delta = (r(1) - r(0)) / 2 = (0 - (-1)) / 2 = 0.5 at both anchors (K = 1,
    # one policy sample): the same rise, scaled by its own RMS: +1 from p0.
    assert target.tolist() == pytest.approx([PRIOR_LOGIT + 1.0] * 2)


def test_r_squared():
    t = torch.tensor([0.0, 1.0, 2.0, 3.0])
    assert r_squared(t, t) == 1.0
    assert r_squared(torch.full((4,), 1.5), t) == pytest.approx(0.0)
    assert math.isnan(r_squared(t, torch.ones(4)))
