"""``vdyn brake-efficiency``: proportioning, braking coefficients, efficiency, first lockup."""

from __future__ import annotations

import numpy as np

from vdyn.calculators.needs import AXLE_LOADS, CG_HEIGHT, ROAD_MU, Need, known, require
from vdyn.physics import braking as phys
from vdyn.result import Column, Result, finite_or_none
from vdyn.vehicle import Vehicle

NEEDS = (
    *AXLE_LOADS,
    CG_HEIGHT,
    Need("brakes.front_gain"),
    Need("brakes.rear_gain"),
    Need("brakes.proportioning"),
    Need("tires.rolling_radius"),
    ROAD_MU,
)

COLUMNS = [
    Column("front_pressure", "pressure"),
    Column("rear_pressure", "pressure"),
    Column("front_brake_force", "force"),
    Column("rear_brake_force", "force"),
    Column("deceleration", "acceleration"),
    Column("front_axle_load", "force"),
    Column("rear_axle_load", "force"),
    Column("front_braking_coefficient"),
    Column("rear_braking_coefficient"),
    Column("braking_efficiency", "percent"),
]


class BrakeSystem:
    """Line pressures and axle brake forces as functions of the front application pressure."""

    def __init__(self, vehicle: Vehicle):
        self.front_gain = vehicle.brakes.front_gain
        self.rear_gain = vehicle.brakes.rear_gain
        self.proportioning = known(vehicle.brakes.proportioning)
        self.front_radius = vehicle.front.tire.rolling_radius
        self.rear_radius = vehicle.rear.tire.rolling_radius

    def forces(self, front_pressure):
        """(rear pressure, front force, rear force) for front pressures (eqs 3-31, 3-32)."""
        p = np.asarray(front_pressure, dtype=float)
        front = phys.axle_brake_force(self.front_gain, p, self.front_radius)
        prop = self.proportioning
        if prop.kind == "valve":
            rear_p = phys.valve_rear_pressure(p, prop.knee_pressure, prop.slope)
            rear = phys.axle_brake_force(self.rear_gain, rear_p, self.rear_radius)
        else:
            rear = phys.fixed_share_rear_force(front, prop.front_share)
            rear_p = phys.line_pressure(rear, self.rear_gain, self.rear_radius)
        return rear_p, front, rear

    def breakpoints(self) -> list[float]:
        """Front pressures where the system is piecewise linear: 0, the knee, and far beyond."""
        knee = [known(self.proportioning.knee_pressure)] if self.proportioning.kind == "valve" else []
        return [0.0, *knee, 1e12]


def brake_efficiency(vehicle: Vehicle, *, mu: float | None, pressures: list[float]) -> Result:
    """Gillespie eqs 3-21 … 3-33 over a list of front application pressures."""
    require(vehicle, "brake-efficiency", NEEDS, mu=mu)
    mu = vehicle.road_mu if mu is None else mu
    assert mu is not None
    car = vehicle
    brakes = BrakeSystem(vehicle)

    p = np.asarray(pressures, dtype=float)
    rear_p, ff, fr = brakes.forces(p)
    decel = phys.deceleration_g(ff, fr, car.weight)
    decel_si = phys.deceleration(ff, fr, car.mass)
    wf, wr = phys.braking_axle_loads(car.front.static_load, car.rear.static_load, car.cg_height, car.wheelbase, decel)
    with np.errstate(divide="ignore", invalid="ignore"):
        mu_f = np.where(wf > 0, ff / wf, np.nan)
        mu_r = np.where(wr > 0, fr / wr, np.nan)
    eff = phys.braking_efficiency(decel, mu_f, mu_r)
    notes: list[str] = []
    lifted = wr <= 0
    if np.any(lifted):
        notes.append(
            "the rear wheels lift at the highest pressures (the car would pitch over): "
            "loads, braking coefficients and efficiency are left empty there"
        )
    rows = [
        [
            float(p[i]),
            float(rear_p[i]),
            float(ff[i]),
            float(fr[i]),
            float(decel_si[i]),
            *(
                [None] * 5
                if lifted[i]
                else [
                    float(wf[i]),
                    float(wr[i]),
                    finite_or_none(mu_f[i]),
                    finite_or_none(mu_r[i]),
                    finite_or_none(eff[i]),
                ]
            ),
        ]
        for i in range(p.size)
    ]

    # First lockup, solved exactly on the piecewise-linear pressure map (eqs 3-23/3-24).
    xs = np.asarray(brakes.breakpoints())
    _, bf, br = brakes.forces(xs)
    margin_f, margin_r = phys.lockup_margins(
        bf, br, car.front.static_load, car.rear.static_load, car.cg_height, car.wheelbase, mu
    )
    p_front = phys.first_root_piecewise_linear(xs, margin_f)
    p_rear = phys.first_root_piecewise_linear(xs, margin_r)
    candidates = [x for x in (p_front, p_rear) if x is not None]
    if not candidates:
        axle = p_lock = decel_lock = eff_lock = None
        notes.append("no axle locks at any pressure")
    else:
        p_lock = min(candidates)
        if p_front is not None and p_rear is not None and abs(p_front - p_rear) <= 1e-9 * max(p_lock, 1.0):
            axle = "both"
        else:
            axle = "front" if p_lock == p_front else "rear"
        _, lf, lr = brakes.forces(p_lock)
        d = float(phys.deceleration_g(lf, lr, car.weight))
        decel_lock = float(phys.deceleration(lf, lr, car.mass))
        eff_lock = d / mu  # the locking axle's braking coefficient equals mu there
    summary = [
        (Column("first_lockup_axle", "text"), axle),
        (Column("lockup_pressure", "pressure"), p_lock),
        (Column("lockup_deceleration", "acceleration"), decel_lock),
        (Column("efficiency_at_lockup", "percent"), eff_lock),
        (
            Column("ideal_front_share"),
            float(
                phys.ideal_front_share(car.front.static_load, car.rear.static_load, car.cg_height, car.wheelbase, mu)
            ),
        ),
        (Column("mu"), mu),
    ]
    return Result("brake-efficiency", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
