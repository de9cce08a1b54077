"""The quasi-steady solver (physics/envelope.py, LR 314 §4, eqs 42–44): its states solve the
equations of docs/combined-braking-envelope.md, written out here again from the tyres' own
force functions; its Jacobian is the derivative of its residuals; a state does not depend on
the batch it is solved in; a wheel that cannot carry its demand is locked and slides."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import G0, VEHICLES
from vdyn.calculators.envelope import build_car
from vdyn.physics import envelope as phys
from vdyn.physics.envelope_limits import EVENTS, FOLDS, max_cornering, state_at
from vdyn.physics.tires.slip import similarity_forces
from vdyn.spec.loader import load_spec
from vdyn.vehicle import Vehicle

RADIUS = 45.8
PATH = phys.Path(radius=RADIUS)
CARS = ["rrl-lr314-saloon", "rrl-lr314-brush", "rrl-lr314-burckhardt", "rrl-lr314-saloon-tir"]


def car_of(name: str, *overrides: str):
    return build_car(Vehicle.from_spec(load_spec(str(VEHICLES / f"{name}.toml"), list(overrides))), None)[0]


@pytest.fixture(scope="module", params=CARS)
def car(request):
    return car_of(request.param)


def tyre_forces(car, w, kappa, alpha, fz):
    """(F_x, F_y) of wheel w by the tyre's own functions: the similarity method in κ
    (slip.similarity_forces) or the .tir file's forces, each wheel on its side."""
    side = "right" if w in (0, 2) else "left"  # the outer wheels of the (left, ISO) turn
    tire = (car.front if w < 2 else car.rear).on_side(side)
    if hasattr(tire, "raw_forces"):  # F_x counted from free rolling (the offsets at κ = 0 are no force)
        fx, fy = tire.forces(alpha=alpha, kappa=kappa, fz=fz)
        return fx - tire.forces(alpha=alpha, kappa=np.zeros(np.shape(kappa)), fz=fz)[0], fy
    return similarity_forces(tire, alpha, kappa, fz)


def residuals(car, st):
    """Eqs 42–44 (N, N, N·m), the wheels' longitudinal equations (N) and the kinematics (rad)
    at the states, every force recomputed here: the loads of eqs 27–30, each wheel's tyre at
    the state's slip, a locked wheel sliding at sliding_mu·F_z against its velocity."""
    m, n = st.m, st.n
    delta, beta, brake = st.X[0], st.X[1], st.X[2]
    W, a, b, L = car.weight, car.a, car.b, car.wheelbase
    cb, sb, cd, sd = np.cos(beta), np.sin(beta), np.cos(delta), np.sin(delta)
    ax, ay = G0 * (m * cb - n * sb), G0 * (n * cb + m * sb)
    long = W * car.cg_height / L * ax / G0 / 2
    rf, rr = (float(x) for x in car.transfer(np.array(1.0)))
    front, rear = car.front_static / 2 + long, car.rear_static / 2 - long
    dff, dfr = np.minimum(rf * ay, front), np.minimum(rr * ay, rear)
    fz = np.stack([front + dff, front - dff, rear + dfr, rear - dfr])
    alpha_f, alpha_r = delta + beta - a / RADIUS, beta + b / RADIUS
    alpha = np.stack([alpha_f, alpha_f, alpha_r, alpha_r])
    brakes = (brake > 0) & (m > 0)
    share = np.where(brakes, car.front_share, car.drive_front_share)
    demand = np.stack([share * brake / 2] * 2 + [(1 - share) * brake / 2] * 2)
    braking, side, wheel_eqs = [], [], []
    for w in range(4):
        fx, fy = tyre_forces(car, w, -st.X[3 + w], alpha[w], fz[w])
        tire = car.front if w < 2 else car.rear
        if hasattr(tire, "raw_forces"):  # a locked .tir wheel: the file's forces at κ = KPUMIN
            sx, sy = tyre_forces(car, w, np.full(fz[w].shape, tire.tir["KPUMIN"]), alpha[w], fz[w])
            slid_b, slid_y = -sx, sy
        else:  # sliding_mu·F_z against the wheel's velocity
            slid_b, slid_y = tire.sliding * fz[w] * np.cos(alpha[w]), tire.sliding * fz[w] * np.sin(alpha[w])
        locked = st.locked[w]
        braking.append(np.where(locked, slid_b, demand[w]))
        side.append(np.where(locked, slid_y, fy))
        wheel_eqs.append(np.where(locked | (demand[w] == 0), 0.0, -fx - np.abs(demand[w])))
    bf, br = braking[0] + braking[1], braking[2] + braking[3]
    sf, sr = side[0] + side[1], side[2] + side[3]
    d_f, d_r = car.rolling * (fz[0] + fz[1]), car.rolling * (fz[2] + fz[3])
    d_a = car.aero * n * G0 * RADIUS
    e42 = (bf + d_f) * cd + sf * sd + br + d_r + d_a * cb - W * (m * cb - n * sb)
    e43 = sf * cd + sr - (bf + d_f) * sd - W * (n * cb + m * sb) + d_a * sb
    e44 = b * sr - a * sf * cd + a * (bf + d_f) * sd - car.yaw_inertia * m * G0 / RADIUS
    steer = delta - (L / RADIUS + st.alpha_front - st.alpha_rear)
    return e42, e43, e44, np.stack(wheel_eqs), steer, fz


def test_interior_states_solve_the_equations_with_the_tyres_own_forces(car):
    m, n = np.meshgrid([0.0, 0.05, 0.1, 0.15], [0.05, 0.1, 0.15, 0.2])
    st = phys.solve(car, PATH, m.ravel(), n.ravel())
    assert st.feasible.all()
    e42, e43, e44, wheels, steer, fz = residuals(car, st)
    assert np.abs(e42).max() < 1e-8 * car.weight
    assert np.abs(e43).max() < 1e-8 * car.weight
    assert np.abs(e44).max() < 1e-8 * car.weight * car.wheelbase
    assert np.abs(wheels).max() < 1e-8 * car.weight
    assert np.abs(steer).max() < 1e-12
    np.testing.assert_allclose(st.loads, fz, rtol=1e-12)


def test_the_jacobian_is_the_derivative_of_the_residuals(car):
    st = phys.solve(car, PATH, np.array([0.0, 0.1, 0.2]), np.array([0.2, 0.15, 0.1]))
    X = st.X.copy()
    _, jac, extras = phys.residuals_and_jacobian(car, PATH, st.m, X, st.locked)
    for k in range(8):
        h = 1e-6 * (car.weight if k == 2 else 1.0)
        up, down = X.copy(), X.copy()
        up[k] += h
        down[k] -= h
        r_up = phys.residuals_and_jacobian(car, PATH, st.m, up, st.locked)[0]
        r_down = phys.residuals_and_jacobian(car, PATH, st.m, down, st.locked)[0]
        np.testing.assert_allclose(jac[:, :, k], ((r_up - r_down) / (2 * h)).T, rtol=1e-5, atol=1e-9)
    m_up = phys.residuals_and_jacobian(car, PATH, st.m + 1e-6, X, st.locked)[0]
    m_down = phys.residuals_and_jacobian(car, PATH, st.m - 1e-6, X, st.locked)[0]
    np.testing.assert_allclose(extras["r_m"], (m_up - m_down) / 2e-6, rtol=1e-5, atol=1e-9)


def test_a_state_does_not_depend_on_the_batch_it_is_solved_in():
    car = car_of("rrl-lr314-saloon")
    m = np.array([0.0, 0.0, 0.1, 0.2, 0.25])
    n = np.array([0.1, 0.27, 0.2, 0.15, 0.05])
    together = phys.solve(car, PATH, m, n)
    for i in range(m.size):
        alone = phys.solve(car, PATH, m[i : i + 1], n[i : i + 1])
        np.testing.assert_allclose(alone.X[:, 0], together.X[:, i], rtol=0, atol=1e-11)
        assert alone.feasible[0] == together.feasible[i]


def test_a_wheel_that_cannot_carry_its_demand_locks_and_slides():
    # the .tir saloon braking at 0.9 g in a gentle turn: its inner rear wheel, lightly loaded,
    # cannot carry its half of the rear brake force; the outer one can
    car = car_of("rrl-lr314-saloon-tir")
    st = phys.solve(car, PATH, np.array([0.9]), np.array([0.1]))
    assert st.locked[:, 0].tolist() == [False, False, False, True] and st.feasible[0]
    # its forces (the file's at κ = KPUMIN) in eqs 42–44: written out again in residuals()
    e42, e43, e44, wheels, _, fz = residuals(car, st)
    assert max(abs(e42[0]), abs(e43[0])) < 1e-8 * car.weight and abs(e44[0]) < 1e-8 * car.weight * 2.44
    assert np.abs(wheels).max() < 1e-8 * car.weight
    # and it could not roll there: its demand is above the largest braking force its tyre gives
    from vdyn.physics.tires.wheel import peak_braking

    top, _ = peak_braking(car.wheels[3], st.alpha_rear, st.loads[3])
    assert abs(st.chain["demand"][3, 0]) > top[0]
    # the fewest locked wheels: with every wheel rolling there is no state
    assert not phys.solve(car, PATH, np.array([0.9]), np.array([0.1]), patterns=False).exists[0]


def test_limit_states_hold_and_a_level_just_above_does_not(car):
    m = np.array([0.0, 0.1, 0.2])
    lim = max_cornering(car, m, PATH)
    assert lim.started.all()
    # just below a fold of the branch (an axle's turn, a wheel's lock) a second state, past the
    # fold, is within √ of the gap: a start interpolated from the search's states can fall on
    # either, so those limits are checked 1e-4 g below (where the two are well apart)
    gap = np.where(np.isin(lim.event, FOLDS), 1e-4, 1e-6)
    near = np.stack([state_at(car, PATH, lim, i, lim.limit[i] - gap[i]) for i in range(m.size)], axis=1)
    below = phys.solve(car, PATH, m, lim.limit - gap, start=near)
    assert below.feasible.all()
    above = phys.solve(car, PATH, m, lim.limit + 1e-6, start=near)
    assert not above.feasible.any()


@pytest.mark.parametrize("name", ["rrl-lr314-saloon", "rrl-lr314-saloon-tir"])
def test_peaks_searched_per_set_are_each_wheels_own(name):
    # the wheels of a tyre set searched together give each wheel's peak_braking exactly
    from vdyn.physics.tires.wheel import peak_braking

    car = car_of(name)
    alpha = [np.radians(np.array([0.5, 2.0, 6.0]) + w) for w in range(4)]
    fz = [np.array([1500.0, 2670.0, 4000.0]) + 100 * w for w in range(4)]
    start = [np.array([0.01, 0.05, 0.1]) for _ in range(4)]
    tops = phys._peaks(car, alpha, fz, start, None)
    for w in range(4):
        alone, _ = peak_braking(car.wheels[w], alpha[w], fz[w], start[w])
        np.testing.assert_array_equal(tops[w], alone)


def test_a_search_trial_that_needs_an_axle_locked_is_left_unsolved():
    # the saloon braking straight at 0.28 g, just past its largest deceleration with control
    # (0.2729 g): from the 0.27 g state both front wheels lock, a state that exists (plough);
    # a limit search's trial (axle_locks False) does not solve it: it has no control and is
    # no state on the search's branch
    car = car_of("rrl-lr314-saloon")
    near = phys.solve(car, PATH, np.array([0.27]), np.array([0.0]))
    full = phys.solve(car, PATH, np.array([0.28]), np.array([0.0]), start=near.X)
    assert full.locked[:2, 0].all() and full.exists[0] and full.failure[0] == "plough"
    trial = phys.solve(car, PATH, np.array([0.28]), np.array([0.0]), start=near.X, axle_locks=False)
    assert not trial.solved[0] and not trial.locked[:2, 0].all() and not trial.feasible[0]


def test_a_start_from_the_first_approximation_that_needs_an_axle_locked_is_left_unsolved():
    # the rows' starts at n = 0 (max_cornering) beyond the saloon's largest deceleration with
    # control: the first approximation predicts both front wheels locked; with axle_locks False
    # the state is neither locked so nor solved (no control either way: the same verdict)
    car = car_of("rrl-lr314-saloon")
    m = np.array([0.28, 0.4, 0.5])
    full = phys.solve(car, PATH, m, np.zeros(3))
    assert (full.locked[0] & full.locked[1]).all() and not full.feasible.any()
    trial = phys.solve(car, PATH, m, np.zeros(3), axle_locks=False)
    assert not trial.solved.any() and not (trial.locked[0] & trial.locked[1]).any() and not trial.feasible.any()
    # below it the start is the full procedure's
    ok = phys.solve(car, PATH, np.array([0.25]), np.zeros(1), axle_locks=False)
    assert ok.feasible[0] and ok.solved[0]


def test_the_halved_steps_of_one_newton_iteration_are_linearised_together(monkeypatch):
    # The brush car's 51 starts from the first approximation backtrack in several attempts of
    # one iteration (residuals alone): the states each attempt accepts are linearised once,
    # together, after the attempts, not once per attempt (a linearisation between two residual
    # evaluations would be one per attempt).
    car = car_of("rrl-lr314-brush")
    m = np.round(np.arange(0.0, 0.505, 0.01), 10)
    calls: list[str] = []
    linearise, residual = phys.residuals_and_jacobian, phys.residuals

    def counted_linearise(*args):
        calls.append("J")
        return linearise(*args)

    def counted_residual(*args):
        calls.append("r")
        return residual(*args)

    monkeypatch.setattr(phys, "residuals_and_jacobian", counted_linearise)
    monkeypatch.setattr(phys, "residuals", counted_residual)
    phys.solve(car, PATH, m, np.zeros(m.size), axle_locks=False)
    sequence = "".join(calls)
    assert "r" in sequence and "rJr" not in sequence


def test_a_fold_reached_in_another_wheels_coordinate_is_the_locking_wheels():
    # the Burckhardt car braking at 0.79 g on the 45.8 m path: the branch ends where the inner
    # rear wheel locks (the reference solution: spin, at n = 0.0366840386, the front's
    # conditions holding well beyond), reached in the search by following the inner front
    # wheel's slip, which falls toward its own lock first; the label is the inner rear's
    car = car_of("rrl-lr314-burckhardt")
    lim = max_cornering(car, np.array([0.787, 0.79]), PATH)
    assert abs(lim.limit[1] - 0.0366840386) < 2e-9 and abs(lim.limit[0] - 0.0402010381) < 2e-9
    assert lim.why.tolist() == ["spin", "spin"] and [EVENTS[k] for k in lim.event] == ["lock_3", "lock_3"]
