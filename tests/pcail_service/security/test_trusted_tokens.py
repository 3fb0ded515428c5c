"""A process trusts a token it checked for ``trusted_token_s``, for reads only,
and forgets every such trust when a write of its own commits."""

from __future__ import annotations

import time
from datetime import UTC, datetime, timedelta

from sqlalchemy import event, select, update

from pcail_service.db import session_factory
from pcail_service.models import ApiToken, Run, User
from pcail_service.testing import make_settings, start_api


def _token_queries(api) -> list[str]:
    """Every statement of the request engine that reads the token table."""
    from pcail_service.db import get_engine

    seen: list[str] = []
    engine = get_engine(api.settings.sqlalchemy_url, requests=True)

    @event.listens_for(engine, "before_cursor_execute")
    def _seen(conn, cursor, statement, *args) -> None:
        if "api_tokens" in statement:
            seen.append(statement)

    return seen


def _revoke_in_database(api, role: str) -> None:
    """Revoke ``role``'s session as another process would: in the database."""
    email = f"{role}@x.org"
    with session_factory(api.settings.sqlalchemy_url)() as session:
        user_id = session.scalar(select(User.id).where(User.email == email))
        session.execute(
            update(ApiToken)
            .where(ApiToken.user_id == user_id)
            .values(revoked_at=datetime.now(UTC))
        )
        session.commit()


def test_reads_within_the_window_check_the_token_once(api) -> None:
    seen = _token_queries(api)
    for _ in range(5):
        assert api.call("GET", "/auth/me", "labeler").status_code == 200
    assert len(seen) == 1


def test_a_revocation_elsewhere_holds_for_reads_within_the_window(
    tmp_path, sqlite_url
) -> None:
    service = start_api(make_settings(tmp_path, sqlite_url, trusted_token_s=0.5))
    with service.client:
        assert service.call("GET", "/auth/me", "labeler").status_code == 200
        _revoke_in_database(service, "labeler")
        time.sleep(0.6)
        r = service.call("GET", "/auth/me", "labeler")
        assert r.status_code == 401, r.text


def test_writes_never_use_a_trusted_token(api) -> None:
    """A write without a body (which the body guard does not check) is
    refused by the caller's own check, in the database."""
    assert api.call("GET", "/auth/me", "labeler").status_code == 200
    _revoke_in_database(api, "labeler")
    r = api.call("DELETE", "/auth/tokens/999999", "labeler")
    assert r.status_code == 401, r.text


def test_a_revocation_through_this_process_holds_at_once(api) -> None:
    made = api.call(
        "POST",
        "/auth/tokens",
        "researcher",
        json={"name": "script", "current_password": "password-1"},
    )
    assert made.status_code == 201, made.text
    headers = {"Authorization": f"Bearer {made.json()['token']}"}
    assert api.client.get("/api/v1/auth/me", headers=headers).status_code == 200
    api.call("DELETE", f"/auth/tokens/{made.json()['id']}", "researcher")
    assert api.client.get("/api/v1/auth/me", headers=headers).status_code == 401


def test_a_deactivation_through_this_process_holds_at_once(api) -> None:
    assert api.call("GET", "/runs", "labeler").status_code == 200
    users = api.call("GET", "/users", "admin").json()["data"]
    labeler = next(u for u in users if u["email"] == "labeler@x.org")
    r = api.call("PATCH", f"/users/{labeler['id']}", "admin", json={"is_active": False})
    assert r.status_code == 200
    assert api.call("GET", "/runs", "labeler").status_code == 401


def test_a_token_expiring_inside_the_window_is_refused(tmp_path, sqlite_url) -> None:
    service = start_api(make_settings(tmp_path, sqlite_url, trusted_token_s=60))
    with service.client:
        soon = datetime.now(UTC) + timedelta(seconds=1)
        with session_factory(service.settings.sqlalchemy_url)() as session:
            session.execute(update(ApiToken).values(expires_at=soon))
            session.commit()
        assert service.call("GET", "/auth/me", "labeler").status_code == 200
        time.sleep(max(0.0, (soon - datetime.now(UTC)).total_seconds()) + 0.1)
        assert service.call("GET", "/auth/me", "labeler").status_code == 401


def test_a_trusted_read_sees_the_user_a_checked_read_sees(api, tmp_path) -> None:
    """The remembered user, merged into the request's session, answers like
    the one loaded from the database: the same record, the same role (a
    labeler's trusted read still hides server paths)."""
    seen = _token_queries(api)
    checked = api.call("GET", "/auth/me", "labeler").json()
    trusted = api.call("GET", "/auth/me", "labeler").json()
    assert trusted == checked and trusted["role"] == "labeler"
    with session_factory(api.settings.sqlalchemy_url)() as session:
        run = Run(
            name="r",
            algo="gail",
            env_id="Pendulum-v1",
            config={"dataset": str(tmp_path)},
        )
        session.add(run)
        session.commit()
        run_id = run.id
    for _ in range(2):
        r = api.call("GET", f"/runs/{run_id}", "labeler")
        assert r.status_code == 200 and "dataset" not in r.json()["config"]
    assert len(seen) == 1
