"""A typed client of the run service's REST API (``/api/v1``).

Example:
    >>> client = Client.login("http://127.0.0.1:8000", "me@lab.org", "secret")
    >>> run = client.submit({"algo": "pcail", "env_id": "Pendulum-v1",
    ...                      "dataset": "bundled/pendulum_mixture"})
    >>> run = client.wait(run.id)
    >>> client.metrics(run.id, ["eval/return_mean"])["eval/return_mean"][-1]
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping, Sequence
from datetime import datetime
from typing import Any

import httpx

from pcail.config import TrainConfig

FINAL = frozenset({"succeeded", "failed", "errored", "cancelled", "lost"})
"""Statuses a run does not leave by itself."""
RETRIED_METHODS = frozenset({"GET", "HEAD", "PUT", "DELETE", "OPTIONS"})
"""Idempotent methods (RFC 9110, 9.2.2): sending one again changes nothing more,
so a busy answer to one is retried; a POST is never sent twice."""
BUSY = frozenset({429, 503})
"""Statuses that say "later": retried when they carry ``Retry-After``."""


class RemoteError(RuntimeError):
    """The service refused a request; ``field`` names the bad config field."""

    def __init__(self, status: int, detail: str, field: str | None = None) -> None:
        super().__init__(f"HTTP {status}: {detail}")
        self.status = status
        self.detail = detail
        self.field = field


@dataclasses.dataclass(frozen=True)
class Run:
    """A run as the service reports it."""

    id: int
    name: str
    algo: str
    env_id: str
    status: str
    config: dict[str, Any]
    tags: tuple[str, ...]
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    attempt: int
    progress_done: int
    progress_total: int
    score: float | None
    iterations: int | None
    timesteps: int | None
    error: str | None
    worker: str | None

    @property
    def finished(self) -> bool:
        """Whether the run reached a final status."""
        return self.status in FINAL

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Run:
        """Build from the API's ``RunPublic`` JSON, or a ``RunSummary`` of the
        run list (no config: ``config`` is then empty, :meth:`Client.run` has it)."""

        def when(key: str) -> datetime | None:
            value = data.get(key)
            return datetime.fromisoformat(value) if value else None

        names = {f.name for f in dataclasses.fields(cls)}
        values = {k: v for k, v in data.items() if k in names}
        values.update(
            config=dict(data.get("config", {})),
            tags=tuple(data.get("tags", ())),
            created_at=when("created_at"),
            started_at=when("started_at"),
            finished_at=when("finished_at"),
        )
        return cls(**values)


Series = list[tuple[int, float]]


def _retry_after(response: httpx.Response) -> float | None:
    """Seconds a busy answer (429, 503) asks to wait, else None. Only the
    delay-seconds form of ``Retry-After`` is read (the service sends it)."""
    if response.status_code not in BUSY:
        return None
    value = response.headers.get("retry-after", "")
    try:
        seconds = float(value)
    except ValueError:
        return None
    return seconds if seconds >= 0 else None


class Client:
    """Talks to one service with one bearer token."""

    def __init__(
        self,
        url: str,
        token: str | None = None,
        *,
        timeout: float = 30.0,
        transport: httpx.BaseTransport | None = None,
        retries: int = 3,
        max_wait_s: float = 30.0,
    ) -> None:
        """A client of the service at ``url``.

        Args:
            url: The service (``http://host:port``).
            token: A bearer token (:meth:`login` gets one).
            timeout: Seconds a request may take.
            transport: httpx's transport, where not the network.
            retries: How often an idempotent request answered 503 or 429
                with ``Retry-After`` (a busy database, a rate limit) is sent
                again, after waiting what the header says.
            max_wait_s: The longest such wait.
        """
        self.retries = retries
        self.max_wait_s = max_wait_s
        headers = {"Authorization": f"Bearer {token}"} if token else {}
        self.http = httpx.Client(
            base_url=url.rstrip("/") + "/api/v1",
            headers=headers,
            timeout=timeout,
            transport=transport,
        )

    @classmethod
    def login(cls, url: str, email: str, password: str, **kwargs: Any) -> Client:
        """Log in with email and password and keep the token."""
        client = cls(url, **kwargs)
        body = client._request(
            "POST", "/auth/login", data={"username": email, "password": password}
        )
        client.http.headers["Authorization"] = f"Bearer {body['access_token']}"
        return client

    def close(self) -> None:
        """Close the connection pool."""
        self.http.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def _send(self, method: str, path: str, **kwargs: Any) -> httpx.Response:
        """One request, sent again while the service says it is busy (see
        ``retries``)."""
        response = self.http.request(method, path, **kwargs)
        for _ in range(self.retries):
            wait = _retry_after(response)
            if wait is None or method.upper() not in RETRIED_METHODS:
                break
            time.sleep(min(wait, self.max_wait_s))
            response = self.http.request(method, path, **kwargs)
        return response

    def _request(self, method: str, path: str, **kwargs: Any) -> Any:
        response = self._send(method, path, **kwargs)
        if response.is_error:
            try:
                body = response.json()
            except ValueError:
                body = {"detail": response.text}
            detail = body.get("detail", body)
            raise RemoteError(response.status_code, str(detail), body.get("field"))
        if response.status_code == 204:
            return None
        return response.json()

    # -- service ---------------------------------------------------------------
    def health(self) -> dict[str, Any]:
        """Database, broker and worker status (also when degraded, a 503)."""
        response = self._send("GET", "/health")
        if response.status_code not in (200, 503):
            return self._request("GET", "/health")
        return response.json()

    def change_password(self, current: str, new: str) -> None:
        """Replace this user's password (other tokens of theirs are revoked)."""
        self._request(
            "POST",
            "/auth/password",
            json={"current_password": current, "new_password": new},
        )

    def create_token(
        self, name: str, expires_in_days: int = 90, current_password: str | None = None
    ) -> str:
        """A new API token for scripts (its secret is returned once). A token may
        not outlive the one that makes it (a sign-in lasts hours) unless
        ``current_password`` confirms it is the account's owner."""
        body: dict[str, Any] = {"name": name, "expires_in_days": expires_in_days}
        if current_password is not None:
            body["current_password"] = current_password
        return self._request("POST", "/auth/tokens", json=body)["token"]

    # -- datasets --------------------------------------------------------------
    def register_dataset(
        self, name: str, path: str, env_id: str | None = None
    ) -> dict[str, Any]:
        """Register a file the service can read; returns the dataset."""
        return self._request(
            "POST", "/datasets", json={"name": name, "path": path, "env_id": env_id}
        )

    def datasets(self, env_id: str | None = None) -> list[dict[str, Any]]:
        """Registered datasets (first 500)."""
        params = {"limit": 500, **({"env_id": env_id} if env_id else {})}
        return self._request("GET", "/datasets", params=params)["data"]

    # -- runs --------------------------------------------------------------------
    def submit(
        self,
        config: TrainConfig | Mapping[str, Any],
        *,
        name: str = "",
        dataset_id: int | None = None,
        label_set_id: int | None = None,
    ) -> Run:
        """Launch a run; it comes back ``pending``."""
        data = config.to_dict() if isinstance(config, TrainConfig) else dict(config)
        body = self._request(
            "POST",
            "/runs",
            json={
                "config": data,
                "name": name,
                "dataset_id": dataset_id,
                "label_set_id": label_set_id,
            },
        )
        return Run.from_json(body)

    def run(self, run_id: int) -> Run:
        """One run."""
        return Run.from_json(self._request("GET", f"/runs/{run_id}"))

    def runs(
        self,
        *,
        status: Sequence[str] = (),
        algo: str | None = None,
        env_id: str | None = None,
        tag: str | None = None,
        sweep_id: int | None = None,
        offset: int = 0,
        limit: int = 50,
    ) -> list[Run]:
        """Runs, newest first, filtered: summaries, with an empty ``config``
        (:meth:`run` gives a run's whole record)."""
        params: dict[str, Any] = {"offset": offset, "limit": limit}
        if status:
            params["status"] = list(status)
        for key, value in (
            ("algo", algo),
            ("env_id", env_id),
            ("tag", tag),
            ("sweep_id", sweep_id),
        ):
            if value is not None:
                params[key] = value
        body = self._request("GET", "/runs", params=params)
        return [Run.from_json(r) for r in body["data"]]

    def sweep(
        self,
        name: str,
        *,
        base: Mapping[str, Any],
        algos: Sequence[str],
        envs: Sequence[str],
        seeds: Sequence[int] = (0,),
        fields: Mapping[str, Sequence[Any]] | None = None,
        datasets: Mapping[str, str] | None = None,
    ) -> dict[str, Any]:
        """Launch a grid of runs: ``algos x envs x seeds`` and every combination
        of the values of ``fields`` (dotted config fields, e.g.
        ``{"params.disc_lr": [1e-4, 3e-4]}``) on ``base``. One invalid run
        rejects the whole sweep. Returns the sweep with its ``run_ids``."""
        return self._request(
            "POST",
            "/sweeps",
            json={
                "name": name,
                "base": dict(base),
                "algos": list(algos),
                "envs": list(envs),
                "seeds": list(seeds),
                "fields": {k: list(v) for k, v in (fields or {}).items()},
                "datasets": dict(datasets or {}),
            },
        )

    def cancel(self, run_id: int) -> Run:
        """Cancel a pending or running run."""
        return Run.from_json(self._request("POST", f"/runs/{run_id}/cancel"))

    def retry(self, run_id: int) -> Run:
        """Start a new attempt (a lost run resumes from its checkpoint)."""
        return Run.from_json(self._request("POST", f"/runs/{run_id}/retry"))

    def wait(
        self, run_id: int, *, timeout: float | None = None, poll_s: float = 2.0
    ) -> Run:
        """Poll until the run is final.

        Raises:
            TimeoutError: When ``timeout`` seconds pass first.
        """
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            run = self.run(run_id)
            if run.finished:
                return run
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError(f"run {run_id} still {run.status} after {timeout} s")
            time.sleep(poll_s)

    def versions(self, run_id: int) -> dict[str, Any] | None:
        """The code a finished run was made with (its ``versions.json``), or
        None when the service has none for it (a run made before 0.2.0)."""
        try:
            return dict(self._request("GET", f"/runs/{run_id}/files/versions"))
        except RemoteError as exc:
            if exc.status == 404:
                return None
            raise

    def metrics(
        self,
        run_id: int,
        keys: Sequence[str] = (),
        *,
        since: int | None = None,
        max_points: int = 2000,
    ) -> dict[str, Series]:
        """``{key: [(step, value), ...]}``; ``prefix/*`` keys select groups."""
        params: dict[str, Any] = {"max_points": max_points}
        if keys:
            params["keys"] = list(keys)
        if since is not None:
            params["since"] = since
        body = self._request("GET", f"/runs/{run_id}/metrics", params=params)
        return {
            s["key"]: list(zip(s["steps"], s["values"], strict=True))
            for s in body["series"]
        }
