"""Logging of the API: tokens never reach the access log."""

from __future__ import annotations

import logging
import re

_SECRET = re.compile(r"((?:access_token|token|ticket)=)[^&\s\"']+", re.IGNORECASE)


def redact(text: str) -> str:
    """``text`` with every ``access_token=...`` (and the like) value replaced."""
    return _SECRET.sub(r"\1[redacted]", text)


class RedactTokens(logging.Filter):
    """Rewrites a log record's arguments so query-string tokens are not written."""

    def filter(self, record: logging.LogRecord) -> bool:
        if isinstance(record.args, tuple):
            record.args = tuple(
                redact(a) if isinstance(a, str) else a for a in record.args
            )
        if isinstance(record.msg, str):
            record.msg = redact(record.msg)
        return True


def redact_access_log() -> None:
    """Install :class:`RedactTokens` on uvicorn's loggers (once)."""
    for name in ("uvicorn.access", "uvicorn.error"):
        logger = logging.getLogger(name)
        if not any(isinstance(f, RedactTokens) for f in logger.filters):
            logger.addFilter(RedactTokens())
