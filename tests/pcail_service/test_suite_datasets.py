"""The suites' datasets registered at start-up, and paper-core's cells."""

from __future__ import annotations

from pcail_service.suite_datasets import BENCH_DIR
from pcail_service.testing import make_settings, start_api

USV_CACHED = BENCH_DIR / "paper-core" / "datasets" / "usv-operators-s0.npz"
"""The USV operators' set, generated (and cached) by the first paper-core run."""


def test_suite_datasets_are_registered_with_source_and_licence(
    tmp_path, sqlite_url, peer_demos
) -> None:
    api = start_api(make_settings(tmp_path, sqlite_url, suite_datasets=True))
    with api.client:
        rows = api.call("GET", "/datasets", params={"limit": 100}).json()["data"]
        by_name = {r["name"]: r for r in rows}
        for name in (
            "suite/pendulum-pngail",
            "suite/hopper-2iwil",
            "suite/walker2d-2iwil",
            "suite/halfcheetah-2iwil",
            "suite/swimmer-2iwil",
            "suite/ant-uid",
            *(["suite/usv-operators"] if USV_CACHED.is_file() else []),
        ):
            assert name in by_name, sorted(by_name)
            provenance = by_name[name]["provenance"]
            assert provenance["origin"] and provenance["licence"]
            assert "paper-core" in provenance["suites"]
        hopper = by_name["suite/hopper-2iwil"]
        assert hopper["env_id"] == "Hopper-v5" and hopper["source"] == "suite"
        assert "kristery" in hopper["provenance"]["origin"]
        if USV_CACHED.is_file():  # generated sets are registered once a run made them
            usv = by_name["suite/usv-operators"]
            assert usv["provenance"]["licence"].startswith("MIT")
        else:
            assert "suite/usv-operators" not in by_name
        # a second start registers nothing twice
        from pcail_service.server import prepare

        prepare(api.settings)
        again = api.call("GET", "/datasets", params={"limit": 100}).json()["count"]
        assert again == len(rows)

        cells = {c["cell"]: c for c in api.call("GET", "/paper/cells").json()}
        pendulum = cells["pendulum-pngail/pcail/lf200"]
        assert pendulum["total_timesteps"] == 614_400
        assert pendulum["iterations"] == 300
        assert pendulum["dataset_id"] == by_name["suite/pendulum-pngail"]["id"]
        # a seed counts once the store calls it done under today's settings;
        # the others are listed apart, made under earlier settings
        current = [r["seed"] for r in pendulum["results"]]
        earlier = [r["seed"] for r in pendulum["earlier_results"]]
        assert sorted(current + earlier) == [0, 1, 2, 3, 4]
        gail = cells["pendulum-pngail/gail/nolabels"]
        assert [r["seed"] for r in gail["results"]] == [0, 1, 2, 3, 4]
        assert gail["score_mean"] < 0 and gail["earlier_results"] == []
        assert cells["hopper-2iwil/gail/nolabels"]["label_fraction"] is None
        assert "hopper-2iwil/airl/nolabels" not in cells
        assert api.call("GET", "/paper/cells", "labeler").status_code == 403

        config = {**pendulum["config"], "total_timesteps": 512}
        r = api.call(
            "POST",
            "/runs",
            json={"config": config, "dataset_id": pendulum["dataset_id"]},
        )
        assert r.status_code == 202, r.text
        assert "paper-cell:pendulum-pngail/pcail/lf200" in r.json()["tags"]


def test_start_up_says_how_to_sign_in(tmp_path, sqlite_url, capsys) -> None:
    from pcail_service.server import print_banner

    settings = make_settings(tmp_path, sqlite_url)
    print_banner(settings, "one-time-secret")
    first = capsys.readouterr().out
    assert "one-time password: one-time-secret" in first
    assert f"sign in as {settings.admin_email} with the one-time password" in first
    print_banner(settings, None)
    later = capsys.readouterr().out
    assert f"Sign in: open http://{settings.host}:{settings.port}/" in later
    assert "POST /api/v1/users" in later and "one-time-secret" not in later
    assert f"Users page (http://{settings.host}:{settings.port}/users" in later
