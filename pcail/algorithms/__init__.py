"""PCAIL, its ablations and the baselines, on one adversarial trainer.

``METHODS`` maps each adversarial method's name to its class (the
hyper-parameters each reads are :data:`pcail.config.PARAMS_USED`); ``bc`` and
``bc-conf`` have no discriminator and are trained by
:class:`pcail.algorithms.bc.BCLearner` and
:class:`pcail.algorithms.bc_conf.ConfidenceWeightedBC`.
"""

from __future__ import annotations

from pcail.algorithms.airl import AIRL
from pcail.algorithms.base import AdversarialMethod, MethodContext, MethodError
from pcail.algorithms.bc import BCLearner
from pcail.algorithms.bc_conf import ConfidenceWeightedBC
from pcail.algorithms.gail import GAIL
from pcail.algorithms.icgail import ICGAIL
from pcail.algorithms.pcail import PCAIL, PCAILWithoutDualScore, PCAILWithoutScheduler
from pcail.algorithms.pngail import PNGAIL
from pcail.algorithms.twoiwil import TwoIWIL
from pcail.algorithms.wgail import WGAIL

METHODS: dict[str, type[AdversarialMethod]] = {
    cls.name: cls
    for cls in (
        PCAIL,
        PCAILWithoutDualScore,
        PCAILWithoutScheduler,
        GAIL,
        AIRL,
        TwoIWIL,
        ICGAIL,
        WGAIL,
        PNGAIL,
    )
}


__all__ = [
    "METHODS",
    "AdversarialMethod",
    "BCLearner",
    "ConfidenceWeightedBC",
    "MethodContext",
    "MethodError",
]
