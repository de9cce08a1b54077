"""The quantity registry (vdyn.units): every display size checked against pint, and every
module's units derived from it."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import VEHICLES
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


def test_own_units_convert_as_pint_does():
    """vdyn converts each kind's own units (its SI unit, its display units; a mass as an axle
    load) with the factors of vdyn.units and anything else through pint: for every own unit
    pint's path gives the same factor (and accepts the unit's power of angle for the kind)."""
    from vdyn.quantities import _unit_factor, own_units

    table = own_units()
    assert ("axle_load", (("kg", 1),)) in table and ("roll_stiffness", (("lbf", 1), ("ft", 1), ("deg", -1))) in table
    assert ("roll_stiffness", (("kN", 1), ("m", 1), ("rad", -1))) in table and ("length", (("mm", 1),)) in table
    for (kind, units), factor in table.items():
        assert _unit_factor(units, kind) == pytest.approx(factor, rel=1e-12), (kind, units)


@pytest.mark.parametrize(
    ("text", "kind", "si"),
    [  # by hand: 1 lbf = 4.4482216152605 N, 1 in = 0.0254 m, 1 ft = 0.3048 m, 1 deg = pi/180 rad
        ("2100 lbf", "axle_load", 2100 * 4.4482216152605),
        ("952 kg", "axle_load", 952 * 9.80665),
        ("21 in", "length", 21 * 0.0254),
        ("1150 lbf*ft/deg", "roll_stiffness", 1150 * 4.4482216152605 * 0.3048 * 180 / 3.141592653589793),
        ("1150 lbf ft / deg", "roll_stiffness", 1150 * 4.4482216152605 * 0.3048 * 180 / 3.141592653589793),
        ("80 km/h", "speed", 80 / 3.6),
        ("25 cm", "length", 0.25),  # a prefixed SI unit: vdyn's own
        ("2 kN", "force", 2000.0),
        ("35 kN/rad", "cornering_stiffness", 35000.0),
        ("3 ft", "length", 3 * 0.3048),  # not one of the length's units: pint's path
        ("2 kgf", "force", 2 * 9.80665),
        ("0.8 MPa", "pressure", 8e5),
    ],
)
def test_both_paths_give_the_hand_value(text, kind, si):
    """A unit string gives the same SI value through vdyn's own factors and through pint."""
    from vdyn.quantities import _unit_factor, own_unit_factor, parse_text, to_si

    parsed = parse_text(text)
    own = own_unit_factor(parsed.units, kind)
    assert to_si(text, kind) == pytest.approx(si, rel=1e-12)
    assert parsed.number * _unit_factor(parsed.units, kind) == pytest.approx(si, rel=1e-12)
    assert (own is None) == (text in ("3 ft", "2 kgf"))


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


# ---- angles are a dimension (issue 26, item 1) ------------------------------------------------


def _angle_power(ureg, unit: str) -> int:
    """pint's power of the radian in ``unit`` (pint counts the radian as dimensionless)."""
    return dict(ureg.Quantity("1 " + _pint_unit(unit)).to_root_units().unit_items()).get("radian", 0)


@pytest.mark.parametrize("kind", sorted(QUANTITIES))
def test_every_kind_declares_the_power_of_angle_of_its_units(kind, ureg):
    q = QUANTITIES[kind]
    for unit in {q.si_unit, q.si.unit, q.us.unit} - {""}:
        assert _angle_power(ureg, unit) == q.angle, (kind, unit)


def _input_kinds() -> list[str]:
    """Every kind a spec key or a calculator option is read as."""
    from vdyn.calculators import CALCULATORS
    from vdyn.spec.models import Spec
    from vdyn.spec.reference import dimension_of, spec_keys

    kinds = {dimension_of(key) for key in spec_keys(Spec)}
    kinds |= {option.dimension for c in CALCULATORS.values() for option in c.options.values()}
    return sorted(k for k in kinds if k)


@pytest.mark.parametrize("kind", _input_kinds())
def test_a_unit_has_the_angle_of_its_kind(kind, ureg):
    """Each display unit of an input kind converts as pint converts it; the same unit times or
    over a degree, the same dimension to pint, is refused, naming the angle."""
    from vdyn.quantities import QuantityError, _convert

    q = QUANTITIES[kind]
    for unit in {q.si.unit, q.us.unit}:
        if unit:
            expected = ureg.Quantity("1 " + _pint_unit(unit)).to(q.si_unit).magnitude
            assert _convert(f"1 {unit}", kind) == pytest.approx(expected, rel=1e-12), unit
        wrong = [f"1 {unit}*deg", f"1 {unit}/deg"] if unit else ["1 deg", "1 /rad"]
        for text in wrong:
            with pytest.raises(QuantityError, match="wrong dimension: the unit has (no angle|an angle|angle)"):
                _convert(text, kind)


@pytest.mark.parametrize(
    ("key", "value", "problem"),
    [
        ("tires.cornering_stiffness", '"900 N"', "the unit has no angle"),
        ("tires.cornering_stiffness", '"900 N*deg"', "the unit has angle^1, expected angle^-1"),
        ("suspension.front_roll_stiffness", '"1150 lbf*ft"', "the unit has no angle"),
        ("suspension.front_compliance_steer", '"0.2 m/kN/m"', "the unit has no angle"),
        ("road.mu", '"0.62 deg"', "the unit has an angle"),
        ("road.cross_slope", '"12 %"', "the unit has no angle"),
        ("steering.caster", '"12 %"', "the unit has no angle"),
        ("engine.idle_speed", '"94 s^-1"', "the unit has no angle"),
        ("aero.side_force_coefficient", '"0.035"', None),
        ("aero.side_force_coefficient", '"0.035 m/m"', "the unit has no angle"),
    ],
)
def test_angle_less_and_wrong_angle_units_are_refused(key, value, problem):
    from vdyn.errors import InputError
    from vdyn.spec.loader import apply_overrides, parse_toml, validate_data

    data = apply_overrides(parse_toml(b'vdyn = 1\nname = "x"\n', "car.toml"), [f"{key}={value}"], "car.toml")
    try:
        validate_data(data, "car.toml")
    except InputError as exc:
        assert problem is not None, exc.lines
        [line] = exc.lines
        assert line.startswith(f"car.toml: {key}: ") and problem in line and f"(given {value}, expected " in line
    else:
        assert problem is None


def test_hertz_is_a_revolution_per_second_where_an_angle_belongs():
    """15 Hz as an engine speed is 15 rev/s = 900 rpm = 30π rad/s (never 15 rad/s)."""
    import math

    from vdyn.quantities import _convert

    assert _convert("15 Hz", "rotational_speed") == pytest.approx(30 * math.pi, rel=1e-12)
    assert _convert("900 rpm", "rotational_speed") == pytest.approx(30 * math.pi, rel=1e-12)
    assert _convert("0.9 kHz", "rotational_speed") == pytest.approx(1800 * math.pi, rel=1e-12)
    assert _convert("2 Hz", "frequency") == 2.0  # a frequency has no angle: 2 Hz is 2 Hz


def test_a_grade_in_percent_stays_a_grade_and_a_bare_number_stays_si():
    import math

    from vdyn.spec.loader import validate_data

    spec = validate_data(
        {
            "vdyn": 1,
            "name": "x",
            "road": {"grade": "3 %", "mu": "62 %", "cross_slope": 0.05},
            "tires": {"cornering_stiffness": 50000.0},
            "engine": {"idle_speed": 80.0},
        },
        "car.toml",
    )
    assert spec.road.grade == pytest.approx(math.atan(0.03), rel=1e-12)
    assert spec.road.mu == pytest.approx(0.62, rel=1e-12)
    assert spec.road.cross_slope == 0.05  # rad
    assert spec.tires.cornering_stiffness == 50000.0  # N/rad
    assert spec.engine.idle_speed == 80.0  # rad/s


def test_understeer_refuses_a_stiffness_without_its_angle():
    """The issue's case: "900 N" per tyre gave K = -5.1 deg/g (900 N taken per rad) where
    "900 N/deg" gives +0.48; now it is exit 2 naming the key and the kind."""
    from conftest import VEHICLES, cli

    saab = str(VEHICLES / "saab-9-3.toml")
    code, out, err, _ = cli("understeer", saab, "--set", 'tires.front.cornering_stiffness="900 N"', "-f", "json")
    assert code == 2 and out == ""
    assert err == (
        f'{saab}: tires.front.cornering_stiffness: wrong dimension: the unit has no angle (given "900 N", '
        'expected a force per angle, e.g. "300 lbf/deg")\n'
    )


@pytest.mark.parametrize(
    ("command", "option", "value"),
    [("tire", "--camber", "2 %"), ("rollover", "--cross-slope", "3 %"), ("road-load", "--wind-angle", "0.5")],
)
def test_angle_options_take_angle_units_and_bare_degrees(command, option, value):
    from vdyn.errors import OptionError
    from vdyn.runner import parse_options

    name = option.removeprefix("--")
    if value.endswith("%"):
        with pytest.raises(OptionError, match="the unit has no angle"):
            parse_options(command, {name: value})
    else:  # a bare number to an option is in degrees, as before
        import math

        kwargs = parse_options(command, {name: value})
        assert kwargs[name.replace("-", "_")] == pytest.approx(0.5 * math.pi / 180, rel=1e-12)


def test_energy_in_us_units_is_foot_pounds():
    """Contract §2: energy keys end `_kj` / `_ft_lbf`; a stop from 100 km/h of a car of known
    mass has the kinetic energy ½·m·v², in ft·lbf = 1.3558179483314004 J."""
    import json

    from conftest import VEHICLES, cli

    code, out, err, _ = cli(
        "stopping",
        str(VEHICLES / "rrl-lr314-saloon.toml"),
        "--decel",
        "0.25",
        "--speeds",
        "100",
        "-f",
        "json",
        "--units",
        "us",
    )
    assert code == 0, err
    row = json.loads(out)["rows"][0]
    assert "brake_energy_ft_lbf" in row and not any(k.endswith("_kj") for k in row)
    code, out, err, _ = cli(
        "stopping", str(VEHICLES / "rrl-lr314-saloon.toml"), "--decel", "0.25", "--speeds", "100", "-f", "json"
    )
    si = json.loads(out)["rows"][0]["brake_energy_kj"]
    assert row["brake_energy_ft_lbf"] == pytest.approx(si * 1e3 / 1.3558179483314004, rel=1e-5)


@pytest.mark.parametrize("name", ["rrl-lr314-saloon", "rrl-lr314-brush", "bma4723-fwd-car", "tme102-problem4-truck"])
def test_bundled_specs_in_prefixed_si_units_do_not_import_pint(name):
    """The LR 314 cars (kN), the BMA4723 car (cm) and the TME102 truck (kN/rad) load without
    pint: its import and registry would add about four times numpy's start to every run."""
    probe = "import sys; from vdyn.spec.loader import load_spec; load_spec(sys.argv[1]); print('pint' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", probe, str(VEHICLES / f"{name}.toml")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"
