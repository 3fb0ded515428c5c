"""The dashboard's most frequent requests are matched first: a request passes
every route before its own, at about 50 Python calls each (FastAPI's included
routers), which cost a run page's request about a third of the event loop's
work when the runs' routes came after the other resources'."""

from __future__ import annotations

import json

from pcail_service import openapi

RUN_PAGE = (
    "/api/v1/runs",
    "/api/v1/runs/{run_id}",
    "/api/v1/runs/{run_id}/metrics",
    "/api/v1/runs/{run_id}/rollouts",
    "/api/v1/runs/{run_id}/log",
)


def test_the_run_routes_come_before_every_other_resource() -> None:
    paths = list(json.loads(openapi.render())["paths"])  # in the matching order
    first_other = next(
        i for i, p in enumerate(paths) if not p.startswith("/api/v1/runs")
    )
    assert all(paths.index(p) < first_other for p in RUN_PAGE)
    assert paths[first_other] == "/api/v1/health"
