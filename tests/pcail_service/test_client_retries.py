"""The Python client waits out a busy service: an idempotent request answered
503 with ``Retry-After`` (no free database connection in time) is sent again
after the wait; a POST is never sent twice. Before, a script's ``wait()`` or
``runs()`` died on the first busy answer."""

from __future__ import annotations

import threading
import time

import pytest

from pcail.remote import Client, RemoteError
from pcail_service.db import get_engine
from pcail_service.testing import make_settings, serving, start_api


@pytest.fixture
def api(tmp_path, db_url):
    """The service under uvicorn with one request connection, given up in 0.2 s."""
    settings = make_settings(tmp_path, db_url, db_pool_size=1, db_pool_timeout_s=0.2)
    api = start_api(settings)
    with api.client, serving(api.client.app) as url:
        api.url = url
        yield api


def _client(api, **kwargs) -> Client:
    return Client(api.url, api.tokens["researcher"], **kwargs)


def test_a_busy_read_is_sent_again_after_the_wait(api) -> None:
    engine = get_engine(api.settings.sqlalchemy_url, requests=True)
    with _client(api, max_wait_s=0.3) as client:
        held = engine.connect()  # the request engine's only connection
        threading.Timer(0.6, held.close).start()
        start = time.monotonic()
        assert client.runs() == []
        assert time.monotonic() - start >= 0.5  # two busy answers, then this one


def test_without_retries_the_busy_answer_is_the_error(api) -> None:
    engine = get_engine(api.settings.sqlalchemy_url, requests=True)
    client = _client(api, retries=0)
    with client, engine.connect(), pytest.raises(RemoteError) as busy:
        client.runs()
    assert busy.value.status == 503
    assert "PCAIL_DB_POOL_SIZE" in busy.value.detail


def test_a_busy_post_is_not_sent_again(api) -> None:
    engine = get_engine(api.settings.sqlalchemy_url, requests=True)
    config = {"algo": "bc", "env_id": "Pendulum-v1", "dataset": "missing"}
    with _client(api, max_wait_s=0.3) as client:
        with engine.connect():
            start = time.monotonic()
            with pytest.raises(RemoteError) as busy:
                client.submit(config)
            assert time.monotonic() - start < 0.3  # no wait, no second try
        assert busy.value.status == 503
        assert client.runs() == []
