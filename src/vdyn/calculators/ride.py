"""``vdyn ride``: ride rates, corner frequencies (Olley), damping, wheel hop and the
bounce/pitch modes of the sprung mass (Gillespie ch. 5)."""

from __future__ import annotations

import math

import numpy as np

from vdyn.calculators.base import Calculator
from vdyn.calculators.needs import Need, require
from vdyn.physics import ride as phys
from vdyn.physics.loads import mass_of_weight
from vdyn.result import Column, Result
from vdyn.units import display_size, display_unit
from vdyn.vehicle import Vehicle

ENDS = ("front", "rear")

#: One row per end (per wheel values).
COLUMNS = [
    Column("end", "text"),
    Column("spring_rate", "spring_rate"),
    Column("tire_rate", "spring_rate"),
    Column("ride_rate", "spring_rate"),
    Column("sprung_mass", "mass"),
    Column("ride_frequency", "frequency"),
    Column("damping", "damping"),
    Column("damping_ratio"),
    Column("unsprung_mass", "mass"),
    Column("wheel_hop_frequency", "frequency"),
    Column("body_mode_frequency", "frequency"),
    Column("body_mode_damping_ratio"),
    Column("wheel_hop_mode_frequency", "frequency"),
    Column("wheel_hop_mode_damping_ratio"),
]


NEEDS = (
    Need("mass.front_axle_load"),
    Need("mass.rear_axle_load"),
    Need("ride.front_spring_rate"),
    Need("ride.rear_spring_rate"),
)


def ride(vehicle: Vehicle) -> Result:
    """Per-end ride rate and frequency, Gillespie's damping ratio, the exact quarter-car modes
    (:func:`vdyn.physics.ride.quarter_car_modes`), and the 2-DOF bounce/pitch modes of the
    sprung mass.

    Sprung mass: the axle loads over g less two wheels' unsprung mass at each end (an
    unsprung mass left out is none, so the sprung mass is then the axle's whole mass, as in
    Gillespie's corner-frequency estimate from the wheel loads). The bounce/pitch model uses
    that sprung mass, its own CG (from the sprung masses at the two ends) and the axle ride
    rates; its centres are measured from that CG, positive ahead.

    The one-off run is the sweep's array form (:func:`ride_batch`) at one point.
    """
    return ride_batch(vehicle, 1).result(0)


def ride_batch(vehicle: Vehicle, points: int):
    """:func:`ride` of every point of a sweep at once (a :class:`~vdyn.result.SweepResult`): the vehicle's swept
    values are arrays of shape (points, 1); the same equations, rows and notes (the
    bounce/pitch modes of :func:`vdyn.physics.ride.bounce_pitch_modes`, per point)."""
    from typing import Any

    import numpy as np

    from vdyn.result import SweepResult

    require(vehicle, "ride", NEEDS)
    front_load, rear_load = vehicle.front.static_load, vehicle.rear.static_load
    r = vehicle.ride
    springs = {end: getattr(r, f"{end}_spring_rate") for end in ENDS}
    notes: list[tuple[object, object]] = []

    def one(x) -> np.ndarray:
        """A value per point, shape (points,); NaN for None."""
        return np.broadcast_to(np.asarray(np.nan if x is None else x, dtype=float).ravel(), (points,))

    def flat(x):
        """A spec value per point, shape (points,), or None where the spec has none."""
        return None if x is None else one(x)

    springs = {end: flat(v) for end, v in springs.items()}
    loads = {"front": flat(front_load), "rear": flat(rear_load)}
    tires = {end: flat(getattr(r, f"{end}_tire_rate")) for end in ENDS}
    unsprung = {end: flat(getattr(r, f"{end}_unsprung_mass")) for end in ENDS}
    dampers = {end: flat(getattr(r, f"{end}_damping")) for end in ENDS}
    with np.errstate(all="ignore"):
        rates = {end: one(phys.ride_rate(springs[end], tires[end])) for end in ENDS}
        sprung_wheel = {
            end: one(mass_of_weight(loads[end]) / 2 - (0.0 if unsprung[end] is None else unsprung[end])) for end in ENDS
        }
        freq = {end: one(phys.natural_frequency(rates[end], sprung_wheel[end])) for end in ENDS}
        zeta: dict[str, Any] = {}
        hop: dict[str, Any] = {}
        quarter: dict[str, Any] = {}
        cells: list[list[Any]] = []
        for end in ENDS:
            if dampers[end] is not None:
                zeta[end] = one(phys.damping_ratio(dampers[end], springs[end], sprung_wheel[end]))
            if unsprung[end] is not None and tires[end] is not None:
                hop[end] = one(phys.wheel_hop_frequency(springs[end], tires[end], unsprung[end]))
                if dampers[end] is None:
                    notes.append(
                        (True, f"{end}: no ride.{end}_damping, so the quarter-car modes are undamped (damping ratio 0)")
                    )
                quarter[end] = {
                    name: one(value)
                    for name, value in phys.quarter_car_modes(
                        sprung_wheel[end],
                        unsprung[end],
                        springs[end],
                        tires[end],
                        0.0 if dampers[end] is None else dampers[end],
                    ).items()
                }
                for kind in ("body", "wheel_hop"):
                    z = quarter[end][f"{kind}_damping_ratio"]
                    still = np.isfinite(z) & ~np.isfinite(quarter[end][f"{kind}_frequency"])
                    label = kind.replace("_", "-")
                    texts = [
                        f"{end} {label} mode: overdamped (damping ratio {x:.3g} >= 1), it does not oscillate "
                        "(its frequency empty)"
                        if o
                        else ""
                        for x, o in zip(z.tolist(), still.tolist(), strict=True)
                    ]
                    notes.append((still, texts))
                notes.append(
                    (
                        ~np.isfinite(quarter[end]["body_damping_ratio"]),
                        f"{end} quarter car: no mode oscillates (four real eigenvalues), so it has no body and "
                        "wheel-hop modes; left empty",
                    )
                )
            elif unsprung[end] is not None or tires[end] is not None:
                lacking = "tire_rate" if unsprung[end] is not None else "unsprung_mass"
                notes.append(
                    (True, f"{end} wheel hop and the quarter-car modes need ride.{end}_{lacking} too; left empty")
                )
            qc = quarter.get(end, {})
            cells.append(
                [
                    springs[end],
                    tires[end],
                    rates[end],
                    sprung_wheel[end],
                    freq[end],
                    dampers[end],
                    zeta.get(end),
                    unsprung[end],
                    hop.get(end),
                    qc.get("body_frequency"),
                    qc.get("body_damping_ratio"),
                    qc.get("wheel_hop_frequency"),
                    qc.get("wheel_hop_damping_ratio"),
                ]
            )
        rows: list[Any] = [list(ENDS)] + [np.stack([one(c[i]) for c in cells], axis=1) for i in range(len(COLUMNS) - 1)]

        mass = 2 * (sprung_wheel["front"] + sprung_wheel["rear"])
        modes: dict[str, Any] | None = None
        inertia: Any = None
        index: Any = None
        wheelbase = vehicle.wheelbase
        if wheelbase is None:
            notes.append((True, "bounce and pitch need geometry.wheelbase; left empty"))
        elif r.dynamic_index is None and r.pitch_inertia is None:
            notes.append((True, "bounce and pitch need ride.dynamic_index or ride.pitch_inertia; left empty"))
        else:
            a = one(wheelbase) * sprung_wheel["rear"] / (sprung_wheel["front"] + sprung_wheel["rear"])
            b = one(wheelbase) - a
            if r.pitch_inertia is not None:
                inertia = one(r.pitch_inertia)
                index = inertia / (mass * a * b)
            else:
                index = one(r.dynamic_index)
                inertia = one(phys.pitch_inertia_from_dynamic_index(mass, index, a, b))
            alpha, beta, gamma = phys.bounce_pitch_coefficients(
                2 * rates["front"], 2 * rates["rear"], mass, inertia, a, b
            )
            k2 = inertia / mass
            low, high = phys.mode_frequencies_squared(alpha, beta, gamma, k2)
            x_low = one(phys.oscillation_center(alpha, beta, gamma, k2, low))
            x_high = one(phys.oscillation_center(alpha, beta, gamma, k2, high))
            f_low, f_high = one(np.sqrt(low) / phys.TWO_PI), one(np.sqrt(high) / phys.TWO_PI)
            first = (np.abs(x_low) >= np.abs(x_high)) | np.isnan(x_high)
            modes = {
                "bounce_frequency": np.where(first, f_low, f_high),
                "bounce_center": np.where(first, x_low, x_high),
                "pitch_frequency": np.where(first, f_high, f_low),
                "pitch_center": np.where(first, x_high, x_low),
            }
            for name in ("bounce_center", "pitch_center"):
                notes.append(
                    (
                        ~np.isfinite(modes[name]),
                        f"{name.replace('_', ' ')}: at infinity (uncoupled: K_f·a = K_r·b, the mode is pure "
                        "bounce); left empty",
                    )
                )

    def mode(name):
        return None if modes is None else modes[name]

    summary = [
        (Column("bounce_frequency", "frequency"), one(mode("bounce_frequency"))),
        (Column("pitch_frequency", "frequency"), one(mode("pitch_frequency"))),
        (Column("bounce_center_ahead_of_cg", "length"), one(mode("bounce_center"))),
        (Column("pitch_center_ahead_of_cg", "length"), one(mode("pitch_center"))),
        (Column("front_ride_frequency", "frequency"), freq["front"]),
        (Column("rear_ride_frequency", "frequency"), freq["rear"]),
        (Column("frequency_ratio_front_rear"), freq["front"] / freq["rear"]),
        (Column("pitch_inertia", "inertia"), one(inertia)),
        (Column("dynamic_index"), one(index)),
        (Column("sprung_mass", "mass"), mass),
        (Column("front_ride_rate", "spring_rate"), rates["front"]),
        (Column("rear_ride_rate", "spring_rate"), rates["rear"]),
    ]
    for end in ENDS:
        if end in zeta:
            summary.append((Column(f"damping_ratio_{end}"), zeta[end]))
    for end in ENDS:
        if end in hop:
            summary.append((Column(f"{end}_wheel_hop_frequency", "frequency"), hop[end]))
    for end in ENDS:
        if end in quarter:
            summary += [
                (Column(f"body_mode_frequency_{end}", "frequency"), quarter[end]["body_frequency"]),
                (Column(f"body_mode_damping_ratio_{end}"), quarter[end]["body_damping_ratio"]),
                (Column(f"wheel_hop_frequency_{end}", "frequency"), quarter[end]["wheel_hop_frequency"]),
                (Column(f"wheel_hop_damping_ratio_{end}"), quarter[end]["wheel_hop_damping_ratio"]),
            ]
    result = SweepResult("ride", vehicle.name, vehicle.source, points, summary, COLUMNS, rows, 2, notes)
    if points == 1 and modes is not None:  # the mode shapes of --plot
        result.plot_data = {
            "wheelbase": float(one(wheelbase)[0]),
            "a": float(a[0]),
            "modes": {name: float(one(value)[0]) for name, value in modes.items()},
        }
    return result


def _shape(x, center, body):
    """Displacement at ``x`` of the mode whose centre is ``center`` (m ahead of the CG):
    z − x·θ ∝ (center − x), scaled to +1 at its largest on the body (``body`` = the x of the
    axles); uniform for a centre at infinity."""
    if center is None or not math.isfinite(center):
        return np.ones_like(x)
    ends = center - np.asarray(body)
    return (center - x) / ends[np.argmax(np.abs(ends))]


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): Bounce and pitch mode shapes:
    the sprung body's vertical motion along the wheelbase."""
    from vdyn.plots import panels, summary_value  # a figure's helpers: not imported for a table

    fig, axes = panels(plt, ax, (2, 1), figsize=(7, 6), sharex=True)
    scale = 1 / display_size("length", units)
    unit = display_unit("length", units)
    for r in results:
        data = r.plot_data
        if not data:
            continue
        a, wheelbase = data["a"], data["wheelbase"]
        body = (-(wheelbase - a), a)
        x = np.linspace(*body, 101)
        for ax, mode in zip(axes, ("bounce", "pitch"), strict=True):
            center = data["modes"][f"{mode}_center"]
            f = summary_value(r, f"{mode}_frequency", units)
            line = ax.plot(x * scale, _shape(x, center, body), label=f"{r.vehicle}: {f:.3g} Hz")[0]
            if center is not None and math.isfinite(center) and abs(center) < 2 * wheelbase:
                near = body[0] if center < body[0] else body[1]
                reach = np.array([near, center]) if not body[0] <= center <= body[1] else np.array([center])
                ax.plot(reach * scale, _shape(reach, center, body), linestyle=":", color=line.get_color())
                ax.plot([center * scale], [0], marker="o", color=line.get_color())
    for ax, mode in zip(axes, ("Bounce", "Pitch"), strict=True):
        ax.axhline(0, color="grey", linewidth=0.8)
        ax.set_ylabel(f"{mode}: relative motion")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_title("Mode shapes of the sprung mass, rear axle to front axle (o: centre)")
    axes[1].set_xlabel(f"position ahead of the sprung-mass CG [{unit}]")
    return fig


CALCULATOR = Calculator(
    "ride",
    ride,
    options={},
    needs=NEEDS,
    help="Ride: corner ride rates and frequencies (spring and tyre in series), damping, wheel hop, and the "
    "bounce/pitch modes of the sprung mass with their oscillation centres (Gillespie ch. 5).",
    example="vdyn ride vehicles/vdyn-ride-example.toml --units us",
    figure=figure,
    batch=ride_batch,
)
