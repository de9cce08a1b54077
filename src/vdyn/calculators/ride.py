"""``vdyn ride``: ride rates, corner frequencies (Olley), damping, wheel hop and the
bounce/pitch modes of the sprung mass (Gillespie ch. 5)."""

from __future__ import annotations

import math

from vdyn.calculators.needs import Need, require
from vdyn.physics import ride as phys
from vdyn.physics.loads import mass_of_weight
from vdyn.result import Column, Result, finite_or_none
from vdyn.vehicle import Vehicle

ENDS = ("front", "rear")

#: One row per end (per wheel values).
COLUMNS = [
    Column("end", "text"),
    Column("spring_rate", "spring_rate"),
    Column("tire_rate", "spring_rate"),
    Column("ride_rate", "spring_rate"),
    Column("sprung_mass", "mass"),
    Column("ride_frequency", "frequency"),
    Column("damping", "damping"),
    Column("damping_ratio"),
    Column("damped_frequency", "frequency"),
    Column("unsprung_mass", "mass"),
    Column("wheel_hop_frequency", "frequency"),
]


NEEDS = (
    Need("mass.front_axle_load"),
    Need("mass.rear_axle_load"),
    Need("ride.front_spring_rate"),
    Need("ride.rear_spring_rate"),
)


def ride(vehicle: Vehicle) -> Result:
    """Per-end ride rate and frequency, and the 2-DOF bounce/pitch modes of the sprung mass.

    Sprung mass: the axle loads over g less two wheels' unsprung mass at each end (an
    unsprung mass left out is none, so the sprung mass is then the axle's whole mass, as in
    Gillespie's corner-frequency estimate from the wheel loads). The bounce/pitch model uses
    that sprung mass, its own CG (from the sprung masses at the two ends) and the axle ride
    rates; its centres are measured from that CG, positive ahead.
    """
    require(vehicle, "ride", NEEDS)
    front_load, rear_load = vehicle.front.static_load, vehicle.rear.static_load
    r = vehicle.ride
    springs = {end: getattr(r, f"{end}_spring_rate") for end in ENDS}
    notes: list[str] = []

    loads = {"front": front_load, "rear": rear_load}
    tires = {end: getattr(r, f"{end}_tire_rate") for end in ENDS}
    unsprung = {end: getattr(r, f"{end}_unsprung_mass") for end in ENDS}
    dampers = {end: getattr(r, f"{end}_damping") for end in ENDS}
    rates = {end: float(phys.ride_rate(springs[end], tires[end])) for end in ENDS}
    sprung_wheel = {end: mass_of_weight(loads[end]) / 2 - (unsprung[end] or 0.0) for end in ENDS}
    freq = {end: float(phys.natural_frequency(rates[end], sprung_wheel[end])) for end in ENDS}

    rows, zeta, damped, hop = [], {}, {}, {}
    for end in ENDS:
        if dampers[end] is not None:
            zeta[end] = float(phys.damping_ratio(dampers[end], rates[end], sprung_wheel[end]))
            damped[end] = finite_or_none(phys.damped_frequency(freq[end], zeta[end]))
            if damped[end] is None:
                notes.append(
                    f"{end}: damping ratio {zeta[end]:.3g} >= 1, no damped oscillation (damped frequency empty)"
                )
        if unsprung[end] is not None and tires[end] is not None:
            hop[end] = float(phys.wheel_hop_frequency(springs[end], tires[end], unsprung[end]))
        elif unsprung[end] is not None or tires[end] is not None:
            lacking = "tire_rate" if unsprung[end] is not None else "unsprung_mass"
            notes.append(f"{end} wheel hop needs ride.{end}_{lacking} too; left empty")
        rows.append(
            [
                end,
                springs[end],
                tires[end],
                rates[end],
                sprung_wheel[end],
                freq[end],
                dampers[end],
                zeta.get(end),
                damped.get(end),
                unsprung[end],
                hop.get(end),
            ]
        )

    mass = 2 * (sprung_wheel["front"] + sprung_wheel["rear"])
    modes, inertia, index = None, None, None
    wheelbase = vehicle.wheelbase
    if wheelbase is None:
        notes.append("bounce and pitch need geometry.wheelbase; left empty")
    elif r.dynamic_index is None and r.pitch_inertia is None:
        notes.append("bounce and pitch need ride.dynamic_index or ride.pitch_inertia; left empty")
    else:
        a = wheelbase * sprung_wheel["rear"] / (sprung_wheel["front"] + sprung_wheel["rear"])  # front axle to sprung CG
        b = wheelbase - a
        if r.pitch_inertia is not None:
            inertia = r.pitch_inertia
            index = inertia / (mass * a * b)
        else:
            index = r.dynamic_index
            inertia = float(phys.pitch_inertia_from_dynamic_index(mass, index, a, b))
        modes = phys.bounce_pitch_modes(2 * rates["front"], 2 * rates["rear"], mass, inertia, a, b)
        for name in ("bounce_center", "pitch_center"):
            if not math.isfinite(modes[name]):
                notes.append(
                    f"{name.replace('_', ' ')}: at infinity (uncoupled: K_f·a = K_r·b, the mode is pure "
                    "bounce); left empty"
                )

    def mode(name):
        return None if modes is None else finite_or_none(modes[name])

    summary = [
        (Column("bounce_frequency", "frequency"), mode("bounce_frequency")),
        (Column("pitch_frequency", "frequency"), mode("pitch_frequency")),
        (Column("bounce_center_ahead_of_cg", "length"), mode("bounce_center")),
        (Column("pitch_center_ahead_of_cg", "length"), mode("pitch_center")),
        (Column("front_ride_frequency", "frequency"), freq["front"]),
        (Column("rear_ride_frequency", "frequency"), freq["rear"]),
        (Column("frequency_ratio_front_rear"), freq["front"] / freq["rear"]),
        (Column("pitch_inertia", "inertia"), inertia),
        (Column("dynamic_index"), index),
        (Column("sprung_mass", "mass"), mass),
        (Column("front_ride_rate", "spring_rate"), rates["front"]),
        (Column("rear_ride_rate", "spring_rate"), rates["rear"]),
    ]
    for end in ENDS:
        if end in zeta:
            summary += [
                (Column(f"{end}_damping_ratio"), zeta[end]),
                (Column(f"{end}_damped_frequency", "frequency"), damped[end]),
            ]
    for end in ENDS:
        if end in hop:
            summary.append((Column(f"{end}_wheel_hop_frequency", "frequency"), hop[end]))
    result = Result("ride", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
    if modes is not None:
        result.plot_data = {"wheelbase": wheelbase, "a": a, "modes": modes}
    return result
