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
    from pcail_service.testing import (
        DRIVE_FAST,
        DRIVE_SEED,
        aim_at_target,
        cheap_password_hashes,
        connect,
        drive,
        make_settings,
        open_session,
        start_api,
    )

    cheap_password_hashes()
    tmp = Path(tempfile.mkdtemp())
    api = start_api(make_settings(tmp, f"sqlite:///{tmp / 'db.sqlite'}"))
    with api.client:
        ds = api.call(
            "POST",
            "/drive/datasets",
            json={"name": "disk", "env_id": "pcail/USVRecon-v0"},
        ).json()
        session = open_session(
            api, ds["id"], layout_seed=DRIVE_SEED, time_scale=DRIVE_FAST
        )
        with connect(api, session) as ws:
            for n in range(1, args.episodes + 1):
                drive(ws, aim_at_target)
                files = list((api.settings.artifacts_root / "datasets").rglob("*"))
                files = [f for f in files if f.is_file()]
                size = sum(f.stat().st_size for f in files) / 2**20
                print(f"episode {n}: {len(files)} files, {size:.2f} MiB", flush=True)


if __name__ == "__main__":
    main()
