"""Every method is told apart in the figures without colour."""

from __future__ import annotations

from pcail.bench.style import CYCLE, GREY, METHOD_STYLES, OKABE_ITO, styles
from pcail.bench.suites import SUITES, VARIANTS
from pcail.config import ALGORITHMS

FAMILY = (
    "pcail",
    "pcail-d",
    "pcail-s",
    *(v for v in VARIANTS if v.startswith("pcail")),
)


def test_every_method_of_every_suite_has_its_own_style():
    methods = {m for s in SUITES.values() for m in s.methods} | set(ALGORITHMS)
    assert methods <= set(METHOD_STYLES)
    for method, style in METHOD_STYLES.items():
        assert style.color in (*OKABE_ITO.values(), GREY), method


def test_shape_alone_tells_the_methods_apart():
    shapes = {(str(s.linestyle), s.marker) for s in METHOD_STYLES.values()}
    assert len(shapes) == len(METHOD_STYLES)
    # PCAIL's family: no marker, one dash pattern each; everything else a marker
    family = [METHOD_STYLES[m] for m in FAMILY]
    assert all(s.marker is None for s in family)
    assert len({str(s.linestyle) for s in family}) == len(family)
    others = [s for m, s in METHOD_STYLES.items() if m not in FAMILY]
    assert all(s.marker is not None for s in others)
    assert len({s.marker for s in others}) == len(others)


def test_unlisted_names_take_the_cycle_in_order():
    got = styles(["pcail 20 %", "gail", "pcail 1 %"])
    assert got["gail"] == METHOD_STYLES["gail"]
    assert (got["pcail 20 %"], got["pcail 1 %"]) == CYCLE[:2]
    assert METHOD_STYLES["gail"].kwargs(80)["markevery"] == 10
    assert "marker" not in METHOD_STYLES["pcail"].kwargs(80)
