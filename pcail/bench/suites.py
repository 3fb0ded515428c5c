"""The benchmark suites, declared as data.

A :class:`Suite` is a set of :class:`TaskSpec` (one dataset on one task, with
its budget and label fractions), a list of methods and a list of seeds. Its
matrix (:meth:`Suite.runs`) is every (method, task, label fraction, seed)
with two rules:

- a method that reads no labels (``gail``, ``airl``, ``wgail``, ``bc``) runs
  once per task and seed, whatever the label fractions (its ``label_fraction``
  is ``None`` in the matrix, and the report draws it as a reference line);
- ``airl`` needs next states, so it is left out on datasets of bare pairs
  (the 2IWIL files).

Budgets are per task; the iteration count of each task is in the report,
because PCAIL's scheduler only acts after ``window`` (100) iterations.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from typing import Any, Literal

from pcail.config import (
    ALGORITHMS,
    GENERIC_PPO,
    NEEDS_NEXT_OBS,
    PPO_DEFAULTS,
    READS_LABELS,
    AlgoParams,
    PPOParams,
    TrainConfig,
)

Source = Literal["peer", "peer-progression", "bundled", "generated", "file"]


@dataclasses.dataclass(frozen=True)
class DatasetSpec:
    """Where a suite dataset comes from.

    Attributes:
        key: short name, ``<task>-<origin>``, e.g. ``hopper-2iwil``; the run
            folders and the report use it.
        env_id: the task.
        source: ``peer`` (a file under the peer-demos folder,
            ``PCAIL_PEER_DEMOS``), ``peer-progression`` (UID's D1 files of
            one task under that folder, joined in training order and cached
            under the suite folder), ``bundled`` (a dataset shipped with the
            package), ``generated`` (made by a registered generator and
            cached under the suite folder) or ``file`` (a user's dataset file
            or folder, any format ``load_dataset`` reads; a suite file's).
        ref: the path under the peer-demos folder (a folder for
            ``peer-progression``), the bundled name, the generator name or
            the file's path.
        title: a few words for the report.
        pairs_only: rows are bare state-action pairs (no next states).
        seed: the generator's seed.
        options: the generator's keyword options.
    """

    key: str
    env_id: str
    source: Source
    ref: str
    title: str
    pairs_only: bool = False
    seed: int = 0
    options: tuple[tuple[str, Any], ...] = ()


@dataclasses.dataclass(frozen=True)
class TaskSpec:
    """One dataset on its task with a budget.

    Attributes:
        dataset: the demonstrations.
        total_timesteps: generator timesteps of every adversarial run, at the
            task's PPO defaults (a suite never shrinks rollouts to buy
            iterations).
        label_fractions: labeled fractions of the label-using methods; the
            first is the one of the main tables.
        ppo: PPO settings of its runs; None: the task's defaults (a user's
            suite file may set them).
    """

    dataset: DatasetSpec
    total_timesteps: int
    label_fractions: tuple[float, ...] = (0.2,)
    ppo: PPOParams | None = None

    @property
    def iterations(self) -> int:
        ppo = self.ppo or PPO_DEFAULTS.get(self.dataset.env_id, GENERIC_PPO)
        return -(-self.total_timesteps // (ppo.n_envs * ppo.n_steps))


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One cell of a suite's matrix."""

    method: str
    task: TaskSpec
    label_fraction: float | None
    seed: int

    @property
    def run_id(self) -> str:
        """``<dataset>/<method>/<lf>/s<seed>``, ``lf`` as ``lf020`` (per mille) or
        ``nolabels``; also the run's folder under the suite's ``runs/``."""
        lf = (
            "nolabels"
            if self.label_fraction is None
            else f"lf{round(1000 * self.label_fraction):03d}"
        )
        return f"{self.task.dataset.key}/{self.method}/{lf}/s{self.seed}"


@dataclasses.dataclass(frozen=True)
class Suite:
    """A named matrix of runs (see the module docstring).

    Attributes:
        name: the suite's name (``pcail bench run --suite NAME``).
        description: one line for ``--help`` and the report.
        tasks: datasets with budgets.
        methods: methods, in the order of the tables.
        seeds: seeds of every cell.
        params: method hyper-parameters of every run.
        eval_every: iterations between evaluations.
        eval_episodes: episodes per evaluation.
        checkpoint_every: iterations between checkpoints.
        superseded_by: the suite whose report measures this one's datasets at
            the paper's budgets; this one's report says so and points there.
        method_fractions: label fractions of some label-reading methods, in
            place of each task's (references run at one fraction only).
    """

    name: str
    description: str
    tasks: tuple[TaskSpec, ...]
    methods: tuple[str, ...] = ALGORITHMS
    seeds: tuple[int, ...] = (0, 1, 2)
    params: AlgoParams = dataclasses.field(default_factory=AlgoParams)
    eval_every: int = 10
    eval_episodes: int = 5
    checkpoint_every: int = 10
    superseded_by: str = ""
    method_fractions: tuple[tuple[str, tuple[float, ...]], ...] = ()

    def subset(
        self,
        methods: Sequence[str] = (),
        datasets: Sequence[str] = (),
        seeds: Sequence[int] = (),
    ) -> Suite:
        """The same suite (name, store, configs) cut to some of its methods,
        datasets (by key) and seeds; an empty selection keeps all.

        Raises:
            ValueError: naming the field and the values it does not have.
        """
        keys = [t.dataset.key for t in self.tasks]
        for field, asked, known in (
            ("--methods", methods, self.methods),
            ("--datasets", datasets, keys),
            ("--seeds", seeds, self.seeds),
        ):
            unknown = [str(v) for v in asked if v not in known]
            if unknown:
                raise ValueError(
                    f"{field}: {self.name} has no {', '.join(unknown)}; "
                    f"it has {', '.join(str(v) for v in known)}"
                )
        return dataclasses.replace(
            self,
            methods=tuple(m for m in self.methods if not methods or m in methods),
            tasks=tuple(
                t for t in self.tasks if not datasets or t.dataset.key in datasets
            ),
            seeds=tuple(s for s in self.seeds if not seeds or s in seeds),
        )

    def runs(self) -> list[RunSpec]:
        """The matrix, seed-major: every cell at seed 0 first, then seed 1, ...;
        within a seed, every task at its main label fraction before the sweeps."""
        out = []
        fixed = dict(self.method_fractions)
        for seed in self.seeds:
            for sweep in (False, True):
                for task in self.tasks:
                    main, rest = task.label_fractions[:1], task.label_fractions[1:]
                    for method in self.methods:
                        if not applies(method, task):
                            continue
                        fractions: tuple[float | None, ...]
                        if not uses_labels(method):
                            fractions = () if sweep else (None,)
                        elif method in fixed:
                            fractions = () if sweep else fixed[method]
                        else:
                            fractions = rest if sweep else main
                        out += [RunSpec(method, task, lf, seed) for lf in fractions]
        return out

    def config(self, spec: RunSpec, dataset_path: str) -> TrainConfig:
        """The :class:`TrainConfig` of one cell, on the resolved dataset path."""
        task = spec.task
        algo, overrides, run_overrides = VARIANTS.get(
            spec.method, (spec.method, (), ())
        )
        return TrainConfig(
            algo=algo,
            env_id=task.dataset.env_id,
            dataset=dataset_path,
            label_fraction=task.label_fractions[0]
            if spec.label_fraction is None
            else spec.label_fraction,
            seed=spec.seed,
            total_timesteps=task.total_timesteps,
            eval_every=self.eval_every,
            eval_episodes=self.eval_episodes,
            record_all_episodes=False,
            checkpoint_every=self.checkpoint_every,
            device="cpu",
            ppo=task.ppo,
            params=dataclasses.replace(self.params, **dict(overrides)),
            tags=("bench", f"suite:{self.name}", spec.run_id),
            **dict(run_overrides),
        )


_Overrides = tuple[tuple[str, Any], ...]
_BY_END: _Overrides = (("episode_ends", "absorbing-by-end"),)
VARIANTS: dict[str, tuple[str, _Overrides, _Overrides]] = {
    "pcail+demo-range": ("pcail", (("progress_scale", "demo_range"),), ()),
    "pcail+likelihood": ("pcail", (("promise_target", "likelihood_gain"),), ()),
    "gail+by-end": ("gail", (), _BY_END),
    "pcail+by-end": ("pcail", (), _BY_END),
}
"""The project's variants of a method, which a suite runs as methods of their
own beside the literal default: name -> (algorithm, parameter overrides, run
setting overrides). ``pcail+demo-range``: the scheduler reads the return on
the demonstrations' range; ``pcail+likelihood``: the promise target is the
policy's likelihood gain; ``*+by-end``: each terminal state leads to an
absorbing state of its own (``episode_ends = "absorbing-by-end"``;
docs/algorithms.md)."""


def algorithm_of(method: str) -> str:
    """The algorithm a suite method (an algorithm or a :data:`VARIANTS` name) runs."""
    return VARIANTS[method][0] if method in VARIANTS else method


def applies(method: str, task: TaskSpec) -> bool:
    """Whether a method can run on a task's data (AIRL needs next states)."""
    return cannot_run(method, task) is None


def cannot_run(method: str, task: TaskSpec) -> str | None:
    """Why a method cannot run on a task's data, in words; None where it can."""
    if algorithm_of(method) in NEEDS_NEXT_OBS and task.dataset.pairs_only:
        return (
            "it learns from each step's next observation, which these "
            "state-action pairs do not carry"
        )
    return None


@functools.cache
def uses_labels(method: str) -> bool:
    """Whether a method reads labels (and so is swept over label fractions)."""
    return algorithm_of(method) in READS_LABELS


# -- datasets ------------------------------------------------------------------

PENDULUM_PNGAIL = DatasetSpec(
    "pendulum-pngail",
    "Pendulum-v1",
    "peer",
    "pn-gail/Pendulum-v1_mixture.npy",
    "PN-GAIL 1:4 mixture (5 trajectories)",
)
PENDULUM_BUNDLED = DatasetSpec(
    "pendulum-bundled",
    "Pendulum-v1",
    "bundled",
    "pendulum_mixture",
    "project's bundled 1:4 mixture",
)
USV_OPERATORS = DatasetSpec(
    "usv-operators",
    "pcail/USVRecon-v0",
    "generated",
    "usv-operators",
    "simulated operators, 200 trajectories",
)


def pairs_dataset(task: str, env_id: str) -> DatasetSpec:
    return DatasetSpec(
        f"{task}-2iwil",
        env_id,
        "peer",
        f"2iwil/{env_id.split('-')[0]}-v2_mixture.npy",
        "2IWIL pairs (optimal + non-optimal)",
        pairs_only=True,
    )


ANT_UID = DatasetSpec(
    "ant-uid",
    "Ant-v5",
    "peer-progression",
    "uid/TRAJ_h5_D1/Ant-v2",
    "UID D1 progression (4 checkpoints; confidence = file return on [0, 1])",
)


# -- suites --------------------------------------------------------------------

_TINY = AlgoParams(
    assess_pretrain_steps=20,
    assess_updates=2,
    classifier_steps=20,
    disc_updates=2,
    wgail_every=1,
    bc_steps=40,
    bc_eval_every=20,
)

SMOKE = Suite(
    name="smoke",
    description=(
        "all eleven methods where the data allow them on Pendulum and Hopper "
        "pairs, two iterations: minutes"
    ),
    tasks=(
        TaskSpec(PENDULUM_PNGAIL, total_timesteps=4096, label_fractions=(0.2, 0.05)),
        TaskSpec(pairs_dataset("hopper", "Hopper-v5"), total_timesteps=4096),
    ),
    seeds=(0,),
    params=_TINY,
    eval_every=1,
    eval_episodes=1,
    checkpoint_every=1,
)

_CPU_HOPPER_STEPS = 300_000
_CPU_PENDULUM_STEPS = 200_000
# What two cores do in an evening: the paper's Hopper figure (and issue 4's
# bc-conf measurement) and the few-label sweep on the cheapest task. Every task
# runs at its PPO defaults (2048 transitions per iteration): budgets are never
# bought by shrinking rollouts, so the suite has 98-147 iterations and PCAIL's
# phase-aware schedule (window = 100 iterations) barely acts; the schedule's
# evidence is the paper-scale suites'. Why two tasks, measured: "The suites"
# in docs/benchmarks.md.
CPU = Suite(
    name="cpu",
    description=(
        "Hopper pairs at 300k and the PN-GAIL Pendulum file at 200k timesteps "
        "(147 and 98 iterations at the tasks' PPO defaults; 20/5/1 % labeled on "
        "Pendulum), all eleven methods where the data allow them, 3 seeds: about "
        "4 hours on 2 cores"
    ),
    tasks=(
        TaskSpec(pairs_dataset("hopper", "Hopper-v5"), _CPU_HOPPER_STEPS),
        TaskSpec(
            PENDULUM_PNGAIL,
            _CPU_PENDULUM_STEPS,
            label_fractions=(0.2, 0.05, 0.01),
        ),
    ),
    superseded_by="paper-core",
)

_PAPER_STEPS = 1_000_000
# 300 Pendulum iterations at its PPO defaults: issue 15 asks every budget
# where PCAIL's schedule matters for 300 (window = 100); issue 18's 500k
# would give 244.
_PENDULUM_PPO = PPO_DEFAULTS["Pendulum-v1"]
_PAPER_PENDULUM_STEPS = 300 * _PENDULUM_PPO.n_envs * _PENDULUM_PPO.n_steps


def _paper_tasks(label_fractions: tuple[float, ...]) -> tuple[TaskSpec, ...]:
    def task(spec: DatasetSpec, steps: int = _PAPER_STEPS) -> TaskSpec:
        return TaskSpec(spec, steps, label_fractions=label_fractions)

    return (
        task(PENDULUM_PNGAIL, _PAPER_PENDULUM_STEPS),
        task(pairs_dataset("hopper", "Hopper-v5")),
        task(pairs_dataset("walker2d", "Walker2d-v5")),
        task(pairs_dataset("halfcheetah", "HalfCheetah-v5")),
        task(pairs_dataset("swimmer", "Swimmer-v5")),
        task(ANT_UID),
        task(USV_OPERATORS),
    )


PAPER_CORE = Suite(
    name="paper-core",
    description=(
        "the paper's seven tasks (Pendulum 614k, the rest 1M timesteps: 300 and "
        "489 iterations), all eleven methods where the data allow them, 20 % "
        "labeled, 5 seeds: the headline result"
    ),
    tasks=_paper_tasks((0.2,)),
    seeds=(0, 1, 2, 3, 4),
)

ABLATION = Suite(
    name="ablation",
    description=(
        "PCAIL's parts (pcail, pcail-d, pcail-s) and the project's variants of "
        "it (pcail+demo-range, pcail+likelihood) beside gail, 2iwil and bc-conf "
        "on Pendulum (PN-GAIL file and bundled set, 300 iterations), Hopper "
        "pairs and USV operators (1M), 20 % labeled, 5 seeds; shares "
        "paper-core's cells"
    ),
    tasks=(
        TaskSpec(PENDULUM_PNGAIL, _PAPER_PENDULUM_STEPS, label_fractions=(0.2,)),
        TaskSpec(PENDULUM_BUNDLED, _PAPER_PENDULUM_STEPS, label_fractions=(0.2,)),
        TaskSpec(pairs_dataset("hopper", "Hopper-v5"), _PAPER_STEPS, (0.2,)),
        TaskSpec(USV_OPERATORS, _PAPER_STEPS, label_fractions=(0.2,)),
    ),
    methods=(
        "pcail",
        "pcail+demo-range",
        "pcail+likelihood",
        "pcail-d",
        "pcail-s",
        "gail",
        "2iwil",
        "bc-conf",
    ),
    seeds=(0, 1, 2, 3, 4),
)

_SWEEP = (0.2, 0.15, 0.10, 0.05, 0.03, 0.01)
PAPER = Suite(
    name="paper",
    description=(
        "paper-core plus label fractions 15/10/5/3/1 %, 5 seeds: a cluster's work; "
        "shares its 20 % cells with paper-core"
    ),
    tasks=_paper_tasks(_SWEEP),
    seeds=(0, 1, 2, 3, 4),
)

_FEW = (0.15, 0.10, 0.05, 0.03, 0.01)
FEW_LABELS = Suite(
    name="few-labels",
    description=(
        "the paper's few-label experiment (Fig. 6 and 8): pcail at 15/10/5/3/1 % "
        "labeled on the six MuJoCo tasks (Pendulum 614k, the rest 1M), pcail-d "
        "and 2iwil at 1 % as references, 5 seeds; the same label draw for every "
        "method at a fraction and seed; shares paper's cells"
    ),
    tasks=tuple(t for t in _paper_tasks(_FEW) if t.dataset.key != "usv-operators"),
    methods=("pcail", "pcail-d", "2iwil"),
    seeds=(0, 1, 2, 3, 4),
    method_fractions=(("pcail-d", (0.01,)), ("2iwil", (0.01,))),
)

EPISODE_ENDS = Suite(
    name="episode-ends",
    description=(
        "how a learned reward treats episode ends (issue 38): gail and pcail "
        "under DAC's one absorbing state (the default) and with an absorbing "
        "state per end (gail+by-end, pcail+by-end) on the USV operators and "
        "Hopper pairs, 1M timesteps, 20 % labeled, 5 seeds; shares "
        "paper-core's cells"
    ),
    tasks=(
        TaskSpec(USV_OPERATORS, _PAPER_STEPS, label_fractions=(0.2,)),
        TaskSpec(pairs_dataset("hopper", "Hopper-v5"), _PAPER_STEPS, (0.2,)),
    ),
    methods=("gail", "gail+by-end", "pcail", "pcail+by-end"),
    seeds=(0, 1, 2, 3, 4),
)

SUITES: dict[str, Suite] = {
    s.name: s
    for s in (SMOKE, CPU, PAPER_CORE, ABLATION, PAPER, FEW_LABELS, EPISODE_ENDS)
}
"""Every suite by name."""


def get_suite(name: str) -> Suite:
    """The suite called ``name``.

    Raises:
        KeyError: With the known names, when there is no such suite.
    """
    if name not in SUITES:
        raise KeyError(f"no suite {name!r}; known: {', '.join(SUITES)}")
    return SUITES[name]
