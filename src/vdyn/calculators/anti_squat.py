"""``vdyn anti-squat``: anti-squat, anti-dive and the body pitch under drive and braking
(Gillespie ch. 7, equivalent trailing arm analysis)."""

from __future__ import annotations

import numpy as np

from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.needs import AXLE_LOAD_PAIR, Need, known, require
from vdyn.calculators.shared import MAX_ACCELERATION
from vdyn.options import Bounds
from vdyn.physics import anti_squat as phys
from vdyn.physics.loads import mass_of_weight
from vdyn.physics.ride import ride_rate
from vdyn.result import Column, Result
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


#: The anti percentages need only h, L and the pivots; the pitch also needs the weight (either
#: form: mass.weight or both axle loads): without it, it is empty with a note.
NEEDS = (
    *AXLE_LOAD_PAIR,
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
    geometries, and the pitch angle per g and at ``ax`` (negative: braking).

    The one-off run is the sweep's array form (:func:`anti_squat_batch`) at one point (where
    the pitch terms cannot differ between points, so it always answers)."""
    batch = anti_squat_batch(vehicle, 1, ax=ax)
    assert batch is not None  # one point: nothing differs between points
    return batch.result(0)


def anti_squat_batch(vehicle: Vehicle, points: int, *, ax: float | None = None):
    """:func:`anti_squat` of every point of a sweep at once (a :class:`~vdyn.result.SweepResult`): the vehicle's
    swept values are arrays of shape (points, 1); the same equations, rows and notes. None
    where a swept value decides which terms apply (the sweep then runs point by point)."""
    from typing import Any

    from vdyn.result import SweepResult

    ax = ONE_G if ax is None else ax
    require(vehicle, "anti-squat", NEEDS)
    weight = vehicle.road_load.weight  # mass.weight or both axle loads; None: no pitch
    h, wheelbase, driven = known(vehicle.cg_height), known(vehicle.wheelbase), known(vehicle.driveline.driven)
    sv = vehicle.side_view
    axle_type = vehicle.driveline.axle if driven in ("front", "rear") else None
    notes: list[tuple[object, object]] = []
    mass = None if weight is None else mass_of_weight(weight)
    pivots = {
        end: (getattr(sv, f"{end}_pivot_height"), getattr(sv, f"{end}_pivot_length")) for end in ("front", "rear")
    }
    has = {end: all(x is not None for x in pivots[end]) for end in pivots}

    def per_point(x) -> np.ndarray:
        return np.broadcast_to(np.asarray(np.nan if x is None else x, dtype=float), (points, 1)).ravel()

    anti_squat_value: Any = None
    full: Any = None
    zero: Any = None
    drive_lever: Any = None
    r_drive = 0.0
    if driven == "all":
        notes.append(
            (
                True,
                "all-wheel drive: the anti-squat needs the drive split between the axles, which the spec "
                "does not give; drive values left empty",
            )
        )
    else:
        if axle_type == "independent":
            r_drive = vehicle.axle(driven).tire.rolling_radius or 0.0
        e, d = pivots[driven]
        anti_squat_value = phys.anti_percentage(e, d, h, wheelbase, 1.0, r_drive)
        full = phys.full_anti_e_over_d(h, wheelbase, d, 1.0, r_drive)
        drive_lever = (e - r_drive) / d

    r = vehicle.ride
    springs = {end: getattr(r, f"{end}_spring_rate") for end in ("front", "rear")}
    tires = {end: getattr(r, f"{end}_tire_rate") for end in ("front", "rear")}
    springs_known = all(x is not None for x in springs.values())
    rates_known = springs_known and mass is not None
    if rates_known:
        k = {end: 2 * springs[end] for end in springs}
        kt = {end: None if tires[end] is None else 2 * tires[end] for end in tires}
        rr = {end: ride_rate(k[end], kt[end]) for end in k}
        if driven in ("front", "rear"):
            other = "rear" if driven == "front" else "front"
            zero = phys.zero_pitch_e_over_d(h, wheelbase, pivots[driven][1], k[driven], rr[driven], rr[other], r_drive)
    elif springs_known:
        notes.append((True, "pitch needs the weight (mass.weight, or both axle loads); pitch values left empty"))
    else:
        notes.append((True, "pitch needs ride.front_spring_rate and ride.rear_spring_rate; pitch values left empty"))

    share, share_source = brake_front_share(vehicle)
    anti_dive: Any = None
    rear_lift: Any = None
    full_dive: Any = None
    if share is None:
        notes.append(
            (
                True,
                "anti-dive needs the brake proportioning: brakes.proportioning (fixed front_share) or "
                "brakes.front_gain and brakes.rear_gain; braking values left empty",
            )
        )
    else:
        notes.append(
            (
                True,
                f"brake front share {share:.4g} from {share_source}; outboard brakes assumed (the arm reacts "
                "the brake torque)",
            )
        )
        if has["front"]:
            anti_dive = phys.anti_percentage(*pivots["front"], h, wheelbase, share)
            full_dive = phys.full_anti_e_over_d(h, wheelbase, pivots["front"][1], share)
        else:
            notes.append(
                (True, "anti-dive needs suspension.geometry.front_pivot_height and front_pivot_length; left empty")
            )
        if has["rear"]:
            rear_lift = phys.anti_percentage(*pivots["rear"], h, wheelbase, 1.0 - share)

    def lever(end: str, braking: bool):
        if braking:
            return (pivots[end][0] / pivots[end][1]) if has[end] else None
        if end == driven:
            return drive_lever
        return 0.0

    def pitch(a: float):
        """(pitch angle, front and rear compression) at one acceleration over the points, or
        None where unknown; raises ValueError where that differs between points."""
        braking = a < 0
        if not rates_known or (not braking and driven == "all") or (braking and share is None):
            return None
        lf, lr = lever("front", braking), lever("rear", braking)
        m = known(mass)
        if braking:
            assert share is not None
            ff, fr = share * m * a, (1 - share) * m * a
        else:
            ff, fr = (m * a, 0.0) if driven == "front" else (0.0, m * a)
        unknown = (np.asarray(ff) != 0) & (lf is None) | (np.asarray(fr) != 0) & (lr is None)
        if unknown.any() and not unknown.all():
            raise ValueError("the known pitch terms differ between points")
        if unknown.all():
            return None
        lf = 0.0 if lf is None else lf  # the per-point path's `lf or 0.0`: the same numbers
        lr = 0.0 if lr is None else lr
        cf, cr = phys.end_compressions(
            a, m, h, wheelbase, ff, fr, lf, lr, k["front"], k["rear"], kt["front"], kt["rear"]
        )
        return phys.pitch_angle(cf, cr, wheelbase), cf, cr

    try:
        gradient, braking_gradient, at_ax = (pitch(a) for a in (ONE_G, -ONE_G, ax))
    except ValueError:
        return None
    if braking_gradient is None and share is not None and rates_known:
        notes.append((True, "braking pitch needs both ends' pivots (suspension.geometry); left empty"))
    levels = np.linspace(-abs(ax), abs(ax), ROW_POINTS) if ax != 0 else np.array([0.0])
    try:
        pitched = [pitch(a) for a in levels.tolist()]
    except ValueError:
        return None
    n = levels.size

    def column(i: int) -> np.ndarray:
        """Pitch angle, front or rear compression per level: (levels,), or (points, levels) where they differ."""
        if not any(p is not None and np.size(p[i]) > 1 for p in pitched):
            return np.array([np.nan if p is None else float(np.asarray(p[i]).ravel()[0]) for p in pitched])
        return np.hstack(
            [
                np.full((points, 1), np.nan)
                if p is None
                else np.broadcast_to(np.asarray(p[i], dtype=float), (points, 1))
                for p in pitched
            ]
        )

    rows = [levels, column(0), column(1), column(2)]
    summary = [
        (Column("anti_squat", "percent"), per_point(anti_squat_value)),
        (Column("anti_dive", "percent"), per_point(anti_dive)),
        (Column("full_anti_squat_e_over_d"), per_point(full)),
        (Column("zero_pitch_e_over_d"), per_point(zero)),
        (Column("pitch_gradient", "gradient_g"), per_point(None if gradient is None else gradient[0])),
        (Column("pitch_angle", "angle"), per_point(None if at_ax is None else at_ax[0])),
        (Column("longitudinal_acceleration", "acceleration"), per_point(ax)),
        (Column("rear_anti_lift", "percent"), per_point(rear_lift)),
        (Column("full_anti_dive_e_over_d"), per_point(full_dive)),
        (
            Column("braking_pitch_gradient", "gradient_g"),
            per_point(None if braking_gradient is None else braking_gradient[0]),
        ),
        (Column("front_brake_share"), per_point(share)),
    ]
    return SweepResult("anti-squat", vehicle.name, vehicle.source, points, summary, COLUMNS, rows, n, notes)


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): Body pitch angle vs
    longitudinal acceleration (braking left, drive right)."""
    from vdyn.plots import axis_label, column, panels  # a figure's helpers: not imported for a table

    fig, ax = panels(plt, ax, (1, 1), figsize=(7, 4.5))
    for r in results:
        accel = column(r, "longitudinal_acceleration", units)
        pitch = [p if p is not None else float("nan") for p in column(r, "pitch_angle", units)]
        ax.plot(accel, pitch, marker=".", label=r.vehicle)
    ax.axhline(0, color="grey", linewidth=0.8)
    ax.axvline(0, color="grey", linewidth=0.8)
    ax.set_xlabel(axis_label(results[0], "longitudinal_acceleration", units) + " (negative: braking)")
    ax.set_ylabel(axis_label(results[0], "pitch_angle", units) + " (positive: nose down)")
    ax.set_title("Pitch of the body on its suspension and tyres")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


CALCULATOR = Calculator(
    "anti-squat",
    anti_squat,
    options={
        "ax": Option(
            "quantity",
            "acceleration",
            bounds=Bounds(-MAX_ACCELERATION, MAX_ACCELERATION),
            metavar="AX",
            default="1 g",
            help="Longitudinal acceleration of the reported pitch angle (negative: braking); "
            "the rows run from -|AX| to +|AX|.",
            broadcast=True,
        ),
    },
    needs=NEEDS,
    help="Anti-squat: equivalent trailing arm analysis of the side-view suspension geometry under drive and "
    "braking, and the body pitch per g (Gillespie ch. 7).",
    example="vdyn anti-squat vehicles/vdyn-ride-example.toml --ax 0.5g",
    figure=figure,
    batch=anti_squat_batch,
)
