"""Agreement of a simulated three-labeler campaign on the USV operator data.

Run: ``python benchmarks/labeling_agreement.py [--dataset FILE] [--out MD]``.
The campaign is planned as the service plans one (``pcail_service.campaigns.plan``:
20 % of the transitions in 20-step segments, half of the items to all three
labelers, 30 hidden gold items to everyone); three simulated labelers answer
every item assigned to them right with probability 0.95, 0.85 and 0.70
(``pcail.data.label_noise.simulated_answers``, the truth being the dataset's
ground-truth label of the segment, as gold items get it); the figures are
``pcail.data.agreement.agreement`` under the majority rule, beside what
independent labelers give in expectation: equal answers with probability
``p q + (1 - p)(1 - q)``, and Cohen's kappa ``(p_o - p_e) / (1 - p_e)`` with
``p_e`` from the two labelers' rates of saying optimal at the data's
prevalence ``pi`` (``r = pi p + (1 - pi)(1 - p)``).
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

import numpy as np

from pcail.data.agreement import agreement
from pcail.data.label_noise import simulated_answers
from pcail.data.loading import load_dataset
from pcail_service.campaigns import plan, truth_label

ACCURACY = {"ann (0.95)": 0.95, "ben (0.85)": 0.85, "cai (0.70)": 0.70}
DEFAULT = Path("benchmarks/results/bench/paper-core/datasets/usv-operators-s0.npz")


def expected_kappa(p: float, q: float, prevalence: float) -> tuple[float, float]:
    """Expected share of equal answers and Cohen's kappa of two independent
    labelers of accuracies ``p`` and ``q`` at a class prevalence ``prevalence``."""
    observed = p * q + (1 - p) * (1 - q)
    rp = prevalence * p + (1 - prevalence) * (1 - p)
    rq = prevalence * q + (1 - prevalence) * (1 - q)
    chance = rp * rq + (1 - rp) * (1 - rq)
    return observed, (observed - chance) / (1 - chance)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--dataset", type=Path, default=DEFAULT)
    parser.add_argument(
        "--out", type=Path, default=Path("benchmarks/results/labeling_agreement.md")
    )
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    data = load_dataset(str(args.dataset), env_id="pcail/USVRecon-v0")
    names = list(ACCURACY)
    items = plan(
        data,
        fraction=0.2,
        segment_length=20,
        overlap=0.5,
        raters=3,
        labelers=names,
        gold_items=30,
        seed=args.seed,
    )
    truth = np.array([truth_label(data, *span) for span, _, _ in items])
    rng = np.random.default_rng(args.seed)
    ratings = np.full((len(items), len(names)), np.nan)
    for j, name in enumerate(names):
        answers = simulated_answers(truth, 1, ACCURACY[name], rng=rng)[:, 0]
        assigned = np.array([name in who for _, who, _ in items])
        ratings[assigned, j] = answers[assigned]
    gold = np.array([np.nan if g is None else g for _, _, g in items])
    result = agreement(ratings, names, "majority", gold=gold)
    prevalence = float(truth.mean())
    lines = [
        "# Agreement of a simulated three-labeler campaign (USV operators)",
        "",
        f"Data: `{args.dataset}` ({data.n_trajectories} trajectories, "
        f"{len(data)} transitions). Written by `benchmarks/labeling_agreement.py` "
        f"(seed {args.seed}).",
        "",
        f"{len(items)} items ({result.overlapped} answered by all three, 30 of "
        f"them hidden gold); {100 * prevalence:.1f} % of the items are optimal "
        "by ground truth.",
        "",
        f"Krippendorff's alpha (nominal), all labelers: "
        f"**{result.krippendorff_alpha:.3f}**",
        "",
        "| pair | items | equal answers | expected | Cohen's kappa | expected |",
        "|---|---|---|---|---|---|",
    ]
    for pair, (a, b) in zip(
        result.pairs, itertools.combinations(names, 2), strict=True
    ):
        obs, kappa = expected_kappa(ACCURACY[a], ACCURACY[b], prevalence)
        lines.append(
            f"| {a} / {b} | {pair.items} | {pair.observed:.3f} | {obs:.3f} | "
            f"{pair.kappa:.3f} | {kappa:.3f} |"
        )
    lines += [
        "",
        "| labeler | answered | agreement with majority (overlapped) | "
        "confusion [[c0: 0, 1], [c1: 0, 1]] | gold accuracy |",
        "|---|---|---|---|---|",
    ]
    for p in result.per_labeler:
        lines.append(
            f"| {p.labeler} | {p.answered} | {p.with_consensus:.3f} "
            f"({p.overlapped} items) | {p.confusion} | {p.gold_accuracy:.3f} "
            f"({p.gold_items}) |"
        )
    args.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
