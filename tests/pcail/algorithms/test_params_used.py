"""``PARAMS_USED``: one entry per method, real fields only, each field read."""

from __future__ import annotations

import dataclasses

from pcail.algorithms import METHODS
from pcail.config import ALGORITHMS, PARAMS_USED, AlgoParams


def test_every_method_lists_real_fields_and_every_field_is_read() -> None:
    assert list(PARAMS_USED) == list(ALGORITHMS)
    fields = {f.name for f in dataclasses.fields(AlgoParams)}
    for algo, names in PARAMS_USED.items():
        assert len(set(names)) == len(names), algo
        assert set(names) <= fields, (algo, set(names) - fields)
    assert set().union(*PARAMS_USED.values()) == fields


def test_adversarial_methods_read_the_discriminator_fields() -> None:
    for algo in METHODS:
        assert {"disc_lr", "disc_updates", "disc_batch_size"} <= set(PARAMS_USED[algo])
    assert "alpha_fixed" in PARAMS_USED["pcail-s"]
    assert "alpha0" not in PARAMS_USED["pcail-s"]
    assert "promise_neighbours" not in PARAMS_USED["pcail-d"]
