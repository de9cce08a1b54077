"""The quasi-steady solver of the braking envelope (physics/envelope.py, LR 314 §4, eqs 42–44)
and its limit search (physics/envelope_limits.py): a state it returns is a solution of the
equations it cites, and a limit it returns is held while a level just above is not."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import G0, VEHICLES
from vdyn.calculators.envelope import build_car
from vdyn.physics import envelope as phys
from vdyn.physics.envelope_limits import REFINE, ROUNDS, SCAN, max_cornering
from vdyn.spec.loader import load_spec
from vdyn.vehicle import Vehicle

RADIUS = 45.8
CARS = ["rrl-lr314-saloon", "rrl-lr314-brush", "rrl-lr314-burckhardt", "rrl-lr314-saloon-tir"]


def car_of(name: str, *overrides: str):
    return build_car(Vehicle.from_spec(load_spec(str(VEHICLES / f"{name}.toml"), list(overrides))), None)[0]


@pytest.fixture(scope="module", params=CARS)
def car(request):
    return car_of(request.param)


def residuals(car, st):
    """Eqs 42, 43, 44 (left minus right, N and N·m) and the two kinematic relations
    δ = L/ρ + α_F − α_R, β = α_R − b/ρ (rad) at the returned states; β is the paper's sign."""
    m, n = st["m"], st["n"]
    delta, beta = st["delta"], -st["beta"]  # the results carry ISO body slip, −β
    loads = st["loads"]
    d_front = car.rolling * (loads[0] + loads[1])
    d_rear = car.rolling * (loads[2] + loads[3])
    share = np.where(st["brake"] < 0, car.drive_front_share, car.front_share)
    b_front, b_rear = share * st["brake"], (1 - share) * st["brake"]
    s_f, s_r = st["side_front"], st["side_rear"]
    drag = car.aero * st["speed_squared"]
    cd, sd, cb, sb = np.cos(delta), np.sin(delta), np.cos(beta), np.sin(beta)
    W, a, b = car.weight, car.a, car.b
    eq42 = (b_front + d_front) * cd + s_f * sd + b_rear + d_rear + drag * cb - W * (m * cb - n * sb)
    eq43 = s_f * cd + s_r - (b_front + d_front) * sd - W * (n * cb + m * sb) + drag * sb
    eq44 = b * s_r - a * s_f * cd + a * (b_front + d_front) * sd - car.yaw_inertia * m * G0 / RADIUS
    steer = delta - (car.wheelbase / RADIUS + st["alpha_front"] - st["alpha_rear"])
    slip = beta - (st["alpha_rear"] - car.b / RADIUS)
    return eq42, eq43, eq44, steer, slip


def axle_forces(car, st):
    """Side forces (front, rear) the tyres give at the returned slip angles, loads and demands."""
    out = []
    for axle, tire, wheels in (("front", car.front, (0, 1)), ("rear", car.rear, (2, 3))):
        curves = phys.axle_curves(tire, [st["loads"][w] for w in wheels], [st["bfc"][w] for w in wheels])
        out.append(phys.axle_force(curves, st[f"alpha_{axle}"])[0])
    return out


def test_interior_states_solve_eqs_42_to_44_and_the_slip_relations(car):
    # a grid of decelerations and cornering levels well inside every bundled car's envelope
    m, n = np.meshgrid([0.0, 0.05, 0.1, 0.15], [0.05, 0.1, 0.15, 0.2])
    st = phys.quasi_steady_state(car, m.ravel(), n.ravel(), RADIUS)
    assert st["converged"].all() and np.isfinite(st["alpha_front"]).all() and np.isfinite(st["alpha_rear"]).all()
    eq42, eq43, eq44, steer, slip = residuals(car, st)
    assert np.abs(eq42).max() < 1e-7 * car.weight
    assert np.abs(eq43).max() < 1e-7 * car.weight
    assert np.abs(eq44).max() < 1e-7 * car.weight * car.wheelbase
    # the fixed point: the returned δ, β are the ones the returned slip angles give
    assert np.abs(steer).max() < 1e-7 and np.abs(slip).max() < 1e-7
    front, rear = axle_forces(car, st)
    np.testing.assert_allclose(front, st["side_front"], rtol=1e-6, atol=1e-3)
    np.testing.assert_allclose(rear, st["side_rear"], rtol=1e-6, atol=1e-3)
    # the steer a real car needs: more than the Ackermann L/ρ at low lateral acceleration is
    # not required, but it is of that order (a few degrees on a 45.8 m path)
    assert np.all(np.abs(st["delta"]) < 10 * math.pi / 180)


def test_limit_states_solve_the_equations_and_a_level_above_is_not_held(car):
    m = np.round(np.arange(0.0, 0.31, 0.03), 10)
    n_max, why, at, ok = max_cornering(car, m, RADIUS)
    assert ok[0]
    held = ok & np.isfinite(n_max)
    assert phys.feasible(at)[held].all()  # the state returned at each limit is controllable
    eq42, eq43, eq44, steer, slip = residuals(car, {k: v for k, v in at.items()})
    for r in (eq42, eq43):
        assert np.abs(r[held]).max() < 1e-7 * car.weight
    assert np.abs(eq44[held]).max() < 1e-7 * car.weight * car.wheelbase
    # converged at the iteration's acceptance step (phys.ACCEPT) even next to the fold
    assert np.abs(steer[held]).max() < 2 * phys.ACCEPT and np.abs(slip[held]).max() < 2 * phys.ACCEPT
    # the same states, solved afresh at the limit level, are the ones returned
    again = phys.quasi_steady_state(car, m[held], n_max[held], RADIUS)
    np.testing.assert_allclose(again["delta"], at["delta"][held], rtol=0, atol=1e-12)
    # the last bracket is top/SCAN/(REFINE + 1)**ROUNDS wide: at its upper end control is lost
    width = 1.3 * max(car.front.mu, car.rear.mu, 0.1) / SCAN / (REFINE + 1) ** ROUNDS
    above = phys.quasi_steady_state(car, m[held], n_max[held] + 1.001 * width, RADIUS)
    assert not phys.feasible(above).any()
    # and for the physical reason the limit gives: spin, the converged state fails eq 33 (or
    # the rear axle gives out); plough, the front axle cannot give the side force (or no
    # steady state exists: the iteration has no fixed point beyond the fold)
    spin, plough = why[held] == "spin", why[held] == "plough"
    assert spin.any() or plough.any()
    assert np.all((above["converged"] & ~above["stable"]) | ~above["rear_ok"] | ~spin)
    assert np.all(~above["front_ok"] | ~above["converged"] | ~plough)
    assert set(why[held]) <= {"spin", "plough"}


def test_dugoff_limit_is_held_and_a_level_above_is_not():
    car = car_of("rrl-lr314-saloon", 'tires.model="dugoff"')
    m = np.array([0.0, 0.1, 0.2])
    n_max, _, at, ok = max_cornering(car, m, RADIUS)
    assert ok.all() and phys.feasible(at).all()
    width = 1.3 * max(car.front.mu, car.rear.mu) / SCAN / (REFINE + 1) ** ROUNDS
    assert not phys.feasible(phys.quasi_steady_state(car, m, n_max + 1.001 * width, RADIUS)).any()
    eq42, eq43, eq44, steer, slip = residuals(car, at)
    assert np.abs(eq43).max() < 1e-7 * car.weight and np.abs(steer).max() < 2 * phys.ACCEPT
