"""A search trial as a run on the service (``pcail tune --remote``).

The trial's config is submitted as a run; while it trains, its new
``eval/return_mean`` points are read back from the service's metrics and
reported to the trial at their iterations, as the local search's reporter
does. A trial the pruner stops has its run cancelled; a cancelled run counts
as pruned, a succeeded one gives its score, any other end is an error.
"""

from __future__ import annotations

import math
import time
from typing import Any

from pcail.config import TrainConfig
from pcail.remote.client import Client, RemoteError, Run

EVAL_KEY = "eval/return_mean"


class RemoteTrialError(RuntimeError):
    """A trial's run ended without a score (failed, errored, lost)."""


def _report_new_points(client: Client, trial: Any, run_id: int, after: int) -> int:
    """Report the evaluations after step ``after``; return the newest step."""
    points = client.metrics(run_id, [EVAL_KEY], since=after).get(EVAL_KEY, [])
    for step, value in points:
        after = max(after, int(step))
        if math.isfinite(value):
            trial.report(float(value), int(step))
    return after


def run_remote_trial(
    client: Client,
    trial: Any,
    config: TrainConfig,
    *,
    name: str,
    poll_s: float = 2.0,
) -> float:
    """Train ``config`` on the service for ``trial``; return the run's score.

    Raises:
        optuna.TrialPruned: When the pruner stopped the trial before its run
            finished (the run is cancelled).
        RemoteTrialError: When the run failed, errored or was lost.
    """
    import optuna

    run = client.submit(config, name=name)
    trial.set_user_attr("run_id", run.id)
    newest = -1
    pruned = False
    try:
        while True:
            run = client.run(run.id)  # the status first: a final run's points
            newest = _report_new_points(client, trial, run.id, newest)  # are all in
            if run.finished:
                break
            if trial.should_prune():
                pruned = True
                run = _cancel(client, run, poll_s)
                break
            time.sleep(poll_s)
    except BaseException:
        if not run.finished:  # interrupted: leave no orphan run on the workers
            _cancel(client, run, poll_s=0)
        raise
    if run.status == "cancelled":
        raise optuna.TrialPruned(
            f"run {run.id} cancelled at iteration {newest}"
            + ("" if pruned else " (not by the search)")
        )
    if run.status != "succeeded" or run.score is None:
        raise RemoteTrialError(f"run {run.id} ended {run.status}: {run.error or ''}")
    return float(run.score)


def _cancel(client: Client, run: Run, poll_s: float) -> Run:
    """Cancel ``run`` and, when ``poll_s``, wait until it is final."""
    try:
        client.cancel(run.id)
    except RemoteError as exc:
        if exc.status != 409:  # 409: it ended in the meantime
            raise
    return client.wait(run.id, poll_s=poll_s) if poll_s else run
