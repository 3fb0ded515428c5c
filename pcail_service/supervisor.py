"""The embedded service's worker subprocess, kept alive and stopped with it.

:class:`Supervisor` starts the worker in its own process group, restarts it
(with back-off) whenever it dies, and on :meth:`Supervisor.stop` sends it
SIGTERM (Celery's warm shutdown), waits up to ``grace_s`` and then kills
what is left of its process group, so no worker outlives the service.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import subprocess
import threading
import time
from collections.abc import Sequence

log = logging.getLogger(__name__)


class Supervisor:
    """One supervised subprocess (the embedded Celery worker)."""

    def __init__(
        self,
        command: Sequence[str],
        *,
        grace_s: float = 30.0,
        poll_s: float = 1.0,
        max_backoff_s: float = 30.0,
    ) -> None:
        self.command = list(command)
        self.grace_s = grace_s
        self.poll_s = poll_s
        self.max_backoff_s = max_backoff_s
        self.process: subprocess.Popen[bytes] | None = None
        self.restarts = 0
        self._stopping = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(
            target=self._watch, name="worker-supervisor", daemon=True
        )

    def start(self) -> Supervisor:
        """Start the worker and the thread that restarts it."""
        self._spawn()
        self._thread.start()
        return self

    def _spawn(self) -> None:
        with self._lock:
            if self._stopping.is_set():
                return
            self.process = subprocess.Popen(self.command, start_new_session=True)
            log.info("worker started (pid %d)", self.process.pid)

    def _watch(self) -> None:
        backoff = 1.0
        while not self._stopping.wait(self.poll_s):
            process = self.process
            if process is None or process.poll() is None:
                continue
            started = time.monotonic()
            log.warning(
                "worker (pid %d) exited with %s; restarting in %.0f s",
                process.pid,
                process.returncode,
                backoff,
            )
            if self._stopping.wait(backoff):
                return
            self._kill_group(process, signal.SIGKILL)  # leftovers of its group
            self.restarts += 1
            self._spawn()
            lived = time.monotonic() - started
            backoff = 1.0 if lived > 60 else min(self.max_backoff_s, backoff * 2)

    @staticmethod
    def _kill_group(process: subprocess.Popen[bytes], sig: int) -> None:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(process.pid, sig)

    def stop(self) -> None:
        """SIGTERM the worker, wait ``grace_s``, then SIGKILL its whole group."""
        self._stopping.set()
        with self._lock:
            process = self.process
        if process is None:
            return
        with contextlib.suppress(ProcessLookupError):
            process.send_signal(signal.SIGTERM)  # Celery's warm shutdown
        try:
            process.wait(timeout=self.grace_s)
        except subprocess.TimeoutExpired:
            log.warning("worker still running after %.0f s; killing it", self.grace_s)
        self._kill_group(process, signal.SIGKILL)  # its pool children too
        process.wait()
