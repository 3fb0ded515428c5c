"""The worker's Celery app: ``celery -A workers.celery_app worker``.

Each worker process gets one torch thread (set when the process starts,
before any task), and the worker heartbeats its own row in ``workers`` so
that ``/health`` can list live workers on any broker.
"""

from __future__ import annotations

import os
import socket
from typing import Any

from celery.signals import worker_process_init, worker_ready, worker_shutdown

from backend.db import forget_engines
from backend.queue import make_celery
from backend.settings import get_settings
from workers.presence import Presence

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

settings = get_settings()
app = make_celery(settings)
app.conf.include = ["workers.tasks"]
_presence: Presence | None = None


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
