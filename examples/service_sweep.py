"""Submit a sweep over a config field to a running service with the typed client.

Signs in, registers a dataset file the service can read (or uses a
registered one by name), and launches ``algos x seeds x values`` runs, e.g.
GAIL and PCAIL at two discriminator learning rates::

    python examples/service_sweep.py http://127.0.0.1:8000 \\
        --email me@lab.org --password ... --dataset bundled/pendulum_mixture \\
        --env Pendulum-v1 --algo gail --algo pcail \\
        --field params.disc_lr=0.0001,0.0003 --timesteps 200000 --wait

The dashboard's Compare page groups the finished runs by the swept field.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from pcail.remote.client import Client


def parse_field(text: str) -> tuple[str, list[Any]]:
    """``params.disc_lr=0.0001,0.0003`` -> (name, values as JSON numbers,
    booleans or strings)."""
    name, _, values = text.partition("=")
    if not name or not values:
        raise argparse.ArgumentTypeError(f"{text!r}: expected FIELD=V1,V2,...")

    def value(v: str) -> Any:
        try:
            return json.loads(v)
        except json.JSONDecodeError:
            return v

    return name, [value(v) for v in values.split(",")]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("url")
    parser.add_argument("--email", required=True)
    parser.add_argument("--password", required=True)
    parser.add_argument("--dataset", required=True, help="a registered name or path")
    parser.add_argument("--env", default="Pendulum-v1")
    parser.add_argument("--algo", action="append", default=[])
    parser.add_argument("--seed", type=int, action="append", default=[])
    parser.add_argument("--field", type=parse_field, action="append", default=[])
    parser.add_argument("--timesteps", type=int, default=200_000)
    parser.add_argument("--name", default="field sweep")
    parser.add_argument("--wait", action="store_true", help="wait for every run")
    args = parser.parse_args(argv)

    with Client.login(args.url, args.email, args.password) as client:
        sweep = client.sweep(
            args.name,
            base={"dataset": args.dataset, "total_timesteps": args.timesteps},
            algos=args.algo or ["gail"],
            envs=[args.env],
            seeds=args.seed or [0],
            fields=dict(args.field),
        )
        print(f"sweep {sweep['id']}: {len(sweep['run_ids'])} runs")
        for run in client.runs(sweep_id=sweep["id"], limit=200):
            print(f"  run {run.id}: {run.name} ({run.status})")
        if args.wait:
            for run_id in sweep["run_ids"]:
                run = client.wait(run_id)
                print(f"  run {run.id}: {run.status}, score {run.score}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
