"""Fixtures of the dashboard's browser tests: see :mod:`tests.e2e.stack`."""

from tests.e2e.stack import browser_page, chromium, stack  # noqa: F401
