"""Property-based requests from the OpenAPI schema: no input makes a server error.

Bounded to a few examples per operation. The event stream is left out: it
stays open until a run ends, and no worker runs here.
"""

from __future__ import annotations

import pytest
import schemathesis
from hypothesis import HealthCheck, given, settings
from schemathesis.checks import not_a_server_error

from pcail_service.testing import make_settings, start_api


@pytest.fixture(scope="module")
def service(tmp_path_factory, pendulum_file_module):
    from argon2 import PasswordHasher

    from pcail_service import security

    security._hasher = PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)
    tmp = tmp_path_factory.mktemp("schemathesis")
    api = start_api(make_settings(tmp, f"sqlite:///{tmp / 'pcail.sqlite'}"))
    with api.client:
        ds = api.call(
            "POST", "/datasets", json={"name": "pendulum", "path": pendulum_file_module}
        ).json()
        api.call(
            "POST",
            "/runs",
            json={
                "config": {"algo": "bc", "env_id": "Pendulum-v1"},
                "dataset_id": ds["id"],
            },
        )
        api.call("POST", "/labels/sets", json={"dataset_id": ds["id"], "name": "s"})
        _a_live_worker(api)
        yield api


def _a_live_worker(api) -> None:
    """A worker row with a fresh heartbeat, so /health answers 200 (not 503)."""
    from datetime import UTC, datetime, timedelta

    from pcail_service.db import session_factory
    from pcail_service.models import Worker

    with session_factory(api.settings.sqlalchemy_url)() as session:
        later = datetime.now(UTC) + timedelta(hours=1)
        session.add(Worker(hostname="schemathesis", heartbeat_at=later))
        session.commit()


@pytest.fixture(scope="module")
def pendulum_file_module(peer_demos) -> str:
    return str(peer_demos / "pn-gail" / "Pendulum-v1_mixture.npy")


def test_no_server_error(service) -> None:
    schema = schemathesis.openapi.from_asgi("/api/v1/openapi.json", service.client.app)
    headers = service.as_("admin")
    tested = 0
    for result in schema.get_all_operations():
        operation = result.ok()
        if operation.path.endswith("/events"):
            continue

        @given(case=operation.as_strategy())
        @settings(
            max_examples=6,
            deadline=None,
            suppress_health_check=list(HealthCheck),
            derandomize=True,
            database=None,
        )
        def check(case) -> None:
            case.call_and_validate(headers=headers, checks=[not_a_server_error])

        check()
        tested += 1
    assert tested > 30


def test_stateful_sequences_make_no_server_error(service) -> None:
    """Linked calls (create, then read, change, delete what was made): no 5xx."""
    from schemathesis.specs.openapi.stateful import OpenAPIStateMachine

    schema = schemathesis.openapi.from_asgi("/api/v1/openapi.json", service.client.app)
    schema = schema.exclude(path_regex=r"/events$|/auth/(password|session)$")
    headers = service.as_("admin")
    machine = schema.as_state_machine()
    assert issubclass(machine, OpenAPIStateMachine)

    class Checked(machine):  # type: ignore[misc, valid-type]
        def get_call_kwargs(self, case):
            return {"headers": headers}

        def validate_response(self, response, case, **kwargs):
            case.validate_response(response, checks=[not_a_server_error])

    Checked.run(
        settings=settings(
            max_examples=15,
            stateful_step_count=6,
            deadline=None,
            suppress_health_check=list(HealthCheck),
            derandomize=True,
            database=None,
        )
    )
