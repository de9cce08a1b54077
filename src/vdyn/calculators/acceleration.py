"""``vdyn acceleration``: power-limited acceleration through the gears (Gillespie ch. 2)."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.needs import Need, known, require
from vdyn.calculators.shared import MU, SPEEDS
from vdyn.calculators.traction import own_configuration
from vdyn.options import MAX_SPEED, Bounds, default_range
from vdyn.physics import powertrain as phys
from vdyn.physics import traction as trac
from vdyn.physics.aero import air_drag_factor
from vdyn.plots import panels
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_size, quantity
from vdyn.vehicle import Vehicle

KPH, MPH = display_size("speed"), display_size("speed", "us")  # m/s
SPEED_STEP = 5 * KPH  # default rows: every 5 km/h
DEFAULT_SPEEDS = "0 to the top gear's redline speed in 5 km/h steps"
SPEED_BOUNDS = Bounds(0.0, MAX_SPEED)  # those of a typed --speeds
#: The runs' targets (m/s, m).
KPH_100, MPH_60, KPH_80, KPH_120, QUARTER = 100 * KPH, 60 * MPH, 80 * KPH, 120 * KPH, 400.0
POINTS = 2000  # quadrature speeds per phase of the run
ACCURACY = 1e-3  # s: a time that moves more than this when the quadrature is halved gets a note

GEAR_COLUMNS = [
    Column("gear", "count"),
    Column("overall_ratio"),
    Column("mass_factor"),
    Column("effective_inertia", "inertia"),
    Column("max_tractive_force", "force"),
    Column("speed_at_max_tractive_force", "speed"),
    Column("max_speed", "speed"),
    Column("gradeability", "percent"),
    Column("drivetrain_inertia", "inertia"),
    Column("shift_speed", "speed"),
]


def road_load(vehicle, weight: float | None, grade: float = 0.0):
    """The road load R(V) (N) of the vehicle, as a function of speed (m/s): rolling
    resistance, aerodynamic drag and grade (:func:`vdyn.physics.powertrain.road_load_force`).
    The one place the acceleration run reads the road load; no aero data means no drag, no
    rolling_resistance_coefficient no rolling resistance (contract §6)."""
    fr = vehicle.aero.rolling_resistance_coefficient or 0.0
    drag = air_drag_factor(vehicle.aero.air_density, vehicle.aero.drag_coefficient, vehicle.aero.frontal_area)
    w = weight or 0.0
    return lambda v: phys.road_load_force(v, w, fr, drag, grade)


def _traction(vehicle, mu, radius, notes):
    """The spec's own configuration's traction limit (N) and the level-ground gradeability
    it allows (tan theta), by Gillespie eqs 2-23 … 2-26 (:mod:`vdyn.physics.traction`); (inf,
    None) with a note when the spec lacks the data."""
    d = vehicle.driveline
    own = own_configuration(d)
    need = {
        "driveline.driven": d.driven,
        "road.mu": mu,
        "mass.cg_height": vehicle.cg_height,
        "geometry.wheelbase": vehicle.wheelbase,
        "mass.front_axle_load": vehicle.front.static_load,
        "mass.rear_axle_load": vehicle.rear.static_load,
    }
    shift = 0.0
    if own is not None and own.endswith("solid-open"):
        axle = "rear" if own.startswith("rwd") else "front"
        need.update(
            {
                f"geometry.{axle}_track": vehicle.axle(axle).track,
                "suspension.front_roll_stiffness": vehicle.front.roll_stiffness,
                "suspension.rear_roll_stiffness": vehicle.rear.roll_stiffness,
            }
        )
    absent = [k for k, v in need.items() if v is None]
    if absent:
        notes.append(f"no traction limit applied: it needs {', '.join(absent)}")
        return math.inf, None, own
    w = vehicle.weight
    fr = vehicle.aero.rolling_resistance_coefficient or 0.0
    h, L = vehicle.cg_height, vehicle.wheelbase
    if own == "awd":
        return mu * w, float(trac.gradeability(1.0, h, L, mu, rear=None, rolling_resistance=fr)), own
    rear = own.startswith("rwd")
    static = vehicle.rear.static_load if rear else vehicle.front.static_load
    if own.endswith("solid-open"):
        kf, kr = vehicle.front.roll_stiffness, vehicle.rear.roll_stiffness
        shift = trac.drive_torque_shift(
            radius, d.final_drive_ratio, vehicle.axle("rear" if rear else "front").track, kf if rear else kr, kf + kr
        )
    force = float(trac.max_tractive_force(w, static, h, L, mu, rear=rear, shift=shift))
    grade = float(trac.gradeability(static / w, h, L, mu, rear=rear, shift=shift, rolling_resistance=fr))
    if not math.isfinite(force):
        notes.append(f"no traction limit applied: the front axle lifts before the rear tyres saturate ({own})")
        return math.inf, None, own
    return force, grade if math.isfinite(grade) else None, own


def _drive_axle(vehicle: Vehicle) -> str:
    """The axle whose tyres' radius sets the road speed: the front for front drive, else the rear."""
    return "front" if vehicle.driveline.driven == "front" else "rear"


NEEDS = (
    Need("engine", present=lambda v: v.powertrain is not None and v.powertrain.engine is not None),
    Need("transmission.ratios", present=lambda v: v.powertrain is not None and v.powertrain.ratios is not None),
    Need("driveline.final_drive_ratio"),
    Need("tires.rolling_radius", present=lambda v: v.axle(_drive_axle(v)).tire.rolling_radius is not None),
)


def geared_car(vehicle: Vehicle, cap: float) -> tuple[phys.GearedCar, np.ndarray]:
    """The full-throttle car of ``vehicle`` (:class:`vdyn.physics.powertrain.GearedCar`) with the
    traction limit ``cap`` (N, inf for none), and each gear's drive-train inertia referred to
    the wheels (kg·m²): the acceleration run's car, also the engine limit of ``gg-diagram``
    and ``lap``. The spec has what :data:`NEEDS` asks."""
    p = vehicle.powertrain
    assert p is not None and p.engine is not None and p.ratios is not None
    assert p.inertias is not None and p.efficiencies is not None
    e = p.engine
    nf = known(vehicle.driveline.final_drive_ratio)
    radius = known(vehicle.axle(_drive_axle(vehicle)).tire.rolling_radius)
    weight = vehicle.weight
    mass = vehicle.mass
    wheels = p.drive_wheel_inertia + p.nondrive_wheel_inertia
    drivetrain = np.array(
        [
            float(phys.drivetrain_inertia(e.inertia, it, n, p.final_drive_inertia, nf, p.drive_wheel_inertia))
            for it, n in zip(p.inertias, p.ratios, strict=True)
        ]
    )
    rotating = drivetrain + p.nondrive_wheel_inertia  # every rotating part, referred to the wheels
    masses = tuple(mass + phys.equivalent_mass(rotating, radius)) if mass else (1.0,) * len(p.ratios)
    launch_inertia = (
        float(
            phys.drivetrain_inertia(0.0, p.inertias[0], p.ratios[0], p.final_drive_inertia, nf, p.drive_wheel_inertia)
        )
        + p.nondrive_wheel_inertia
    )
    coast_inertia = p.final_drive_inertia * nf**2 + wheels  # the engine and gearbox disconnected
    car = phys.GearedCar(
        curve_speeds=e.curve[0],
        curve_values=e.curve[1],
        kind=e.kind,
        idle_speed=e.idle_speed,
        redline=e.redline,
        ratios=p.ratios,
        efficiencies=p.efficiencies,
        final_drive_ratio=nf,
        final_drive_efficiency=p.final_drive_efficiency,
        tire_radius=radius,
        masses=masses,
        launch_mass=(mass or 1.0) + float(phys.equivalent_mass(launch_inertia, radius)),
        coast_mass=(mass or 1.0) + float(phys.equivalent_mass(coast_inertia, radius)),
        traction_limit=cap,
        traction_mass=(mass or 1.0) + float(phys.equivalent_mass(p.nondrive_wheel_inertia, radius)),
        weight=weight or 0.0,
        rolling_resistance_coefficient=vehicle.aero.rolling_resistance_coefficient or 0.0,
        drag_factor=air_drag_factor(vehicle.aero.air_density, vehicle.aero.drag_coefficient, vehicle.aero.frontal_area),
        shift_engine_speed=p.shift_speed,
        shift_time=p.shift_time,
    )
    return car, drivetrain


def acceleration(
    vehicle: Vehicle, *, mu: float | None = None, table: str | None = None, speeds: list[float] | None = None
) -> Result:
    """Tractive effort per gear, shift points, top speed, the full-throttle run and the
    gear table (Gillespie eqs 2-1 … 2-11, the traction limit of eqs 2-23 … 2-26 and where it
    governs: :func:`vdyn.physics.powertrain.drive_acceleration`)."""
    require(vehicle, "acceleration", NEEDS)
    p = vehicle.powertrain
    radius = known(vehicle.axle(_drive_axle(vehicle)).tire.rolling_radius)
    mu = mu if mu is not None else vehicle.road_mu
    notes: list[str] = []
    if vehicle.driveline.driven == "all" and vehicle.front.tire.rolling_radius not in (None, radius):
        notes.append("all-wheel drive on tyres of different radius: the rear tyres' radius is used")

    # require() refused a spec without an engine or gears
    assert p is not None and p.engine is not None and p.ratios is not None
    assert p.inertias is not None and p.efficiencies is not None
    e = p.engine
    weight = vehicle.weight
    mass = vehicle.mass
    if mass is None:
        notes.append(
            "the run, the mass factors and the gradeability need mass.front_axle_load and "
            "mass.rear_axle_load; left empty"
        )
    if vehicle.aero.drag_coefficient is None or vehicle.aero.frontal_area is None:
        notes.append("no aero.drag_coefficient and frontal_area: no aerodynamic drag")
    if vehicle.aero.rolling_resistance_coefficient is None:
        notes.append("no aero.rolling_resistance_coefficient: no rolling resistance")
    elif mass is None:
        notes.append("the rolling resistance needs the axle loads: left out of the road load")
    cap, cap_grade, own = _traction(vehicle, mu, radius, notes)
    resist = road_load(vehicle, weight)

    car, drivetrain = geared_car(vehicle, cap)
    masses = car.masses
    rotating = drivetrain + p.nondrive_wheel_inertia  # every rotating part, referred to the wheels
    if table != "gears" and speeds is None:  # the default rows, bounded like typed ones, before any work
        top_gear_redline = car.speed_range(car.gears - 1)[1]
        speeds = default_range(top_gear_redline, SPEED_STEP, "speed", "speeds", DEFAULT_SPEEDS, SPEED_BOUNDS)
    shifts = car.shift_speeds()
    limits = [car.gear_max_speed(k) for k in range(car.gears)]

    # -- gear table ---------------------------------------------------------------------------
    gear_rows = []
    curve_speeds = np.asarray(e.curve[0])
    fr = vehicle.aero.rolling_resistance_coefficient or 0.0
    for k in range(car.gears):
        n = car.overall_ratio(k)
        # the maximum of a piecewise-linear torque (or power) table lies at a table point or an end
        ends = np.array([e.idle_speed, e.redline])
        w = np.sort(np.clip(np.concatenate((curve_speeds, ends)), e.idle_speed, e.redline))
        w = w[np.concatenate(([True], w[1:] != w[:-1]))]  # distinct (np.unique would import numpy.ma: ~12 ms)
        forces = car.engine_force(k, phys.road_speed(w, n, radius))
        i = int(np.nanargmax(forces))
        grade = None
        if mass is not None:
            lo, hi = car.speed_range(k)
            v = np.linspace(lo, hi, 2001)
            net = float(np.nanmax(car.engine_force(k, v) - car.drag_factor * v**2))  # steady speed: less the drag
            g_power = float(phys.grade_for_force(net, weight, fr))
            g = [x for x in (g_power, cap_grade) if x is not None and math.isfinite(x)]
            grade = max(min(g), 0.0) if g else None
        gear_rows.append(
            [
                k + 1,
                n,
                finite_or_none(masses[k] / mass) if mass else None,
                float(rotating[k]),
                finite_or_none(forces[i]),
                float(phys.road_speed(w[i], n, radius)),
                finite_or_none(limits[k][0]),
                grade,
                float(drivetrain[k]),
                finite_or_none(shifts[k]),
            ]
        )
        if mass is not None and grade is None:
            notes.append(
                f"gear {k + 1}: no gradeability (the drive could hold the car on any grade, and no traction limit)"
            )

    # -- top speed ------------------------------------------------------------------------------
    top = max((v for v, _ in limits if math.isfinite(v)), default=None)
    top_gear = next((k + 1 for k, (v, _) in enumerate(limits) if v == top), None) if top is not None else None
    limited_by = limits[top_gear - 1][1] if top_gear else None
    if top is None:
        notes.append("no top speed: the road load exceeds the tractive force in every gear")

    # -- the run --------------------------------------------------------------------------------
    times = dict.fromkeys(("0_100", "0_60", "80_120", "400"))
    run = None
    if mass is not None:
        run, end_gear = car.run(POINTS)
        coarse, _ = car.run(POINTS // 2)

        def targets(r):
            t, v, x, _ = r
            t80, t120 = phys.time_to_speed(t, v, KPH_80), phys.time_to_speed(t, v, KPH_120)
            return {
                "0_100": phys.time_to_speed(t, v, KPH_100),
                "0_60": phys.time_to_speed(t, v, MPH_60),
                "80_120": t120 - t80,
                "400": phys.time_to_distance(t, x, QUARTER),
            }

        times, check = targets(run), targets(coarse)
        worst = max((abs(times[k] - check[k]) for k in times if math.isfinite(times[k])), default=0.0)
        if worst > ACCURACY:
            notes.append(f"the run's times are accurate to about {worst:.2g} s (quadrature halved)")
        reached = float(np.max(run[1]))
        for key, name, what in (
            ("0_100", "0_100_kph", "100 km/h"),
            ("0_60", "0_60_mph", "60 mph"),
            ("80_120", "80_120_kph", "120 km/h"),
            ("400", "400_m", "400 m"),
        ):
            if not math.isfinite(times[key]):
                notes.append(
                    f"time_{name}_s: {what} not reached (the run tops out at {reached / KPH:.4g} km/h "
                    f"in gear {end_gear})"
                )
        if math.isfinite(cap):
            _traction_note(car, run, cap, own, mu, notes)

    # -- rows -----------------------------------------------------------------------------------
    if table == "gears":
        columns, rows = GEAR_COLUMNS, gear_rows
    else:
        columns, rows = _speed_rows(car, shifts, speeds, mass)
    summary = [
        (Column("top_speed", "speed"), finite_or_none(top)),
        (Column("top_speed_limited_by", "text"), limited_by),
        (Column("top_speed_gear", "count"), top_gear),
        (Column("time_0_100_kph", "time"), finite_or_none(times["0_100"])),
        (Column("time_0_60_mph", "time"), finite_or_none(times["0_60"])),
        (Column("time_80_120_kph", "time"), finite_or_none(times["80_120"])),
        (Column("time_400_m", "time"), finite_or_none(times["400"])),
        (Column("traction_limit", "force"), finite_or_none(cap)),
        (Column("max_tractive_force", "force"), gear_rows[0][4]),
        (Column("speed_at_max_tractive_force", "speed"), gear_rows[0][5]),
        (Column("first_gear_effective_inertia", "inertia"), gear_rows[0][3]),
    ]
    plot: dict[str, Any] = {
        "gears": [_gear_curve(car, k) for k in range(car.gears)],
        "traction_limit": finite_or_none(cap),
    }
    v_plot = np.linspace(0.0, max(car.speed_range(car.gears - 1)[1], top or 0.0), 200)
    plot["road_load"] = (v_plot, resist(v_plot)) if mass is not None else None
    return Result("acceleration", vehicle.name, vehicle.source, summary, columns, rows, notes, plot_data=plot)


#: Speeds of each gear's curve in the figure, idle to redline (the engine map's points added)
PLOT_POINTS = 200


def _gear_curve(car, k):
    """Gear k's tractive force at :data:`PLOT_POINTS` road speeds from idle to redline and at
    the road speed of each of the engine map's points between: the map is interpolated
    piecewise-linearly between its points (contract §6), so the curve's corners are drawn
    where the map puts them (its tabulated peak among them), not cut off between samples."""
    lo, hi = car.speed_range(k)
    points = phys.road_speed(np.asarray(car.curve_speeds, dtype=float), car.overall_ratio(k), car.tire_radius)
    v = np.union1d(np.linspace(lo, hi, PLOT_POINTS), points[(points > lo) & (points < hi)])
    return v, car.engine_force(k, v)


def _traction_note(car, run, cap, own, mu, notes):
    """Where on the run the traction limit governs (the engine could give more)."""
    t, v, _, gears = run
    limited = np.zeros(v.shape, dtype=bool)
    launch = (gears == 1) & (v < car.speed_range(0)[0])
    for k in range(car.gears):
        sel = (gears == k + 1) & ~launch
        limited[sel] = car.traction_governs(k, v[sel])
    limited[launch] = car.traction_governs(0, v[launch], launch=True)
    if not limited.any():
        notes.append(f"the traction limit ({own}, mu = {mu:g}: {cap:.0f} N) never governs: the engine is the limit")
        return
    used = sorted({int(g) for g in gears[limited]})
    notes.append(
        f"the traction limit ({own}, mu = {mu:g}: {cap:.0f} N) governs up to "
        f"{float(np.max(v[limited])) / KPH:.4g} km/h (gear {', '.join(map(str, used))})"
    )


def _speed_rows(car, shifts, speeds, mass):
    """The tractive-effort–speed diagram: per speed, the gear the run uses, its engine speed,
    the tractive force at the ground, the road load and the acceleration
    (:func:`vdyn.physics.powertrain.drive_acceleration`), then every gear's engine-map force."""
    top = car.speed_range(car.gears - 1)[1]
    v = np.asarray(speeds, dtype=float)
    columns = [
        Column("speed", "speed"),
        Column("gear", "count"),
        Column("engine_speed", "rotational_speed"),
        Column("tractive_force", "force"),
        Column("road_load", "force"),
        Column("acceleration", "acceleration"),
    ]
    columns += [Column(f"tractive_force_gear_{k + 1}", "force") for k in range(car.gears)]
    starts = np.concatenate(([0.0], shifts[:-1]))
    per_gear = np.array([car.engine_force(k, v) for k in range(car.gears)])
    rows = []
    launch_end = car.speed_range(0)[0]
    for i, speed in enumerate(v):
        k = int(np.searchsorted(starts, speed, side="right")) - 1
        if speed > top * (1 + 1e-12):
            k = -1
        load = float(car.road_load(speed))
        force = rpm = accel = None
        if k >= 0 and speed < launch_end:
            rpm = car.idle_speed
            force = min(car.clutch_force(), car.traction_limit)
            if mass is not None:
                accel = float(car.launch_acceleration(speed))
        elif k >= 0:
            rpm = float(phys.engine_speed(speed, car.overall_ratio(k), car.tire_radius))
            force = float(car.force(k, speed))
            if mass is not None:
                accel = float(car.acceleration(k, speed))
        if accel is not None:  # the ground force: the inertia of what the engine spins up is known
            force = float(phys.ground_force(accel, load, car.traction_mass))
        rows.append(
            [
                float(speed),
                k + 1 if k >= 0 else None,
                finite_or_none(rpm),
                finite_or_none(force),
                load,
                finite_or_none(accel),
                *(finite_or_none(f) for f in per_gear[:, i]),
            ]
        )
    return columns, rows


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): The tractive effort-speed
    diagram (Gillespie Fig. 2.4): each gear's tractive force from the engine map against road
    speed, the road load and the traction limit."""
    speed, force = quantity("speed").display(units), quantity("force").display(units)
    fig, ax = panels(plt, ax, (1, 1), figsize=(7, 6))
    for r in results:
        d = r.plot_data
        if not d:
            continue
        color = None
        for k, (v, f) in enumerate(d["gears"]):
            f = np.where(np.isfinite(f), f, np.nan)
            line = ax.plot(
                np.asarray(v) / speed.size,
                f / force.size,
                color=color,
                label=f"{r.vehicle}: tractive effort, gears 1–{len(d['gears'])}" if k == 0 else None,
            )[0]
            color = line.get_color()
            ax.annotate(
                str(k + 1),
                (float(v[0]) / speed.size, float(f[0]) / force.size),
                xytext=(2, 2),
                textcoords="offset points",
                color=color,
                fontsize=8,
            )
        if d.get("road_load") is not None:
            v, load = d["road_load"]
            ax.plot(
                np.asarray(v) / speed.size,
                np.asarray(load) / force.size,
                color=color,
                linestyle="--",
                label=f"{r.vehicle}: road load",
            )
        if d.get("traction_limit") is not None:
            ax.axhline(
                d["traction_limit"] / force.size, color=color, linestyle=":", label=f"{r.vehicle}: traction limit"
            )
    ax.set_xlabel(f"speed [{speed.label}]")
    ax.set_ylabel(f"tractive force [{force.label}]")
    ax.set_title("Tractive effort per gear (Gillespie Fig. 2.4)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    # under the axes, clear of the curves (the first gear's peak reaches the top corners)
    ax.legend(
        fontsize=8,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.13),
        title="the engine map is linear between its points: the curves' corners",
        title_fontsize=7,
    )
    return fig


CALCULATOR = Calculator(
    "acceleration",
    acceleration,
    options={
        "mu": replace(MU, help="Road peak friction of the traction limit, 0.01 to 3; overrides road.mu."),
        "table": Option(
            "choice",
            choices=("speeds", "gears"),
            metavar="speeds|gears",
            default="speeds",
            help="Rows: speeds (the tractive-effort diagram) or gears (one row per gear).",
        ),
        "speeds": replace(
            SPEEDS,
            default_note="0 to the top gear's redline speed in 5 km/h steps",
            help="Speeds of the rows, >= 0: list or START:STOP:STEP, unit optional (bare numbers km/h).",
        ),
    },
    needs=NEEDS,
    help="Power-limited acceleration through the gears: tractive effort, effective mass, shift points, top speed, "
    "0-100 km/h and 400 m times, traction capped (Gillespie ch. 2).",
    example="vdyn acceleration vehicles/bma4723-drivetrain-problem.toml --table gears",
    figure=figure,
)
