"""``vdyn anti-squat``: anti-squat, anti-dive and the body pitch under drive and braking
(Gillespie ch. 7, equivalent trailing arm analysis)."""

from __future__ import annotations

import numpy as np

from vdyn.calculators.needs import Need, known, require
from vdyn.physics import anti_squat as phys
from vdyn.physics.loads import mass_of_weight
from vdyn.physics.ride import ride_rate
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_size
from vdyn.vehicle import Vehicle

ONE_G = display_size("acceleration")  # m/s^2: the pitch angle at 1 g is the gradient (rad per g)
ROW_POINTS = 21  # rows: -|ax| ... +|ax|

COLUMNS = [
    Column("longitudinal_acceleration", "acceleration"),
    Column("pitch_angle", "angle"),
    Column("front_compression", "length"),
    Column("rear_compression", "length"),
]


def brake_front_share(vehicle) -> tuple[float | None, str]:
    """Front share of the brake force and where it comes from.

    ``fixed`` proportioning: its ``front_share``. A valve (or no proportioning): equal
    pressures below the knee, so the share of the gains, G_f/r_f ÷ (G_f/r_f + G_r/r_r)
    (F = 2·G·P/r, Gillespie eq 3-31), with the tyre radii when both are given (else the
    radii are taken equal and a note says so).
    """
    b = vehicle.brakes
    if b.proportioning is not None and b.proportioning.kind == "fixed":
        return b.proportioning.front_share, "brakes.proportioning.front_share"
    if b.front_gain is None or b.rear_gain is None:
        return None, ""
    rf, rr = vehicle.front.tire.rolling_radius, vehicle.rear.tire.rolling_radius
    where = "below the valve's knee" if b.proportioning is not None else "equal line pressures"
    if rf is None or rr is None:
        return b.front_gain / (b.front_gain + b.rear_gain), f"the brake gains ({where}; equal tyre radii assumed)"
    return (b.front_gain / rf) / (b.front_gain / rf + b.rear_gain / rr), f"the brake gains and tyre radii ({where})"


def _one_driven_axle(vehicle: Vehicle, options) -> bool:
    return vehicle.driveline.driven in ("front", "rear")


def _driven_is(end: str):
    return lambda vehicle, options: vehicle.driveline.driven == end


NEEDS = (
    Need("mass.front_axle_load"),
    Need("mass.rear_axle_load"),
    Need("mass.cg_height"),
    Need("geometry.wheelbase"),
    Need("driveline.driven"),
    Need("driveline.axle", when=_one_driven_axle),
    *(Need(f"suspension.geometry.{end}_pivot_height", when=_driven_is(end)) for end in ("front", "rear")),
    *(Need(f"suspension.geometry.{end}_pivot_length", when=_driven_is(end)) for end in ("front", "rear")),
    Need(
        "tires.rolling_radius",
        when=lambda v, o: _one_driven_axle(v, o) and v.driveline.axle == "independent",
        present=lambda v: v.axle(known(v.driveline.driven)).tire.rolling_radius is not None,
    ),
)


def anti_squat(vehicle: Vehicle, *, ax: float | None = None) -> Result:
    """Anti-squat of the driven axle, anti-dive of the front, their 100 % and zero-pitch
    geometries, and the pitch angle per g and at ``ax`` (negative: braking)."""
    ax = ONE_G if ax is None else ax
    require(vehicle, "anti-squat", NEEDS)
    wf, wr = known(vehicle.front.static_load), known(vehicle.rear.static_load)
    h, wheelbase, driven = known(vehicle.cg_height), known(vehicle.wheelbase), known(vehicle.driveline.driven)
    sv = vehicle.side_view
    axle_type = vehicle.driveline.axle if driven in ("front", "rear") else None
    notes: list[str] = []
    mass = mass_of_weight(wf + wr)
    pivots = {
        end: (getattr(sv, f"{end}_pivot_height"), getattr(sv, f"{end}_pivot_length")) for end in ("front", "rear")
    }
    has = {end: None not in pivots[end] for end in pivots}

    # drive: the driven axle's arm takes the tractive force at r (0 for a solid axle)
    anti_squat_value = full = zero = drive_lever = None
    r_drive = 0.0
    if driven == "all":
        notes.append(
            "all-wheel drive: the anti-squat needs the drive split between the axles, which the spec "
            "does not give; drive values left empty"
        )
    else:
        if axle_type == "independent":
            r_drive = vehicle.axle(driven).tire.rolling_radius or 0.0  # given: require() passed
        e, d = pivots[driven]
        anti_squat_value = float(phys.anti_percentage(e, d, h, wheelbase, 1.0, r_drive))
        full = float(phys.full_anti_e_over_d(h, wheelbase, d, 1.0, r_drive))
        drive_lever = (e - r_drive) / d

    # rates per axle (both wheels); the pitch needs both spring rates
    r = vehicle.ride
    springs = {end: getattr(r, f"{end}_spring_rate") for end in ("front", "rear")}
    tires = {end: getattr(r, f"{end}_tire_rate") for end in ("front", "rear")}
    rates_known = None not in springs.values()
    if rates_known:
        k = {end: 2 * springs[end] for end in springs}
        kt = {end: None if tires[end] is None else 2 * tires[end] for end in tires}
        rr = {end: float(ride_rate(k[end], kt[end])) for end in k}
        if driven in ("front", "rear"):
            other = "rear" if driven == "front" else "front"
            zero = float(
                phys.zero_pitch_e_over_d(h, wheelbase, pivots[driven][1], k[driven], rr[driven], rr[other], r_drive)
            )
    else:
        notes.append("pitch needs ride.front_spring_rate and ride.rear_spring_rate; pitch values left empty")

    # braking: outboard brakes, so each arm takes its brake force at the ground (r = 0)
    share, share_source = brake_front_share(vehicle)
    anti_dive = rear_lift = full_dive = None
    if share is None:
        notes.append(
            "anti-dive needs the brake proportioning: brakes.proportioning (fixed front_share) or "
            "brakes.front_gain and brakes.rear_gain; braking values left empty"
        )
    else:
        notes.append(
            f"brake front share {share:.4g} from {share_source}; outboard brakes assumed (the arm reacts "
            "the brake torque)"
        )
        if has["front"]:
            anti_dive = float(phys.anti_percentage(*pivots["front"], h, wheelbase, share))
            full_dive = float(phys.full_anti_e_over_d(h, wheelbase, pivots["front"][1], share))
        else:
            notes.append("anti-dive needs suspension.geometry.front_pivot_height and front_pivot_length; left empty")
        if has["rear"]:
            rear_lift = float(phys.anti_percentage(*pivots["rear"], h, wheelbase, 1.0 - share))

    def lever(end: str, braking: bool) -> float | None:
        if braking:
            return (pivots[end][0] / pivots[end][1]) if has[end] else None
        if end == driven:
            return drive_lever
        return 0.0  # no longitudinal force in the undriven axle's arm

    def pitch(accels):
        """Pitch angle (rad) and end compressions (m) at each acceleration; None where unknown."""
        out = []
        for a in np.atleast_1d(accels):
            braking = a < 0
            if not rates_known or (not braking and driven == "all") or (braking and share is None):
                out.append((float(a), None, None, None))
                continue
            lf, lr = lever("front", braking), lever("rear", braking)
            if braking:
                ff, fr = share * mass * a, (1 - share) * mass * a
            else:
                ff, fr = (mass * a, 0.0) if driven == "front" else (0.0, mass * a)
            if (ff != 0 and lf is None) or (fr != 0 and lr is None):
                out.append((float(a), None, None, None))
                continue
            lf, lr = lf or 0.0, lr or 0.0
            cf, cr = (
                float(c)
                for c in phys.end_compressions(
                    a, mass, h, wheelbase, ff, fr, lf, lr, k["front"], k["rear"], kt["front"], kt["rear"]
                )
            )
            theta = float(phys.pitch_angle(cf, cr, wheelbase))
            out.append((float(a), theta, cf, cr))
        return out

    gradient = pitch([ONE_G])[0][1]
    braking_gradient = pitch([-ONE_G])[0][1]
    at_ax = pitch([ax])[0][1]
    if braking_gradient is None and share is not None and rates_known:
        notes.append("braking pitch needs both ends' pivots (suspension.geometry); left empty")
    levels = np.linspace(-abs(ax), abs(ax), ROW_POINTS) if ax != 0 else np.array([0.0])
    rows = [list(p) for p in pitch(levels)]

    summary = [
        (Column("anti_squat", "percent"), finite_or_none(anti_squat_value)),
        (Column("anti_dive", "percent"), finite_or_none(anti_dive)),
        (Column("full_anti_squat_e_over_d"), finite_or_none(full)),
        (Column("zero_pitch_e_over_d"), finite_or_none(zero)),
        (Column("pitch_gradient", "gradient_g"), gradient),
        (Column("pitch_angle", "angle"), at_ax),
        (Column("longitudinal_acceleration", "acceleration"), ax),
        (Column("rear_anti_lift", "percent"), finite_or_none(rear_lift)),
        (Column("full_anti_dive_e_over_d"), finite_or_none(full_dive)),
        (Column("braking_pitch_gradient", "gradient_g"), braking_gradient),
        (Column("front_brake_share"), share),
    ]
    result = Result("anti-squat", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
    return result
