"""The /api/v1 router: every resource's router, in one place.

A request is matched against the routes in this order, one after the
other, at a cost of about 50 Python calls per route it passes (FastAPI's
included routers), so the routes the dashboard asks most often come first:
the runs' (the run list, a run's page, its metrics and events), then the
health check. Routes under different prefixes never overlap, so the order
changes no answer. It is also the order of the paths in the OpenAPI schema
(``frontend/openapi.json``); :mod:`pcail_service.main` mounts it.
"""

from fastapi import APIRouter

from pcail_service.api.routes import (
    algorithms,
    auth,
    campaigns,
    dataset_deletes,
    datasets,
    drive,
    envs,
    health,
    labels,
    paper,
    presets,
    replays,
    run_events,
    run_files,
    run_metrics,
    run_outputs,
    runs,
    sweeps,
    users,
)

api_router = APIRouter()
for module in (
    runs,
    run_metrics,
    run_outputs,
    run_events,
    run_files,
    health,
    auth,
    users,
    datasets,
    dataset_deletes,
    labels,
    campaigns,
    sweeps,
    algorithms,
    envs,
    presets,
    paper,
):
    api_router.include_router(module.router)
api_router.include_router(drive.router)
api_router.include_router(replays.router)
