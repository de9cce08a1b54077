"""``vdyn traction``: traction-limited acceleration for every drive configuration."""

from __future__ import annotations

import math
from typing import Any

from vdyn.calculators.needs import AXLE_LOADS, CG_HEIGHT, ROAD_MU, known, require
from vdyn.physics import traction as phys
from vdyn.result import Column, Result, finite_or_none
from vdyn.vehicle import Vehicle

#: The solid-axle open-differential rows need the driveline and roll data too: without them
#: those rows are left empty with a note, so they are not in the table.
NEEDS = (*AXLE_LOADS, CG_HEIGHT, ROAD_MU)

CONFIGURATIONS = ("rwd-solid-open", "rwd-locked", "fwd-solid-open", "fwd-locked", "awd")

COLUMNS = [
    Column("configuration", "text"),
    Column("max_tractive_force", "force"),
    Column("max_acceleration", "acceleration"),
    Column("drive_axle_load", "force"),
    Column("gradeability", "percent"),
]


def own_configuration(d) -> str | None:
    """The spec's own drive configuration from its driveline (:class:`vdyn.vehicle.Driveline`)."""
    if d.driven is None:
        return None
    if d.driven == "all":
        return "awd"
    prefix = "rwd" if d.driven == "rear" else "fwd"
    open_solid = (d.axle or "solid") == "solid" and (d.differential or "open") == "open"
    return f"{prefix}-solid-open" if open_solid else f"{prefix}-locked"


def traction(vehicle: Vehicle, *, mu: float | None = None) -> Result:
    """Gillespie eqs 2-23 … 2-26 for the five configurations; summary = the spec's own."""
    require(vehicle, "traction", NEEDS, mu=mu)
    mu = vehicle.road_mu if mu is None else mu
    weight, mass, h, L = vehicle.weight, vehicle.mass, vehicle.cg_height, vehicle.wheelbase
    assert mu is not None and weight is not None and mass is not None and h is not None and L is not None

    # Only the solid-axle open-differential rows need the driveline and roll data.
    nf = vehicle.driveline.final_drive_ratio
    kf, kr = vehicle.front.roll_stiffness, vehicle.rear.roll_stiffness
    radius = {axle: vehicle.axle(axle).tire.rolling_radius for axle in ("front", "rear")}
    tracks = {"front": vehicle.front.track, "rear": vehicle.rear.track}
    fr = vehicle.aero.rolling_resistance_coefficient or 0.0

    notes: list[str] = []
    rows: list[list[Any]] = []
    for config in CONFIGURATIONS:
        if config == "awd":
            force, load, grade = (
                mu * weight,
                weight,
                phys.gradeability(1.0, h, L, mu, rear=None, rolling_resistance=fr),
            )
        else:
            rear = config.startswith("rwd")
            axle = "rear" if rear else "front"
            static = known(vehicle.axle(axle).static_load)
            shift = 0.0
            if config.endswith("solid-open"):
                absent = [
                    k
                    for k, v in (
                        ("driveline.final_drive_ratio", nf),
                        ("tires.rolling_radius", radius[axle]),
                        (f"geometry.{axle}_track", tracks[axle]),
                        ("suspension.front_roll_stiffness", kf),
                        ("suspension.rear_roll_stiffness", kr),
                    )
                    if v is None
                ]
                if absent:
                    notes.append(f"{config}: needs {', '.join(absent)}; left empty")
                    rows.append([config, None, None, None, None])
                    continue
                assert nf is not None and kf is not None and kr is not None  # none is absent
                shift = phys.drive_torque_shift(radius[axle], nf, tracks[axle], kf if rear else kr, kf + kr)
            force = phys.max_tractive_force(weight, static, h, L, mu, rear=rear, shift=shift)
            load = phys.dynamic_drive_axle_load(static, weight, h, L, force, rear=rear)
            grade = phys.gradeability(static / weight, h, L, mu, rear=rear, shift=shift, rolling_resistance=fr)
            if not math.isfinite(float(force)):
                notes.append(f"{config}: the front axle lifts before the rear tyres reach their traction limit")
        f = finite_or_none(force)
        rows.append(
            [
                config,
                f,
                None if f is None else f / mass,
                finite_or_none(load) if f is not None else None,
                finite_or_none(grade),
            ]
        )

    own = own_configuration(vehicle.driveline)
    row = next((r for r in rows if r[0] == own), [own, None, None])
    if own is None:
        notes.append("the summary needs driveline.driven to know the spec's own configuration")
    elif row[1] is None:
        notes.append(f"the spec's own configuration ({own}) could not be computed")
    summary = [
        (Column("configuration", "text"), own),
        (Column("max_tractive_force", "force"), row[1]),
        (Column("max_acceleration", "acceleration"), row[2]),
        (Column("mu"), mu),
    ]
    if fr:
        notes.append(f"gradeability includes rolling resistance f_r = {fr:g}")
    return Result("traction", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
