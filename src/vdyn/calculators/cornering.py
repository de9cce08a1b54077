"""What the cornering calculators share: axle loads, tyre stiffness per axle, roll and the
lateral load-transfer model, gathered once from a spec (understeer, handling-diagram,
combined-braking-envelope)."""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import TYPE_CHECKING

import numpy as np

from vdyn.calculators.needs import Chassis, Needs
from vdyn.physics import loads
from vdyn.physics.tires import Tire, make_tire
from vdyn.physics.tires.stiffness import cornering_stiffness
from vdyn.spec import rules
from vdyn.vehicle import Vehicle

if TYPE_CHECKING:  # the brush, Burckhardt and .tir modules load only for a spec that uses them
    from vdyn.physics.tires.tir_tire import TirTire

TIRE_KEYS: tuple[str, ...] = (
    "model",
    "mu",
    "cornering_stiffness",
    "cornering_stiffness_table",
    "nominal_load",
    "load_sensitivity",
    "shape",
    "curvature",
    "camber_stiffness",
    "longitudinal_stiffness",
    "sliding_mu",
    "curves",
)
TIRE_KEYS += ("contact_pressure", "tread_stiffness", "contact_length", "surface", "c1", "c2", "c3", "pneumatic_trail")


class AxleTires:
    """The tyres of one axle as the spec gives them (per tyre)."""

    def __init__(self, needs: Needs, axle: str):
        self.axle = axle
        self.model_name = needs.vehicle.axle(axle).tire.model
        self.table = needs.tire(axle, "cornering_stiffness_table", optional=True)
        self.constant = needs.tire(axle, "cornering_stiffness", optional=True)
        self.camber_stiffness = needs.tire(axle, "camber_stiffness", optional=True, default=0.0)
        self.pneumatic_trail = needs.tire(axle, "pneumatic_trail", optional=True, default=0.0)
        self.params = {k: needs.tire(axle, k, optional=True) for k in TIRE_KEYS}
        # ---- tir ---- a .tir file is the whole model; its camber stiffness and trail at the static load
        self.tir_tire: TirTire | None = None
        tir = needs.tire(axle, "tir", optional=True)
        if tir is not None:
            from vdyn.physics.tires.tir_tire import TirTire

            tir_tire = make_tire("tir", tir=tir)
            assert isinstance(tir_tire, TirTire)
            self.tir_tire = tir_tire
            load = needs.vehicle.axle(axle).static_load
            if load is not None:
                self.camber_stiffness = float(tir_tire.camber_thrust_stiffness(load / 2))
                tir_tire.camber_stiffness = self.camber_stiffness  # the camber thrust of handling-diagram
                self.pneumatic_trail = float(tir_tire.pneumatic_trail_at(load / 2))

    def model(self, *, road_mu: float | None, weight: float) -> Tire:
        """The force model of these tyres (per tyre), defaults filled in; ``weight`` (N) gives
        the nominal tyre load by :func:`vdyn.spec.rules.nominal_load`."""
        if self.tir_tire is not None:  # ---- tir ---- one tyre object per axle: it records the ranges it met
            return self.tir_tire
        p = self.params
        common = {
            "mu": p["mu"] or road_mu or 1.0,
            "stiffness_constant": p["cornering_stiffness"],
            "stiffness_table": p["cornering_stiffness_table"],
            "nominal_load": rules.nominal_load(p["nominal_load"], weight),
            "camber_stiffness": p["camber_stiffness"] or 0.0,
            "longitudinal_stiffness": p["longitudinal_stiffness"],
            "sliding_mu": p["sliding_mu"],
        }
        if self.model_name == "magic-formula":
            for key in ("load_sensitivity", "shape", "curvature"):
                if p[key] is not None:
                    common[key] = p[key]
        if self.model_name == "table":
            common["curves"] = list(p["curves"] or ())
        if self.model_name == "brush":
            from vdyn.physics.tires.brush import slip_stiffness

            if p["tread_stiffness"] is not None and p["contact_length"] is not None:
                common["stiffness_constant"] = slip_stiffness(p["tread_stiffness"], p["contact_length"])
            common |= {
                "contact_pressure": p["contact_pressure"] or "parabolic",
                "contact_length": p["contact_length"],
                "pneumatic_trail": p["pneumatic_trail"],
            }
        if self.model_name == "burckhardt":
            from vdyn.physics.tires.burckhardt import SURFACES

            c1, c2, c3 = SURFACES[p["surface"]] if p["surface"] is not None else (p["c1"], p["c2"], p["c3"])
            common |= {"c1": c1, "c2": c2, "c3": c3}
        return make_tire(self.model_name, **common)

    @property
    def own_friction(self) -> bool:
        """The model fixes its friction itself (measured curves, Burckhardt's law, a .tir
        file): road.mu and --mu do not apply to it."""
        return self.model_name in ("table", "burckhardt", "tir")

    @property
    def has_stiffness(self) -> bool:
        if self.tir_tire is not None:  # ---- tir ----
            return True
        if self.model_name == "table":
            return bool(self.params["curves"])
        if self.model_name == "burckhardt":
            return True  # (c1·c2 − c3)·F_z
        if self.model_name == "brush" and self.params["tread_stiffness"] is not None:
            return True  # c·l²/2
        return self.table is not None or self.constant is not None

    def stiffness(self, load):
        """Per-tyre cornering stiffness (N/rad) at per-tyre load: the initial slope of the
        measured curves for a table-model axle, else the stiffness table, else the constant
        (the spec rules forbid giving more than one source)."""
        if (
            self.model_name in ("table", "burckhardt")
            or self.tir_tire is not None
            or (  # tir: K_yα of the file
                self.model_name == "brush" and self.constant is None and self.table is None
            )
        ):
            return self.model(road_mu=None, weight=4.0).stiffness(load)
        if self.table is not None:
            return cornering_stiffness(load, table=self.table)
        return cornering_stiffness(load, constant=self.constant)


def suspension_of(vehicle: Vehicle) -> SimpleNamespace:
    """The suspension values of both axles under their spec names (front_roll_stiffness …)."""
    out = {"lateral_transfer_front_share": vehicle.lateral_transfer_front_share}
    for axle in ("front", "rear"):
        a = vehicle.axle(axle)
        out |= {
            f"{axle}_roll_stiffness": a.roll_stiffness,
            f"{axle}_roll_center_height": a.roll_center_height,
            f"{axle}_roll_steer": a.roll_steer,
            f"{axle}_camber_per_roll": a.camber_per_roll,
            f"{axle}_compliance_steer": a.compliance_steer,
        }
    return SimpleNamespace(**out)


class CorneringSetup:
    """Axle loads, geometry, tyres, roll and lateral transfer for the cornering commands."""

    def __init__(self, needs: Needs, *, require_stiffness: bool = True):
        vehicle = self.vehicle = needs.vehicle
        self.car = Chassis(needs, cg_height=False)
        self.cg_height = vehicle.cg_height
        self.front = AxleTires(needs, "front")
        self.rear = AxleTires(needs, "rear")
        if require_stiffness and not (self.front.has_stiffness and self.rear.has_stiffness):
            needs.report("tires.cornering_stiffness")
        self.suspension = suspension_of(vehicle)
        self.front_track = vehicle.front.track
        self.rear_track = vehicle.rear.track
        self.steering_stiffness = vehicle.steering_stiffness
        self.notes: list[str] = []

    # ---- derived -------------------------------------------------------------------------
    @property
    def nominal_load(self) -> float:
        """``tires.nominal_load`` for every tyre, by :func:`vdyn.spec.rules.nominal_load`."""
        return rules.nominal_load(None, self.car.weight)

    @property
    def yaw_inertia(self) -> float | None:
        """I_z (kg·m²) by the one rule of :func:`vdyn.spec.rules.yaw_inertia`."""
        return self.vehicle.yaw_inertia

    def tire(self, axle: str, road_mu: float | None) -> Tire:
        """The force model of one axle's tyres (per tyre)."""
        return getattr(self, axle).model(road_mu=road_mu, weight=self.car.weight)

    @property
    def front_load(self) -> float:
        return self.car.front_static

    @property
    def rear_load(self) -> float:
        return self.car.rear_static

    def static_tire_stiffness(self) -> tuple[float, float]:
        return float(self.front.stiffness(self.front_load / 2)), float(self.rear.stiffness(self.rear_load / 2))

    def require_positive_stiffness(self) -> None:
        """An input error (exit 2) where a tyre's cornering stiffness at its static load is
        not positive: a stiffness table that extrapolates to 0 there, or curves without an
        initial slope. A car cannot corner on such a tyre."""
        from vdyn.errors import InputError, Problem

        problems = []
        for axle, load in (("front", self.front_load), ("rear", self.rear_load)):
            tires = getattr(self, axle)
            c = float(tires.stiffness(load / 2))
            if not c > 0:
                key = (
                    "tir"
                    if tires.tir_tire is not None
                    else "curves"
                    if tires.model_name == "table"
                    else ("cornering_stiffness_table" if tires.table is not None else "cornering_stiffness")
                )
                problems.append(
                    Problem(
                        f"tires.{key}",
                        f"the {axle} cornering stiffness is {c:g} N/rad at the static "
                        f"load of {load / 2:.6g} N per tyre (expected a positive stiffness there)",
                    )
                )
        if problems:
            raise InputError(self.vehicle.source, problems)

    @property
    def h1(self) -> float | None:
        """CG height above the roll axis."""
        if self.cg_height is None:
            return None
        s = self.suspension
        return self.cg_height - loads.roll_axis_height_at_cg(
            s.front_roll_center_height, s.rear_roll_center_height, self.car.a, self.car.wheelbase
        )

    def roll_gradient(self) -> float | None:
        """dφ/da_y in rad/(m/s²), or None (with a note) when the roll data are absent."""
        if not hasattr(self, "_roll"):
            self._roll = self._roll_gradient()
        return self._roll

    def _roll_gradient(self) -> float | None:
        s = self.suspension
        absent = [
            k
            for k, v in (
                ("mass.cg_height", self.cg_height),
                ("suspension.front_roll_stiffness", s.front_roll_stiffness),
                ("suspension.rear_roll_stiffness", s.rear_roll_stiffness),
            )
            if v is None
        ]
        if absent:
            return None
        g = float(loads.roll_gradient(self.car.weight, self.h1, s.front_roll_stiffness, s.rear_roll_stiffness))
        if not math.isfinite(g):
            self.notes.append("roll stiffness is less than W·h1: the body has no steady roll angle")
            return None
        return g

    def transfer_model(self) -> str | None:
        """'roll' (roll stiffness split and roll centres), 'share' or None (no transfer known)."""
        s = self.suspension
        given = s.front_roll_stiffness is not None and s.rear_roll_stiffness is not None
        steady = (
            given
            and None not in (self.cg_height, self.front_track, self.rear_track)
            and self.roll_gradient() is not None
        )
        return rules.lateral_transfer_model(
            self.cg_height, self.front_track, self.rear_track, given, steady, s.lateral_transfer_front_share
        )

    def lateral_transfer(self, ay):
        """Per-wheel lateral load transfer (front, rear) at lateral acceleration ``ay`` (m/s²)."""
        model = self.transfer_model()
        s = self.suspension
        if model == "roll":
            return loads.lateral_transfer_roll(
                ay,
                self.front_load,
                self.rear_load,
                self.front_track,
                self.rear_track,
                s.front_roll_center_height,
                s.rear_roll_center_height,
                self.roll_gradient(),
                s.front_roll_stiffness,
                s.rear_roll_stiffness,
            )
        if model == "share":
            return loads.lateral_transfer_share(
                ay, self.car.weight, self.cg_height, self.front_track, self.rear_track, s.lateral_transfer_front_share
            )
        zero = np.zeros_like(np.asarray(ay, dtype=float))
        return zero, zero


def tir_notes(**tires) -> list[str]:
    """The range notes of the .tir tyres among ``tires`` (axle name -> tyre): what their
    evaluations clamped to the file's valid ranges (:meth:`TirTire.range_notes`)."""
    out = []
    for axle, tire in tires.items():
        out += [f"{axle} tyres: {note}" for note in (getattr(tire, "range_notes", None) or list)()]
    return out
