"""``vdyn handling-diagram``: non-linear steady-state handling (Harris & Riley, LR 314 §3)."""

from __future__ import annotations

import math

import numpy as np

from vdyn import G0
from vdyn.calculators.cornering import CorneringSetup
from vdyn.calculators.needs import Needs
from vdyn.physics import handling as phys
from vdyn.physics.solve import first_failure
from vdyn.result import Column, Result, finite_or_none
from vdyn.spec.loader import LoadedSpec

DEFAULT_RADIUS = 100.0  # m, when neither --radius nor --speed is given
LEVEL_STEP = 0.02  # default a_y/g steps

HANDLING_COLUMNS = [
    Column("lateral_acceleration", "acceleration"),
    Column("front_slip_angle", "angle"),
    Column("rear_slip_angle", "angle"),
    Column("slip_angle_difference", "angle"),
    Column("understeer_gradient", "gradient"),
    Column("critical_speed", "speed"),
    Column("steer_angle", "angle"),
    Column("speed", "speed"),
    Column("radius", "length"),
    Column("stable", "flag"),
]
PSI_COLUMNS = [Column("slip_angle", "angle"), Column("front_psi"), Column("rear_psi")]


class Axle:
    """psi(alpha, y) of one axle: both tyres at one slip angle, per-wheel loads static ± the
    lateral transfer at y, camber thrust, and the compliance/roll-steer shift (LR 314 §3.4.6)."""

    def __init__(self, setup: CorneringSetup, which: str, road_mu: float | None):
        self.which = which
        tires = setup.front if which == "front" else setup.rear
        self.load = setup.front_load if which == "front" else setup.rear_load
        self.tyre = tires.model(road_mu=road_mu, static_load=self.load / 2)
        self.setup = setup
        s = setup.suspension
        self.roll = setup.roll_gradient() or 0.0  # rad per m/s^2
        self.camber_per_roll = s.front_camber_per_roll if which == "front" else s.rear_camber_per_roll
        self.roll_steer = s.front_roll_steer if which == "front" else s.rear_roll_steer
        self.compliance = s.front_compliance_steer if which == "front" else s.rear_compliance_steer
        trail = setup.front.pneumatic_trail if which == "front" else 0.0
        ks = setup.steering_stiffness
        self.aligning = trail / ks if (trail and ks) else 0.0

    def wheel_loads(self, y):
        df_front, df_rear = self.setup.lateral_transfer(np.asarray(y, dtype=float) * G0)
        d = df_front if self.which == "front" else df_rear
        d = np.minimum(d, self.load / 2)  # the inner wheel lifts: the outer carries the whole axle
        return self.load / 2 + d, self.load / 2 - d

    def psi(self, alpha, y):
        outer, inner = self.wheel_loads(y)
        camber = self.camber_per_roll * self.roll * np.asarray(y) * G0  # toward the outside
        force = self.tyre.lateral(alpha, outer) + self.tyre.lateral(alpha, inner) - 2 * self.tyre.camber_stiffness * camber
        return force / self.load

    def shift(self, y):
        """Δ: the steer of this axle's wheels toward the outside at level y (roll, compliance, aligning torque)."""
        y = np.asarray(y, dtype=float)
        side_force = y * self.load
        return self.roll_steer * self.roll * y * G0 + (self.compliance + self.aligning) * side_force

    def slip(self, y):
        """Effective slip angle α + Δ on the rising branch (NaN beyond the axle's reach)."""
        return phys.rising_branch_slip(self.psi, y) + self.shift(y)

    def peak(self, y):
        return phys.peak_psi(self.psi, y)


class HandlingModel:
    def __init__(self, loaded: LoadedSpec, mu: float | None):
        needs = Needs(loaded, "handling-diagram")
        self.setup = setup = CorneringSetup(needs, require_stiffness=False)
        road_mu = needs.mu(mu) if (mu is not None or loaded.spec.road.mu is not None) else None
        for axle in ("front", "rear"):
            tires = getattr(setup, axle)
            model = tires.params["model"] or "linear"
            if model == "table":
                if not tires.params["curves"]:
                    needs.get("tires.curves")
            elif not tires.has_stiffness:
                needs.get("tires.cornering_stiffness")
            if tires.params["mu"] is None and road_mu is None and model != "table":
                needs.get("road.mu")
        needs.check()
        self.front = Axle(setup, "front", road_mu)
        self.rear = Axle(setup, "rear", road_mu)
        car = setup.car
        self.L, self.a, self.b = car.wheelbase, car.a, car.b
        spec = loaded.spec
        if spec.mass.yaw_radius_of_gyration is not None:
            self.k = spec.mass.yaw_radius_of_gyration
        elif spec.mass.yaw_inertia is not None:
            self.k = math.sqrt(spec.mass.yaw_inertia / car.mass)
        else:
            self.k = None

    def feasible(self, y):
        return (self.front.peak(y) >= y) & (self.rear.peak(y) >= y)

    def saturation_limit(self) -> tuple[float, str]:
        """Largest y both axles can reach, solved; and the axle that limits there."""
        y = first_failure(self.feasible, 0.0, 3.0, steps=150)
        y = 3.0 if y is None else y
        pf, pr = self.front.peak(np.array([y]))[0], self.rear.peak(np.array([y]))[0]
        if abs(pf - pr) > 1e-6:
            return y, "front" if pf < pr else "rear"
        # equal peaks: the axle whose slip grows faster just below the limit saturates first
        dfront, drear = self.derivatives(np.array([y * (1 - 1e-3)]))
        return y, "front" if dfront[0] >= drear[0] else "rear"

    def derivatives(self, y):
        return phys.slopes(self.front.slip, y), phys.slopes(self.rear.slip, y)

    def speed_squared(self, y, radius, speed):
        y = np.asarray(y, dtype=float)
        return y * G0 * radius if speed is None else np.full_like(y, speed**2)

    def stable(self, y, radius, speed):
        dfront, drear = self.derivatives(y)
        s1, s2 = phys.stability_margins(self.a, self.b, self.k, self.L, self.speed_squared(y, radius, speed), dfront, drear)
        return (s1 > 0) & (s2 > 0)


def handling_diagram(loaded: LoadedSpec, *, mu: float | None = None, levels: list[float] | None = None,
                     radius: float | None = None, speed: float | None = None, table: str = "handling") -> Result:
    if radius is not None and speed is not None:
        from vdyn.errors import OptionError

        raise OptionError("--speed", "give --radius or --speed, not both")
    model = HandlingModel(loaded, mu)
    notes = model.setup.notes
    if radius is None and speed is None:
        radius = DEFAULT_RADIUS
    y_sat, sat_axle = model.saturation_limit()
    y_stab = first_failure(lambda y: model.stable(y, radius, speed), 1e-6, y_sat * (1 - 1e-9), steps=40)
    if y_stab is not None and y_stab < y_sat * (1 - 1e-6):  # lost before saturation, not at it
        limit, axle, behaviour = y_stab, "rear", "spin"
    else:
        limit, axle = y_sat, sat_axle
        behaviour = "plough" if sat_axle == "front" else "spin"
    d0f, d0r = phys.slopes(model.front.slip, np.array([0.0]), 1e-5), phys.slopes(model.rear.slip, np.array([0.0]), 1e-5)
    linear_k = float(d0f[0] - d0r[0]) / G0
    mode = (Column("radius", "length"), radius) if speed is None else (Column("speed", "speed"), speed)
    summary = [
        (Column("max_lateral_acceleration", "acceleration"), limit * G0),
        (Column("limit_axle", "text"), axle),
        (Column("limit_behaviour", "text"), behaviour),
        (Column("linear_understeer_gradient", "gradient"), linear_k),
        (Column("saturation_lateral_acceleration", "acceleration"), y_sat * G0),
        mode,
    ]
    psi = psi_rows(model, limit)
    curve_y = np.linspace(0.0, limit, 60)[1:-1]
    cf, cr = model.front.slip(curve_y), model.rear.slip(curve_y)
    sf, sr = model.derivatives(curve_y)
    plot_data = {
        "psi": np.array(psi, dtype=float),
        "levels": curve_y, "front_slip": cf, "rear_slip": cr,
        # Fig. 3 construction: the critical point lies FP_c = y·((dα/dψ)_R − (dα/dψ)_F) right of F
        "critical_line": np.where(sr > sf, cf + curve_y * (sr - sf), np.nan),
        "limit": limit, "behaviour": behaviour,
    }
    if table == "psi":
        return Result("handling-diagram", loaded.spec.name, loaded.source, summary, PSI_COLUMNS, psi, notes,
                      plot_data=plot_data)

    y = np.asarray(levels, dtype=float) / G0 if levels is not None else np.arange(0.0, limit, LEVEL_STEP)
    af, ar = model.front.slip(y), model.rear.slip(y)
    dfront, drear = model.derivatives(y)
    vc2 = phys.critical_speed_squared(model.L, dfront, drear)
    v2 = model.speed_squared(y, radius, speed)
    s1, s2 = phys.stability_margins(model.a, model.b, model.k, model.L, v2, dfront, drear)
    beyond = ~(np.isfinite(af) & np.isfinite(ar)) | (y > y_sat * (1 + 1e-12))
    if np.any(beyond):
        notes.append(f"levels above the saturation limit ({y_sat:.4g} g) have no steady state: left empty")
    if np.any(~beyond & (y > limit)):
        notes.append(f"levels above {limit:.4g} g are steady states that are not stable (stable = false)")
    rows = []
    for i, yi in enumerate(y):
        if beyond[i]:
            rows.append([yi * G0] + [None] * (len(HANDLING_COLUMNS) - 1))
            continue
        diff = af[i] - ar[i]
        r = radius if speed is None else (speed**2 / (yi * G0) if yi > 0 else None)
        v = math.sqrt(v2[i]) if speed is None else speed
        steer = (model.L / r + diff) if r else (0.0 if yi == 0 else None)
        rows.append([
            yi * G0, af[i], ar[i], diff, finite_or_none((dfront[i] - drear[i]) / G0),
            finite_or_none(math.sqrt(vc2[i]) if np.isfinite(vc2[i]) else None), steer, v, r,
            bool(s1[i] > 0 and s2[i] > 0),
        ])
    return Result("handling-diagram", loaded.spec.name, loaded.source, summary, HANDLING_COLUMNS, rows, notes,
                  plot_data=plot_data)


def psi_rows(model: HandlingModel, limit: float) -> list[list]:
    """psi–alpha curves on a common slip-angle grid, each point at the lateral transfer of its
    own psi (fixed-point iteration), abscissa shifted by compliance and roll steer (§3.4.6)."""
    grid = np.radians(np.arange(0.0, 20.0 + 1e-9, 0.25))
    out = []
    for axle in (model.front, model.rear):
        y = np.zeros_like(grid)
        for _ in range(30):
            y = axle.psi(grid, y)
        shifted = np.maximum.accumulate(grid + axle.shift(y))
        out.append(np.interp(grid, shifted, y, left=np.nan, right=np.nan))
    return [[float(a), finite_or_none(f), finite_or_none(r)] for a, f, r in zip(grid, out[0], out[1], strict=True)]
