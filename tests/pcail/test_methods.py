"""The method registry (pcail.methods) names real classes and real fields, and
each method needs the data its entry declares."""

from __future__ import annotations

import dataclasses

import pytest
import torch

from pcail.algorithms import METHODS, MethodError
from pcail.algorithms.base import AdversarialMethod
from pcail.config import ALGORITHMS, NEEDS_NEXT_OBS, READS_LABELS, AlgoParams
from pcail.methods import METHOD_SPECS
from pcail.trainer.bc_trainer import BCTrainer
from tests.pcail.algorithms.toy import demo_tensors, prepared

ADVERSARIAL = [n for n, m in METHOD_SPECS.items() if m.trainer == "adversarial"]


def test_each_entry_loads_the_class_that_runs_it() -> None:
    for name, spec in METHOD_SPECS.items():
        cls = spec.load()
        if spec.trainer == "adversarial":
            assert issubclass(cls, AdversarialMethod) and cls.name == name
            assert METHODS[name] is cls
        else:
            assert issubclass(cls, BCTrainer), name
    assert sorted(METHODS) == sorted(ADVERSARIAL)
    assert {"bc", "bc-conf"} == set(METHOD_SPECS) - set(ADVERSARIAL)


def test_every_method_lists_real_fields_and_every_field_is_read() -> None:
    fields = {f.name for f in dataclasses.fields(AlgoParams)}
    for name, spec in METHOD_SPECS.items():
        assert len(set(spec.params)) == len(spec.params), name
        assert set(spec.params) <= fields, (name, set(spec.params) - fields)
    assert set().union(*(m.params for m in METHOD_SPECS.values())) == fields


def test_the_config_tables_are_views_of_the_registry() -> None:
    labeled = {"pcail", "pcail-d", "pcail-s", "2iwil", "icgail", "pngail", "bc-conf"}
    assert list(ALGORITHMS) == list(METHOD_SPECS)
    assert set(READS_LABELS) == labeled
    assert set(NEEDS_NEXT_OBS) == {"airl"}
    assert not METHOD_SPECS["bc"].reads_episode_ends
    assert METHOD_SPECS["gail"].reads_episode_ends


def _toy_demos(labeled: bool, next_obs: bool):
    gen = torch.Generator().manual_seed(0)
    obs, acts = torch.randn(64, 3, generator=gen), torch.randn(64, 2, generator=gen)
    labels = torch.full((64,), float("nan"))
    if labeled:
        labels[:16] = torch.tensor([1.0, 0.0]).repeat(8)
    demos = demo_tensors(obs, acts, labels)
    if not next_obs:
        demos = dataclasses.replace(demos, next_obs=torch.full_like(obs, float("nan")))
    return demos


@pytest.mark.parametrize("algo", ADVERSARIAL)
def test_a_method_refuses_data_without_what_its_entry_says_it_needs(algo) -> None:
    spec, params = METHOD_SPECS[algo], AlgoParams(classifier_steps=5)
    prepared(algo, _toy_demos(labeled=True, next_obs=True), params)
    if spec.reads_labels:
        with pytest.raises(MethodError, match="needs labeled demonstrations"):
            prepared(algo, _toy_demos(labeled=False, next_obs=True), params)
    if spec.needs_next_obs:
        with pytest.raises(MethodError, match="needs next states"):
            prepared(algo, _toy_demos(labeled=True, next_obs=False), params)
    else:
        prepared(algo, _toy_demos(labeled=True, next_obs=False), params)
