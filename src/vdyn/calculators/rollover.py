"""``vdyn rollover``: quasi-static rollover thresholds, side loads and speeds on a curve with
a cross slope (Gillespie ch. 9, :mod:`vdyn.physics.rollover`).

The roll gradient of the suspended-vehicle threshold is the one ``understeer`` reports:
:func:`vdyn.physics.loads.roll_gradient` with the CG height above the roll axis interpolated
between the roll centres at the CG (:func:`vdyn.physics.loads.roll_axis_height_at_cg`).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from vdyn import G0
from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.needs import AXLE_LOAD_PAIR, Need, known, require
from vdyn.calculators.shared import RADIUS, SIGNED_AY, SPEEDS
from vdyn.options import MAX_SPEED, Bounds
from vdyn.physics import loads
from vdyn.physics import rollover as phys
from vdyn.physics.loads import mass_of_weight
from vdyn.plots import axis_label, mark_speed, panels, summary_value
from vdyn.result import Column, Result
from vdyn.units import display_size, display_unit, in_display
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


def _side_loads(mass, a_y, a_z, track, h):
    """Inner and outer side loads (N), NaN where the inner side has lifted (rolled over) or
    the weight is unknown (``mass`` None); and where the inner side has lifted."""
    lifted = phys.inner_side_lifted(a_y, a_z, track, h)
    if mass is None:
        nan = np.full(np.shape(lifted), np.nan)
        return nan, nan, lifted
    inner, outer = phys.side_loads(mass, a_y, a_z, track, h)
    return np.where(lifted, np.nan, inner), np.where(lifted, np.nan, outer), lifted


def _tracks_differ(v: Vehicle, options) -> bool:
    tf, tr = v.front.track, v.rear.track
    return tf is not None and tr is not None and bool(np.any(np.asarray(tf) != np.asarray(tr)))


#: What each formula uses: the thresholds and speeds only t and h; the axle loads only where
#: the tracks differ (the track at the CG); the side loads and the suspended threshold the
#: weight (mass.weight or both axle loads; without it they are empty with a note).
NEEDS = (
    Need("mass.cg_height"),
    Need("geometry.front_track"),
    Need("geometry.rear_track"),
    *AXLE_LOAD_PAIR,
    *(
        Need(f"mass.{end}_axle_load", when=_tracks_differ, why="for the track at the CG (the two tracks differ)")
        for end in ("front", "rear")
    ),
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
    """Quasi-static rollover thresholds, side loads and speeds (Gillespie ch. 9).

    The one-off run is the sweep's array form (:func:`rollover_batch`) at one point: one
    implementation, so a sweep and a single run cannot disagree."""
    return rollover_batch(
        vehicle, 1, speed=speed, radius=radius, cross_slope=cross_slope, target_ay=target_ay, speeds=speeds
    ).result(0)


def rollover_batch(
    vehicle: Vehicle,
    points: int,
    *,
    speed: float | None = None,
    radius: float | None = None,
    cross_slope: float | None = None,
    target_ay: float | None = None,
    speeds: list[float] | None = None,
):
    """:func:`rollover` of every point of a sweep at once (a :class:`~vdyn.result.SweepResult`): the vehicle's
    swept values are arrays of shape (points, 1); the same equations, rows and notes."""
    from vdyn.result import SweepResult

    require(vehicle, "rollover", NEEDS)
    wf, wr, h = vehicle.front.static_load, vehicle.rear.static_load, known(vehicle.cg_height)
    tf, tr = known(vehicle.front.track), known(vehicle.rear.track)
    notes: list[tuple[object, object]] = []
    speed = DEFAULT_SPEED if speed is None else speed
    radius = DEFAULT_RADIUS if radius is None else radius
    phi = cross_slope if cross_slope is not None else (vehicle.road_cross_slope or 0.0)
    target = target_ay or 0.0
    weight = vehicle.road_load.weight  # mass.weight or both axle loads
    split = wf is not None and wr is not None
    mass = None if weight is None else mass_of_weight(weight)
    if mass is None:
        notes.append((True, "the side loads need the weight (mass.weight, or both axle loads); left empty"))

    def one(x) -> np.ndarray:
        """A value per point, shape (points, 1)."""
        return np.broadcast_to(np.asarray(x, dtype=float), (points, 1))

    with np.errstate(all="ignore"):
        track = phys.effective_track(wf, wr, tf, tr) if split else tf  # equal tracks without the split (NEEDS)
        rigid = phys.rollover_threshold_g(track, h)
        kf, kr = vehicle.front.roll_stiffness, vehicle.rear.roll_stiffness
        rc_f, rc_r = vehicle.front.roll_center_height, vehicle.rear.roll_center_height
        gradient: Any = np.nan
        suspended: Any = np.nan
        if kf is None or kr is None:
            notes.append(
                (True, "rollover_threshold_suspended_g needs suspension.front_roll_stiffness and rear_roll_stiffness")
            )
        elif weight is None:
            notes.append((True, "rollover_threshold_suspended_g needs the weight (mass.weight, or both axle loads)"))
        elif not split and bool(np.any(np.asarray(rc_f) != np.asarray(rc_r))):
            notes.append(
                (
                    True,
                    "rollover_threshold_suspended_g needs both axle loads: the roll centres differ, so the roll "
                    "axis height at the CG depends on where the CG is",
                )
            )
        else:
            h_r = loads.roll_axis_height_at_cg(rc_f, rc_r, known(wr) / weight, 1.0) if split else rc_f
            gradient = one(loads.roll_gradient_per_g(weight, h - h_r, kf, kr))
            steady = np.isfinite(gradient)
            notes.append((~steady, "roll stiffness is less than W·h1: the body has no steady roll angle"))
            gradient = np.where(steady, gradient, np.nan)
            suspended = np.where(steady, phys.suspended_rollover_threshold_g(track, h, h_r, gradient), np.nan)

        a_c = speed**2 / radius
        a_y, a_z = phys.vehicle_accelerations(a_c, phi)
        inner, outer, lifted = _side_loads(mass, a_y, a_z, track, h)
        notes.append((lifted, "the inner side has lifted at --speed: the car rolls over (side loads empty)"))

        rc = one(phys.rollover_centripetal_g(rigid, phi))
        nan = np.isnan(rc)
        notes.append((nan, "no speed rolls the car over on this bank (1 − (t/2h)·tan φ ≤ 0)"))
        notes.append(
            (~nan & (rc <= 0), "the slope falls outward more steeply than atan(t/2h): the car tips over at rest")
        )
        rolls = ~nan & (rc > 0)
        v_roll = np.where(rolls, phys.rollover_speed(rc, radius), np.nan)
        roll_y, roll_z = phys.vehicle_accelerations(rc * G0, phi)  # at the threshold, in vehicle axes
        roll_y, roll_z = np.where(rolls, roll_y, np.nan), np.where(rolls, roll_z, np.nan)
        v_neutral = one(phys.neutral_speed(radius, phi))
        notes.append((~np.isfinite(v_neutral), "neutral speed is empty: a slope that falls outward balances no speed"))
        slope_for = one(phys.cross_slope_for(a_c, target))
        notes.append((~np.isfinite(slope_for), "no cross slope within ±90° gives --target-ay at --speed on --radius"))

        v = np.asarray(speeds if speeds is not None else DEFAULT_SPEEDS, dtype=float)
        n = v.size
        rows_y, rows_z = phys.vehicle_accelerations(v**2 / radius, phi)
        rows_in, rows_out, rows_lifted = _side_loads(mass, rows_y, rows_z, track, h)
        rows_ratio = np.where(rows_lifted, np.nan, phys.load_transfer_ratio(rows_y, rows_z, track, h))
        rows_lifted = np.broadcast_to(rows_lifted, (points, n))
        first = np.min(np.where(rows_lifted, v, np.inf), axis=1)
        texts = [
            f"rows from {f / KPH:g} km/h ({f / MPH:.4g} mph): the inner side has lifted (rolled over), side loads empty"
            if math.isfinite(f)
            else ""
            for f in first.tolist()
        ]
        notes.append((rows_lifted.any(axis=1), texts))
        rows = [
            v,
            v**2 / radius,
            rows_y * np.ones(n),
            rows_z * np.ones(n),
            rows_in * np.ones(n),
            rows_out * np.ones(n),
            rows_ratio * np.ones(n),
        ]

    def per_point(x) -> np.ndarray:
        return one(x).ravel()

    summary = [
        (Column("rollover_threshold", "acceleration_g"), per_point(rigid)),
        (Column("rollover_threshold_suspended", "acceleration_g"), per_point(suspended)),
        (Column("centrifugal_acceleration", "acceleration"), per_point(a_c)),
        (Column("lateral_acceleration", "acceleration"), per_point(a_y)),
        (Column("vertical_acceleration", "acceleration"), per_point(a_z)),
        (Column("inner_side_load", "force"), per_point(inner)),
        (Column("outer_side_load", "force"), per_point(outer)),
        (Column("rollover_speed", "speed"), per_point(v_roll)),
        (Column("rollover_lateral_acceleration", "acceleration"), per_point(roll_y)),
        (Column("rollover_vertical_acceleration", "acceleration"), per_point(roll_z)),
        (Column("neutral_speed", "speed"), per_point(v_neutral)),
        (Column("cross_slope_for_target", "angle"), per_point(slope_for)),
        (Column("track", "length"), per_point(track)),
        (Column("roll_gradient", "gradient_g"), per_point(gradient)),
        (Column("cross_slope", "angle"), per_point(phi)),
        (Column("speed", "speed"), per_point(speed)),
        (Column("radius", "length"), per_point(radius)),
        (Column("target_lateral_acceleration", "acceleration"), per_point(target)),
        # NHTSA's SSF = t/(2h), t the mean track (rollover_threshold_g uses the load-weighted one)
        (Column("static_stability_factor"), per_point(phys.static_stability_factor(tf, tr, h))),
    ]
    result = SweepResult("rollover", vehicle.name, vehicle.source, points, summary, COLUMNS, rows, n, notes)
    if points == 1 and n:  # the figure's curves: the side loads at PLOT_POINTS speeds over the rows' range
        dense = np.linspace(float(np.min(v)), float(np.max(v)), PLOT_POINTS)
        with np.errstate(all="ignore"):
            d_y, d_z = phys.vehicle_accelerations(dense**2 / radius, phi)
            d_in, d_out, _ = _side_loads(mass, d_y, d_z, track, h)
        result.plot_data = {
            "speed": dense,
            "inner": np.broadcast_to(np.asarray(d_in, dtype=float), (1, PLOT_POINTS))[0],
            "outer": np.broadcast_to(np.asarray(d_out, dtype=float), (1, PLOT_POINTS))[0],
        }
    return result


#: Speeds of the figure's curves (the rows' speeds would draw the side loads as a polyline that
#: stops a row short of the rollover speed)
PLOT_POINTS = 301


def _nan(values):
    return [float("nan") if v is None else v for v in values]


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): Side loads against speed on the
    curve, drawn at :data:`PLOT_POINTS` speeds over the rows' range, rollover speed marked
    (Gillespie ch. 9, 2-D model)."""
    fig, ax = panels(plt, ax, (1, 1), figsize=(7, 5))
    for r in results:
        d = r.plot_data
        if not d:
            continue
        v = in_display(d["speed"], "speed", units)
        line = ax.plot(v, in_display(d["outer"], "force", units), label=f"{r.vehicle}: outer side")[0]
        ax.plot(
            v,
            in_display(d["inner"], "force", units),
            color=line.get_color(),
            linestyle="--",
            label=f"{r.vehicle}: inner side",
        )
        mark_speed([ax], summary_value(r, "rollover_speed", units), "rollover", line.get_color(), ":", v)
    r0 = results[0]
    radius = in_display(r0.summary["radius"], "distance", units)
    ax.set_title(
        f"Side loads on R = {radius:.4g} {display_unit('distance', units)}, "
        f"cross slope {summary_value(r0, 'cross_slope', units):.3g} deg"
    )
    ax.set_xlabel(axis_label(r0, "speed", units))
    ax.set_ylabel(f"side load [{display_unit('force', units)}]")  # both sides' lines
    speeds = [in_display(r.plot_data["speed"], "speed", units) for r in results if r.plot_data]
    if speeds:
        ax.set_xlim(min(float(x[0]) for x in speeds), max(float(x[-1]) for x in speeds))
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


CALCULATOR = Calculator(
    "rollover",
    rollover,
    options={
        "speed": Option(
            "quantity",
            "speed",
            bounds=Bounds(0.0, MAX_SPEED),
            metavar="SPEED",
            default="100 km/h",
            help="Speed on the curve, unit optional (bare numbers km/h), e.g. 60mph.",
            broadcast=True,
        ),
        "radius": replace(RADIUS, default="100 m", broadcast=True),
        "cross-slope": Option(
            "quantity",
            "angle",
            keyword="cross_slope",
            bounds=Bounds(-math.pi / 4, math.pi / 4),
            metavar="ANGLE",
            default_note="road.cross_slope, else level",
            help="Cross slope within ±45°, + banks the road into the turn (bare numbers deg).",
            broadcast=True,
        ),
        "target-ay": Option(
            "quantity",
            "acceleration",
            keyword="target_ay",
            bounds=SIGNED_AY,
            metavar="AY",
            default="0 g",
            help="Lateral acceleration in vehicle axes that cross_slope_for_target_deg achieves, "
            "within ±3 g (bare numbers g).",
        ),
        "speeds": replace(
            SPEEDS,
            default="0:200:10 km/h",
            default_us="0:120:5 mph",
            help="Speeds of the rows >= 0: list or START:STOP:STEP, unit optional (bare numbers km/h).",
        ),
    },
    needs=NEEDS,
    help="Quasi-static rollover of the rigid and the suspended vehicle, side loads, rollover and balance speeds on a "
    "cross slope (Gillespie ch. 9).",
    example="vdyn rollover vehicles/gillespie-rwd-sedan.toml --speed 60mph --radius 300ft --cross-slope 3deg",
    figure=figure,
    batch=rollover_batch,
)
