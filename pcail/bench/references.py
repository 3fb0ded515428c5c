"""Each benchmark dataset's two reference returns: what 0 and 1 mean on its task.

A score is put on the scale ``(score - random) / (best - random)``:

- 0 is the random policy: the mean return of uniformly random actions under
  the evaluation protocol's seeds (:func:`pcail.random_return`, 10 episodes);
- 1 is the best demonstrator: the mean return of the best policy or operator
  that made the dataset, where the data record it; the 2IWIL pairs carry no
  rewards, and UID's Ant files are scored on Ant-v2's reward, so on those
  tasks the project's own expert on the ``-v5`` task stands in
  (``pcail/experts/weights/experts.json``).

A method *learns* a task when its IQM over seeds is above the random policy
by at least :data:`LEARNS_AT` of this range (a normalised IQM of 0.1 or
more). A claim that compares methods none of which learns the task says
nothing about them: :mod:`pcail.bench.tables` calls it *not testable here*.
"""

from __future__ import annotations

import dataclasses

LEARNS_AT = 0.1
"""The share of the way from the random policy to the best demonstrator that a
method's IQM must reach for it to count as learning the task."""


@dataclasses.dataclass(frozen=True)
class Reference:
    """A task's random-policy return and best demonstrator's return.

    Attributes:
        random: mean return of uniformly random actions.
        best: mean return of the best demonstrator (or the stand-in expert).
        best_source: where ``best`` comes from, in words.
    """

    random: float
    best: float
    best_source: str

    def normalise(self, score: float) -> float:
        """0 at the random policy, 1 at the best demonstrator."""
        return (score - self.random) / (self.best - self.random)

    def learns(self, iqm: float) -> bool:
        """Whether an IQM is at least :data:`LEARNS_AT` above the random policy."""
        return self.normalise(iqm) >= LEARNS_AT


RANDOM_RETURNS = {
    "Pendulum-v1": -1391.2,
    "Hopper-v5": 24.8,
    "Walker2d-v5": 3.6,
    "HalfCheetah-v5": -271.5,
    "Swimmer-v5": -1.6,
    "Ant-v5": -68.2,
    "pcail/USVRecon-v0": -9.5,
}
"""``pcail.random_return(env_id)`` per task, rounded to 0.1."""

_EXPERT = "the project's {env} expert (the data record no demonstrator's return)"
REFERENCES: dict[str, Reference] = {
    "pendulum-pngail": Reference(
        RANDOM_RETURNS["Pendulum-v1"], -114.0, "the file's optimal trajectory"
    ),
    "pendulum-bundled": Reference(
        RANDOM_RETURNS["Pendulum-v1"], -123.4, "the set's optimal trajectory"
    ),
    "hopper-2iwil": Reference(
        RANDOM_RETURNS["Hopper-v5"], 3111.5, _EXPERT.format(env="Hopper-v5")
    ),
    "walker2d-2iwil": Reference(
        RANDOM_RETURNS["Walker2d-v5"], 4817.5, _EXPERT.format(env="Walker2d-v5")
    ),
    "halfcheetah-2iwil": Reference(
        RANDOM_RETURNS["HalfCheetah-v5"],
        6434.8,
        _EXPERT.format(env="HalfCheetah-v5"),
    ),
    "swimmer-2iwil": Reference(
        RANDOM_RETURNS["Swimmer-v5"], 324.9, _EXPERT.format(env="Swimmer-v5")
    ),
    "ant-uid": Reference(
        RANDOM_RETURNS["Ant-v5"],
        1891.4,
        "the project's Ant-v5 expert (UID's files are scored on Ant-v2's reward)",
    ),
    "usv-operators": Reference(
        RANDOM_RETURNS["pcail/USVRecon-v0"],
        13.5,
        "the best of the five simulated operators (mean over its 40 episodes)",
    ),
}
"""Dataset key -> its references (module docstring). Sources: the PN-GAIL
file's and the bundled set's optimal trajectory (docs/datasets.md; the bundled
file's ``traj_meta``), ``experts.json``'s ``return_mean``, and the returns
by operator of ``generate_operator_dataset()``
(``pcail.data.generators.usv_operators``)."""
