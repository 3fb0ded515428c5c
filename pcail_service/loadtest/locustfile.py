"""What a simulated dashboard user requests, one scenario per locust run.

Read from the environment (set by :mod:`pcail_service.loadtest.bench`):
``PCAIL_LOAD_SCENARIO`` (``runs``, ``run_page``, ``run_page_each``,
``compare``, ``static``, ``health``), ``PCAIL_LOAD_TOKENS`` (JSON list: the
lab users' tokens, shared round-robin), ``PCAIL_LOAD_RUNS`` (JSON list of
run ids with series), ``PCAIL_LOAD_MAX_TASKS`` (each user stops after this
many tasks: the count bound beside locust's ``--run-time``) and
``PCAIL_LOAD_WAIT_S`` (a user's pause between tasks, uniform in [0.5, 1.5]
times it: a person's dashboard refreshing).

A task is what one page asks for. ``run_page`` is what the dashboard's run
page requests, in its order: the run, then at once (as a browser sends
them) every series (``points`` 5,000; the series carry the metric keys and
the alpha trace ``schedule/alpha``), the rollouts and the log, reported
together as ``run page data (run, then 3 at once)``. ``run_page_each`` asks
every run endpoint in turn (the run, its metric keys, every series, the
alpha trace, the rollouts), together as ``run page data (5 requests in
turn)``: the cost of a client that reads them one by one. ``compare`` is
the run, keys and returns of 10 runs, all asked at once as the Compare page
does, together as ``compare data (10 runs)``. A user has a browser's six
connections.
Like a browser, a user sends back the ``ETag`` it got for a URL
(``If-None-Match``). Users are locust's ``FastHttpUser`` (geventhttpclient):
the load generator shares the server's cores, and it costs a fraction of the
``requests``-based ``HttpUser``'s CPU per request.
"""

from __future__ import annotations

import itertools
import json
import os
import random
import re
import time
from urllib.parse import urlencode

from gevent.pool import Group
from locust import FastHttpUser, between, events, task
from locust.exception import StopUser

SCENARIO = os.environ.get("PCAIL_LOAD_SCENARIO", "runs")
TOKENS = json.loads(os.environ.get("PCAIL_LOAD_TOKENS", "[]"))
RUNS = json.loads(os.environ.get("PCAIL_LOAD_RUNS", "[]"))
MAX_TASKS = int(os.environ.get("PCAIL_LOAD_MAX_TASKS", "60"))
WAIT_S = float(os.environ.get("PCAIL_LOAD_WAIT_S", "1.0"))
API = "/api/v1"
_numbers = itertools.count()


class DashboardUser(FastHttpUser):
    """One person with the dashboard open on the scenario's page."""

    wait_time = between(0.5 * WAIT_S, 1.5 * WAIT_S)
    concurrency = 6
    """Connections per user: a browser's six per host (HTTP/1.1)."""

    def on_start(self) -> None:
        number = next(_numbers)
        self.auth = {"Authorization": f"Bearer {TOKENS[number % len(TOKENS)]}"}
        self.rng = random.Random(number)
        self.tasks_done = 0
        self.etags: dict[str, str] = {}
        self.assets: list[str] = []

    def _fetch(self, path: str, name: str, **params) -> None:
        url = f"{path}?{urlencode(params, doseq=True)}" if params else path
        headers = dict(self.auth)
        if url in self.etags:
            headers["If-None-Match"] = self.etags[url]
        with self.client.get(url, headers=headers, name=name, catch_response=True) as r:
            if r.status_code not in (200, 304):
                r.failure(f"{r.status_code}: {(r.text or '')[:200]}")
            elif r.headers.get("etag"):
                self.etags[url] = r.headers["etag"]

    def _timed(self, name: str, steps) -> None:
        """Time ``steps`` as one page: each step is a call, or a tuple of calls
        sent at once (the page waits for all of them)."""
        start = time.perf_counter()
        error = None
        try:
            for step in steps:
                if isinstance(step, tuple):
                    group = Group()
                    for call in step:
                        group.spawn(call)
                    group.join(raise_error=True)
                else:
                    step()
        except Exception as exc:  # reported as the group's failure
            error = exc
        events.request.fire(
            request_type="PAGE",
            name=name,
            response_time=(time.perf_counter() - start) * 1000,
            response_length=0,
            exception=error,
            context={},
        )

    @task
    def page(self) -> None:
        if self.tasks_done >= MAX_TASKS:
            raise StopUser()
        self.tasks_done += 1
        getattr(self, SCENARIO)()

    def runs(self) -> None:
        self._fetch(f"{API}/runs?limit=50", "GET /runs?limit=50")

    def run_page(self) -> None:
        run = self.rng.choice(RUNS)
        base = f"{API}/runs/{run}"
        self._timed(
            "run page data (run, then 3 at once)",
            [
                lambda: self._fetch(base, "GET /runs/{id}"),
                (
                    lambda: self._fetch(
                        f"{base}/metrics",
                        "GET /runs/{id}/metrics (all keys)",
                        points=5000,
                    ),
                    lambda: self._fetch(f"{base}/rollouts", "GET /runs/{id}/rollouts"),
                    lambda: self._fetch(f"{base}/log", "GET /runs/{id}/log"),
                ),
            ],
        )

    def run_page_each(self) -> None:
        run = self.rng.choice(RUNS)
        base = f"{API}/runs/{run}"
        self._timed(
            "run page data (5 requests in turn)",
            [
                lambda: self._fetch(base, "GET /runs/{id}"),
                lambda: self._fetch(
                    f"{base}/metrics/keys", "GET /runs/{id}/metrics/keys"
                ),
                lambda: self._fetch(
                    f"{base}/metrics",
                    "GET /runs/{id}/metrics (all keys)",
                    points=1000,
                    max_points=1000,
                ),
                lambda: self._fetch(f"{base}/alpha", "GET /runs/{id}/alpha"),
                lambda: self._fetch(f"{base}/rollouts", "GET /runs/{id}/rollouts"),
            ],
        )

    def compare(self) -> None:
        picked = self.rng.sample(RUNS, 10)
        calls: list = []
        for run in picked:
            base = f"{API}/runs/{run}"
            calls += [
                lambda base=base: self._fetch(base, "GET /runs/{id}"),
                lambda base=base: self._fetch(
                    f"{base}/metrics/keys", "GET /runs/{id}/metrics/keys"
                ),
                lambda base=base: self._fetch(
                    f"{base}/metrics",
                    "GET /runs/{id}/metrics (eval/return_mean)",
                    keys="eval/return_mean",
                    points=1000,
                    max_points=1000,
                ),
            ]
        self._timed("compare data (10 runs)", [tuple(calls)])

    def static(self) -> None:
        if not self.assets:
            index = self.client.get("/", name="GET / (index.html)").text
            self.assets = re.findall(r'(?:src|href)="(/assets/[^"]+)"', index)
        self._fetch("/", "GET / (index.html)")
        for asset in self.assets:
            self._fetch(asset, "GET /assets/* (js, css)")

    def health(self) -> None:
        self._fetch(f"{API}/health", "GET /health")
