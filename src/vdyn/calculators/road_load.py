"""``vdyn road-load``: aerodynamic forces and moments in a wind, rolling resistance, grade,
total road load and its power per speed; coast-down from a speed (Gillespie ch. 4 and ch. 3)."""

from __future__ import annotations

import math

import numpy as np

from vdyn.calculators.needs import Need, require
from vdyn.errors import OptionError
from vdyn.physics import road_load as phys
from vdyn.physics.aero import air_drag_factor
from vdyn.physics.loads import mass_of_weight
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_size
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


class RoadLoadModel:
    """The road-load forces of one vehicle as functions of speed (SI), from its spec data.

    Coefficients left out are none (0), as the contract says; what an absent key removes is
    listed in :attr:`absent`. Used by ``road-load`` and ``stopping``, whose tables
    (:data:`NEEDS`, :func:`weight_needs`) hold what it needs.
    """

    def __init__(self, v: Vehicle):
        rl = v.road_load
        a = v.aero
        self.weight = rl.weight  # None only for road-load without rolling resistance and grade
        self.grade = rl.grade
        self.density = a.air_density
        self.f_o = a.rolling_resistance_coefficient
        self.f_1 = rl.rolling_resistance_linear_coefficient or 0.0
        self.f_s = rl.rolling_resistance_speed_coefficient or 0.0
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

    @property
    def mass(self) -> float | None:
        return None if self.weight is None else float(mass_of_weight(self.weight))

    def required_mass(self) -> float:
        """M (kg) where the command required the weight (its ``require()`` has passed)."""
        if self.weight is None:
            raise RuntimeError("the weight was required but is missing")
        return float(mass_of_weight(self.weight))

    @property
    def drag_factor(self) -> float:
        """½ρC_D·A (N/(m/s)²), 0 without drag data."""
        return air_drag_factor(self.density, self.cd, self.area)

    @property
    def constant_rolling(self) -> bool:
        return self.f_1 == 0.0 and self.f_s == 0.0

    def rolling_coefficient(self, speed):
        if self.f_o is None:
            return np.zeros_like(np.asarray(speed, dtype=float))
        return phys.rolling_resistance_coefficient(speed, self.f_o, self.f_1, self.f_s)

    def rolling(self, speed):
        if self.weight is None:  # then there is no rolling resistance
            return np.zeros_like(np.asarray(speed, dtype=float))
        return phys.rolling_resistance(self.weight, self.rolling_coefficient(speed), self.grade)

    def grade_force(self) -> float:
        return 0.0 if self.weight is None else float(phys.grade_force(self.weight, self.grade))

    def aero(self, speed, wind=0.0, wind_angle=0.0) -> dict:
        """Air speed, yaw angle and every aerodynamic force and moment at ground speeds ``speed``."""
        vx, vy = phys.relative_wind(speed, wind, wind_angle)
        air = phys.air_speed(vx, vy)
        beta = phys.aerodynamic_yaw_angle(vx, vy)
        q = phys.dynamic_pressure(self.density, air)
        area = self.area or 0.0
        length = self.length or 0.0

        def moment(c, yawed=False):
            if c is None:
                return np.zeros_like(q)
            return phys.aerodynamic_moment(q, c * phys.effective_yaw_angle(beta) if yawed else c, area, length)

        return {
            "air_speed": air,
            "yaw": beta,
            "drag": phys.drag_force(q, self.cd or 0.0, area, vx),
            "lift": phys.lift_force(q, self.cl or 0.0, area),
            "side": phys.side_force(q, self.cs or 0.0, area, beta),
            "pitch": moment(self.cpm),
            "yaw_moment": moment(self.cym, True),
            "roll": moment(self.crm, True),
        }

    def retarding(self, wind=0.0, wind_angle=0.0, extra=0.0, drag=True):
        """F(V) (N): the forces against the motion at ground speed V, plus ``extra`` (brakes)."""

        def force(v):
            f = self.rolling(v) + self.grade_force() + extra
            return f + self.aero(v, wind, wind_angle)["drag"] if drag else f

        return force

    def stop(self, initial, final=0.0, *, wind=0.0, wind_angle=0.0, extra=0.0, drag=True):
        """(time s, distance m) from ``initial`` down to ``final`` speed: Gillespie eq. 3-10's
        closed forms in still air with a constant f_r, else the numerical integral."""
        t, x = self.stops([initial], final, wind=wind, wind_angle=wind_angle, extra=extra, drag=drag)
        return float(t[0]), float(x[0])

    def stops(self, initial, final=0.0, *, wind=0.0, wind_angle=0.0, extra=0.0, drag=True):
        """:meth:`stop` for an array of initial speeds: (times, distances) arrays."""
        v0 = np.asarray(initial, dtype=float)
        if wind == 0.0 and self.constant_rolling:
            f0 = float(self.rolling(0.0)) + self.grade_force() + extra
            c = self.drag_factor if drag else 0.0
            return (
                phys.stop_time_closed(self.required_mass(), f0, c, v0, final),
                phys.stop_distance_closed(self.required_mass(), f0, c, v0, final),
            )
        force = self.retarding(wind, wind_angle, extra, drag)
        pairs = [phys.stop_integrals(self.required_mass(), force, v, final) for v in v0]
        return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


def road_load(
    vehicle: Vehicle, *, speeds: list[float], wind: float, wind_angle: float, speed: float, coast_to: float
) -> Result:
    """Road-load forces per ground speed (Gillespie ch. 4) in a wind of ``wind`` m/s against the
    car from ``wind_angle`` rad; summary at ``speed`` with the coast-down to ``coast_to`` (SI;
    the defaults are the registry's, :mod:`vdyn.commands`)."""
    require(vehicle, "road-load", NEEDS)
    model = RoadLoadModel(vehicle)
    if coast_to >= speed:
        raise OptionError(
            "coast-to", f"not below --speed (given {kph(coast_to):g} km/h, expected less than {kph(speed):g} km/h)"
        )

    def loads(v):
        v = np.asarray(v, dtype=float)
        aero = model.aero(v, wind, wind_angle)
        rolling = model.rolling(v)
        grade = np.full_like(v, model.grade_force())
        total = phys.road_load(rolling, aero["drag"], grade)
        return aero, rolling, grade, total, phys.road_load_power(total, v)

    v = np.asarray(speeds, dtype=float)
    aero, rolling, grade, total, power = loads(v)
    fr = model.rolling_coefficient(v)
    rows = [
        [
            float(v[i]),
            float(aero["air_speed"][i]),
            float(aero["drag"][i]),
            float(aero["lift"][i]),
            float(aero["side"][i]),
            float(rolling[i]),
            float(grade[i]),
            float(total[i]),
            float(power[i]),
            float(aero["pitch"][i]),
            float(aero["yaw_moment"][i]),
            float(aero["roll"][i]),
            float(aero["yaw"][i]),
            float(fr[i]),
        ]
        for i in range(v.size)
    ]

    notes: list[str] = []
    if model.absent:
        notes.append(f"not in the spec, so none: {', '.join(model.absent)}")
    a1, r1, g1, t1, p1 = loads([speed])
    if model.weight is None:
        time = distance = decel = None
        notes.append("the coast-down needs the weight (mass.weight, or both axle loads); left empty")
    else:
        time, distance = model.stop(speed, coast_to, wind=wind, wind_angle=wind_angle)
        decel = float(t1[0]) / model.required_mass()
    if time is not None and not math.isfinite(time):
        why = (
            "the road load vanishes at low speed (no rolling resistance)"
            if model.f_o is None and model.grade >= 0
            else "the road load is not positive all the way down (a tail wind or a downhill grade drives the car)"
        )
        notes.append(
            f"the car never coasts down to {kph(coast_to):g} km/h from {kph(speed):g} km/h: {why}; "
            "coast-down time and distance left empty"
        )
    summary = [
        (Column("speed", "speed"), speed),
        (Column("air_speed", "speed"), float(a1["air_speed"][0])),
        (Column("drag_force", "force"), float(a1["drag"][0])),
        (Column("lift_force", "force"), float(a1["lift"][0])),
        (Column("side_force", "force"), float(a1["side"][0])),
        (Column("rolling_resistance", "force"), float(r1[0])),
        (Column("grade_force", "force"), float(g1[0])),
        (Column("road_load", "force"), float(t1[0])),
        (Column("road_load_power", "power"), float(p1[0])),
        (Column("drag_area", "area"), (model.cd or 0.0) * (model.area or 0.0)),
        (Column("air_density", "density"), model.density),
        (Column("coast_down_end_speed", "speed"), coast_to),
        (Column("coast_down_time", "time"), finite_or_none(time)),
        (Column("coast_down_distance", "distance"), finite_or_none(distance)),
        (Column("coast_down_deceleration", "acceleration"), decel),
    ]
    result = Result("road-load", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
    result.plot_data = {
        "speed": v,
        "drag": aero["drag"],
        "rolling": rolling,
        "grade": grade,
        "total": total,
        "power": power,
    }
    return result
