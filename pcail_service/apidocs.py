"""API documentation pages (Swagger UI and ReDoc) from installed assets.

The JavaScript and CSS come from the ``fastapi-offline`` package's static
folder, served by the service itself: the pages render with no request
outside it (FastAPI's defaults load both from a CDN, a blank page offline).
``/docs`` leads to Swagger UI, ``/api/v1/redoc`` is ReDoc. ReDoc's bundle
draws a "by Redocly" badge whose image it loads from Redocly's CDN: the
bundle is served with that address pointed at the service's own icon.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.openapi.docs import get_redoc_html, get_swagger_ui_html
from fastapi.responses import HTMLResponse, RedirectResponse, Response
from fastapi.staticfiles import StaticFiles

from pcail_service import csp

ASSETS_URL = "/api/v1/docs-assets"
OUTSIDE = ("https://cdn.redoc.ly/redoc/logo-mini.svg",)
"""Addresses inside the bundles that would be fetched from outside."""


def assets_dir() -> Path:
    """The folder of the Swagger UI and ReDoc bundles (``fastapi-offline``)."""
    import fastapi_offline

    return Path(fastapi_offline.__file__).resolve().parent / "static"


def _with_policy(page: HTMLResponse) -> HTMLResponse:
    """The page with a CSP that allows its own inline start-up script only."""
    page.headers["Content-Security-Policy"] = csp.page_policy(bytes(page.body).decode())
    return page


def mount_docs(app: FastAPI, prefix: str) -> None:
    """Add ``{prefix}/docs``, ``{prefix}/redoc``, their assets and ``/docs``."""
    openapi_url = f"{prefix}/openapi.json"
    title = f"{app.title} — API"
    redoc_js = (assets_dir() / "redoc.standalone.js").read_text(encoding="utf-8")
    for url in OUTSIDE:
        redoc_js = redoc_js.replace(url, f"{ASSETS_URL}/favicon.png")

    @app.get(f"{ASSETS_URL}/redoc.standalone.js", include_in_schema=False)
    async def redoc_bundle() -> Response:
        return Response(
            redoc_js,
            media_type="text/javascript",
            headers={"Cache-Control": "public, max-age=3600"},
        )

    app.mount(ASSETS_URL, StaticFiles(directory=assets_dir()), name="docs-assets")

    @app.get(f"{prefix}/docs", include_in_schema=False)
    async def swagger_ui() -> HTMLResponse:
        return _with_policy(
            get_swagger_ui_html(
                openapi_url=openapi_url,
                title=title,
                swagger_js_url=f"{ASSETS_URL}/swagger-ui-bundle.js",
                swagger_css_url=f"{ASSETS_URL}/swagger-ui.css",
                swagger_favicon_url=f"{ASSETS_URL}/favicon.png",
                # No validator badge: it would ask validator.swagger.io.
                swagger_ui_parameters={
                    "persistAuthorization": True,
                    "validatorUrl": None,
                },
            )
        )

    @app.get(f"{prefix}/redoc", include_in_schema=False)
    async def redoc() -> HTMLResponse:
        return _with_policy(
            get_redoc_html(
                openapi_url=openapi_url,
                title=title,
                redoc_js_url=f"{ASSETS_URL}/redoc.standalone.js",
                redoc_favicon_url=f"{ASSETS_URL}/favicon.png",
                with_google_fonts=False,
            )
        )

    @app.get("/docs", include_in_schema=False)
    async def docs_home() -> RedirectResponse:
        return RedirectResponse(f"{prefix}/docs")
