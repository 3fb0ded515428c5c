"""``pcail.train``, the public :func:`pcail.api.train`, as a module.

``import pcail.train`` would bind this submodule over the package's ``train``
attribute, so the module itself is callable: ``pcail.train(config, ...)`` is
:func:`pcail.api.train`, and ``from pcail.train import run`` is
:func:`pcail.training.run`, the lower-level entry point.
"""

from __future__ import annotations

import sys
import types
from typing import Any

from pcail.training import RunResult, run

__all__ = ["RunResult", "run"]


class _CallableModule(types.ModuleType):
    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        from pcail.api import train

        return train(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
