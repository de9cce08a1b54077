"""``vdyn stopping``: stopping distance and time under a constant brake force, with and without
aerodynamic drag, plus rolling resistance and grade; brake energy and power (Gillespie ch. 3)."""

from __future__ import annotations

import math

import numpy as np

from vdyn.calculators import brake_efficiency
from vdyn.calculators.brake_efficiency import BrakeSystem
from vdyn.calculators.needs import Need, require
from vdyn.calculators.road_load import AERO_NEEDS, RoadLoadModel, weight_needs
from vdyn.errors import OptionError
from vdyn.physics import braking
from vdyn.physics import road_load as phys
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import in_g
from vdyn.vehicle import Vehicle

COLUMNS = [
    Column("initial_speed", "speed"),
    Column("deceleration", "acceleration"),
    Column("stopping_distance", "distance"),
    Column("stopping_time", "time"),
    Column("stopping_distance_no_drag", "distance"),
    Column("brake_energy", "energy"),
    Column("mean_brake_power", "power"),
    Column("mean_deceleration", "acceleration"),
    Column("peak_brake_power", "power"),
    Column("front_brake_energy", "energy"),
    Column("rear_brake_energy", "energy"),
    Column("front_mean_brake_power", "power"),
    Column("rear_mean_brake_power", "power"),
    Column("front_peak_brake_power", "power"),
    Column("rear_peak_brake_power", "power"),
]


def pedal_pressure(pedal_force, pedal_ratio, booster_gain, bore):
    """Line pressure (Pa) from a pedal force: P = F·pedal ratio·booster gain / (π·d²/4), the
    master-cylinder piston's force over its area (hydraulic brake system, Gillespie ch. 3
    "Brakes"; the book's pedal force gain is the resulting deceleration per pedal force)."""
    return pedal_force * pedal_ratio * booster_gain / (math.pi * bore**2 / 4)


def _through_brakes(v: Vehicle, options) -> bool:
    """A pressure or a pedal force, not a deceleration: the brake system and its lockup."""
    return options.get("decel") is None


def _by_pedal(v: Vehicle, options) -> bool:
    return options.get("pedal_force") is not None


def _at_a_deceleration(need: Need):
    """``need`` where a deceleration is given (the weight's rows, conditional themselves)."""
    return lambda v, o: not _through_brakes(v, o) and (need.when is None or need.when(v, o))


#: Through the brakes: brake-efficiency's table (loads, CG height, gains, proportioning, tyre
#: radii, mu) and the pedal's keys; at a given deceleration, the weight. Then the aero rows.
NEEDS = (
    *(
        Need(n.key, when=_through_brakes, option=n.option, present=n.present, axles=n.axles)
        for n in brake_efficiency.NEEDS
    ),
    *(
        Need(key, when=lambda v, o: _through_brakes(v, o) and _by_pedal(v, o))
        for key in ("brakes.pedal_ratio", "brakes.master_cylinder_diameter")
    ),
    *(Need(n.key, when=_at_a_deceleration(n)) for n in weight_needs(always=True)),
    *AERO_NEEDS,
)


def _brake_force_from_pressure(car: Vehicle, pressure: float, mu: float, notes: list[str]):
    """(front, rear) brake forces (N) at a front application pressure through the spec's brake
    system (``brake-efficiency``'s eqs 3-31/3-32), capped at the first lockup at ``mu``
    (eqs 3-23/3-24, solved exactly on the piecewise-linear pressure map)."""
    brakes = BrakeSystem(car)
    xs = np.asarray(brakes.breakpoints())
    _, bf, br = brakes.forces(xs)
    margin_f, margin_r = braking.lockup_margins(
        bf, br, car.front.static_load, car.rear.static_load, car.cg_height, car.wheelbase, mu
    )
    locks = {axle: braking.first_root_piecewise_linear(xs, m) for axle, m in (("front", margin_f), ("rear", margin_r))}
    found = {k: p for k, p in locks.items() if p is not None}
    if found:
        axle, p_lock = min(found.items(), key=lambda kv: kv[1])
        if pressure > p_lock:
            _, lf, lr = brakes.forces(p_lock)
            d = float(braking.deceleration_g(lf, lr, car.weight))
            notes.append(
                f"the {axle} wheels lock at {p_lock / 1e3:.4g} kPa on mu = {mu:g}: the deceleration is capped "
                f"at that first lockup, {d:.4g} g (given {pressure / 1e3:.4g} kPa)"
            )
            return float(lf), float(lr)
    _, ff, fr = brakes.forces(pressure)
    return float(ff), float(fr)


def _front_share(v: Vehicle, brake_force: float) -> float | None:
    """Front share of a total brake force through the spec's proportioning, or None without it."""
    prop = v.brakes.proportioning
    if prop is None:
        return None
    if prop.kind == "fixed":
        return prop.front_share
    if None in (v.brakes.front_gain, v.brakes.rear_gain, v.front.tire.rolling_radius, v.rear.tire.rolling_radius):
        return None
    brakes = BrakeSystem(v)  # every value it reads is present
    xs = np.asarray(brakes.breakpoints())
    _, bf, br = brakes.forces(xs)
    p = float(np.interp(brake_force, bf + br, xs))
    _, ff, fr = brakes.forces(p)
    return float(ff / (ff + fr))


def stopping(
    vehicle: Vehicle,
    *,
    speeds: list[float],
    decel: float | None,
    pressure: float | None,
    pedal_force: float | None,
    speed: float,
    mu: float | None,
) -> Result:
    """Stops from each initial speed under a constant brake force (Gillespie eq. 3-10): the brakes'
    deceleration ``decel`` (m/s²), or the front pressure ``pressure`` (Pa), or ``pedal_force``
    (N); summary at ``speed`` (SI; the defaults are the registry's, :mod:`vdyn.commands`)."""
    given = [
        name
        for name, x in (("--decel", decel), ("--pressure", pressure), ("--pedal-force", pedal_force))
        if x is not None
    ]
    if len(given) != 1:
        raise OptionError(
            given[1] if given else "decel",
            f"{'more than one brake input given' if given else 'no brake input given'} "
            "(expected exactly one of --decel, --pressure, --pedal-force)",
        )
    require(vehicle, "stopping", NEEDS, decel=decel, pedal_force=pedal_force, mu=mu)
    notes: list[str] = []
    if decel is None:  # the brake system and its first lockup need the axle loads
        mu = vehicle.road_mu if mu is None else mu
        ratio, bore = vehicle.road_load.pedal_ratio, vehicle.road_load.master_cylinder_diameter
    model = RoadLoadModel(vehicle)
    if decel is not None:
        brake_force = decel * model.required_mass()
        share = _front_share(vehicle, brake_force)
        limit = mu if mu is not None else vehicle.road_mu
        if limit is not None and in_g(decel) > limit * (1 + 1e-12):
            notes.append(f"--decel {in_g(decel):g} g is more than mu = {limit:g} gives: the wheels would lock")
        if share is None:
            notes.append(
                "per-axle brake energy and power need brakes.proportioning (and, for a valve, the brake "
                "gains and tyre radii); left empty"
            )
    else:
        if pedal_force is not None:
            assert ratio is not None and bore is not None  # require() passed
            pressure = pedal_pressure(pedal_force, ratio, vehicle.road_load.booster_gain, bore)
            notes.append(f"pedal force {pedal_force:.4g} N gives a front line pressure of {pressure / 1e3:.4g} kPa")
        assert pressure is not None and mu is not None  # given, or from the pedal; require() passed
        front, rear = _brake_force_from_pressure(vehicle, pressure, mu, notes)
        brake_force = front + rear
        share = front / brake_force if brake_force > 0 else None
    if brake_force <= 0:
        raise OptionError(given[0], "gives no brake force (expected a deceleration or pressure above 0)")

    v = np.array([float(x) for x in speeds] + [speed])
    times, distances = model.stops(v, extra=brake_force)
    _, no_drag = model.stops(v, extra=brake_force, drag=False)
    decel_si = brake_force / model.required_mass()
    table = []
    never = []
    for v0, time, distance, distance_no_drag in zip(v, times, distances, no_drag, strict=True):
        if not math.isfinite(distance):
            never.append(v0)
            table.append([v0, decel_si, None, None, finite_or_none(distance_no_drag), *[None] * 10])
            continue
        energy = float(phys.brake_energy(brake_force, distance))
        mean = float(phys.mean_power(energy, time))
        peak = brake_force * v0
        mean_decel = v0**2 / (2 * distance) if distance > 0 else None
        axle = (
            [None] * 6
            if share is None
            else [
                share * energy,
                (1 - share) * energy,
                share * mean,
                (1 - share) * mean,
                share * peak,
                (1 - share) * peak,
            ]
        )
        table.append(
            [
                float(v0),
                decel_si,
                float(distance),
                float(time),
                finite_or_none(distance_no_drag),
                energy,
                mean,
                mean_decel,
                peak,
                *axle,
            ]
        )
    rows, at = table[:-1], table[-1]
    if never:
        notes.append("the brakes cannot stop the car down this grade at some speeds: those rows are empty")
    if model.absent:
        notes.append(f"not in the spec, so none: {', '.join(model.absent)}")
    saved = None if at[2] is None or at[4] is None else at[4] - at[2]
    summary = [
        (Column("initial_speed", "speed"), speed),
        (Column("deceleration", "acceleration"), at[1]),
        (Column("stopping_distance", "distance"), at[2]),
        (Column("stopping_time", "time"), at[3]),
        (Column("stopping_distance_no_drag", "distance"), at[4]),
        (Column("distance_saved_by_drag", "distance"), saved),
        (Column("brake_energy", "energy"), at[5]),
        (Column("mean_brake_power", "power"), at[6]),
        (Column("peak_brake_power", "power"), at[8]),
        (Column("front_brake_share"), share),
    ]
    return Result("stopping", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
