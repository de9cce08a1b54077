"""``vdyn understeer``: linear steady-state cornering and the understeer budget."""

from __future__ import annotations

import numpy as np

from vdyn.calculators.cornering import (
    STIFFNESS,
    require_positive_stiffness,
    roll_notes,
    static_tire_stiffness,
    tir_notes,
)
from vdyn.calculators.needs import AXLE_LOADS, known, require
from vdyn.physics import understeer as phys
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_size
from vdyn.vehicle import Vehicle

NEEDS = (*AXLE_LOADS, STIFFNESS)

NEUTRAL_TOLERANCE = 1e-9 * display_size("gradient")  # |K| < 1e-9 deg/g is neutral

COLUMNS = [
    Column("speed", "speed"),
    Column("steer_angle", "angle"),
    Column("ackermann_angle", "angle"),
    Column("lateral_acceleration", "acceleration"),
    Column("lateral_acceleration_gain", "accel_gain"),
    Column("yaw_velocity_gain", "rate_gain"),
    Column("sideslip_angle", "angle"),
    Column("handwheel_angle", "angle"),
    Column("steering_sensitivity", "steering_sensitivity"),
]


def budget(vehicle: Vehicle, ay_ref: float, notes: list[str]):
    """Every understeer contribution per axle (rad/(m/s²)), the roll gradient, and the per-tyre
    static cornering stiffnesses (front, rear) for one vehicle; why a term is 0 goes to ``notes``.

    Returns (terms, front, rear, roll, cf, cr): ``front``/``rear`` are each axle's own parts
    of the budget (its effective cornering compliance, summed), ``terms`` their differences.
    """
    fa, ra = vehicle.front, vehicle.rear
    ft, rt = fa.tires, ra.tires
    cf, cr = static_tire_stiffness(vehicle)
    wf, wr = known(fa.static_load), known(ra.static_load)
    roll = vehicle.roll_gradient
    notes += roll_notes(vehicle)
    uses_roll = any(v != 0 for v in (fa.roll_steer, ra.roll_steer, fa.camber_per_roll, ra.camber_per_roll))
    if roll is None and uses_roll:
        notes.append(
            "roll steer / camber terms are 0: the roll gradient needs mass.cg_height and both roll stiffnesses"
        )
    phi = roll or 0.0

    llt_front = llt_rear = 0.0
    load_dependent = any(t.table is not None or t.model_name in ("table", "tir") for t in (ft, rt))
    if load_dependent:
        if vehicle.transfer_model is None:
            notes.append(
                "load-transfer term is 0: it needs mass.cg_height, both tracks and roll stiffnesses "
                "or suspension.lateral_transfer_front_share"
            )
        else:
            dff, dfr = (float(x) for x in vehicle.lateral_transfer(ay_ref))
            if dff >= wf / 2 or dfr >= wr / 2:
                notes.append("an inner wheel lifts at the --ay of the load-transfer term")
            llt_front = float(
                phys.gradient_load_transfer(wf, cf, ft.stiffness(wf / 2 + dff), ft.stiffness(wf / 2 - dff))
            )
            llt_rear = float(
                phys.gradient_load_transfer(wr, cr, rt.stiffness(wr / 2 + dfr), rt.stiffness(wr / 2 - dfr))
            )

    k_at = 0.0
    if ft.pneumatic_trail:
        if vehicle.steering_stiffness is None:
            notes.append("aligning-torque term is 0: it needs steering.stiffness")
        else:
            k_at = phys.gradient_aligning_torque(wf, ft.pneumatic_trail, vehicle.steering_stiffness)

    # each axle's part: the two-axle formulas with the other axle's data zeroed
    front = {
        "tires": phys.gradient_tires(wf, 0.0, 2 * cf, 1.0),
        "camber": phys.gradient_camber(ft.camber_stiffness / cf, 0.0, fa.camber_per_roll, 0.0, phi),
        "roll_steer": phys.gradient_roll_steer(fa.roll_steer, 0.0, phi),
        "load_transfer": llt_front,
        "compliance_steer": phys.gradient_compliance_steer(fa.compliance_steer, 0.0, wf, 0.0),
        "aligning_torque": k_at,
    }
    rear = {
        "tires": -phys.gradient_tires(0.0, wr, 1.0, 2 * cr),
        "camber": -phys.gradient_camber(0.0, rt.camber_stiffness / cr, 0.0, ra.camber_per_roll, phi),
        "roll_steer": -phys.gradient_roll_steer(0.0, ra.roll_steer, phi),
        "load_transfer": llt_rear,
        "compliance_steer": -phys.gradient_compliance_steer(0.0, ra.compliance_steer, 0.0, wr),
        "aligning_torque": 0.0,
    }
    front = {k: float(v) for k, v in front.items()}
    rear = {k: float(v) for k, v in rear.items()}
    terms = {k: front[k] - rear[k] for k in front}
    return terms, front, rear, roll, cf, cr


def understeer(vehicle: Vehicle, *, radius: float, speeds: list[float], ay: float) -> Result:
    """Gillespie ch. 6 steady-state cornering: the understeer gradient and its budget."""
    require(vehicle, "understeer", NEEDS)
    require_positive_stiffness(vehicle)
    notes: list[str] = []
    v = np.asarray(speeds, dtype=float)
    terms, front, rear, roll, cf, cr = budget(vehicle, ay, notes)
    d_front, d_rear = phys.axle_compliance(front), phys.axle_compliance(rear)
    k = d_front - d_rear
    L, a, b = known(vehicle.wheelbase), known(vehicle.a), known(vehicle.b)
    wf, wr = known(vehicle.front.static_load), known(vehicle.rear.static_load)

    if abs(k) < NEUTRAL_TOLERANCE:
        steer_class, k_class = "neutral", 0.0
    else:
        steer_class, k_class = ("understeer" if k > 0 else "oversteer"), k
    v_char = phys.characteristic_speed(L, k_class)
    v_crit = phys.critical_speed(L, k_class)
    # static margin and sideslip from the same effective axle compliances as K
    e, margin = phys.static_margin(a, b, wf, wr, d_front, d_rear)
    if e is None:
        notes.append("static margin is empty: an axle's effective cornering compliance is not positive")

    ay_rows = v**2 / radius
    a_gain = phys.lateral_acceleration_gain(v, L, k)
    r_gain = phys.yaw_velocity_gain(v, L, k)
    ratio = vehicle.steering_ratio

    def handwheel(i):
        """Handwheel angle and steering sensitivity (a_y per handwheel angle), with a ratio."""
        if ratio is None:
            return [None, None]
        steer = float(phys.steer_angle(L, radius, k, ay_rows[i]))
        gain = finite_or_none(a_gain[i])
        return [ratio * steer, None if gain is None else gain / ratio]

    if np.any(~np.isfinite(a_gain)):
        notes.append("gains are empty at and above the critical speed (no stable steady state)")
    rows = [
        [
            float(v[i]),
            float(phys.steer_angle(L, radius, k, ay_rows[i])),
            L / radius,
            float(ay_rows[i]),
            finite_or_none(a_gain[i]),
            finite_or_none(r_gain[i]),
            float(phys.sideslip_angle(v[i], radius, b, d_rear)),
            *handwheel(i),
        ]
        for i in range(v.size)
    ]
    if vehicle.front.track is not None:
        inner, outer = phys.ackermann_wheel_angles(L, radius, vehicle.front.track)
    else:
        inner = outer = None
        notes.append("Ackermann wheel angles need geometry.front_track")

    summary = [
        (Column("understeer_gradient", "gradient"), k),
        (Column("steer_class", "text"), steer_class),
        (Column("characteristic_speed", "speed"), v_char),
        (Column("critical_speed", "speed"), v_crit),
        (Column("static_margin"), margin),
        (Column("neutral_steer_point_behind_cg", "length"), e),
        (Column("front_cornering_stiffness", "cornering_stiffness"), cf),
        (Column("rear_cornering_stiffness", "cornering_stiffness"), cr),
        *[(Column(f"gradient_{name}", "gradient"), value) for name, value in terms.items()],
        (Column("roll_gradient", "gradient"), roll),
        (Column("radius", "length"), radius),
        (Column("ackermann_inner_angle", "angle"), inner),
        (Column("ackermann_outer_angle", "angle"), outer),
        (Column("handwheel_understeer_gradient", "gradient"), None if ratio is None else ratio * k),
    ]
    if ratio is None:
        notes.append("handwheel angle and steering sensitivity need steering.ratio")
    notes.extend(tir_notes(front=vehicle.front.tires.tir_tire, rear=vehicle.rear.tires.tir_tire))
    return Result("understeer", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes, side_by_side=True)
