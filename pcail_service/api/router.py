"""The /api/v1 router: every resource's router, in one place.

Their order is the order of the paths in the OpenAPI schema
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
    health,
    auth,
    users,
    datasets,
    dataset_deletes,
    labels,
    campaigns,
    runs,
    run_metrics,
    run_outputs,
    run_events,
    run_files,
    sweeps,
    algorithms,
    envs,
    presets,
    paper,
):
    api_router.include_router(module.router)
api_router.include_router(drive.router)
api_router.include_router(replays.router)
