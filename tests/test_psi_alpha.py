"""Harris & Riley's ψ–α car (physics/psi_alpha.py, RRL LR 314 §3) at the level of the model.

ψ is the axle side force over the static axle load (eq. 3) and a steady turn has
ψ_F = ψ_R = y = a_y/g (eq. 4); steer effects shift an axle's slip angle (§3.4.6). With
linear tyres and no load transfer the construction must reduce to the classic linear
theory (Gillespie ch. 6, slides ch. 6): per-axle cornering compliance W_axle/(2 C), the
understeer gradient K = W_f/C_f − W_r/C_r (rad per g, C per axle) and, for K < 0, the
critical speed V_crit² = −g·L/K. The numbers below are worked from those formulas, not
from the module.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import G0
from vdyn.physics import handling
from vdyn.physics.psi_alpha import PsiAlphaCar, PsiAxle, radius_of_gyration
from vdyn.physics.tires import make_tire

C = 50_000.0  # N/rad per tyre
L = 2.5  # m


def axle(front: bool, load: float, mu: float = 1.0, **effects) -> PsiAxle:
    """Linear tyres, no lateral transfer, no CG height (no longitudinal transfer)."""
    return PsiAxle(
        front=front,
        static_load=load,
        tire=make_tire("linear", mu=mu, stiffness_constant=C),
        transfer=lambda ay: np.zeros(np.shape(ay)),
        weight=14_000.0,
        cg_height=None,
        wheelbase=L,
        **effects,
    )


def car(wf: float, wr: float, *, speed=None, radius=None, mu_f=1.0, mu_r=1.0) -> PsiAlphaCar:
    w = wf + wr
    a, b = L * wr / w, L * wf / w
    return PsiAlphaCar(axle(True, wf, mu_f), axle(False, wr, mu_r), a, b, 1.2, radius=radius, speed=speed)


def test_psi_is_the_axle_side_force_over_its_static_load():
    # eq. 3: two tyres at 0.01 rad each give 2·C·α = 1000 N; over 8000 N static load: 0.125
    front = axle(True, 8000.0)
    assert float(front.psi(0.01, 0.0)) == pytest.approx(2 * C * 0.01 / 8000.0, rel=1e-12)
    # the linear tyre saturates at mu·F_z per tyre: ψ tops out at mu
    assert float(front.psi(0.5, 0.0)) == pytest.approx(1.0, rel=1e-12)


def test_rising_branch_slip_inverts_psi_and_adds_the_steer_shift():
    plain = axle(False, 6000.0)
    y = np.array([0.1, 0.3, 0.6])
    assert plain.slip(y) == pytest.approx(y * 6000.0 / (2 * C), rel=1e-6)  # α = ψ·W/(2C)
    # §3.4.6: roll steer ε per rad of roll (roll = dφ/da_y · y·g) and compliance steer per N
    # of axle side force (y·W_axle) add to the slip angle the axle needs
    steered = axle(False, 6000.0, roll_gradient=math.radians(4.0) / G0, roll_steer=0.1, compliance=2e-6)
    shift = 0.1 * math.radians(4.0) * y + 2e-6 * y * 6000.0
    assert steered.slip(y) == pytest.approx(y * 6000.0 / (2 * C) + shift, rel=1e-6)
    assert steered.shift_rate() == pytest.approx(0.1 * math.radians(4.0) + 2e-6 * 6000.0, rel=1e-12)


def test_slip_per_psi_is_the_axle_cornering_compliance():
    for load in (5000.0, 9000.0):
        d = axle(True, load).slip_per_psi(np.array([0.2, 0.5]))
        assert d == pytest.approx(load / (2 * C), rel=1e-4)


def test_an_axle_saturates_at_its_tyres_mu():
    assert axle(True, 8000.0, mu=0.9).limit() == pytest.approx(0.9, abs=0.03)


def test_the_weaker_axle_limits_the_car():
    assert car(7000.0, 7000.0).saturation_limit()[1] == "both"
    y, which = car(7000.0, 7000.0, mu_r=0.8).saturation_limit()
    assert which == "rear" and y == pytest.approx(0.8, abs=0.03)
    y, which = car(7000.0, 7000.0, mu_f=0.7).saturation_limit()
    assert which == "front" and y == pytest.approx(0.7, abs=0.03)


def test_linear_oversteer_critical_speed_is_the_classic_one():
    # rear-heavy on equal tyres: K = (W_f − W_r)/(2C) = (6000 − 8000)/100 000 = −0.02 rad per g,
    # V_crit² = −g·L/K = 9.80665·2.5/0.02 = 1225.83 m²/s² (35.01 m/s)
    oversteer = car(6000.0, 8000.0, radius=100.0)
    dfront, drear = oversteer.derivatives(np.array([0.05]))
    v2 = float(handling.critical_speed_squared(L, dfront, drear)[0])
    assert v2 == pytest.approx(G0 * L / 0.02, rel=1e-4)
    # an understeering car (K > 0) has none
    dfront, drear = car(8000.0, 6000.0, radius=100.0).derivatives(np.array([0.05]))
    assert np.isnan(handling.critical_speed_squared(L, dfront, drear)[0])


def test_linear_oversteer_is_stable_below_the_critical_speed_only():
    v_crit = math.sqrt(G0 * L / 0.02)
    y = np.array([0.05, 0.2])
    assert car(6000.0, 8000.0, speed=0.9 * v_crit).stable(y).all()
    assert not car(6000.0, 8000.0, speed=1.1 * v_crit).stable(y).any()


def test_radius_of_gyration():
    assert radius_of_gyration(1768.0, 1089.0) == pytest.approx(math.sqrt(1768.0 / 1089.0))
    assert radius_of_gyration(None, 1089.0) is None
