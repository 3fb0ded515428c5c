"""Fixtures of the dashboard's browser tests: see :mod:`tests.e2e.stack`."""

from tests.e2e import csp_polling
from tests.e2e.stack import browser_page, chromium, stack  # noqa: F401

csp_polling.install()  # the pages' CSP forbids eval, which Playwright's own uses
