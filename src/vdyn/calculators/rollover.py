"""``vdyn rollover``: quasi-static rollover thresholds, side loads and speeds on a curve with
a cross slope (Gillespie ch. 9, :mod:`vdyn.physics.rollover`).

The roll gradient of the suspended-vehicle threshold is the one ``understeer`` reports:
:func:`vdyn.physics.loads.roll_gradient` with the CG height above the roll axis interpolated
between the roll centres at the CG (:func:`vdyn.physics.loads.roll_axis_height_at_cg`).
"""

from __future__ import annotations

import math

import numpy as np

from vdyn.calculators.needs import Need, known, require
from vdyn.physics import loads
from vdyn.physics import rollover as phys
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_size
from vdyn.vehicle import Vehicle

KPH, MPH = display_size("speed"), display_size("speed", "us")  # m/s
DEFAULT_SPEED = 100 * KPH  # the registry's defaults, for direct calls
DEFAULT_RADIUS = 100.0  # m
DEFAULT_SPEEDS = [v * KPH for v in range(0, 201, 10)]

COLUMNS = [
    Column("speed", "speed"),
    Column("centrifugal_acceleration", "acceleration"),
    Column("lateral_acceleration", "acceleration"),
    Column("vertical_acceleration", "acceleration"),
    Column("inner_side_load", "force"),
    Column("outer_side_load", "force"),
    Column("load_transfer_ratio"),
]


def _roll(vehicle, weight: float, cg_height: float, notes: list[str]):
    """(roll gradient rad/g, roll-axis height under the CG m) by the model of ``understeer``,
    or (None, None) with a note."""
    kf, kr = vehicle.front.roll_stiffness, vehicle.rear.roll_stiffness
    if kf is None or kr is None:
        notes.append("rollover_threshold_suspended_g needs suspension.front_roll_stiffness and rear_roll_stiffness")
        return None, None
    # a/L = W_r/W: the roll axis under the CG needs no wheelbase
    h_r = float(
        loads.roll_axis_height_at_cg(
            vehicle.front.roll_center_height, vehicle.rear.roll_center_height, vehicle.rear.static_load / weight, 1.0
        )
    )
    gradient = float(loads.roll_gradient_per_g(weight, cg_height - h_r, kf, kr))
    if not math.isfinite(gradient):
        notes.append("roll stiffness is less than W·h1: the body has no steady roll angle")
        return None, None
    return gradient, h_r


def _side_loads(mass, a_y, a_z, track, h):
    """Inner and outer side loads (N), None where the inner side has lifted (rolled over)."""
    inner, outer = phys.side_loads(mass, a_y, a_z, track, h)
    lifted = inner < 0
    return np.where(lifted, np.nan, inner), np.where(lifted, np.nan, outer), lifted


NEEDS = tuple(
    Need(key)
    for key in (
        "mass.front_axle_load",
        "mass.rear_axle_load",
        "mass.cg_height",
        "geometry.front_track",
        "geometry.rear_track",
    )
)


def rollover(
    vehicle: Vehicle,
    *,
    speed: float | None = None,
    radius: float | None = None,
    cross_slope: float | None = None,
    target_ay: float | None = None,
    speeds: list[float] | None = None,
) -> Result:
    require(vehicle, "rollover", NEEDS)
    wf, wr, h = known(vehicle.front.static_load), known(vehicle.rear.static_load), known(vehicle.cg_height)
    tf, tr = vehicle.front.track, vehicle.rear.track
    notes: list[str] = []
    speed = DEFAULT_SPEED if speed is None else speed
    radius = DEFAULT_RADIUS if radius is None else radius
    phi = cross_slope if cross_slope is not None else (vehicle.road_cross_slope or 0.0)
    target = target_ay or 0.0
    weight = wf + wr
    mass = vehicle.mass
    track = float(phys.effective_track(wf, wr, tf, tr))

    rigid = float(phys.rollover_threshold_g(track, h))
    gradient, h_r = _roll(vehicle, weight, h, notes)
    suspended = None if gradient is None else float(phys.suspended_rollover_threshold_g(track, h, h_r, gradient))

    a_c = speed**2 / radius
    a_y, a_z = (float(x) for x in phys.vehicle_accelerations(a_c, phi))
    inner, outer, lifted = _side_loads(mass, a_y, a_z, track, h)
    if lifted:
        notes.append("the inner side has lifted at --speed: the car rolls over (side loads empty)")

    rc = float(phys.rollover_centripetal_g(rigid, phi))
    if math.isnan(rc):
        v_roll = None
        notes.append("no speed rolls the car over on this bank (1 − (t/2h)·tan φ ≤ 0)")
    elif rc <= 0:
        v_roll = None
        notes.append("the slope falls outward more steeply than atan(t/2h): the car tips over at rest")
    else:
        v_roll = float(phys.rollover_speed(rc, radius))
    v_neutral = finite_or_none(phys.neutral_speed(radius, phi))
    if v_neutral is None:
        notes.append("neutral speed is empty: a slope that falls outward balances no speed")
    slope_for = finite_or_none(phys.cross_slope_for(a_c, target))
    if slope_for is None:
        notes.append("no cross slope within ±90° gives --target-ay at --speed on --radius")

    v = np.asarray(speeds if speeds is not None else DEFAULT_SPEEDS, dtype=float)
    rows_y, rows_z = phys.vehicle_accelerations(v**2 / radius, phi)
    rows_in, rows_out, rows_lifted = _side_loads(mass, rows_y, rows_z, track, h)
    if np.any(rows_lifted):
        first = float(np.min(v[rows_lifted]))  # a_y/a_z rises with speed: lifted from here on
        notes.append(
            f"rows from {first / KPH:g} km/h ({first / MPH:.4g} mph): the inner side has lifted "
            "(rolled over), side loads empty"
        )
    rows = [
        [
            float(v[i]),
            float(v[i] ** 2 / radius),
            float(rows_y[i]),
            float(rows_z[i]),
            finite_or_none(rows_in[i]),
            finite_or_none(rows_out[i]),
            finite_or_none((rows_out[i] - rows_in[i]) / (rows_out[i] + rows_in[i])),
        ]
        for i in range(v.size)
    ]
    summary = [
        (Column("rollover_threshold", "acceleration_g"), rigid),
        (Column("rollover_threshold_suspended", "acceleration_g"), suspended),
        (Column("centrifugal_acceleration", "acceleration"), a_c),
        (Column("lateral_acceleration", "acceleration"), a_y),
        (Column("vertical_acceleration", "acceleration"), a_z),
        (Column("inner_side_load", "force"), finite_or_none(inner)),
        (Column("outer_side_load", "force"), finite_or_none(outer)),
        (Column("rollover_speed", "speed"), v_roll),
        (Column("neutral_speed", "speed"), v_neutral),
        (Column("cross_slope_for_target", "angle"), slope_for),
        (Column("track", "length"), track),
        (Column("roll_gradient", "gradient_g"), gradient),
        (Column("cross_slope", "angle"), phi),
        (Column("speed", "speed"), speed),
        (Column("radius", "length"), radius),
        (Column("target_lateral_acceleration", "acceleration"), target),
    ]
    return Result("rollover", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
