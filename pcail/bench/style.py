"""How every report figure draws each method: one colour, line style and marker.

Colours are Okabe and Ito's colour-blind-safe set ("Color Universal Design",
2008). Thirteen methods share its seven colours, so shape tells them apart
without colour:

- PCAIL and its ablations and variants: no marker, one dash pattern each
  (pcail solid and thicker, pcail-d dashed, pcail-s dotted, the variants
  dash-dotted);
- the adversarial baselines: thin solid lines, one marker each;
- BC and BC-conf: long dashes with a marker (they take no environment steps,
  so the learning curves draw them as level lines).

A name that is not listed (a curve per label fraction, a new method) gets
a colour and a dash pattern from :data:`CYCLE` by its position.
"""

from __future__ import annotations

import dataclasses

OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky blue": "#56B4E9",
    "bluish green": "#009E73",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish purple": "#CC79A7",
}
"""Okabe and Ito's palette (its yellow left out: too faint on white)."""
GREY = "#999999"


@dataclasses.dataclass(frozen=True)
class LineStyle:
    """Matplotlib keyword values for one method."""

    color: str
    linestyle: str | tuple[int, tuple[int, ...]]
    marker: str | None = None
    linewidth: float = 1.4

    def kwargs(self, points: int = 0) -> dict[str, object]:
        """``plot`` keywords; ``points`` spaces the markers along a curve
        (about eight per line)."""
        out: dict[str, object] = {
            "color": self.color,
            "linestyle": self.linestyle,
            "linewidth": self.linewidth,
        }
        if self.marker is not None:
            out.update(marker=self.marker, markersize=5)
            if points > 8:
                out["markevery"] = max(1, points // 8)
        return out


_C = OKABE_ITO
_LONG_DASH = (0, (8, 3))
METHOD_STYLES: dict[str, LineStyle] = {
    "pcail": LineStyle(_C["vermillion"], "-", linewidth=2.4),
    "pcail-d": LineStyle(_C["orange"], "--", linewidth=2.0),
    "pcail-s": LineStyle(_C["reddish purple"], ":", linewidth=2.4),
    "pcail+demo-range": LineStyle(_C["vermillion"], "-.", linewidth=1.8),
    "pcail+likelihood": LineStyle(
        _C["reddish purple"], (0, (6, 2, 1, 2, 1, 2)), linewidth=1.8
    ),
    "pcail+by-end": LineStyle(_C["orange"], (0, (1, 1)), linewidth=2.0),
    "gail": LineStyle(_C["blue"], "-", "o"),
    "gail+by-end": LineStyle(_C["blue"], "--", "h"),
    "airl": LineStyle(_C["sky blue"], "-", "v"),
    "2iwil": LineStyle(_C["bluish green"], "-", "s"),
    "icgail": LineStyle(_C["black"], "-", "^"),
    "wgail": LineStyle(GREY, "-", "D"),
    "pngail": LineStyle(_C["sky blue"], "-", "X"),
    "bc": LineStyle(GREY, _LONG_DASH, "*"),
    "bc-conf": LineStyle(_C["black"], _LONG_DASH, "P"),
}
"""Method -> its style in every figure (see the module docstring)."""

CYCLE = tuple(
    LineStyle(color, dash)
    for dash in ("-", "--", ":", "-.")
    for color in (_C["vermillion"], _C["blue"], _C["bluish green"], _C["orange"])
)
"""Styles for names outside :data:`METHOD_STYLES`, in order."""


def styles(names: list[str] | tuple[str, ...]) -> dict[str, LineStyle]:
    """Each name's style: its own where listed, else the next of :data:`CYCLE`."""
    unlisted = [n for n in names if n not in METHOD_STYLES]
    return {
        n: METHOD_STYLES.get(n) or CYCLE[unlisted.index(n) % len(CYCLE)] for n in names
    }
