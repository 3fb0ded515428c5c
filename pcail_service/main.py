"""The FastAPI application (:func:`create_app`): /api/v1, the reaper, the built
frontend at /.

The service's other entry files: ``__main__.py`` (``python -m pcail_service``)
hands over to ``cli.py`` (the commands), whose ``serve``, ``api`` and
``worker`` start processes through ``server.py``; ``api/router.py`` gathers the
routers this app mounts.
"""

from __future__ import annotations

import asyncio
import contextlib
import gc
import logging
import math
from collections.abc import AsyncIterator, Iterator
from typing import Any

from fastapi import FastAPI, Request, status
from fastapi.concurrency import run_in_threadpool
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.middleware.cors import CORSMiddleware
from fastapi.responses import JSONResponse
from sqlalchemy.exc import DataError, OperationalError
from sqlalchemy.exc import TimeoutError as PoolTimeout

from pcail.config import ConfigError
from pcail.data import DatasetError
from pcail_service import reaper
from pcail_service.api.router import api_router
from pcail_service.apidocs import mount_docs
from pcail_service.artifacts import make_store
from pcail_service.db import PoolLimits, configure_pool, session_factory
from pcail_service.frontend import dashboard_dir, mount_frontend
from pcail_service.logs import redact_access_log
from pcail_service.middleware import RequestGuard, SecurityHeaders, token_check
from pcail_service.queue import RunQueue
from pcail_service.ratelimit import LoginLimiter
from pcail_service.run_feed import RunFeeds
from pcail_service.runs import TooManyActive
from pcail_service.series_cache import SeriesCache
from pcail_service.settings import Settings, get_settings
from pcail_service.streams import StreamSlots
from pcail_service.trusted_tokens import TrustedTokens

log = logging.getLogger(__name__)
API_PREFIX = "/api/v1"
FRONTEND_DIST = dashboard_dir()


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


@contextlib.contextmanager
def _startup_heap_frozen() -> Iterator[None]:
    """Keep what the process built to start (about 140,000 objects: the app,
    its routes and models, the libraries) out of the garbage collector's
    full passes while it serves. A full pass over them stopped every request
    of the process for about 150 ms, once in about 3,000 requests (a run
    page's, this project's 2-core machine): part of the latency's long tail.
    Frozen, a full pass takes 6-12 ms. What requests allocate is still
    collected. No collection comes first: startup leaves little garbage, and
    a collection would cost every app start (each test's) about 0.1 s."""
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the app; tables must already exist (``pcail_service.migrate.upgrade``)."""
    settings = settings or get_settings()
    configure_pool(PoolLimits(settings.db_pool_size, settings.db_pool_timeout_s))

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        task = None
        if settings.reaper_interval_s > 0:
            task = asyncio.create_task(_reap_forever(settings))
        with _startup_heap_frozen():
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
    app.state.db_permits = asyncio.Semaphore(settings.db_pool_size)
    app.state.queue = RunQueue(settings)
    app.state.artifacts = make_store(settings)
    app.state.stream_slots = StreamSlots(
        settings.sqlalchemy_url, settings.sse_streams_per_user
    )
    app.state.series = SeriesCache()
    app.state.trusted_tokens = TrustedTokens(settings.trusted_token_s)
    app.state.run_feeds = RunFeeds(settings.sqlalchemy_url, settings.sse_poll_s)
    app.state.login_limiter = LoginLimiter(
        settings.sqlalchemy_url,
        account_failures=settings.login_failures_per_account,
        client_failures=settings.login_failures_per_client,
        lockout_s=settings.login_lockout_s,
    )
    limiter: LoginLimiter = app.state.login_limiter
    app.add_middleware(
        RequestGuard,
        settings=settings,
        authorized=token_check(settings),
        locked=lambda client: math.ceil(limiter.clients.retry_after(client)),
    )
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origins,
            allow_methods=["*"],
            allow_headers=["*"],
        )
    app.add_middleware(SecurityHeaders, hsts_seconds=settings.hsts_seconds)
    _add_error_handlers(app, settings)
    redact_access_log()
    app.include_router(api_router, prefix=API_PREFIX)
    mount_docs(app, API_PREFIX)
    mount_frontend(app, settings.frontend_dir or FRONTEND_DIST)
    return app


def json_safe(value: Any, limit: int = 200) -> Any:
    """``value`` as strict JSON: non-finite floats become their names, text with
    lone surrogates is escaped, long text is cut to ``limit`` characters."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, str):
        value = value.encode("utf-8", "backslashreplace").decode("utf-8")
        return value if len(value) <= limit else value[:limit] + "…"
    if isinstance(value, dict):
        return {str(json_safe(k)): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


def _busy(detail: str) -> JSONResponse:
    """503 with ``detail``, asking the client to come back in 5 s."""
    return JSONResponse(
        {"detail": detail},
        status_code=status.HTTP_503_SERVICE_UNAVAILABLE,
        headers={"Retry-After": "5"},
    )


def _add_error_handlers(app: FastAPI, settings: Settings) -> None:
    @app.exception_handler(RequestValidationError)
    async def invalid_request(_: Request, exc: RequestValidationError) -> JSONResponse:
        """FastAPI's 422, also when the input is NaN or holds lone surrogates
        (the default handler fails on those with a 500); nothing is logged."""
        return JSONResponse(
            {"detail": json_safe(jsonable_encoder(exc.errors()))},
            status_code=status.HTTP_422_UNPROCESSABLE_CONTENT,
        )

    @app.exception_handler(ConfigError)
    async def config_error(_: Request, exc: ConfigError) -> JSONResponse:
        code = status.HTTP_422_UNPROCESSABLE_CONTENT
        if isinstance(exc, TooManyActive):
            code = status.HTTP_429_TOO_MANY_REQUESTS
        return JSONResponse({"detail": str(exc), "field": exc.field}, status_code=code)

    @app.exception_handler(DataError)
    async def data_error(_: Request, exc: DataError) -> JSONResponse:
        log.warning("database refused a value: %s", exc.orig)
        return JSONResponse(
            {"detail": "a value is out of range or not allowed by the database"},
            status_code=status.HTTP_422_UNPROCESSABLE_CONTENT,
        )

    @app.exception_handler(PoolTimeout)
    async def pool_exhausted(_: Request, exc: PoolTimeout) -> JSONResponse:
        log.warning("no free database connection: %s", exc)
        return _busy(
            "the database is busy: every connection of this API process stayed "
            f"in use for {settings.db_pool_timeout_s:g} s; try again in a "
            "few seconds (operators: PCAIL_DB_POOL_SIZE, docs/deploy.md)"
        )

    @app.exception_handler(OperationalError)
    async def database_unavailable(_: Request, exc: OperationalError) -> JSONResponse:
        log.error("the database could not answer: %s", exc.orig)
        return _busy(
            "the database could not answer (it may be down, restarting or at "
            "its connection limit); try again in a few seconds"
        )

    @app.exception_handler(OverflowError)
    async def overflow(_: Request, exc: OverflowError) -> JSONResponse:
        return JSONResponse(
            {"detail": "a number is too large"},
            status_code=status.HTTP_422_UNPROCESSABLE_CONTENT,
        )

    @app.exception_handler(DatasetError)
    async def dataset_error(_: Request, exc: DatasetError) -> JSONResponse:
        return JSONResponse(
            {"detail": str(exc), "field": "dataset"},
            status_code=status.HTTP_422_UNPROCESSABLE_CONTENT,
        )
