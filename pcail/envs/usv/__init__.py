"""The USV reconnaissance task ``pcail/USVRecon-v0`` (see :class:`USVReconEnv`).

Modules: :mod:`~pcail.envs.usv.dynamics` (vessel model), :mod:`~.layout`
(scenes), :mod:`~.sensors` (range finder, clearance), :mod:`~.batched` (the
simulator of B boats), :mod:`~.env` (the gymnasium env), :mod:`~.vec_env` (the
SB3 VecEnv; import it from there, it pulls in stable-baselines3),
:mod:`~.metrics` (task metrics), :mod:`~.planner` and :mod:`~.operators`
(simulated operators; the default demonstrations they drive are made by
:mod:`pcail.data.generators.usv_operators`).
"""

from pcail.envs.usv.batched import BatchedUSV, TaskParams
from pcail.envs.usv.dynamics import VesselParams
from pcail.envs.usv.env import USVReconEnv
from pcail.envs.usv.layout import Layout, LayoutParams, sample_layout
from pcail.envs.usv.metrics import usv_metrics

__all__ = [
    "BatchedUSV",
    "Layout",
    "LayoutParams",
    "TaskParams",
    "USVReconEnv",
    "VesselParams",
    "sample_layout",
    "usv_metrics",
]
