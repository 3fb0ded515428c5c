"""pcail.config's method tables (read by the service, which imports no
algorithm) agree with what each method itself requires."""

from __future__ import annotations

from pcail.algorithms import METHODS
from pcail.config import ALGORITHMS, NEEDS_NEXT_OBS, READS_LABELS


def test_reads_labels_is_each_methods_needs_labels() -> None:
    adversarial = {name for name, cls in METHODS.items() if cls.needs_labels}
    assert adversarial | {"bc-conf"} == READS_LABELS
    assert set(ALGORITHMS) >= READS_LABELS
    assert {"gail", "airl", "wgail", "bc"}.isdisjoint(READS_LABELS)


def test_needs_next_obs_is_each_methods_needs_next_obs() -> None:
    assert {n for n, c in METHODS.items() if c.needs_next_obs} == NEEDS_NEXT_OBS
