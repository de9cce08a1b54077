"""The quasi-steady solver's per-evaluation shortcuts give the values of the general paths:
a stiffness table inside and beyond its ends (numbers by hand), the float-array helper,
one tyre on every wheel evaluated at once against each wheel alone (locked wheels sliding),
and the public residual functions against each other."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import VEHICLES
from vdyn.calculators.envelope import build_car
from vdyn.physics import envelope as phys
from vdyn.physics.tires.stiffness import cornering_stiffness
from vdyn.physics.tires.wheel import float_arrays, partials
from vdyn.spec.loader import load_spec
from vdyn.vehicle import Vehicle

TABLE = [(1000.0, 500.0), (2000.0, 700.0), (3000.0, 800.0)]  # N, N/rad


def test_stiffness_table_inside_and_beyond_its_ends():
    # by hand: 1500 N halfway up the first segment (slope 0.2 /rad), 2500 N halfway up the
    # second (slope 0.1); 500 N extrapolated down the first segment, 3500 N up the last
    inside = cornering_stiffness(np.array([1500.0, 2500.0, 1000.0, 3000.0]), table=TABLE)
    assert inside.tolist() == pytest.approx([600.0, 750.0, 500.0, 800.0], abs=1e-9)
    mixed = cornering_stiffness(np.array([500.0, 1500.0, 3500.0]), table=TABLE)
    assert mixed.tolist() == pytest.approx([400.0, 600.0, 850.0], abs=1e-9)
    # far below the table the extrapolation would turn negative: held at zero
    assert cornering_stiffness(np.array([-2000.0]), table=TABLE).tolist() == [0.0]
    assert np.isnan(cornering_stiffness(np.array([np.nan, 1500.0]), table=TABLE)[0])
    assert cornering_stiffness(np.array([[1500.0]]), constant=42.0).tolist() == [[42.0]]


def test_float_arrays_broadcast_or_keep():
    a, b = np.arange(3.0), np.ones(3)
    kept = float_arrays(a, b)
    assert kept[0] is a and kept[1] is b
    x, y = float_arrays(np.arange(3), 2.0)
    assert x.dtype == np.float64 and y.tolist() == [2.0, 2.0, 2.0]


@pytest.fixture(scope="module")
def saloon():
    spec = load_spec(str(VEHICLES / "rrl-lr314-saloon.toml"))
    return build_car(Vehicle.from_spec(spec), None)[0]


def test_one_tyre_on_every_wheel_as_each_wheel_alone(saloon):
    car = saloon
    assert [rows for rows, _ in car.wheel_sets] == [[0, 1, 2, 3]]  # the shortcut's case
    rng = np.random.default_rng(3)
    s = rng.uniform(0.0, 0.2, (4, 5))
    alpha = rng.uniform(-0.1, 0.1, (4, 5))
    fz = rng.uniform(1500.0, 4500.0, (4, 5))
    locked = np.zeros((4, 5), dtype=bool)
    locked[1, 2] = locked[3, 4] = True
    b, y = phys._wheel_forces(car, s, alpha, fz, locked, derivatives=False)
    b_d, y_d, parts = phys._wheel_forces(car, s, alpha, fz, locked, derivatives=True)
    for w, wheel in enumerate(car.wheels):
        rolling_b, rolling_y = wheel.forces(s[w], alpha[w], fz[w])
        sliding_b, sliding_y = wheel.sliding(alpha[w], fz[w])
        want_b = np.where(locked[w], sliding_b, rolling_b)
        want_y = np.where(locked[w], sliding_y, rolling_y)
        np.testing.assert_allclose(b[w], want_b, rtol=1e-14, atol=1e-9)
        np.testing.assert_allclose(y[w], want_y, rtol=1e-14, atol=1e-9)
        np.testing.assert_allclose(b_d[w], want_b, rtol=1e-14, atol=1e-9)
        np.testing.assert_allclose(y_d[w], want_y, rtol=1e-14, atol=1e-9)
        rolls = ~locked[w]
        alone = partials(wheel, s[w], alpha[w], fz[w])
        for k in range(3):
            for j in range(2):  # of b, of F_y
                np.testing.assert_allclose(parts[k][j][w][rolls], alone[2 + k][j][rolls], rtol=1e-9, atol=1e-6)
        # a locked wheel slides: no slip dependence
        assert np.all(parts[0][0][w][~rolls] == 0.0) and np.all(parts[0][1][w][~rolls] == 0.0)


def test_residuals_alone_equal_those_with_the_jacobian(saloon):
    car = saloon
    path = phys.Path(radius=45.8)
    states = phys.solve(car, path, np.array([0.0, 0.1, 0.2]), np.array([0.1, 0.15, 0.2]))
    assert states.solved.all()
    X = states.X.copy()
    X[1] += 1e-3  # off the solution: residuals of order 1e-3
    for locked in (states.locked, np.array([[False] * 3, [True, False, False], [False] * 3, [False] * 3])):
        alone = phys.residuals(car, path, states.m, X, locked)
        with_jacobian, jac, _ = phys.residuals_and_jacobian(car, path, states.m, X, locked)
        assert jac.shape == (3, 7, 8)
        assert np.abs(alone).max() > 1e-5
        np.testing.assert_allclose(alone, with_jacobian, rtol=0, atol=1e-15)
