"""Every committed expert still reaches 90 % of its recorded return."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.experts.policy import ExpertPolicy, load_records, weights_dir
from pcail.experts.publish import ZOO_TARGETS
from pcail.experts.rollout import evaluate

RECORDS = load_records()


@pytest.mark.parametrize("env_id", sorted(ZOO_TARGETS))
def test_expert_reaches_recorded_return(env_id: str) -> None:
    record = RECORDS.get(env_id)
    if record is None:
        pytest.skip(f"no expert committed for {env_id} yet (experts.json)")
    policy = ExpertPolicy.load(env_id)
    returns = evaluate(
        env_id, policy, n_episodes=3, seed=0, rng=np.random.default_rng(0)
    )
    # The median: robust to one fall among a few episodes (Ant falls in
    # about one episode of ten, see its return_std in experts.json).
    assert np.median(returns) >= 0.9 * record["return_mean"], returns


@pytest.mark.parametrize("env_id", sorted(RECORDS))
def test_record_is_complete_and_files_small(env_id: str) -> None:
    record = RECORDS[env_id]
    names = [c["name"] for c in record["checkpoints"]]
    assert names[-1] == record["expert"]
    returns = [c["return_mean"] for c in record["checkpoints"]]
    assert returns == sorted(returns)
    assert record["command"].startswith(
        ("python -m pcail.experts.train", "python -m pcail.experts.ars")
    )
    for name in names:
        path = weights_dir(env_id) / f"{name}.npz"
        assert path.stat().st_size < 1_000_000, path
