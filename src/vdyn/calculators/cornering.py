"""What the cornering calculators share (understeer, handling-diagram, combined-braking-envelope,
transient, steering-torque): the tyre-stiffness row of their tables, the check that a tyre
can corner at its static load, and the notes of roll and ``.tir`` ranges. The values
themselves are the vehicle's (:class:`vdyn.vehicle.Vehicle`: ``front.tires``,
``roll_gradient``, ``lateral_transfer``)."""

from __future__ import annotations

from vdyn.calculators.needs import Need, known
from vdyn.errors import InputError, Problem
from vdyn.physics.tires import Tire
from vdyn.vehicle import Vehicle

AXLES = ("front", "rear")


def has_stiffness(vehicle: Vehicle) -> bool:
    """Both axles' tyres give a cornering stiffness (from any of their sources)."""
    return all(vehicle.axle(axle).tires.has_stiffness for axle in AXLES)


#: The cornering stiffness of both axles' tyres, from whichever source their model has.
STIFFNESS = Need("tires.cornering_stiffness", present=has_stiffness)


def road_mu_needed(vehicle: Vehicle, options) -> bool:
    """Some axle's tyres take their friction from the road: no tyre mu, no own friction law."""
    return any((tires := vehicle.axle(axle).tires).params["mu"] is None and not tires.own_friction for axle in AXLES)


def axle_tire(vehicle: Vehicle, axle: str, road_mu: float | None) -> Tire:
    """The force model of one axle's tyres (per tyre), the nominal load from the car's weight."""
    return vehicle.axle(axle).tires.model(road_mu=road_mu, weight=known(vehicle.weight))


def require_positive_stiffness(vehicle: Vehicle) -> None:
    """An input error (exit 2) where a tyre's cornering stiffness at its static load is not
    positive: a stiffness table that extrapolates to 0 there, or curves without an initial
    slope. A car cannot corner on such a tyre."""
    problems = []
    for axle in AXLES:
        load = known(vehicle.axle(axle).static_load)
        tires = vehicle.axle(axle).tires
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
        raise InputError(vehicle.source, problems)


def roll_notes(vehicle: Vehicle) -> list[str]:
    """Why the vehicle has no roll gradient although its roll data are all given."""
    return ["roll stiffness is less than W·h1: the body has no steady roll angle"] if vehicle.roll_unsteady else []


def tir_notes(**tires) -> list[str]:
    """The range notes of the .tir tyres among ``tires`` (axle name -> tyre): what their
    evaluations clamped to the file's valid ranges (:meth:`TirTire.range_notes`)."""
    out = []
    for axle, tire in tires.items():
        out += [f"{axle} tyres: {note}" for note in (getattr(tire, "range_notes", None) or list)()]
    return out
