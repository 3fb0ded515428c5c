"""``wait_for_function`` that works on pages whose CSP forbids ``eval``.

Playwright's own ``wait_for_function`` builds its predicate in the page with
``new Function``, which the service's Content-Security-Policy refuses
(``script-src`` without ``'unsafe-eval'``, pcail_service/csp.py). This one polls
the expression from Python through ``evaluate`` (the DevTools
protocol, which a page's CSP does not govern), with the same arguments,
timeouts and result, so the browser tests run against the real policy
instead of switching it off (``bypass_csp``).
"""

from __future__ import annotations

import time
from typing import Any

from playwright.sync_api import Frame, JSHandle, Page, TimeoutError


def wait_for_function(
    self: Page | Frame,
    expression: str,
    *,
    arg: Any = None,
    polling: float | str | None = None,
    timeout: float | None = None,
) -> JSHandle:
    """Returns once ``expression`` is truthy, as a handle of its value.

    Raises:
        TimeoutError: After ``timeout`` ms (default: the page's default
            timeout; 0: none).
    """
    page = self if isinstance(self, Page) else self.page
    limit = page._impl_obj._timeout_settings.timeout(timeout)
    deadline = time.monotonic() + limit / 1000 if limit else float("inf")
    interval = polling / 1000 if isinstance(polling, int | float) else 0.1
    while True:
        if self.evaluate(expression, arg):
            return self.evaluate_handle(expression, arg)
        if time.monotonic() > deadline:
            raise TimeoutError(f"wait_for_function: Timeout {limit}ms exceeded.")
        time.sleep(interval)


def install() -> None:
    """Use :func:`wait_for_function` for every Playwright page and frame."""
    Page.wait_for_function = wait_for_function  # type: ignore[method-assign]
    Frame.wait_for_function = wait_for_function  # type: ignore[method-assign]
