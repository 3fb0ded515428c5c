"""The worker's Celery app: ``celery -A pcail_workers.celery_app worker``.

The main process imports the training stack (torch, SB3, the trainers)
before it forks its pool process, so the fresh process each run gets starts
in milliseconds instead of seconds. Each pool process gets one torch thread
and its own database engines, and the worker heartbeats its own row in
``workers`` so that ``/health`` can list live workers on any broker.
"""

from __future__ import annotations

import importlib
import os
import socket
from typing import Any

from celery.signals import (
    worker_init,
    worker_process_init,
    worker_ready,
    worker_shutdown,
)

from pcail_service.db import forget_engines
from pcail_service.queue import make_celery
from pcail_service.settings import get_settings
from pcail_workers.presence import Presence

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

PRELOAD = (
    "torch",
    "stable_baselines3",
    "pcail.trainer.adversarial",
    "pcail.trainer.bc_trainer",
)
"""Modules ``pcail.training.run`` imports lazily; imported once, before forking."""

settings = get_settings()
app = make_celery(settings)
app.conf.include = ["pcail_workers.tasks"]
_presence: Presence | None = None


@worker_init.connect
def _preload(**_: Any) -> None:
    for name in PRELOAD:
        importlib.import_module(name)


@worker_process_init.connect
def _fresh_child(**_: Any) -> None:
    """New database engines and one torch thread in each forked pool process."""
    import torch

    forget_engines()
    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)


@worker_ready.connect
def _announce(sender: Any = None, **_: Any) -> None:
    global _presence
    hostname = getattr(sender, "hostname", None) or socket.gethostname()
    _presence = Presence(settings, hostname).start()


@worker_shutdown.connect
def _leave(**_: Any) -> None:
    if _presence is not None:
        _presence.stop()
