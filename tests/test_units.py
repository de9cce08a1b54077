"""The quantity registry (vdyn.units): every display size checked against pint, and every
module's units derived from it."""

from __future__ import annotations

import pytest

from vdyn.units import QUANTITIES, output_kind


@pytest.fixture(scope="module")
def ureg():
    import pint

    return pint.UnitRegistry()


def _pint_unit(text: str) -> str:
    """The registry writes standard gravity as "g" (as users do); pint calls it g0."""
    import re

    return re.sub(r"\bg\b", "g0", text)


@pytest.mark.parametrize("kind", sorted(QUANTITIES))
def test_every_display_size_matches_pint(kind, ureg):
    q = QUANTITIES[kind]
    for units in ("si", "us"):
        shown = q.display(units)
        if not shown.unit:
            assert shown.size == 1.0 and q.si_unit == "" and shown.suffix == ""
            continue
        expected = ureg.Quantity("1 " + _pint_unit(shown.unit)).to(q.si_unit or "dimensionless").magnitude
        assert shown.size == pytest.approx(expected, rel=1e-12), (kind, units)


def test_one_suffix_means_one_display_unit():
    """Two kinds may share a suffix (acceleration in m/s^2 and acceleration_g, values in g,
    both end in _g), but then they show the same label."""
    for units in ("si", "us"):
        shown: dict[str, str] = {}
        for q in QUANTITIES.values():
            d = q.display(units)
            if d.suffix:
                assert shown.setdefault(d.suffix, d.label) == d.label, d.suffix


def test_every_spec_dimension_has_an_output_kind():
    from vdyn.spec.models import Spec
    from vdyn.spec.reference import dimension_of, spec_keys

    for key in spec_keys(Spec):
        dim = dimension_of(key)
        if dim is not None:
            assert output_kind(dim) in QUANTITIES, key


def test_no_other_module_holds_a_unit_factor():
    """Conversion constants live in vdyn.units only (physics may use G0 in its equations)."""
    import re
    from pathlib import Path

    src = Path(__file__).resolve().parent.parent / "src" / "vdyn"
    pattern = re.compile(r"4\.44822|0\.0254|6894\.7|0\.44704|0\.45359|1609\.34|745\.69|/ 3\.6\b|\* 3\.6\b")
    offenders = [
        str(p.relative_to(src))
        for p in src.rglob("*.py")
        if p.name != "units.py" and pattern.search(p.read_text(encoding="utf-8"))
    ]
    assert offenders == []


def test_angles_are_converted_by_the_registry_outside_physics():
    """Degrees <-> radians outside physics (defaults, messages, plots) go through vdyn.units."""
    import re
    from pathlib import Path

    src = Path(__file__).resolve().parent.parent / "src" / "vdyn"
    pattern = re.compile(r"\b(np|math)\.(degrees|radians|deg2rad|rad2deg)\(|180\s*/\s*(math\.|np\.)?pi")
    offenders = [
        str(p.relative_to(src))
        for p in src.rglob("*.py")
        if p.name != "units.py" and "physics" not in p.parts and pattern.search(p.read_text(encoding="utf-8"))
    ]
    assert offenders == []
