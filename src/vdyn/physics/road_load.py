"""Road loads: air density, aerodynamic forces and moments in a wind, rolling resistance, grade,
total road load and its power; coasting and braking to a stop against them (Gillespie ch. 4
"Road Loads" and ch. 3 "Deceleration with Wind Resistance").

SI in and out; a speed is m/s, an angle rad, a force N. The reference text's excerpt of
Gillespie ends inside chapter 4's "Aerodynamic Aids" section, before the numbered equations
of the chapter, so each formula below is quoted from the course slides that follow the book
(reference ``001``, "Chapter 4: Road Loads and Tires", and "Deceleration with Wind
Resistance" of chapter 3), by the section of Gillespie it belongs to; eq. 3-10 is legible in
the excerpt (the stopping-distance example).

Axes and signs (vehicle axes, ISO 8855: x forward, y left, z up), for a car moving forward
at ``speed`` in a steady wind of ``wind_speed`` blowing toward the car from ``wind_angle``
off straight ahead (a headwind: angle 0, speed > 0; a tailwind: speed < 0; a positive angle
is a wind from the right):

* relative air velocity (the air as the car sees it, rearward positive):
  V_x = V + V_w·cos ψ, V_y = V_w·sin ψ (slides: "V = V_v + V_w" for a head or tail wind);
* aerodynamic yaw angle β_a = atan2(V_y, V_x): positive with the air coming from the right;
* drag acts rearward (positive) while the air comes from ahead, lift upward, the side force
  downwind (toward the left for β_a > 0, so positive), the pitching moment nose-up, the
  yawing moment turning the nose downwind, the rolling moment leaning the car downwind.
"""

from __future__ import annotations

import functools

import numpy as np

#: Sea-level standard air (Gillespie ch. 4 "Air Density"): 1.225 kg/m³ at 101.325 kPa and 15 °C.
STANDARD_DENSITY = 1.225  # kg/m³
STANDARD_PRESSURE = 101_325.0  # Pa
STANDARD_TEMPERATURE = 288.15  # K
#: The reference speed of Gillespie's rolling-resistance formulas: 100 mph.
RR_REFERENCE_SPEED = 44.704  # m/s, 100 mph exactly


def air_density(pressure, temperature):
    """Air density from the barometric pressure and the air temperature (kg/m³).

    Gillespie ch. 4 "Air Density" (SI form, slides ``001`` ch. 4):
    ρ = 1.225·(P_r/101.325)·(288.16/(273.16 + T_r)), P_r in kPa, T_r in °C; here with T in
    kelvin, ρ = 1.225·(P/101 325 Pa)·(288.15 K/T) (the book's 288.16/(273.16 + T_r) is the same
    ratio to 0.004 %). The US form 0.00236·(P_r/29.92)·(519/(460 + T_r)) is the same ideal-gas
    law with a standard density 0.7 % lower (0.00236 slug/ft³ = 1.216 kg/m³).

    Parameters
    ----------
    pressure : float or array
        Barometric (static) pressure P (Pa).
    temperature : float or array
        Air temperature T (K).
    """
    return (
        STANDARD_DENSITY
        * (np.asarray(pressure, dtype=float) / STANDARD_PRESSURE)
        * (STANDARD_TEMPERATURE / np.asarray(temperature, dtype=float))
    )


def relative_wind(speed, wind_speed=0.0, wind_angle=0.0):
    """Components of the air velocity relative to the car (m/s): (V_x rearward, V_y leftward).

    V_x = V + V_w·cos ψ, V_y = V_w·sin ψ (the slides' "V = V_v + V_w", head wind positive,
    tail wind negative, generalised to a wind at ψ from straight ahead, from the right for
    ψ > 0).

    Parameters
    ----------
    speed : float or array
        Vehicle speed V over the ground (m/s).
    wind_speed : float or array
        Wind speed V_w toward the car (m/s): > 0 head wind, < 0 tail wind.
    wind_angle : float or array
        ψ, the wind's direction from straight ahead (rad), positive from the right.
    """
    v = np.asarray(speed, dtype=float)
    lateral = np.broadcast_to(wind_speed * np.sin(wind_angle), v.shape) + 0.0  # + 0.0: no -0.0
    return v + wind_speed * np.cos(wind_angle) + 0.0, lateral


def air_speed(longitudinal, lateral=0.0):
    """Resultant air speed |V_air| = sqrt(V_x² + V_y²) (m/s)."""
    return np.hypot(longitudinal, lateral)


def aerodynamic_yaw_angle(longitudinal, lateral=0.0):
    """Aerodynamic yaw (relative wind) angle β_a = atan2(V_y, V_x) (rad): 0 in still air or a
    pure head/tail wind, positive with the air arriving from the right (Gillespie ch. 4
    "Side Force": the side force is a function of this relative wind angle)."""
    return np.arctan2(lateral, longitudinal)


def effective_yaw_angle(yaw_angle):
    """The yaw angle the linear side-force and yaw/roll-moment laws take (rad): β_a itself with
    the air from ahead (|β_a| ≤ 90°), mirrored to ±(180° − |β_a|) with the air from behind (a
    tail wind faster than the car), so those loads vanish for air straight from behind as
    they do straight from ahead and stay continuous through a pure cross wind."""
    b = np.asarray(yaw_angle, dtype=float)
    return np.where(np.abs(b) <= np.pi / 2, b, np.sign(b) * (np.pi - np.abs(b))) + 0.0


def dynamic_pressure(density, speed):
    """q = ½·ρ·V² (Pa) (Gillespie ch. 4 "Mechanics of Air Flow": total pressure P_s + ½ρV²).

    Parameters
    ----------
    density : float
        Air density ρ (kg/m³).
    speed : float or array
        Air speed relative to the car (m/s).
    """
    return 0.5 * density * np.asarray(speed, dtype=float) ** 2


def drag_force(dynamic_pressure, drag_coefficient, frontal_area, longitudinal=1.0):
    """Aerodynamic drag D_A = ½·ρ·V²·C_D·A = q·C_D·A (N), rearward positive (Gillespie
    eq. 4-3, ch. 4 "Drag"; with wind, V is the total air speed, slides ``001`` ch. 4).

    A tail wind faster than the car blows the air from behind (V_x < 0): the drag then pushes
    the car forward and is negative; ``longitudinal`` (V_x, m/s) carries that sign.

    Parameters
    ----------
    dynamic_pressure : float or array
        q (Pa) of the resultant air speed.
    drag_coefficient : float
        C_D (-).
    frontal_area : float
        A (m²).
    longitudinal : float or array
        V_x (m/s), only its sign is used.
    """
    return np.asarray(dynamic_pressure) * drag_coefficient * frontal_area * np.sign(longitudinal)


def lift_force(dynamic_pressure, lift_coefficient, frontal_area):
    """Aerodynamic lift L_A = ½·ρ·V²·C_L·A (N), upward positive (Gillespie ch. 4 "Lift Force",
    measured at the centre of the wheelbase on the car's centreline).

    Parameters
    ----------
    dynamic_pressure : float or array
        q (Pa).
    lift_coefficient : float
        C_L (-).
    frontal_area : float
        A (m²).
    """
    return np.asarray(dynamic_pressure) * lift_coefficient * frontal_area


def side_force(dynamic_pressure, side_force_slope, frontal_area, yaw_angle):
    """Aerodynamic side force S_A = ½·ρ·V²·C_S·A (N), downwind positive (Gillespie ch. 4
    "Side Force"), with the side-force coefficient linear in the relative wind angle,
    C_S = (dC_S/dβ)·β_a (the book's figure shows C_S rising about linearly with the wind angle
    over the small angles of road driving; 0 at β_a = 0 by symmetry).

    Parameters
    ----------
    dynamic_pressure : float or array
        q (Pa).
    side_force_slope : float
        dC_S/dβ (per rad).
    frontal_area : float
        A (m²).
    yaw_angle : float or array
        β_a (rad), taken through :func:`effective_yaw_angle`.
    """
    return np.asarray(dynamic_pressure) * side_force_slope * effective_yaw_angle(yaw_angle) * frontal_area


def aerodynamic_moment(dynamic_pressure, coefficient, frontal_area, reference_length):
    """An aerodynamic moment M = ½·ρ·V²·C_M·A·L (N·m): pitching PM, yawing YM or rolling RM
    (Gillespie ch. 4 "Pitching Moment", "Yawing Moment", "Rolling Moment"; L the wheelbase
    in the book, used as the characteristic length "to achieve dimensional consistency").

    For the yawing and rolling moments pass the coefficient already multiplied by the
    effective yaw angle, :func:`effective_yaw_angle` (they vanish at β_a = 0 by symmetry, like the side force).

    Parameters
    ----------
    dynamic_pressure : float or array
        q (Pa).
    coefficient : float or array
        C_PM, C_YM or C_RM (-).
    frontal_area : float
        A (m²).
    reference_length : float
        L (m).
    """
    return np.asarray(dynamic_pressure) * np.asarray(coefficient) * frontal_area * reference_length


def rolling_resistance_coefficient(speed, basic, linear=0.0, speed_effect=0.0):
    """Speed-dependent rolling resistance coefficient f_r (-) (Gillespie ch. 4 "Typical
    Coefficients", slides ``001`` ch. 4), V over the 100 mph reference speed:

    f_r = f_o + f_1·(V/100 mph) + 3.24·f_s·(V/100 mph)^2.5

    which holds each of the book's forms: passenger car at low speed f_r = 0.01(1 + V/100)
    (f_o = f_1 = 0.01), the SAE form f_r = f_o + 3.24 f_s (V/100)^2.5 (f_1 = 0), the truck
    forms (0.0041 + 0.000041 V)·C_h radial (f_o = f_1 = 0.0041·C_h) and
    (0.0066 + 0.000046 V)·C_h bias ply (f_o = 0.0066·C_h, f_1 = 0.0046·C_h), V in mph.

    Parameters
    ----------
    speed : float or array
        Vehicle speed V (m/s).
    basic, linear, speed_effect : float
        f_o, f_1 and f_s (-).
    """
    x = np.abs(np.asarray(speed, dtype=float)) / RR_REFERENCE_SPEED
    return basic + linear * x + 3.24 * speed_effect * x**2.5


def rolling_resistance(weight, coefficient, grade_angle=0.0):
    """Rolling resistance R_x = f_r·W·cos θ (N) (Gillespie ch. 4 "Rolling Resistance",
    R_x = R_xf + R_xr = f_r·W; on a grade the tyres carry W·cos θ, 1 to within 0.05 % on a
    3 % grade).

    Parameters
    ----------
    weight : float
        W (N).
    coefficient : float or array
        f_r (-).
    grade_angle : float
        θ (rad).
    """
    return np.asarray(coefficient) * weight * np.cos(grade_angle)


def grade_force(weight, grade_angle):
    """Grade resistance R_g = W·sin θ (N), uphill positive (Gillespie ch. 3 "Braking Forces:
    Grade", ch. 4 "Total Road Loads"; the slides: a 4 % grade is about ±0.04 g)."""
    return weight * np.sin(grade_angle)


def grade_angle(grade):
    """The angle θ = atan(rise/run) (rad) of a grade given as rise/run (0.03 for "3 %")."""
    return np.arctan(grade)


def road_load(rolling_resistance, drag_force, grade_force=0.0):
    """Total road load R_RL = f_r·W + ½·ρ·V²·C_D·A + W·sin θ (N) (Gillespie ch. 4 "Total Road
    Loads", slides ``001`` ch. 4)."""
    return np.asarray(rolling_resistance) + np.asarray(drag_force) + grade_force


def road_load_power(road_load, speed):
    """Road-load power P_RL = R_RL·V (W), V the vehicle's speed over the ground (the slides:
    "total power loss due to road load is the total road load multiplied by vehicle speed";
    with wind, P = ½ρ(V_v + V_w)²C_D·A·V_v)."""
    return np.asarray(road_load) * np.asarray(speed)


def stop_distance_closed(mass, constant_force, drag_factor, initial_speed, final_speed=0.0):
    """Distance (m) to slow from V_0 to V_f under F = F_0 + C·V², F_0 constant (Gillespie
    eq. 3-10 for V_f = 0): x = M/(2C)·ln((F_0 + C·V_0²)/(F_0 + C·V_f²)).

    Integrating M·V·dV = −(F_0 + C·V²)·dx (slides ``001`` ch. 3). C = 0 gives the constant
    deceleration result M·(V_0² − V_f²)/(2·F_0) (Gillespie's SD = V_0²/(2·D_x)). Brake force,
    rolling resistance and grade make up F_0. Infinite where the car never gets down to V_f:
    F(V_f) ≤ 0 (no retarding force left at V_f: F_0 = 0 with V_f = 0, or down a grade
    steeper than the other forces).

    Parameters
    ----------
    mass : float or array
        M (kg).
    constant_force : float or array
        F_0 (N).
    drag_factor : float or array
        C (N/(m/s)²), ½ρC_D·A, still air.
    initial_speed, final_speed : float or array
        V_0 ≥ V_f ≥ 0 (m/s).
    """
    f0 = np.asarray(constant_force, dtype=float)
    v0 = np.asarray(initial_speed, dtype=float)
    vf = np.asarray(final_speed, dtype=float)
    low = f0 + drag_factor * vf**2  # the retarding force at V_f, the smallest on the way
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # x = M·ΔV²/(2·F(V_f)) · ln(1 + u)/u, u = C·ΔV²/F(V_f): the same formula, exact as C → 0
        u = drag_factor * (v0**2 - vf**2) / low
        ratio = np.where(u > 1e-9, np.log1p(np.where(u > 1e-9, u, 0.0)) / np.where(u > 1e-9, u, 1.0), 1.0 - u / 2)
        x = mass * (v0**2 - vf**2) / (2 * low) * ratio
    return np.where(v0 <= vf, 0.0, np.where(low > 0, x, np.inf))


def stop_time_closed(mass, constant_force, drag_factor, initial_speed, final_speed=0.0):
    """Time (s) to slow from V_0 to V_f under F = F_0 + C·V² (Gillespie ch. 3 "Deceleration with
    Wind Resistance", integrating M·dV = −(F_0 + C·V²)·dt):

    t = M/sqrt(F_0·C)·[atan(V_0·sqrt(C/F_0)) − atan(V_f·sqrt(C/F_0))]   (F_0 > 0),

    C = 0 gives M·(V_0 − V_f)/F_0 (Gillespie's t_s = V_0/D_x), F_0 = 0 gives
    (M/C)·(1/V_f − 1/V_0), F_0 = −a² < 0 gives M/(2a√C)·ln[((√C·V_0 − a)(√C·V_f + a)) /
    ((√C·V_0 + a)(√C·V_f − a))]. Infinite where F(V_f) ≤ 0.

    Parameters
    ----------
    mass : float or array
        M (kg).
    constant_force : float or array
        F_0 (N).
    drag_factor : float or array
        C (N/(m/s)²), ≥ 0.
    initial_speed, final_speed : float or array
        V_0 ≥ V_f ≥ 0 (m/s).
    """
    f0 = np.asarray(constant_force, dtype=float)
    v0 = np.asarray(initial_speed, dtype=float)
    vf = np.asarray(final_speed, dtype=float)
    c = np.asarray(drag_factor, dtype=float)
    low = f0 + c * vf**2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        pos = np.where(f0 > 0, f0, np.nan)
        k = np.sqrt(c / pos)
        t_pos = mass / np.sqrt(pos * c) * (np.arctan(v0 * k) - np.arctan(vf * k))
        # tiny C: the series of the same expression, M·ΔV/F_0·(1 − k²(V_0² + V_0·V_f + V_f²)/3)
        small = mass * (v0 - vf) / pos * (1 - (c / pos) * (v0**2 + v0 * vf + vf**2) / 3)
        t_pos = np.where(v0 * k < 1e-6, small, t_pos)
        t_zero = mass / c * (1 / vf - 1 / v0)
        a = np.sqrt(np.where(f0 < 0, -f0, np.nan))
        sc = np.sqrt(c)
        t_neg = mass / (2 * a * sc) * np.log((sc * v0 - a) * (sc * vf + a) / ((sc * v0 + a) * (sc * vf - a)))
        t_drag = np.where(f0 > 0, t_pos, np.where(f0 == 0, t_zero, t_neg))
        t = np.where(c > 0, t_drag, mass * (v0 - vf) / f0)  # C = 0: no drag
    return np.where(v0 <= vf, 0.0, np.where(low > 0, t, np.inf))


@functools.cache
def _gauss_legendre(order: int = 16):
    """Nodes and weights of the ``order``-point Gauss–Legendre rule on [−1, 1] (built on first
    use: ``numpy.polynomial`` costs ~6 ms to import)."""
    return np.polynomial.legendre.leggauss(order)


def stop_nodes(initial_speed, final_speed=0.0, panels: int = 64):
    """(speeds m/s, weights m/s) of the composite 16-point Gauss–Legendre rule on ``panels``
    equal panels of [V_f, V_0] that :func:`stop_integrals` integrates with."""
    edges = np.linspace(float(final_speed), float(initial_speed), panels + 1)
    half = np.diff(edges) / 2
    mid = (edges[:-1] + edges[1:]) / 2
    nodes, weights = _gauss_legendre()
    return (mid[:, None] + half[:, None] * nodes[None, :]).ravel(), (half[:, None] * weights[None, :]).ravel()


def stop_integrals(mass, retarding_force, initial_speed, final_speed=0.0, panels: int = 64):
    """(time s, distance m) to slow from V_0 to V_f under a speed-dependent retarding force,
    t = ∫ M/F(V) dV and x = ∫ M·V/F(V) dV from V_f to V_0 (Newton, M·dV/dt = −F(V); the
    general form of Gillespie's eq. 3-10 integration), by composite 16-point Gauss–Legendre
    quadrature on ``panels`` equal speed panels (:func:`stop_nodes`). Infinite where F(V) ≤ 0
    somewhere in [V_f, V_0] (the car settles at a speed it never drops below).

    Several cars at once: ``retarding_force`` may return an array (cars, speeds) and ``mass``
    be an array (cars, 1); the result is then a pair of arrays (cars,), else of floats.

    Parameters
    ----------
    mass : float or array
        M (kg).
    retarding_force : callable
        F(V) (N) for an array of speeds (m/s), positive against the motion.
    initial_speed, final_speed : float
        V_0 ≥ V_f ≥ 0 (m/s).
    panels : int
        Number of quadrature panels.
    """
    v0, vf = float(initial_speed), float(final_speed)
    if v0 <= vf:  # nothing to slow down (for every car)
        return 0.0, 0.0
    v, w = stop_nodes(v0, vf, panels)
    f = np.asarray(retarding_force(v), dtype=float)
    ends = np.asarray(retarding_force(np.array([vf, v0])), dtype=float)
    never = np.any(f <= 0, axis=-1) | np.any(ends <= 0, axis=-1)  # a speed with no retarding force: never reached
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(never, np.inf, np.sum(w * mass / f, axis=-1))
        x = np.where(never, np.inf, np.sum(w * mass * v / f, axis=-1))
    return (float(t), float(x)) if t.ndim == 0 else (t, x)


def deceleration_g(retarding_force, weight):
    """Deceleration in g, D_x/g = F/W (Gillespie eq. 3-3, F_xt/M with M = W/g)."""
    return np.asarray(retarding_force) / weight


def brake_energy(brake_force, distance):
    """Energy the brakes absorb in a stop (J): a constant brake force times the distance,
    F_xb·SD. Without drag and rolling resistance it equals the kinetic energy M·V_0²/2
    (Gillespie ch. 3 "Energy/Power"); the drag and rolling resistance take the rest."""
    return np.asarray(brake_force) * np.asarray(distance)


def mean_power(energy, time):
    """Mean power (W) over a stop: energy/time (Gillespie ch. 3 "Energy/Power": M·V_0²/(2·t_s)
    without other forces); 0 for a stop of no duration."""
    e, t = np.asarray(energy, dtype=float), np.asarray(time, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(t > 0, e / np.where(t > 0, t, 1.0), 0.0)
