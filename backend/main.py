"""The FastAPI application: /api/v1, the reaper, the built frontend at /."""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import AsyncIterator, Awaitable, Callable
from pathlib import Path

from fastapi import FastAPI, Request, Response, status
from fastapi.concurrency import run_in_threadpool
from fastapi.middleware.cors import CORSMiddleware
from fastapi.responses import JSONResponse

from backend import reaper
from backend.api.main import api_router
from backend.apidocs import mount_docs
from backend.artifacts import make_store
from backend.db import session_factory
from backend.frontend import mount_frontend
from backend.queue import RunQueue
from backend.settings import Settings, get_settings
from pcail.config import ConfigError
from pcail.data import DatasetError

log = logging.getLogger(__name__)
API_PREFIX = "/api/v1"
FRONTEND_DIST = Path(__file__).resolve().parents[1] / "frontend" / "dist"


async def _reap_forever(settings: Settings) -> None:
    factory = session_factory(settings.sqlalchemy_url)

    def once() -> list[int]:
        with factory() as session:
            return reaper.reap(session, settings.heartbeat_timeout_s)

    while True:
        try:
            lost = await run_in_threadpool(once)
            if lost:
                log.warning("runs lost (stale heartbeat): %s", lost)
        except Exception:  # the reaper must outlive a database hiccup
            log.exception("reaper pass failed")
        await asyncio.sleep(settings.reaper_interval_s)


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the app; tables must already exist (``backend.migrate.upgrade``)."""
    settings = settings or get_settings()

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        task = None
        if settings.reaper_interval_s > 0:
            task = asyncio.create_task(_reap_forever(settings))
        yield
        if task is not None:
            task.cancel()

    app = FastAPI(
        title="PCAIL run service",
        version="0.1.0",
        openapi_url=f"{API_PREFIX}/openapi.json",
        docs_url=None,
        redoc_url=None,
        lifespan=lifespan,
    )
    app.state.settings = settings
    app.state.queue = RunQueue(settings)
    app.state.artifacts = make_store(settings)
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origins,
            allow_methods=["*"],
            allow_headers=["*"],
        )
    _add_error_handlers(app)
    _limit_uploads(app, settings)
    app.include_router(api_router, prefix=API_PREFIX)
    mount_docs(app, API_PREFIX)
    mount_frontend(app, settings.frontend_dir or FRONTEND_DIST)
    return app


def _add_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(ConfigError)
    async def config_error(_: Request, exc: ConfigError) -> JSONResponse:
        return JSONResponse(
            {"detail": str(exc), "field": exc.field},
            status_code=status.HTTP_422_UNPROCESSABLE_CONTENT,
        )

    @app.exception_handler(DatasetError)
    async def dataset_error(_: Request, exc: DatasetError) -> JSONResponse:
        return JSONResponse(
            {"detail": str(exc), "field": "dataset"},
            status_code=status.HTTP_422_UNPROCESSABLE_CONTENT,
        )


def _limit_uploads(app: FastAPI, settings: Settings) -> None:
    limit = int(settings.max_upload_mb * 2**20)

    @app.middleware("http")
    async def refuse_large_bodies(
        request: Request, call_next: Callable[[Request], Awaitable[Response]]
    ) -> Response:
        length = request.headers.get("content-length")
        if length and length.isdigit() and int(length) > limit:
            return JSONResponse(
                {"detail": f"request body is {length} bytes; the limit is {limit}"},
                status_code=status.HTTP_413_CONTENT_TOO_LARGE,
            )
        return await call_next(request)
