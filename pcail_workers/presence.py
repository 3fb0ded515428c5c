"""A worker's own heartbeat row in ``workers``, for ``/health``."""

from __future__ import annotations

import logging
import threading

from sqlalchemy import delete, update

from pcail_service.db import session_factory
from pcail_service.models import Worker, utcnow
from pcail_service.settings import Settings

log = logging.getLogger(__name__)


class Presence:
    """Keeps ``workers[hostname].heartbeat_at`` fresh from a daemon thread."""

    def __init__(self, settings: Settings, hostname: str) -> None:
        self.factory = session_factory(settings.sqlalchemy_url)
        self.hostname = hostname
        self.interval = settings.heartbeat_s
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def start(self) -> Presence:
        """Register the worker and start beating."""
        with self.factory() as session, session.begin():
            session.execute(delete(Worker).where(Worker.hostname == self.hostname))
            session.add(Worker(hostname=self.hostname))
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop beating and remove the row."""
        self._stopped.set()
        with self.factory() as session, session.begin():
            session.execute(delete(Worker).where(Worker.hostname == self.hostname))

    def _loop(self) -> None:
        while not self._stopped.wait(self.interval):
            try:
                with self.factory() as session, session.begin():
                    session.execute(
                        update(Worker)
                        .where(Worker.hostname == self.hostname)
                        .values(heartbeat_at=utcnow())
                    )
            except Exception:  # the next beat retries
                log.exception("worker heartbeat failed")
