"""PCAIL, its ablations and the baselines, on one adversarial trainer.

``METHODS`` maps each adversarial method's name to its class, as the
registry (:mod:`pcail.methods`) names them; ``bc`` and ``bc-conf`` have no
discriminator and are trained by :class:`pcail.algorithms.bc.BCLearner` and
:class:`pcail.algorithms.bc_conf.ConfidenceWeightedBC`.
"""

from __future__ import annotations

from pcail.algorithms.base import AdversarialMethod, MethodContext, MethodError
from pcail.algorithms.bc import BCLearner
from pcail.algorithms.bc_conf import ConfidenceWeightedBC
from pcail.methods import METHOD_SPECS

METHODS: dict[str, type[AdversarialMethod]] = {
    spec.name: spec.load()
    for spec in METHOD_SPECS.values()
    if spec.trainer == "adversarial"
}

__all__ = [
    "METHODS",
    "AdversarialMethod",
    "BCLearner",
    "ConfidenceWeightedBC",
    "MethodContext",
    "MethodError",
]
