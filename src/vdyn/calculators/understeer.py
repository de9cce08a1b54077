"""``vdyn understeer``: linear steady-state cornering and the understeer budget."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.cornering import (
    STIFFNESS,
    axle_tire,
    friction_notes,
    grip_limit,
    require_positive_stiffness,
    road_mu_needed,
    tir_notes,
    tyre_values_are_scalars,
)
from vdyn.calculators.needs import AXLE_LOADS, known, require, two_axle_form
from vdyn.calculators.shared import ACCELERATION, DRIVE, MU, RADIUS, SPEEDS
from vdyn.physics import understeer as phys
from vdyn.physics.aero import air_drag_factor, drive_front_share
from vdyn.plots import axis_label, column, mark_speed, panels, summary_value
from vdyn.result import Column, Result
from vdyn.units import display_size, display_unit, in_display
from vdyn.vehicle import Vehicle

#: the two-axle keys only where the vehicle is not of [[axles]] (those it reads from its axles)
NEEDS = tuple(replace(need, when=two_axle_form) for need in (*AXLE_LOADS, STIFFNESS))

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
    Column("understeer_gradient", "gradient"),
    Column("beyond_grip", "flag"),
]
#: Speeds (m/s) on which the characteristic and critical speeds are bracketed where the
#: gradient grows with speed (the tractive-force term): 0.05 … 1000 km/h, then refined.
SPEED_GRID = np.geomspace(0.05, 1000.0, 400) * display_size("speed")


def stiffness_depends_on_load(vehicle: Vehicle) -> bool:
    """Some axle's cornering stiffness depends on its load (a stiffness table, measured curves,
    a .tir file): lateral load transfer then adds an understeer term."""
    return any(
        t.tir_tire is not None or t.table is not None or t.model_name in ("table", "tir")
        for t in (vehicle.front.tires, vehicle.rear.tires)
    )


def budget(vehicle: Vehicle, ay_ref: float, notes: list[str]):
    """:func:`axle_budget` of one vehicle as floats (``transient``'s axle compliances): returns
    (terms, front, rear, roll, cf, cr), why a term is 0 appended to ``notes``."""
    tires = (vehicle.front.tires, vehicle.rear.tires)
    load_dependent = any(
        t.tir_tire is not None or t.table is not None or t.model_name in ("table", "tir") for t in tires
    )
    parts = axle_budget(vehicle, ay_ref, 1, load_dependent)
    assert parts is not None  # the caller checked the stiffness (require_positive_stiffness)
    front, rear, roll, cf, cr, masks = parts
    notes += [text for mask, text in masks if np.any(mask)]

    def one(x) -> float:
        return float(np.ravel(x)[0])

    front, rear = {k: one(v) for k, v in front.items()}, {k: one(v) for k, v in rear.items()}
    terms = {k: front[k] - rear[k] for k in front}
    return terms, front, rear, None if roll is None or np.isnan(one(roll)) else one(roll), one(cf), one(cr)


def understeer(
    vehicle: Vehicle,
    *,
    radius: float,
    speeds: list[float],
    ay: float,
    mu: float | None = None,
    drive: bool = True,
) -> Result:
    """Gillespie ch. 6 steady-state cornering: the understeer gradient and its budget.

    The one-off run is the sweep's array form (:func:`understeer_batch`) at one point."""
    if vehicle.multi_axle:  # [[axles]] beyond the plain two-axle car: the n-axle moment balance
        from vdyn.calculators import multi_axle

        return multi_axle.understeer(vehicle, radius=radius, speeds=speeds, ay=ay, mu=mu, drive=drive, columns=COLUMNS)
    batch = understeer_batch(vehicle, 1, radius=radius, speeds=speeds, ay=ay, mu=mu, drive=drive)
    assert batch is not None  # one point is always covered
    return batch.result(0)


def drive_is_modelled(vehicle: Vehicle, drive: bool) -> bool:
    """The steady drive force enters: asked for, a driven axle, and something to overcome."""
    aero = vehicle.aero
    resists = (
        bool(aero.rolling_resistance_coefficient)
        or air_drag_factor(aero.air_density, aero.drag_coefficient, aero.frontal_area) > 0
    )
    return drive and vehicle.driveline.driven is not None and resists


def tractive_compliances(vehicle: Vehicle, speeds, *, mu: float | None, drive: bool, notes: list[str]):
    """(ΔD_f, ΔD_r): what the steady drive force at each of ``speeds`` (m/s) adds to each
    axle's effective cornering compliance (rad per m/s², arrays like ``speeds``;
    :func:`vdyn.physics.understeer.tractive_force_compliance`), zero with a note where the
    spec has no driven axle, nothing to overcome, or no friction for the driven tyres.

    The drive force is ``handling-diagram``'s steady drive (LR 314 eq. 42 at zero deceleration,
    :func:`vdyn.physics.handling.steady_drive_force`) in the linear limit at each speed
    (a_y → 0: no steer, no body slip): the rolling resistance f_r·W and the aerodynamic drag
    ½ρC_DA·V², shared between the axles as ``handling-diagram`` shares it, half to each
    driven wheel. Its effect on the driven tyres' slope at α = 0 is
    :func:`vdyn.physics.tires.stiffness.cornering_stiffness_at` with that force held.
    """
    v = np.asarray(speeds, dtype=float)
    zero = np.zeros(v.shape)
    if not drive:
        return zero, zero
    driven = vehicle.driveline.driven
    if driven is None:
        notes.append("tractive-force term is 0: no driveline.driven (no axle carries a drive force)")
        return zero, zero
    if not drive_is_modelled(vehicle, drive):
        notes.append(
            "tractive-force term is 0: no aero.rolling_resistance_coefficient and no aerodynamic drag "
            "(aero.drag_coefficient, aero.frontal_area), so no steady drive force"
        )
        return zero, zero
    road_mu = mu if mu is not None else vehicle.road_mu
    if road_mu is None and road_mu_needed(vehicle, {}):
        notes.append("tractive-force term is 0: the driven tyres' friction needs road.mu (or --mu)")
        return zero, zero
    from vdyn.physics.handling import steady_drive_force
    from vdyn.physics.tires.stiffness import cornering_stiffness_at

    aero, w = vehicle.aero, known(vehicle.weight)
    wf, wr = known(vehicle.front.static_load), known(vehicle.rear.static_load)
    fr = aero.rolling_resistance_coefficient or 0.0
    force = steady_drive_force(
        w,
        wf,
        0.0,
        0.0,
        0.0,
        fr * wf,
        fr * wr,
        air_drag_factor(aero.air_density, aero.drag_coefficient, aero.frontal_area) * v**2,
        drive_front_share(driven, wf, w),
    )
    share = drive_front_share(driven, wf, w)
    phi = vehicle.roll_gradient if vehicle.roll_gradient is not None and np.isfinite(vehicle.roll_gradient) else 0.0
    out = []
    for axle, part in (("front", share), ("rear", 1.0 - share)):
        a = vehicle.axle(axle)
        if part == 0:
            out.append(zero)
            continue
        load = known(a.static_load)
        tire = axle_tire(vehicle, axle, road_mu)
        k = float(a.tires.stiffness(load / 2))
        driven_k = cornering_stiffness_at(tire, np.full(v.shape, load / 2), part * force / 2)
        lost = ~(driven_k > 0)
        if lost.any():
            notes.append(
                f"the {axle} tyres cannot carry the steady drive force above "
                f"{in_display(float(v[np.argmax(lost)]), 'speed'):.4g} km/h: the tractive-force term is empty there"
            )
        with np.errstate(divide="ignore", invalid="ignore"):
            delta = phys.tractive_force_compliance(
                load, k, np.where(lost, np.nan, driven_k), a.tires.camber_stiffness * a.camber_per_roll * phi
            )
        out.append(delta)
    return out[0], out[1]


def axle_budget(vehicle: Vehicle, ay_ref: float, points: int, load_dependent: bool):
    """Every understeer contribution of each axle (rad/(m/s²)) over the points of a sweep
    (shape (points, 1) where a swept value enters), the roll gradient, the per-tyre static
    cornering stiffnesses (front, rear) and the notes as (mask over points, text); None where
    a tyre's stiffness is not positive at some point. ``load_dependent``: the tyres' stiffness
    depends on load, so the lateral load transfer at ``ay_ref`` (m/s²) adds a term (one point).

    Each axle's part is the two-axle formula with the other axle's data zeroed (Gillespie
    eq. 6-15 … 6-50's terms: tyres, camber, roll steer, load transfer, compliance steer,
    aligning torque).
    """
    from vdyn.physics import loads

    fa, ra = vehicle.front, vehicle.rear
    ft, rt = fa.tires, ra.tires
    ay = ay_ref

    def grid(x) -> np.ndarray:
        return np.broadcast_to(np.asarray(x, dtype=float), (points, 1))

    wf, wr = known(fa.static_load), known(ra.static_load)
    cf = np.asarray(ft.stiffness(np.asarray(wf, dtype=float) / 2), dtype=float)
    cr = np.asarray(rt.stiffness(np.asarray(wr, dtype=float) / 2), dtype=float)
    if not (np.all(cf > 0) and np.all(cr > 0)):
        return None  # the per-point path names the first point whose stiffness is not positive
    notes: list[tuple[object, str]] = []
    roll: Any
    phi: Any
    absent = any(v is None for v in (vehicle.cg_height, fa.roll_stiffness, ra.roll_stiffness))
    if absent:
        roll, phi, no_roll = None, 0.0, np.ones(points, dtype=bool)
    else:
        with np.errstate(all="ignore"):
            g = grid(loads.roll_gradient(vehicle.weight, vehicle.h1, fa.roll_stiffness, ra.roll_stiffness))
        no_roll = ~np.isfinite(g).ravel()
        notes.append((no_roll, "roll stiffness is less than W·h1: the body has no steady roll angle"))
        roll, phi = np.where(np.isfinite(g), g, np.nan), np.where(np.isfinite(g), g, 0.0)
    uses_roll = any(v != 0 for v in (fa.roll_steer, ra.roll_steer, fa.camber_per_roll, ra.camber_per_roll))
    if uses_roll:
        notes.append(
            (
                no_roll,
                "roll steer / camber terms are 0: the roll gradient needs mass.cg_height and both roll stiffnesses",
            )
        )
    llt_front: object = 0.0
    llt_rear: object = 0.0
    if load_dependent:  # one point: the load-transfer term of the tyres' stiffness against load
        if vehicle.transfer_model is None:
            notes.append(
                (
                    True,
                    "load-transfer term is 0: it needs mass.cg_height, both tracks and roll stiffnesses "
                    "or suspension.lateral_transfer_front_share",
                )
            )
        else:
            dff, dfr = (float(x) for x in vehicle.lateral_transfer(ay))
            if dff >= wf / 2 or dfr >= wr / 2:
                notes.append((True, "an inner wheel lifts at the --ay of the load-transfer term"))
            llt_front = phys.gradient_load_transfer(wf, cf, ft.stiffness(wf / 2 + dff), ft.stiffness(wf / 2 - dff))
            llt_rear = phys.gradient_load_transfer(wr, cr, rt.stiffness(wr / 2 + dfr), rt.stiffness(wr / 2 - dfr))
    k_at: object = 0.0
    if ft.pneumatic_trail:
        if vehicle.steering_stiffness is None:
            notes.append((True, "aligning-torque term is 0: it needs steering.stiffness"))
        else:
            k_at = phys.gradient_aligning_torque(wf, ft.pneumatic_trail, vehicle.steering_stiffness)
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
    return front, rear, roll, cf, cr, notes


def understeer_batch(
    vehicle: Vehicle,
    points: int,
    *,
    radius: float,
    speeds: list[float],
    ay: float,
    mu: float | None = None,
    drive: bool = True,
):
    """:func:`understeer` of every point of a sweep at once (a :class:`~vdyn.result.SweepResult`): the vehicle's
    swept values are arrays of shape (points, 1); the same budget, rows and notes.

    Over several points it covers tyres whose cornering stiffness does not depend on load (no
    load-transfer term), no .tir file (whose range notes are the file's, not a point's), no
    steady drive force (whose term is solved per speed) and the same grip limit at every
    point (``beyond_grip``); otherwise None, and the sweep runs point by point. One point (the
    one-off run) is always covered.

    With the steady drive force (:func:`tractive_compliances`) the gradient depends on speed:
    the summary's budget is the limit at zero speed (rolling resistance only, what
    ``handling-diagram`` reports as its linear gradient on a radius), each row's
    ``understeer_gradient`` is the gradient at its speed (what ``handling-diagram --speed``
    reports), and the rows' steer angles, gains and sideslip use it; the characteristic and
    critical speeds are where K(V)·V² = L and L + K(V)·V² = 0.
    """
    from vdyn.result import SweepResult

    if vehicle.multi_axle:
        return None  # point by point: understeer()'s n-axle form
    require(vehicle, "understeer", NEEDS)
    fa, ra = vehicle.front, vehicle.rear
    ft, rt = fa.tires, ra.tires
    load_dependent = stiffness_depends_on_load(vehicle)
    drives = drive_is_modelled(vehicle, drive)
    if (load_dependent or drives or not tyre_values_are_scalars(vehicle)) and points > 1:
        return None
    if points == 1:
        require_positive_stiffness(vehicle)

    def grid(x) -> np.ndarray:
        return np.broadcast_to(np.asarray(x, dtype=float), (points, 1))

    parts = axle_budget(vehicle, ay, points, load_dependent)
    if parts is None:
        return None
    front, rear, roll, cf, cr, notes = parts
    if points > 1 and not _fixed_grip(vehicle):
        return None
    grip = grip_limit(vehicle, mu if mu is not None else vehicle.road_mu)
    wf, wr = known(fa.static_load), known(ra.static_load)
    terms = {k: front[k] - rear[k] for k in front}
    # phys.axle_compliance, per point: arrays, whatever mix of floats and arrays the terms are
    d_front = np.asarray(sum(front.values()), dtype=float)
    d_rear = np.asarray(sum(rear.values()), dtype=float)
    v = np.asarray(speeds, dtype=float)
    n = v.size
    drive_notes: list[str] = []
    dd_front, dd_rear = tractive_compliances(vehicle, np.append(0.0, v), mu=mu, drive=drive, notes=drive_notes)
    notes += [(True, text) for text in drive_notes]
    tractive = float(dd_front[0] - dd_rear[0])
    k_classic = d_front - d_rear
    d_front, d_rear = d_front + dd_front[0], d_rear + dd_rear[0]
    k = d_front - d_rear
    k_rows = k_classic + (dd_front[1:] - dd_rear[1:])  # the gradient at each row's speed
    d_rear_rows = d_rear - dd_rear[0] + dd_rear[1:]
    L = known(vehicle.wheelbase)
    a, b = known(vehicle.a), known(vehicle.b)
    neutral = np.abs(k) < NEUTRAL_TOLERANCE
    steer_class = grid(np.where(neutral, 0.0, np.where(k > 0, 1.0, -1.0))).ravel().tolist()
    steer_class = [("oversteer", "neutral", "understeer")[int(c) + 1] for c in steer_class]
    k_class = np.where(neutral, 0.0, k)
    with np.errstate(all="ignore"):
        if drives and np.any(dd_front != 0) | np.any(dd_rear != 0):
            v_char, v_crit = speeds_of_gradient(vehicle, float(k_classic.ravel()[0]), L, mu, drive)
            notes.append(
                (
                    True,
                    "includes the steady drive force on the driven tyres (tractive_force_deg_per_g: at 0 km/h, "
                    "rolling resistance only; the rows' understeer_gradient_deg_per_g at each speed, with the "
                    "aerodynamic drag); --no-drive gives the classic budget",
                )
            )
        else:
            v_char = np.where(k_class > 0, np.sqrt(L / k_class), np.nan)
            v_crit = np.where(k_class < 0, np.sqrt(-L / k_class), np.nan)
        positive = (d_front > 0) & (d_rear > 0)
        c_front = wf / (phys.G0 * d_front)
        c_rear = wr / (phys.G0 * d_rear)
        e = np.where(positive, phys.neutral_steer_point_behind_cg(a, b, c_front, c_rear), np.nan)
        margin = np.where(positive, e / (a + b), np.nan)
    notes.append(
        (~positive.ravel(), "static margin is empty: an axle's effective cornering compliance is not positive")
    )

    ay_rows = v**2 / radius
    # rows keep their natural shape: (speeds,) where no swept value enters, else (points, speeds)
    a_gain = phys.lateral_acceleration_gain(v, L, k_rows) * np.ones(n)
    r_gain = phys.yaw_velocity_gain(v, L, k_rows) * np.ones(n)
    steer = phys.steer_angle(L, radius, k_rows, ay_rows) * np.ones(n)
    ratio = vehicle.steering_ratio
    notes.append(
        (~np.isfinite(a_gain).all(axis=-1), "gains are empty at and above the critical speed (no stable steady state)")
    )
    rows = [
        v,
        steer,
        np.asarray(L / radius, dtype=float) * np.ones(n),
        ay_rows,
        np.where(np.isfinite(a_gain), a_gain, np.nan),
        np.where(np.isfinite(r_gain), r_gain, np.nan),
        phys.sideslip_angle(v, radius, b, d_rear_rows) * np.ones(n),
    ]
    if ratio is None:
        rows += [np.full(n, np.nan)] * 2
    else:
        rows += [ratio * steer, np.where(np.isfinite(a_gain), a_gain, np.nan) / ratio]
    rows.append(k_rows * np.ones(n))
    if grip is None:
        rows.append([None] * n)
        notes.append((True, "beyond_grip is empty: the tyres' friction needs road.mu (or --mu)"))
    else:
        beyond = [bool(x) for x in (ay_rows > grip * (1 + 1e-12)).tolist()]
        rows.append(beyond)
        if any(beyond):
            notes.append(
                (
                    True,
                    f"rows above {grip / phys.G0:.4g} g (the lower axle's peak side-force coefficient) are beyond the "
                    "tyres' grip (beyond_grip = true): the linear model's steer angles and gains there describe no "
                    "steady state the car can hold",
                )
            )
    if fa.track is not None:
        inner, outer = phys.ackermann_wheel_angles(L, radius, fa.track)
    else:
        inner = outer = np.nan
        notes.append((True, "Ackermann wheel angles need geometry.front_track"))

    def summary_value(x) -> np.ndarray:
        return grid(np.nan if x is None else x).ravel()

    summary = [
        (Column("understeer_gradient", "gradient"), summary_value(k)),
        (Column("steer_class", "text"), steer_class),
        (Column("characteristic_speed", "speed"), summary_value(v_char)),
        (Column("critical_speed", "speed"), summary_value(v_crit)),
        (Column("static_margin"), summary_value(margin)),
        (Column("neutral_steer_point_behind_cg", "length"), summary_value(e)),
        (Column("front_cornering_stiffness", "cornering_stiffness"), summary_value(cf)),
        (Column("rear_cornering_stiffness", "cornering_stiffness"), summary_value(cr)),
        *[(Column(f"gradient_{name}", "gradient"), summary_value(value)) for name, value in terms.items()],
        (Column("tractive_force", "gradient"), summary_value(tractive)),
        (Column("roll_gradient", "gradient"), summary_value(roll)),
        (Column("radius", "length"), summary_value(radius)),
        (Column("ackermann_inner_angle", "angle"), summary_value(inner)),
        (Column("ackermann_outer_angle", "angle"), summary_value(outer)),
        (Column("handwheel_understeer_gradient", "gradient"), summary_value(None if ratio is None else ratio * k)),
        (Column("equivalent_wheelbase", "length"), summary_value(L)),  # l_e = L for two axles
        (Column("tandem_scrub_moment", "torque"), summary_value(None)),
        (Column("tandem_scrub_limit_radius", "length"), summary_value(None)),
    ]
    if ratio is None:
        notes.append((True, "handwheel angle and steering sensitivity need steering.ratio"))
    notes += [(True, note) for note in friction_notes(vehicle, mu)]
    notes += [(True, note) for note in tir_notes(front=ft.tir_tire, rear=rt.tir_tire)]
    return SweepResult("understeer", vehicle.name, vehicle.source, points, summary, COLUMNS, rows, n, notes)


def _fixed_grip(vehicle: Vehicle) -> bool:
    """No swept value moves the grip limit: the road friction, the loads and every tyre value
    are plain numbers."""
    values: list[Any] = [vehicle.road_mu, vehicle.front.static_load, vehicle.rear.static_load]
    values += [x for t in (vehicle.front.tires, vehicle.rear.tires) for x in t.params.values()]
    return all(isinstance(x, str | list | tuple) or x is None or np.ndim(x) == 0 for x in values)


def speeds_of_gradient(vehicle: Vehicle, k_classic: float, wheelbase: float, mu: float | None, drive: bool):
    """(characteristic, critical) speed (m/s, NaN where there is none below 1000 km/h or the
    driven tyres give out first) of a gradient that grows with speed: the lowest V with
    K(V)·V² = L (K > 0), and with L + K(V)·V² = 0."""

    def gradient(speeds) -> np.ndarray:
        dd_front, dd_rear = tractive_compliances(vehicle, speeds, mu=mu, drive=drive, notes=[])
        return k_classic + dd_front - dd_rear

    k = gradient(SPEED_GRID)
    out = []
    for sign in (1.0, -1.0):  # K·V² − L = 0 and L + K·V² = 0
        f = sign * k * SPEED_GRID**2 - wheelbase
        with np.errstate(invalid="ignore"):
            hit = np.nonzero(f >= 0)[0]
        if hit.size == 0 or hit[0] == 0 or not np.all(np.isfinite(f[: hit[0] + 1])):
            out.append(np.nan)
            continue
        lo, hi = float(SPEED_GRID[hit[0] - 1]), float(SPEED_GRID[hit[0]])
        f_lo, f_hi = float(f[hit[0] - 1]), float(f[hit[0]])
        for _ in range(3):  # secant steps inside the bracket
            x = lo - f_lo * (hi - lo) / (f_hi - f_lo)
            fx = float(sign * gradient(np.array([x]))[0] * x * x - wheelbase)
            if fx >= 0:
                hi, f_hi = x, fx
            else:
                lo, f_lo = x, fx
        out.append(lo - f_lo * (hi - lo) / (f_hi - f_lo))
    return out[0], out[1]


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): Steer angle and yaw-velocity
    gain vs speed (Gillespie figs 6.5 / 6.6 style)."""
    fig, (top, bottom) = panels(plt, ax, (2, 1), figsize=(7, 7), sharex=True)
    for r in results:
        v = column(r, "speed", units)
        line = top.plot(v, column(r, "steer_angle", units), label=r.vehicle)[0]
        top.plot(v, column(r, "ackermann_angle", units), color=line.get_color(), linestyle=":", linewidth=1)
        gain = [g if g is not None else float("nan") for g in column(r, "yaw_velocity_gain", units)]
        bottom.plot(v, gain, color=line.get_color(), label=r.vehicle)
        for name, text in (("characteristic_speed", "char."), ("critical_speed", "crit.")):
            mark_speed([top, bottom], summary_value(r, name, units), text, line.get_color(), "--", v)
    top.set_ylabel(axis_label(results[0], "steer_angle", units))
    radius = in_display(results[0].summary["radius"], "distance", units)  # ft, not in, in US units
    top.set_title(f"Steady-state cornering, R = {radius:.4g} {display_unit('distance', units)} (dotted: Ackermann)")
    bottom.set_ylabel(axis_label(results[0], "yaw_velocity_gain", units))
    bottom.set_xlabel(axis_label(results[0], "speed", units))
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return fig


CALCULATOR = Calculator(
    "understeer",
    understeer,
    options={
        "radius": replace(RADIUS, default="100 m"),
        "speeds": replace(
            SPEEDS,
            default="0:200:10 km/h",
            default_us="0:120:5 mph",
            help="Speeds >= 0: list or START:STOP:STEP, unit optional (bare numbers km/h).",
        ),
        "ay": Option(
            "quantity",
            "acceleration",
            bounds=ACCELERATION,
            metavar="AY",
            default="0.4 g",
            help="Lateral acceleration for the load-transfer term, 0 to 3 g (bare numbers g).",
            broadcast=True,
        ),
        "mu": replace(
            MU,
            help="Road peak friction of the beyond_grip flag and the driven tyres, 0.01 to 3; overrides road.mu.",
        ),
        "drive": DRIVE,
    },
    needs=NEEDS,
    help="Linear steady-state cornering: understeer gradient and its budget, speeds, gains (Gillespie ch. 6).",
    example="vdyn understeer vehicles/bma4723-course-car.toml vehicles/saab-9-3.toml --radius 220 --speeds 0:150:10",
    figure=figure,
    batch=understeer_batch,
)
