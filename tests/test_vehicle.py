"""The vehicle model (vdyn/vehicle.py): SI values read from the spec once, and the only
reader of the spec among the calculators."""

from __future__ import annotations

import ast
from dataclasses import FrozenInstanceError
from pathlib import Path

import pytest

from conftest import IN, LBF, ROOT, VEHICLES
from vdyn.spec.loader import load_spec
from vdyn.vehicle import SPEC_KEYS, Vehicle


def test_vehicle_holds_si_values_and_derived_quantities():
    v = Vehicle.from_spec(load_spec(str(VEHICLES / "gillespie-rwd-sedan.toml")))
    assert v.cg_height == pytest.approx(21 * IN)
    assert v.front.static_load == pytest.approx(2100 * LBF) and v.rear.track == pytest.approx(59 * IN)
    assert v.weight == pytest.approx(3950 * LBF)
    assert v.rear.tire.rolling_radius == pytest.approx(13 * IN)
    assert v.driveline.driven == "rear" and v.front.tire.model == "linear"
    with pytest.raises(FrozenInstanceError):
        v.cg_height = 1.0  # type: ignore[misc]


def test_every_spec_key_resolves_on_the_vehicle():
    v = Vehicle.from_spec(load_spec(str(VEHICLES / "rrl-lr314-saloon.toml")))
    for key in SPEC_KEYS:
        v.value(key)  # no AttributeError
    assert v.value("tires.front.curves") == ()
    assert v.value("mass.yaw_inertia") == pytest.approx(1768)
    assert v.value("brakes.proportioning").front_share == pytest.approx(0.6667)


def test_only_the_vehicle_reads_the_spec():
    # spec -> vehicle -> physics -> result: outside the spec layer itself, only
    # Vehicle.from_spec reads the validated spec (LoadedSpec.spec)
    src = ROOT / "src" / "vdyn"
    for path in sorted(src.rglob("*.py")):
        if path.parent.name in ("vehicle", "spec"):
            continue
        tree = ast.parse(Path(path).read_text())
        reads = [
            node.lineno
            for node in ast.walk(tree)
            if isinstance(node, ast.Attribute)
            and node.attr == "spec"
            and not (isinstance(node.value, ast.Name) and node.value.id in ("c", "check", "o"))  # a check's own spec
        ]
        assert not reads, f"{path.relative_to(src)} reads .spec at lines {reads}"
