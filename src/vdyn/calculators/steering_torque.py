"""``vdyn steering-torque``: moments of the front tyres' forces about the steer axes over a
range of steer angles (Gillespie ch. 8, "Steering System Forces and Moments").

Signs (ISO 8855, :mod:`vdyn.physics.steering`): positive steer is to the left; a moment is
positive when it turns the wheels further in the positive-steer sense, so centring moments
have the sign opposite to the steer angle. ``--ay`` is the steady lateral acceleration of
the car, positive in a left turn; it is one value for every row.
"""

from __future__ import annotations

import math

import numpy as np

from vdyn.calculators.cornering import roll_notes
from vdyn.calculators.needs import Need, known, require
from vdyn.errors import InputError, OptionError, Problem
from vdyn.physics import steering as phys
from vdyn.result import Column, Result
from vdyn.units import from_display, in_g
from vdyn.vehicle import Vehicle

DEFAULT_STEER = [from_display(d, "angle") for d in range(-45, 46, 5)]  # -45 … 45 deg

COLUMNS = [
    Column("steer_angle", "angle"),
    Column("inclination_moment_left", "torque"),
    Column("inclination_moment_right", "torque"),
    Column("inclination_moment", "torque"),
    Column("caster_moment_left", "torque"),
    Column("caster_moment_right", "torque"),
    Column("caster_moment", "torque"),
    Column("moment", "torque"),
    Column("lateral_force_moment", "torque"),
    Column("aligning_moment", "torque"),
    Column("total_moment", "torque"),
]


def _loads_given(v: Vehicle, options) -> bool:
    return options.get("wheel_loads") is not None


def _transfer(v: Vehicle, options) -> bool:
    """The wheel loads come from the roll model: no --wheel-loads and a lateral acceleration."""
    return not _loads_given(v, options) and bool(options.get("ay"))


NEEDS = (
    Need("steering.kingpin_inclination"),
    Need("steering.kingpin_offset"),
    Need("steering.caster"),
    Need("mass.front_axle_load", when=lambda v, o: not _loads_given(v, o)),
    *(
        Need(key, when=_transfer)
        for key in (
            "mass.rear_axle_load",
            "geometry.wheelbase",
            "mass.cg_height",
            "geometry.front_track",
            "geometry.rear_track",
        )
    ),
    *(
        Need(key, when=lambda v, o: _transfer(v, o) and v.lateral_transfer_front_share is None)
        for key in ("suspension.front_roll_stiffness", "suspension.rear_roll_stiffness")
    ),
)


def _wheel_loads(vehicle: Vehicle, wheel_loads, ay: float, notes: list[str]):
    """(left, right) front wheel loads in N: the option's, else static W_f/2 each plus the
    lateral transfer of the roll model at ``ay`` (the one ``understeer`` uses)."""
    if wheel_loads is not None:
        return float(wheel_loads[0]), float(wheel_loads[1])
    wf = vehicle.front.static_load
    assert wf is not None  # require() passed
    if ay == 0.0:
        return wf / 2, wf / 2
    if vehicle.transfer_model is None:
        raise InputError(
            vehicle.source,
            [
                Problem(
                    "suspension.front_roll_stiffness",
                    "the roll stiffnesses are below W·h1, so the body has no steady roll "
                    "angle and no lateral load transfer (expected Kφ_f + Kφ_r > W·h1, or --wheel-loads)",
                )
            ],
        )
    notes.extend(roll_notes(vehicle))
    transfer = float(vehicle.lateral_transfer(abs(ay))[0])
    if transfer > wf / 2:
        notes.append("the inner front wheel lifts at --ay: its load is 0, the outer one carries the axle")
        transfer = wf / 2
    # a left turn (ay > 0) loads the right (outer) wheel
    sign = 1.0 if ay > 0 else -1.0
    return wf / 2 - sign * transfer, wf / 2 + sign * transfer


def steering_torque(
    vehicle: Vehicle,
    *,
    steer: list[float] | None = None,
    wheel_loads: list[float] | None = None,
    ay: float | None = None,
) -> Result:
    if wheel_loads is not None and len(wheel_loads) != 2:
        raise OptionError("wheel-loads", f"not two loads (given {len(wheel_loads)} values, expected LEFT,RIGHT)")
    ay = float(ay or 0.0)
    require(vehicle, "steering-torque", NEEDS, wheel_loads=wheel_loads, ay=ay)
    g = vehicle.steering_geometry
    lam, d, nu = known(g.kingpin_inclination), known(g.kingpin_offset), known(g.caster)
    notes: list[str] = []
    left, right = _wheel_loads(vehicle, wheel_loads, ay, notes)

    trail = vehicle.steering_geometry.mechanical_trail
    pneumatic = vehicle.front.tire.pneumatic_trail or 0.0
    lateral = (left + right) * in_g(ay)  # both front tyres: F_y/F_z = a_y/g in a steady turn
    if ay != 0.0 and trail is None:
        hint = ""
        radius = vehicle.front.tire.rolling_radius
        if radius is not None and nu:
            hint = (
                f" (with the steer axis through the wheel centre it would be r·tan ν = {radius * math.tan(nu):.4g} m)"
            )
        notes.append(f"steering.mechanical_trail not given: the side forces' moment uses none{hint}")
    if ay != 0.0 and not pneumatic:
        notes.append("tires.pneumatic_trail not given: no aligning torque")
    trail = trail or 0.0

    delta = np.asarray(steer if steer is not None else DEFAULT_STEER, dtype=float)
    il = phys.inclination_moment(left, d, lam, delta)
    ir = phys.inclination_moment(right, d, lam, delta)
    cl = phys.caster_moment(left, d, nu, delta, "left")
    cr = phys.caster_moment(right, d, nu, delta, "right")
    m_lat = float(phys.lateral_force_moment(lateral, trail))
    m_al = float(phys.aligning_moment(lateral, pneumatic))
    m_v = il + ir + cl + cr
    rows = [
        [
            float(delta[i]),
            float(il[i]),
            float(ir[i]),
            float(il[i] + ir[i]),
            float(cl[i]),
            float(cr[i]),
            float(cl[i] + cr[i]),
            float(m_v[i]),
            m_lat,
            m_al,
            float(m_v[i]) + m_lat + m_al,
        ]
        for i in range(delta.size)
    ]
    summary = [
        (Column("left_wheel_load", "force"), left),
        (Column("right_wheel_load", "force"), right),
        (Column("lateral_acceleration", "acceleration"), ay),
        (Column("front_lateral_force", "force"), lateral),
        # -dM_V/dδ at δ = 0, per radian: (F_zl + F_zr)·d·sin λ (+ = centring)
        (Column("centring_stiffness", "roll_stiffness"), (left + right) * d * math.sin(lam)),
        (
            Column("moment_at_zero_steer", "torque"),
            float(phys.vertical_force_moment(left, right, d, lam, nu, 0.0)) + m_lat + m_al,
        ),
    ]
    return Result("steering-torque", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
