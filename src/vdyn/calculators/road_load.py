"""``vdyn road-load``: aerodynamic forces and moments in a wind, rolling resistance, grade,
total road load and its power per speed; coast-down from a speed (Gillespie ch. 4 and ch. 3)."""

from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np

from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.needs import Need, require
from vdyn.calculators.shared import SPEED, SPEEDS
from vdyn.errors import InputError, OptionError, Problem
from vdyn.options import MAX_SPEED, Bounds
from vdyn.physics import road_load as phys
from vdyn.physics.aero import air_drag_factor
from vdyn.physics.loads import mass_of_weight
from vdyn.plots import axis_label, panels
from vdyn.result import Column, Result
from vdyn.spec.rules import ROLLING_RESISTANCE_MAX
from vdyn.units import display_size, in_display
from vdyn.vehicle import Vehicle


def kph(speed: float) -> float:
    """A speed (m/s) in km/h, for messages."""
    return speed / display_size("speed")


COLUMNS = [
    Column("speed", "speed"),
    Column("air_speed", "speed"),
    Column("drag_force", "force"),
    Column("lift_force", "force"),
    Column("side_force", "force"),
    Column("rolling_resistance", "force"),
    Column("grade_force", "force"),
    Column("road_load", "force"),
    Column("road_load_power", "power"),
    Column("pitching_moment", "torque"),
    Column("yawing_moment", "torque"),
    Column("rolling_moment", "torque"),
    Column("aerodynamic_yaw_angle", "angle"),
    Column("rolling_resistance_coefficient"),
    Column("dynamic_pressure", "dynamic_pressure"),
]


def _weight_wanted(always: bool):
    """When the weight is needed: always (a stop), or for rolling resistance and grade."""

    def when(v: Vehicle, options) -> bool:
        return v.road_load.weight is None and (
            always or v.aero.rolling_resistance_coefficient is not None or v.road_load.grade != 0.0
        )

    return when


def weight_needs(always: bool) -> tuple[Need, ...]:
    """The weight's rows: ``mass.weight`` when neither axle load is given, else the missing one."""
    wanted = _weight_wanted(always)
    front, rear = (lambda v: v.front.static_load is None), (lambda v: v.rear.static_load is None)
    return (
        Need("mass.weight", when=lambda v, o: wanted(v, o) and front(v) and rear(v)),
        Need("mass.front_axle_load", when=lambda v, o: wanted(v, o) and front(v) and not rear(v)),
        Need("mass.rear_axle_load", when=lambda v, o: wanted(v, o) and rear(v) and not front(v)),
    )


def _lift_pair(v: Vehicle) -> bool:
    return v.road_load.lift_coefficient_front is not None and v.road_load.lift_coefficient_rear is not None


def _moments(v: Vehicle, options) -> bool:
    """A moment coefficient (or a front lift, which makes one) that needs a reference length."""
    rl = v.road_load
    return any(
        c is not None
        for c in (
            rl.pitching_moment_coefficient,
            rl.yawing_moment_coefficient,
            rl.rolling_moment_coefficient,
            rl.lift_coefficient_front,
        )
    )


def _coefficients(v: Vehicle, options) -> bool:
    """Some aerodynamic coefficient is given, which needs the frontal area."""
    rl = v.road_load
    return _moments(v, options) or any(
        c is not None for c in (v.aero.drag_coefficient, rl.lift_coefficient, rl.side_force_coefficient)
    )


#: The aerodynamic rows: a reference length (the wheelbase by default) for the moments and
#: the front/rear lift pair, the frontal area for any coefficient.
AERO_NEEDS = (
    Need("geometry.wheelbase", when=_moments, present=lambda v: v.road_load.reference_length is not None),
    Need("geometry.wheelbase", when=lambda v, o: _lift_pair(v)),
    Need("aero.frontal_area", when=_coefficients),
)
NEEDS = (*weight_needs(always=False), *AERO_NEEDS)


def check_rolling_resistance(vehicle: Vehicle, model: RoadLoadModel, top_speed: float) -> None:
    """Refuse a run whose speed-dependent f_r exceeds :data:`~vdyn.spec.rules.ROLLING_RESISTANCE_MAX`
    at its fastest speed (f_r rises with speed: the coefficients are not negative), naming the
    speed term's key: Gillespie's formula extrapolated far beyond road speeds."""
    if model.f_o is None or np.all(np.asarray(model.constant_rolling)):
        return
    fr = float(np.max(model.rolling_coefficient(np.array([abs(top_speed)]))))
    if fr > ROLLING_RESISTANCE_MAX:
        term = "speed" if np.any(np.asarray(model.f_s) > 0) else "linear"
        raise InputError(
            vehicle.source,
            [
                Problem(
                    f"aero.rolling_resistance_{term}_coefficient",
                    f"f_r = f_o + f_1·(V/100 mph) + 3.24·f_s·(V/100 mph)^2.5 reaches {fr:.4g} at "
                    f"{kph(top_speed):g} km/h (expected at most {ROLLING_RESISTANCE_MAX:g}, the bound of "
                    "aero.rolling_resistance_coefficient, at every speed of the run: the speed terms are fits to "
                    "road speeds; lower the coefficients or the speeds)",
                )
            ],
        )


def _or_zero(x):
    """A coefficient the spec may leave out (None: none), as a number or array."""
    return 0.0 if x is None else x


class RoadLoadModel:
    """The road-load forces of one vehicle as functions of speed (SI), from its spec data.

    Coefficients left out are none (0), as the contract says; what an absent key removes is
    listed in :attr:`absent`. Used by ``road-load`` and ``stopping``, whose tables
    (:data:`NEEDS`, :func:`weight_needs`) hold what it needs. A swept value is an array of
    shape (points, 1) (a :class:`~vdyn.result.SweepResult`), and so is every force that depends on it.
    """

    def __init__(self, v: Vehicle):
        rl = v.road_load
        a = v.aero
        self.weight = rl.weight  # None only for road-load without rolling resistance and grade
        self.grade = rl.grade
        self.density = a.air_density
        self.f_o = a.rolling_resistance_coefficient
        self.f_1 = _or_zero(rl.rolling_resistance_linear_coefficient)
        self.f_s = _or_zero(rl.rolling_resistance_speed_coefficient)
        self.cd = a.drag_coefficient
        lift_front, lift_rear = rl.lift_coefficient_front, rl.lift_coefficient_rear
        self.cl = lift_front + lift_rear if lift_front is not None and lift_rear is not None else rl.lift_coefficient
        self.cs = rl.side_force_coefficient
        self.cym, self.crm = rl.yawing_moment_coefficient, rl.rolling_moment_coefficient
        self.length = rl.reference_length
        self.cpm = rl.pitching_moment_coefficient
        if lift_front is not None and lift_rear is not None:
            # PM about the mid-wheelbase = (L_f − L_r)·L_wb/2 = q·A·L·C_PM.
            wheelbase = v.wheelbase
            if wheelbase is not None and self.length is not None:
                self.cpm = (lift_front - lift_rear) / 2 * wheelbase / self.length
        self.area = a.frontal_area
        #: the two big road loads the spec leaves out (the others are zero for most cars)
        self.absent = [name for name, c in (("drag", self.cd), ("rolling resistance", self.f_o)) if c is None]

    def take(self, start: int, stop: int) -> RoadLoadModel:
        """The model of the points ``start:stop`` of a sweep (values of shape (points, 1) cut)."""
        part = copy.copy(self)
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray) and value.ndim == 2:
                setattr(part, name, value[start:stop])
        return part

    @property
    def mass(self):
        return None if self.weight is None else mass_of_weight(self.weight)

    def required_mass(self):
        """M (kg) where the command required the weight (its ``require()`` has passed)."""
        if self.weight is None:
            raise RuntimeError("the weight was required but is missing")
        return mass_of_weight(self.weight)

    @property
    def drag_factor(self):
        """½ρC_D·A (N/(m/s)²), 0 without drag data."""
        return air_drag_factor(self.density, self.cd, self.area)

    @property
    def constant_rolling(self):
        """f_r does not depend on speed (per point where f_1 or f_s is swept)."""
        return (np.asarray(self.f_1) == 0.0) & (np.asarray(self.f_s) == 0.0)

    def rolling_coefficient(self, speed):
        if self.f_o is None:
            return np.zeros_like(np.asarray(speed, dtype=float))
        return phys.rolling_resistance_coefficient(speed, self.f_o, self.f_1, self.f_s)

    def rolling(self, speed):
        if self.weight is None:  # then there is no rolling resistance
            return np.zeros_like(np.asarray(speed, dtype=float))
        return phys.rolling_resistance(self.weight, self.rolling_coefficient(speed), self.grade)

    def grade_force(self):
        return 0.0 if self.weight is None else phys.grade_force(self.weight, self.grade)

    def _air(self, speed, wind, wind_angle):
        vx, vy = phys.relative_wind(speed, wind, wind_angle)
        air = phys.air_speed(vx, vy)
        return vx, vy, air, phys.dynamic_pressure(self.density, air)

    def drag(self, speed, wind=0.0, wind_angle=0.0):
        """The drag (N) at ground speeds ``speed``: :meth:`aero`'s ``"drag"`` alone."""
        vx, _, _, q = self._air(speed, wind, wind_angle)
        return phys.drag_force(q, _or_zero(self.cd), _or_zero(self.area), vx)

    def aero(self, speed, wind=0.0, wind_angle=0.0) -> dict:
        """Air speed, yaw angle and every aerodynamic force and moment at ground speeds ``speed``."""
        vx, vy, air, q = self._air(speed, wind, wind_angle)
        beta = phys.aerodynamic_yaw_angle(vx, vy)
        area = _or_zero(self.area)
        length = _or_zero(self.length)

        def moment(c, yawed=False):
            if c is None:
                return np.zeros_like(q)
            return phys.aerodynamic_moment(q, c * phys.effective_yaw_angle(beta) if yawed else c, area, length)

        return {
            "air_speed": air,
            "dynamic_pressure": q,
            "yaw": beta,
            "drag": phys.drag_force(q, _or_zero(self.cd), area, vx),
            "lift": phys.lift_force(q, _or_zero(self.cl), area),
            "side": phys.side_force(q, _or_zero(self.cs), area, beta),
            "pitch": moment(self.cpm),
            "yaw_moment": moment(self.cym, True),
            "roll": moment(self.crm, True),
        }

    def retarding(self, wind=0.0, wind_angle=0.0, extra=0.0, drag=True):
        """F(V) (N): the forces against the motion at ground speed V, plus ``extra`` (brakes)."""

        def force(v):
            f = self.rolling(v) + self.grade_force() + extra
            return f + self.drag(v, wind, wind_angle) if drag else f

        return force

    def stops(self, initial, final=0.0, *, wind=0.0, wind_angle=0.0, extra=0.0, drag=True):
        """(times s, distances m) from each of the ``initial`` speeds down to ``final``:
        Gillespie eq. 3-10's closed forms in still air with a constant f_r, else the numerical
        integral. Arrays (initial speeds,), or (points, initial speeds) where a swept value
        enters; ``extra`` (brakes) a number or an array (points, 1)."""
        v0 = np.asarray(initial, dtype=float)
        closed = np.asarray(self.constant_rolling & (wind == 0.0))
        out = []
        if closed.any():
            f0 = self.rolling(0.0) + self.grade_force() + extra
            c = self.drag_factor if drag else 0.0
            mass = self.required_mass()
            out.append(
                (phys.stop_time_closed(mass, f0, c, v0, final), phys.stop_distance_closed(mass, f0, c, v0, final))
            )
        if not closed.all():
            force = self.retarding(wind, wind_angle, extra, drag)
            pairs = [phys.stop_integrals(self.required_mass(), force, v, final) for v in v0.tolist()]
            out.append(tuple(np.stack(np.broadcast_arrays(*(p[k] for p in pairs)), axis=-1) for k in (0, 1)))
        if len(out) == 1:
            return out[0]
        return tuple(np.where(closed, a, b) for a, b in zip(out[0], out[1], strict=True))

    def stops_by_chunk(self, points: int, initial, final=0.0, **kw):
        """:meth:`stops` of every point of a sweep, a few hundred points at a time where the
        numerical integral runs (its arrays are (points, 1024) per speed)."""
        if points <= CHUNK or np.asarray(self.constant_rolling & (kw.get("wind", 0.0) == 0.0)).all():
            return self.stops(initial, final, **kw)
        extra = kw.pop("extra", 0.0)
        parts = []
        for start in range(0, points, CHUNK):
            stop = min(start + CHUNK, points)
            part_extra = extra[start:stop] if isinstance(extra, np.ndarray) and extra.ndim == 2 else extra
            t, x = self.take(start, stop).stops(initial, final, extra=part_extra, **kw)
            shape = (stop - start, np.size(initial))
            parts.append((np.broadcast_to(t, shape), np.broadcast_to(x, shape)))
        return np.vstack([p[0] for p in parts]), np.vstack([p[1] for p in parts])


#: Points whose numerical stop integrals are evaluated at once (arrays of CHUNK × 1024).
CHUNK = 256


def road_load(
    vehicle: Vehicle, *, speeds: list[float], wind: float, wind_angle: float, speed: float, coast_to: float
) -> Result:
    """Road-load forces per ground speed (Gillespie ch. 4) in a wind of ``wind`` m/s against the
    car from ``wind_angle`` rad; summary at ``speed`` with the coast-down to ``coast_to`` (SI;
    the defaults are the registry's, :mod:`vdyn.runner`).

    The one-off run is the sweep's array form (:func:`road_load_batch`) at one point: one
    implementation, so a sweep and a single run cannot disagree."""
    return road_load_batch(
        vehicle, 1, speeds=speeds, wind=wind, wind_angle=wind_angle, speed=speed, coast_to=coast_to
    ).result(0)


def road_load_batch(
    vehicle: Vehicle,
    points: int,
    *,
    speeds: list[float],
    wind: float,
    wind_angle: float,
    speed: float,
    coast_to: float,
):
    """:func:`road_load` of every point of a sweep at once (a :class:`~vdyn.result.SweepResult`): the vehicle's
    swept values are arrays of shape (points, 1); the same equations, rows and notes."""
    from vdyn.result import SweepResult

    require(vehicle, "road-load", NEEDS)
    model = RoadLoadModel(vehicle)
    check_rolling_resistance(vehicle, model, max([speed, *speeds]))
    if coast_to >= speed:
        raise OptionError(
            "coast-to", f"not below --speed (given {kph(coast_to):g} km/h, expected less than {kph(speed):g} km/h)"
        )

    def loads(v):
        aero = model.aero(v, wind, wind_angle)
        rolling = model.rolling(v)
        grade = model.grade_force() + np.zeros_like(v)
        total = phys.road_load(rolling, aero["drag"], grade)
        return aero, rolling, grade, total, phys.road_load_power(total, v)

    v = np.asarray(speeds, dtype=float)
    n = v.size
    aero, rolling, grade, total, power = loads(v)
    fr = model.rolling_coefficient(v)

    def row(x) -> np.ndarray:
        """A column over the rows: (rows,), or (points, rows) where a swept value enters."""
        x = np.asarray(x, dtype=float)
        return np.broadcast_to(x, np.broadcast_shapes(x.shape, (n,)))

    columns = (v, aero["air_speed"], aero["drag"], aero["lift"], aero["side"], rolling, grade, total, power)
    rows = [row(x) for x in columns] + [row(aero[k]) for k in ("pitch", "yaw_moment", "roll", "yaw")]
    rows += [row(fr), row(aero["dynamic_pressure"])]

    def one(x) -> np.ndarray:
        """A value per point, shape (points,)."""
        return np.broadcast_to(np.asarray(x, dtype=float), (points, 1)).ravel()

    notes: list[tuple[object, str]] = []
    if model.absent:
        notes.append((True, f"not in the spec, so none: {', '.join(model.absent)}"))
    a1, r1, g1, t1, p1 = loads(np.array([speed]))
    if model.weight is None:
        time = distance = decel = np.full(points, np.nan)
        notes.append((True, "the coast-down needs the weight (mass.weight, or both axle loads); left empty"))
    else:
        with np.errstate(all="ignore"):
            t, x = model.stops_by_chunk(points, [speed], coast_to, wind=wind, wind_angle=wind_angle)
            time, distance = one(t), one(x)
            decel = one(t1) / one(model.required_mass())
        never = ~np.isfinite(time)
        still = np.broadcast_to(np.asarray(model.grade) >= 0, (points, 1)).ravel() & (model.f_o is None)
        start = f"the car never coasts down to {kph(coast_to):g} km/h from {kph(speed):g} km/h: "
        end = "; coast-down time and distance left empty"
        notes.append((never & still, start + "the road load vanishes at low speed (no rolling resistance)" + end))
        notes.append(
            (
                never & ~still,
                start
                + "the road load is not positive all the way down (a tail wind or a downhill grade drives the car)"
                + end,
            )
        )
    summary = [
        (Column("speed", "speed"), one(speed)),
        (Column("air_speed", "speed"), one(a1["air_speed"])),
        (Column("dynamic_pressure", "dynamic_pressure"), one(a1["dynamic_pressure"])),
        (Column("drag_force", "force"), one(a1["drag"])),
        (Column("lift_force", "force"), one(a1["lift"])),
        (Column("side_force", "force"), one(a1["side"])),
        (Column("rolling_resistance", "force"), one(r1)),
        (Column("grade_force", "force"), one(g1)),
        (Column("road_load", "force"), one(t1)),
        (Column("road_load_power", "power"), one(p1)),
        (Column("drag_area", "area"), one(_or_zero(model.cd) * _or_zero(model.area))),
        (Column("air_density", "density"), one(model.density)),
        (Column("coast_down_end_speed", "speed"), one(coast_to)),
        (Column("coast_down_time", "time"), time),
        (Column("coast_down_distance", "distance"), distance),
        (Column("coast_down_deceleration", "acceleration"), decel),
    ]
    result = SweepResult("road-load", vehicle.name, vehicle.source, points, summary, COLUMNS, rows, n, notes)
    if points == 1 and n:  # the figure's curves: the same loads at PLOT_POINTS speeds over the rows' range
        dense = np.linspace(float(np.min(v)), float(np.max(v)), PLOT_POINTS)
        d_aero, d_rolling, d_grade, d_total, d_power = loads(dense)
        curves = {"drag": d_aero["drag"], "rolling": d_rolling, "grade": d_grade, "total": d_total, "power": d_power}
        result.plot_data = {"speed": dense}
        for k, x in curves.items():
            result.plot_data[k] = np.broadcast_to(np.asarray(x, dtype=float), (1, PLOT_POINTS))[0]
    return result


#: Speeds of the figure's curves (the rows' speeds would draw a parabola as a polyline)
PLOT_POINTS = 301


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): Road-load components and road-
    load power vs speed (Gillespie ch. 4 "Total Road Loads"), each drawn at
    :data:`PLOT_POINTS` speeds over the rows' range."""
    fig, (top, bottom) = panels(plt, ax, (2, 1), figsize=(7, 7), sharex=True)
    drawn: dict[str, str] = {}
    for r in results:
        d = r.plot_data
        if not d:
            continue
        v = in_display(d["speed"], "speed", units)
        line = top.plot(v, in_display(d["total"], "force", units), label=f"{r.vehicle}: total")[0]
        color = line.get_color()
        for name, style, text in (("drag", "--", "drag"), ("rolling", ":", "rolling"), ("grade", "-.", "grade")):
            values = in_display(d[name], "force", units)
            if np.any(values != 0):
                top.plot(v, values, color=color, linestyle=style, linewidth=1, label=f"{r.vehicle}: {text}")
                drawn[text] = {"--": "dashed", ":": "dotted", "-.": "dash-dot"}[style]
        bottom.plot(v, in_display(d["power"], "power", units), color=color, label=r.vehicle)
    top.set_ylabel(axis_label(results[0], "road_load", units))
    names = {"drag": "drag", "rolling": "rolling resistance", "grade": "grade"}
    parts = ", ".join(f"{how}: {names[what]}" for what, how in drawn.items())
    top.set_title("Road load" + (f" ({parts})" if parts else ""))  # the lines it has, no other
    bottom.set_ylabel(axis_label(results[0], "road_load_power", units))
    bottom.set_xlabel(axis_label(results[0], "speed", units))
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return fig


CALCULATOR = Calculator(
    "road-load",
    road_load,
    options={
        "speeds": replace(
            SPEEDS,
            default="0:200:10 km/h",
            default_us="0:120:5 mph",
            help="Ground speeds >= 0: list or START:STOP:STEP, unit optional (bare numbers km/h).",
        ),
        "wind": Option(
            "quantity",
            "speed",
            bounds=Bounds(-MAX_SPEED, MAX_SPEED),
            metavar="SPEED",
            default="0 km/h",
            help="Wind speed against the car, head wind positive, tail wind negative "
            "(--wind=-25mph), unit optional (bare numbers km/h).",
        ),
        "wind-angle": Option(
            "quantity",
            "angle",
            keyword="wind_angle",
            bounds=Bounds(-math.pi, math.pi),
            metavar="DEG",
            default="0 deg",
            help="Wind direction from straight ahead, positive from the right, -180 to 180 deg.",
        ),
        "speed": replace(
            SPEED,
            default="100 km/h",
            help="Speed of the summary's values and start of the coast-down.",
        ),
        "coast-to": Option(
            "quantity",
            "speed",
            keyword="coast_to",
            bounds=Bounds(0.0, MAX_SPEED),
            metavar="SPEED",
            default="0 km/h",
            help="End speed of the coast-down, below --speed.",
        ),
    },
    needs=NEEDS,
    help="Road loads per speed: drag, lift, side force and moments in a wind, rolling resistance, grade, "
    "road-load power; coast-down from --speed (Gillespie ch. 4, eq. 3-10).",
    example="vdyn road-load vehicles/gillespie-heavy-truck.toml --speed 67mph --units us",
    figure=figure,
    batch=road_load_batch,
)
