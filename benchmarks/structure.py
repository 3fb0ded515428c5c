"""The code's structure, measured: import cycles, duplicated code, file sizes.

- Import graph (grimp, which import-linter reads): the arrows between the
  three packages, and inside ``pcail`` the cycles between its top-level
  modules and subpackages and between single modules. A cycle is the only
  way an arrow can run up: an acyclic graph has an order every arrow follows.
- Duplicated code: the ``duplicates`` command, when it is on ``PATH``, per
  package (pairs of places sharing six or more lines; "boilerplate" and
  migration pairs counted apart).
- Lines of the files that hold the concepts issue 46 gave one home each.

Writes ``benchmarks/results/structure.md``::

    .venv/bin/python benchmarks/structure.py
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import grimp
import networkx as nx

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("pcail", "pcail_service", "pcail_workers")
FILES = (
    "pcail/config.py",
    "pcail/params.py",
    "pcail/methods.py",
    "pcail/task_defaults.py",
    "pcail/tasks.py",
    "pcail/training.py",
    "pcail/trainer/interface.py",
    "pcail/bench/peer.py",
    "pcail/bench/runner.py",
    "pcail/bench/store.py",
    "pcail_service/crud.py",
    "pcail_service/deps.py",
    "pcail_service/api/routes/runs.py",
    "pcail_service/api/routes/algorithms.py",
    "pcail_service/api/routes/auth.py",
    "pcail/cli/config_flags.py",
)


def _child(module: str, depth: int = 2) -> str:
    return ".".join(module.split(".")[:depth])


def import_graph() -> dict[str, object]:
    """Arrows between the packages; cycles inside ``pcail``."""
    graph = grimp.build_graph(*PACKAGES)
    between: set[tuple[str, str]] = set()
    children = nx.DiGraph()
    modules = nx.DiGraph()
    for module in graph.modules:
        for imported in graph.find_modules_directly_imported_by(module):
            a, b = _child(module, 1), _child(imported, 1)
            if a != b and b in PACKAGES:
                between.add((a, b))
            if a == b == "pcail":
                modules.add_edge(module, imported)
                if _child(module) != _child(imported):
                    children.add_edge(_child(module), _child(imported))
    return {
        "between": sorted(between),
        "child_cycles": sorted(" -> ".join(c) for c in nx.simple_cycles(children)),
        "module_cycles": sorted(
            ", ".join(sorted(s))
            for s in nx.strongly_connected_components(modules)
            if len(s) > 1
        ),
        "children": children.number_of_nodes(),
        "child_arrows": children.number_of_edges(),
    }


def duplicate_pairs(package: str) -> dict[str, int] | None:
    """Pair counts of the ``duplicates`` command over one package."""
    tool = shutil.which("duplicates")
    if tool is None:
        return None
    out = subprocess.run(
        [tool, "--repo", package, "--most", "200", "--seconds", "120"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    ).stdout
    rows = [line for line in out.splitlines() if re.match(r"^D\d+ ", line)]
    head = re.match(r"^(\d+) pairs", out)
    return {
        "pairs": int(head[1]) if head else len(rows),
        "boilerplate": sum("boilerplate" in r for r in rows),
        "migrations": sum("migrations/" in r for r in rows),
    }


def report() -> str:
    graph = import_graph()
    lines = [
        "# Structure of the code (`benchmarks/structure.py`)",
        "",
        "## Imports",
        "",
        "Arrows between the packages: "
        + ", ".join(f"`{a}` → `{b}`" for a, b in graph["between"]),
        "",
        f"Inside `pcail`: {graph['children']} top-level modules and subpackages, "
        f"{graph['child_arrows']} arrows between them.",
        "",
        f"- cycles between them: {len(graph['child_cycles'])}",
        *[f"  - {c}" for c in graph["child_cycles"]],
        f"- cycles between single modules: {len(graph['module_cycles'])}",
        *[f"  - {c}" for c in graph["module_cycles"]],
        "",
        "## Duplicated code (pairs of places sharing 6 or more lines)",
        "",
    ]
    counts = {p: duplicate_pairs(p) for p in PACKAGES}
    if all(c is None for c in counts.values()):
        lines.append("Not measured: the `duplicates` command is not on PATH.")
    else:
        lines += [
            "| package | pairs | of them boilerplate | of them in migrations |",
            "|---|---|---|---|",
            *[
                f"| `{p}` | {c['pairs']} | {c['boilerplate']} | {c['migrations']} |"
                for p, c in counts.items()
                if c is not None
            ],
        ]
    lines += ["", "## Lines", "", "| file | lines |", "|---|---|"]
    for name in FILES:
        path = ROOT / name
        if path.exists():
            lines.append(f"| `{name}` | {len(path.read_text().splitlines())} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    text = report()
    out = ROOT / "benchmarks" / "results" / "structure.md"
    out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
