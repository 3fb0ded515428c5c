"""Disk used by a recording dataset as episodes are driven (issue 16, item 12).

Drives ``--episodes`` USV episodes through the real drive socket (the test
client of the API, a scripted operator, fast time) into one recording
dataset, and prints after each how many version files the artifact store
holds and their total size.

    .venv/bin/python benchmarks/drive_disk.py [--episodes 20]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20)
    args = parser.parse_args()
    from argon2 import PasswordHasher

    from pcail_service import security
    from tests.pcail_service.conftest import make_settings, start_api
    from tests.pcail_service.test_drive import (
        FAST,
        SEED,
        aim_at_target,
        connect,
        drive,
        open_session,
    )

    security._hasher = PasswordHasher(time_cost=1, memory_cost=8, parallelism=1)
    tmp = Path(tempfile.mkdtemp())
    api = start_api(make_settings(tmp, f"sqlite:///{tmp / 'db.sqlite'}"))
    with api.client:
        ds = api.call(
            "POST",
            "/drive/datasets",
            json={"name": "disk", "env_id": "pcail/USVRecon-v0"},
        ).json()
        session = open_session(api, ds["id"], layout_seed=SEED, time_scale=FAST)
        with connect(api, session) as ws:
            for n in range(1, args.episodes + 1):
                drive(ws, aim_at_target)
                files = list((api.settings.artifacts_root / "datasets").rglob("*"))
                files = [f for f in files if f.is_file()]
                size = sum(f.stat().st_size for f in files) / 2**20
                print(f"episode {n}: {len(files)} files, {size:.2f} MiB", flush=True)


if __name__ == "__main__":
    main()
