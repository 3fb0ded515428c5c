"""Numbers from the PCAIL paper, and earlier measurements with the ``imitation``
library, that this project has here.

Only figures somebody has written down in the project are listed; every
other cell of the paper's tables and plots is "not available here", and the
report says so instead of guessing.
"""

from __future__ import annotations

PAPER_BUDGET = 1_000_000
"""Generator timesteps behind the paper's MuJoCo figures."""

PAPER_SCORES: dict[tuple[str, str], float] = {("hopper-2iwil", "pcail"): 3150.0}
"""(dataset key, method) -> the paper's final return (source: issue 4)."""

PAPER_USV_OPERATORS = {
    "success_rate": 0.62,
    "path_efficiency": 1.48,
    "safety_rate": 0.82,
}
"""The paper's human operators on the USV task (as quoted in
``pcail/data/generators/usv_operators.py``, to which the simulated operators
are calibrated)."""

IMITATION_REFERENCES = (
    "BC on all 2IWIL Hopper pairs: 134-388 (3 seeds)",
    "BC on the pairs with confidence > 0.5: 2721-3434 (3 seeds)",
    "GAIL on all pairs after 500k steps: 283-751",
)
"""Measurements with the ``imitation`` library on the 2IWIL Hopper pairs, made
before this project had its own trainer (quoted in issue 4)."""

PAPER_USV_PCAIL = {
    "success_rate": 0.87,
    "path_efficiency": 1.25,
    "safety_rate": 0.96,
}
"""The paper's PCAIL on the USV task (Fig. 7; source: issue 18). The paper's USV
return (356) is on its Unity task's reward scale, not this simulation's: it is
not compared."""
