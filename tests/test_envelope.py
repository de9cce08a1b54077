"""Combined slip and the braking-in-a-turn envelope (Harris & Riley, RRL LR 314 §4, app. 6.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import G0, VEHICLES
from vdyn.calculators.envelope import build_car, combined_braking_envelope
from vdyn.calculators.handling import handling_diagram
from vdyn.physics import envelope as phys
from vdyn.physics.combined_slip import available_braking, combined_lateral
from vdyn.physics.tire_models import Tyre
from vdyn.spec.loader import load_spec

SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")
DECELS = [x * G0 for x in np.arange(0.0, 0.45, 0.05)]
TYRES = [
    Tyre(model="magic-formula", mu=0.8, stiffness_constant=50000.0, nominal_load=4000.0, sliding_mu=0.6),
    Tyre(model="linear", mu=0.9, stiffness_constant=60000.0, nominal_load=4000.0),
    Tyre(model="dugoff", mu=0.85, stiffness_constant=55000.0, nominal_load=4000.0, longitudinal_stiffness=70000.0),
]


@pytest.fixture(scope="module")
def saloon():
    return combined_braking_envelope(load_spec(SALOON), decels=DECELS)


def table(result):
    keys = [c.key() for c in result.columns]
    return [dict(zip(keys, r, strict=True)) for r in result.rows]


@settings(max_examples=200, deadline=None)
@given(i=st.integers(0, 2), alpha=st.floats(-0.4, 0.4), fz=st.floats(500, 8000), bfc=st.floats(0, 1.2))
def test_combined_resultant_stays_inside_the_friction_circle(i, alpha, fz, bfc):
    tyre = TYRES[i]
    fy, locked = combined_lateral(tyre, alpha, fz, bfc)
    fx = tyre.sliding * fz * math.cos(alpha) if locked else min(bfc * fz, float(available_braking(tyre, alpha, fz)))
    assert math.hypot(float(fy), fx) <= float(tyre.mu_at(fz)) * fz * (1 + 1e-9)


@pytest.mark.parametrize("tyre", TYRES, ids=lambda t: t.model)
def test_available_braking_falls_as_slip_angle_grows(tyre):
    alphas = np.radians(np.linspace(0, 15, 61))
    avail = available_braking(tyre, alphas, 4000.0)
    assert avail[0] == pytest.approx(float(tyre.mu_at(4000.0)) * 4000)
    assert np.all(np.diff(avail) <= 1e-9)


@pytest.mark.parametrize("tyre", TYRES, ids=lambda t: t.model)
def test_zero_bfc_is_the_pure_lateral_curve(tyre):
    alphas = np.radians(np.linspace(-12, 12, 49))
    fy, locked = combined_lateral(tyre, alphas, 4000.0, 0.0)
    assert np.allclose(fy, tyre.lateral(alphas, 4000.0), rtol=1e-9, atol=1e-9) and not locked.any()


@pytest.mark.parametrize("tyre", TYRES, ids=lambda t: t.model)
def test_a_wheel_that_locks_loses_side_force(tyre):
    alpha, fz = np.radians(2.0), 4000.0
    limit = float(available_braking(tyre, alpha, fz)) / fz
    below, lock_below = combined_lateral(tyre, alpha, fz, limit * 0.999)
    above, lock_above = combined_lateral(tyre, alpha, fz, limit * 1.001)
    assert not lock_below and lock_above
    assert float(above) == pytest.approx(tyre.sliding * fz * math.sin(alpha))
    assert float(above) < float(below)
    # and it lowers its axle's side force
    loads, bfcs = (fz, fz), (limit * 0.999, limit * 0.999)
    locked_pair = phys.axle_force(tyre, alpha, loads, (limit * 0.999, limit * 1.001))[0]
    assert float(locked_pair) < float(phys.axle_force(tyre, alpha, loads, bfcs)[0])


def test_friction_circle_holds_at_every_limit(saloon):
    car, _ = build_car(load_spec(SALOON), None)
    top = max(car.front.mu, car.rear.mu)
    for row in table(saloon):
        if row["max_lateral_acceleration_g"] is None:
            continue
        n, m = row["max_lateral_acceleration_g"] / G0, row["deceleration_g"] / G0
        v2 = (row["max_speed_kph"]) ** 2
        d = (car.aero * v2 + car.rolling * car.weight) / car.weight  # drag deceleration alone
        assert math.hypot(n, m - d) <= top + 1e-9


def test_envelope_does_not_rise_with_deceleration_beyond_the_drive_region(saloon):
    # Below about 0.1 g the rear must still drive (the drags and the n·sin β component of
    # the cornering force need it), which costs rear side force: the envelope rises there.
    # Beyond, more braking never buys cornering; where the front inner wheel nears lock
    # (about 0.35–0.4 g for this tyre) the envelope is flat to within 0.005 g.
    rows = [r for r in table(saloon) if r["max_lateral_acceleration_g"] is not None and r["deceleration_g"] >= 0.1 * G0]
    n = [r["max_lateral_acceleration_g"] / G0 for r in rows]
    assert len(n) >= 5 and all(b <= a + 0.005 for a, b in zip(n, n[1:], strict=False))
    assert n[-1] < 0.8 * n[0]
    assert table(saloon)[0]["bfc_rear_inner"] < 0  # at m = 0 the rear drives


def test_zero_deceleration_agrees_with_handling_diagram_within_the_drive_force_effect():
    spec = load_spec(SALOON, ["aero.drag_coefficient=0", "aero.rolling_resistance_coefficient=0"])
    hd = handling_diagram(spec, radius=45.8).summary_si()["max_lateral_acceleration_g"]
    env = combined_braking_envelope(spec, decels=[x * G0 for x in (0.0, 0.02, 0.04, 0.06)])
    n = [r[1] / G0 for r in env.rows]
    # At m = 0 the rear must drive even without drags: the cornering force has a component
    # W·n·sin β along the path (β ≈ 8° here). That costs rear side force: below handling.
    assert n[0] < hd
    # A small deceleration supplies that component instead of a drive force; then the two
    # models agree but for the sin δ / yaw-inertia terms and the four-wheel loads.
    assert max(n) == pytest.approx(hd, rel=0.06)
    with_drags = combined_braking_envelope(load_spec(SALOON), decels=[0.0]).summary_si()["max_lateral_acceleration_g"]
    assert with_drags < n[0]  # the drags need more drive: less still


def test_brake_bias_decides_plough_or_spin_at_high_deceleration():
    front = combined_braking_envelope(load_spec(SALOON, ["brakes.proportioning.front_share=0.9"]), decels=[0.3 * G0])
    rear = combined_braking_envelope(load_spec(SALOON, ["brakes.proportioning.front_share=0.2"]), decels=[0.3 * G0])
    assert table(front)[0]["limit"] == "plough"
    assert table(rear)[0]["limit"] == "spin"


def test_delta_beta_iteration_converges_and_satisfies_the_geometry(saloon):
    car, _ = build_car(load_spec(SALOON), None)
    for row in table(saloon)[:5]:
        m, n = row["deceleration_g"] / G0, row["max_lateral_acceleration_g"] / G0
        s = phys.quasi_steady_state(car, np.array([m]), np.array([n * 0.98]), 45.8)
        assert s["converged"][0]
        # the converged δ, β reproduce themselves through the slip angles (eqs 5, 6)
        assert s["delta"][0] == pytest.approx(car.wheelbase / 45.8 + s["alpha_front"][0] - s["alpha_rear"][0], abs=1e-7)
        assert s["beta"][0] == pytest.approx(s["alpha_rear"][0] - car.b / 45.8, abs=1e-7)
        # and the forces balance eqs 42–44 at them
        d, b = s["delta"][0], s["beta"][0]
        sf, sr, brake = s["side_front"][0], s["side_rear"][0], s["brake"][0]
        share = car.front_share if brake >= 0 else car.drive_front_share
        loads = [x[0] for x in s["loads"]]
        dfr, drr = car.rolling * (loads[0] + loads[1]), car.rolling * (loads[2] + loads[3])
        drag = s["drag"][0]
        W = car.weight
        assert (share * brake + dfr) * math.cos(d) + sf * math.sin(d) + (1 - share) * brake + drr + drag * math.cos(b) \
            == pytest.approx(W * (m * math.cos(b) - n * 0.98 * math.sin(b)), abs=1e-6)
        assert sf * math.cos(d) + sr - (share * brake + dfr) * math.sin(d) == pytest.approx(
            W * (n * 0.98 * math.cos(b) + m * math.sin(b)) - drag * math.sin(b), abs=1e-6)


def test_summary_and_steer_table(saloon):
    s = saloon.summary_si()
    assert s["max_lateral_acceleration_g"] == pytest.approx(table(saloon)[0]["max_lateral_acceleration_g"] / G0)
    assert 0.3 < s["max_deceleration_g"] <= 0.55
    assert 0 < s["deceleration_at_10pct_lateral_loss_g"] < s["max_deceleration_g"]
    steer = combined_braking_envelope(load_spec(SALOON), decels=[0.0, 0.1 * G0, 0.2 * G0], table="steer")
    assert [c.key() for c in steer.columns][:4] == ["deceleration_g", "lateral_acceleration_g", "steer_angle_deg",
                                                    "body_slip_angle_deg"]
    first = [r for r in steer.rows if r[0] == 0.0]
    assert first[0][2] == pytest.approx(2.44 / 45.8, rel=1e-2)  # Ackermann at n -> 0


def test_default_decelerations_stop_where_control_is_impossible():
    # a wetter road: control ends well inside the default 0 … 0.5 g
    result = combined_braking_envelope(load_spec(SALOON), mu=0.45)
    assert all(r[1] is not None for r in result.rows)
    last = result.rows[-1][0] / G0
    assert last <= result.summary_si()["max_deceleration_g"] < last + 0.0101
    assert len(result.rows) < 51 and any("control is impossible" in n for n in result.notes)


def test_missing_inputs_are_named():
    from vdyn.errors import InputError

    with pytest.raises(InputError) as exc:
        combined_braking_envelope(load_spec(str(VEHICLES / "saab-9-3.toml")))
    text = "\n".join(exc.value.lines)
    assert "mass.cg_height: missing" in text and "brakes.proportioning: missing" in text


@settings(max_examples=100, deadline=None)
@given(m=st.floats(0.0, 0.6), ay=st.floats(0.0, 0.6))
def test_wheel_loads_sum_to_the_weight(m, ay):
    car, _ = build_car(load_spec(SALOON), None)
    loads = phys.wheel_loads(car, np.array(m * G0), np.array(ay * G0))
    assert sum(float(x) for x in loads) == pytest.approx(car.weight, rel=1e-12)
    assert all(float(x) >= 0 for x in loads)
    # braking moves load forward, cornering moves it outward
    assert float(loads[0] + loads[1]) >= car.front_static - 1e-9
    assert float(loads[0]) >= float(loads[1]) and float(loads[2]) >= float(loads[3])
