"""The built browser app at ``/``: files of its build, else its index.html.

Client-side routes (``/runs/12``) get ``index.html`` so that a reload or a
shared link opens the page; paths under ``/api``, ``/viewer`` and ``/docs``
are never answered with it (a wrong API path stays a 404).
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from fastapi.staticfiles import StaticFiles
from starlette.exceptions import HTTPException
from starlette.responses import PlainTextResponse, Response
from starlette.types import Scope

RESERVED = ("api", "viewer", "docs")
"""First path segments that belong to the service, not to the app."""
PACKAGED = Path(__file__).resolve().parent / "dashboard"
CHECKOUT = Path(__file__).resolve().parents[1] / "frontend" / "dist"


def dashboard_dir() -> Path:
    """The dashboard's build: shipped in the wheel (``pcail_service/dashboard``, see
    setup.py), else the checkout's ``frontend/dist``."""
    return PACKAGED if (PACKAGED / "index.html").is_file() else CHECKOUT


class SinglePageApp(StaticFiles):
    """Static files with ``index.html`` for every unknown, non-reserved path."""

    async def check_config(self) -> None:
        """A missing build is answered per request, not refused as a setup error."""
        if self._built():
            await super().check_config()

    async def get_response(self, path: str, scope: Scope) -> Response:
        if self._is_client_route(path) and not self._built():
            return PlainTextResponse(
                "The dashboard is not built: run `make frontend`.", status_code=503
            )
        try:
            response = await super().get_response(path, scope)
        except HTTPException as exc:
            if exc.status_code != 404 or not self._is_client_route(path):
                raise
            response = await super().get_response("index.html", scope)
        if response.media_type == "text/html":
            response.headers["Cache-Control"] = "no-cache"
        return response

    def _built(self) -> bool:
        return (Path(str(self.directory)) / "index.html").is_file()

    @staticmethod
    def _is_client_route(path: str) -> bool:
        first = path.strip("/").split("/", 1)[0]
        return first not in RESERVED and "." not in path.rsplit("/", 1)[-1]


def mount_frontend(app: FastAPI, dist: Path) -> None:
    """Serve ``dist`` at ``/`` (after every other route), built now or later."""
    app.mount(
        "/", SinglePageApp(directory=dist, html=True, check_dir=False), name="frontend"
    )
