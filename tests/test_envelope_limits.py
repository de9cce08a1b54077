"""The envelope's limit searches (physics/envelope_limits.py, LR 314 §4 and Fig. 13): the
largest cornering level held at each deceleration and how control is lost there, the
summary values, and their agreement with the handling diagram at zero deceleration."""

from __future__ import annotations

from functools import partial

import numpy as np
import pytest

from conftest import G0, VEHICLES
from vdyn.calculators.envelope import build_car
from vdyn.commands import calculate
from vdyn.errors import InputError
from vdyn.physics.envelope_limits import envelope_limits, envelope_summary, max_cornering
from vdyn.spec.loader import load_spec
from vdyn.vehicle import Vehicle

handling_diagram = partial(calculate, "handling-diagram")
SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")


def test_zero_deceleration_agrees_with_handling_diagram_on_every_bundled_car():
    # With the steady drive force in the handling diagram (LR 314 §3.4.5) the two models of
    # the same car give the same limit at constant speed, to 0.01 g, and the same kind of
    # limit; they differ only by the envelope's sin δ, sin β and four-wheel terms.
    compared = 0
    radius = 45.8  # the envelope's default path
    for path in sorted(VEHICLES.glob("*.toml")):
        spec = load_spec(str(path))
        try:
            car, _ = build_car(
                Vehicle.from_spec(spec), None
            )  # the envelope's car, solved at m = 0 only (no summary grid)
        except InputError:
            continue  # the car lacks the envelope's data
        n_max, why, _, ok = max_cornering(car, np.array([0.0]), radius)
        hd = handling_diagram(spec, radius=radius).summary_si()
        assert ok[0], path.name
        assert hd["max_lateral_acceleration_g"] == pytest.approx(float(n_max[0]), abs=0.01), path.name
        assert hd["limit_behaviour"] == str(why[0]), path.name
        compared += 1
    assert compared >= 1


def test_envelope_limits_solves_rows_and_summary_as_the_separate_searches():
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    decels = np.array([0.0, 0.05, 0.13])
    n_max, why, state, ok, summary = envelope_limits(car, decels, 45.8)
    n_sep, why_sep, state_sep, ok_sep = max_cornering(car, decels, 45.8)
    assert np.array_equal(n_max, n_sep) and np.array_equal(why, why_sep) and np.array_equal(ok, ok_sep)
    assert np.array_equal(state["delta"], state_sep["delta"])
    assert summary == envelope_summary(car, 45.8, decels, n_sep, why_sep)
    assert summary["max_lateral_acceleration"] / G0 == pytest.approx(0.275353, abs=5e-7)
