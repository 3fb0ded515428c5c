"""The /api/v1 router: every resource's router, in one place."""

from fastapi import APIRouter

from backend.api.routes import (
    algorithms,
    auth,
    datasets,
    drive,
    envs,
    health,
    labels,
    replays,
    runs,
    sweeps,
    users,
)

api_router = APIRouter()
for module in (health, auth, users, datasets, labels, runs, sweeps, algorithms, envs):
    api_router.include_router(module.router)
api_router.include_router(drive.router)
api_router.include_router(replays.router)
