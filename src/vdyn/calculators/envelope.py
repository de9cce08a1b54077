"""``vdyn combined-braking-envelope``: the largest cornering acceleration held on a constant
radius while braking steadily, and how control is lost (Harris & Riley LR 314 §4, Fig. 13)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace
from typing import Any, NoReturn

import numpy as np

from vdyn import G0
from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.cornering import (
    STIFFNESS,
    axle_tire,
    friction_notes,
    require_positive_stiffness,
    road_mu_needed,
    roll_notes,
    tir_notes,
)
from vdyn.calculators.needs import AXLE_LOADS, Need, known, require
from vdyn.calculators.shared import ACCELERATION, MU, RADIUS
from vdyn.physics import envelope as phys
from vdyn.physics.aero import air_drag_factor, drive_front_share
from vdyn.physics.envelope_limits import (
    SUMMARY_PHASES,
    EnvelopeSummary,
    Failure,
    envelope_summary,
    max_cornering,
    state_at,
)
from vdyn.plots import panels
from vdyn.progress import phases
from vdyn.result import WANT_ALL, Column, Result
from vdyn.units import display_unit, in_display, in_g
from vdyn.vehicle import Vehicle

DEFAULT_DECELS_G = [round(0.01 * i, 10) for i in range(51)]  # 0:0.5:0.01 g

WHEELS = ("front_outer", "front_inner", "rear_outer", "rear_inner")
COLUMNS = [
    Column("deceleration", "acceleration_g"),
    Column("max_lateral_acceleration", "acceleration_g"),
    Column("max_speed", "speed"),
    Column("limit", "text"),
    Column("steer_angle", "angle"),
    Column("body_slip_angle", "angle"),
    Column("front_slip_angle", "angle"),
    Column("rear_slip_angle", "angle"),
    *[Column(f"load_{w}", "force") for w in WHEELS],
    *[Column(f"bfc_{w}") for w in WHEELS],
]
STEER_COLUMNS = [
    Column("deceleration", "acceleration_g"),
    Column("lateral_acceleration", "acceleration_g"),
    Column("steer_angle", "angle"),
    Column("body_slip_angle", "angle"),
    Column("front_slip_angle", "angle"),
    Column("rear_slip_angle", "angle"),
]


NEEDS = (
    *AXLE_LOADS,
    Need("mass.cg_height"),
    Need("geometry.front_track"),
    Need("geometry.rear_track"),
    Need("brakes.proportioning"),
    Need("mass.yaw_inertia"),
    STIFFNESS,
    Need("road.mu", when=road_mu_needed, option="mu"),
)


def build_car(vehicle: Vehicle, mu: float | None) -> tuple[phys.Car, list[str]]:
    """The quasi-steady model's inputs (:class:`vdyn.physics.envelope.Car`) and the notes."""
    require(vehicle, "combined-braking-envelope", NEEDS, mu=mu)
    share = known(vehicle.brakes.proportioning)
    road_mu = mu if mu is not None else vehicle.road_mu
    require_positive_stiffness(vehicle)
    v = vehicle
    if v.transfer_model is None:
        kf, kr = v.front.roll_stiffness, v.rear.roll_stiffness
        if kf is not None and kr is not None and v.lateral_transfer_front_share is None:
            from vdyn.errors import InputError, Problem

            limit = known(v.weight) * (v.h1 or 0.0)
            raise InputError(
                v.source,
                [
                    Problem(
                        "suspension.front_roll_stiffness",
                        f"roll stiffness too low for a steady roll angle (given K_phi_f + K_phi_r = "
                        f"{kf + kr:.6g} N*m/rad, expected more than W*h1 = {limit:.6g} N*m/rad)",
                    )
                ],
            )
        raise_missing(
            v,
            "suspension.lateral_transfer_front_share",
            "both roll stiffnesses or suspension.lateral_transfer_front_share",
        )
    if share.kind != "fixed":
        raise_missing(v, "brakes.proportioning", '{ kind = "fixed", front_share = ... } (a valve has no single ratio)')
    aero = v.aero
    notes = roll_notes(v) + friction_notes(v, mu)
    if v.driveline.driven is None:
        notes.append("driveline.driven not given: a drive force, when needed, goes to the rear axle")
    if aero.drag_coefficient is None or aero.frontal_area is None:
        notes.append("no aerodynamic drag: aero.drag_coefficient and aero.frontal_area not both given")
    car = quasi_steady_car(
        v, road_mu, drive=True, driven=v.driveline.driven or "rear", brake_share=known(share.front_share)
    )
    return car, notes


def quasi_steady_car(
    vehicle: Vehicle, road_mu: float | None, *, drive: bool, driven: str | None, brake_share: float | None
) -> phys.Car:
    """The four-wheel quasi-steady model of ``vehicle`` (:class:`vdyn.physics.envelope.Car`),
    the one model of ``combined-braking-envelope`` and ``handling-diagram``: the tyres on a
    road of friction ``road_mu``, the drive on the ``driven`` axle (``drive`` False: no
    longitudinal forces, the classic model), the brakes' front share, and the steer effects
    of the spec (roll steer, compliance steer with the aligning-torque compliance of the front
    axle, camber per roll: LR 314 §3.4.6). Keys the model does without are left out: no CG
    height, no longitudinal transfer; no yaw inertia, none (the yaw deceleration I·m·g/ρ is
    zero at constant speed)."""
    v = vehicle
    weight = known(v.weight)
    aero = v.aero
    trail, ks = v.front.tires.pneumatic_trail, v.steering_stiffness
    aligning = trail / ks if (trail and ks) else 0.0
    return phys.Car(
        weight=weight,
        a=known(v.a),
        b=known(v.b),
        cg_height=v.cg_height,
        yaw_inertia=v.yaw_inertia,
        front=axle_tire(v, "front", road_mu),
        rear=axle_tire(v, "rear", road_mu),
        front_share=brake_share,
        drive_front_share=drive_front_share(driven or "rear", known(v.front.static_load), weight),
        aero=air_drag_factor(aero.air_density, aero.drag_coefficient, aero.frontal_area),
        rolling=aero.rolling_resistance_coefficient or 0.0,
        transfer=v.lateral_transfer,
        drive=drive,
        roll_gradient=v.roll_gradient or 0.0,
        camber_per_roll=(v.front.camber_per_roll, v.rear.camber_per_roll),
        roll_steer=(v.front.roll_steer, v.rear.roll_steer),
        compliance=(v.front.compliance_steer + aligning, v.rear.compliance_steer),
    )


def raise_missing(vehicle: Vehicle, key: str, expected: str) -> NoReturn:
    from vdyn.errors import InputError, Problem

    raise InputError(
        vehicle.source, [Problem(key, f"missing; combined-braking-envelope needs it (expected {expected})")]
    )


def combined_braking_envelope(
    vehicle: Vehicle,
    *,
    mu: float | None,
    radius: float,
    decels: list[float] | None,
    table: str,
    want: Iterable[str] = WANT_ALL,
) -> Result:
    """The envelope's rows and summary (LR 314 §4, :mod:`vdyn.physics.envelope_limits`).

    ``want``: what the caller reads, of "rows" (the table), "summary" and "figure" (the plot
    data, from the rows): the CLI's CSV asks the rows, ``check`` and ``snapshot`` the summary
    (no rows solved), ``--plot`` adds the figure. What is not asked for is not solved: the
    summary's values are then None, the table empty."""
    want = frozenset(want)
    car, notes = build_car(vehicle, mu)
    summary_phases = SUMMARY_PHASES if "summary" in want else 0
    if not want & {"rows", "figure"}:
        with phases(summary_phases, "envelope") as bar:
            summary = envelope_summary(car, radius, progress=bar.advance) if "summary" in want else None
        entries = summarise(summary, radius)
        notes.extend(tir_notes(front=car.front, rear=car.rear))
        return Result("combined-braking-envelope", vehicle.name, vehicle.source, entries, COLUMNS, [], notes)
    # a bar on a terminal of the CLI's run after a second: the rows, the summary's searches
    with phases(1 + summary_phases + (table == "steer"), "envelope") as bar:
        return _with_rows(vehicle, car, notes, radius, decels, table, want, bar)


def _with_rows(vehicle: Vehicle, car, notes: list[str], radius: float, decels, table: str, want, bar) -> Result:
    """:func:`combined_braking_envelope` with its rows, ``bar`` advanced as each phase ends."""
    path = phys.Path(radius=radius)
    user_decels = decels is not None
    m = in_g(np.asarray(decels, dtype=float)) if user_decels else np.asarray(DEFAULT_DECELS_G)
    limits = max_cornering(car, m, path)
    bar.advance()
    phys.record(car, limits.state.take(np.nonzero(limits.started)[0]))
    # (a .tir tyre's notes of the ranges its evaluations clamped cover what is written: the
    # rows, and the summary where it is solved with them)
    solved = summarise(
        envelope_summary(car, radius, rows=(m, limits), progress=bar.advance) if "summary" in want else None, radius
    )
    ok = limits.started
    if not user_decels and not ok.all():
        stop = int(np.argmin(ok))
        m = m[:stop]
        notes.append(f"control is impossible from {DEFAULT_DECELS_G[stop]:.2f} g deceleration on: rows stop there")
    elif not ok.all():
        notes.append("no cornering level is controllable at some decelerations: those rows are empty")
    if table == "steer":
        rows = steer_rows(car, path, m, limits)
        bar.advance()
        notes.extend(tir_notes(front=car.front, rear=car.rear))
        return Result("combined-braking-envelope", vehicle.name, vehicle.source, solved, STEER_COLUMNS, rows, notes)
    notes.extend(tir_notes(front=car.front, rear=car.rear))
    st = limits.state
    rows = []
    for i in range(m.size):
        if not ok[i]:
            rows.append([m[i]] + [None] * (len(COLUMNS) - 1))
            continue
        rows.append(
            [
                m[i],
                float(limits.limit[i]),
                float(phys.path_speed(limits.limit[i], radius)),
                str(limits.why[i]),
                float(st.delta[i]),
                float(st.beta_iso[i]),
                float(st.alpha_front[i]),
                float(st.alpha_rear[i]),
                *[float(st.loads[w][i]) for w in range(4)],
                *[float(st.bfc[w][i]) for w in range(4)],
            ]
        )
    result = Result("combined-braking-envelope", vehicle.name, vehicle.source, solved, COLUMNS, rows, notes)
    if "figure" in want:
        result.plot_data = {
            "decel": m,
            "n": np.where(ok[: m.size], limits.limit[: m.size], np.nan),
            "limit": limits.why[: m.size],
            "radius": radius,
        }
    return result


#: The summary metrics, in order (physics: :class:`vdyn.physics.envelope_limits.EnvelopeSummary`).
SUMMARY_KEYS = (
    "max_lateral_acceleration",
    "max_deceleration",
    "deceleration_at_10pct_lateral_loss",
    "max_deceleration_share_at_10pct_lateral_loss",
    "spin_to_plough_deceleration",
)
#: The summary metrics' kinds.
KINDS = {"max_deceleration_share_at_10pct_lateral_loss": "number"}


def _column(name: str) -> Column:
    """The result column of the summary metric ``name``."""
    return Column(name, KINDS.get(name, "acceleration"))


def summarise(summary: EnvelopeSummary | None, radius: float) -> list[tuple[Column, Any]]:
    """The summary's entries, SI (accelerations in m/s², the share as it is; all None where
    the summary was not asked for)."""

    def si(x: float | None) -> float | None:
        return None if x is None else x * G0

    s = summary
    values = {
        "max_lateral_acceleration": None if s is None else si(s.constant_speed_limit),
        "max_deceleration": None if s is None else si(s.max_deceleration),
        "deceleration_at_10pct_lateral_loss": None if s is None else si(s.ten_percent_loss_deceleration),
        "max_deceleration_share_at_10pct_lateral_loss": None if s is None else s.ten_percent_loss_share,
        "spin_to_plough_deceleration": None if s is None else si(s.spin_to_plough_deceleration),
    }
    return [(_column(name), values[name]) for name in SUMMARY_KEYS] + [(Column("radius", "length"), radius)]


LEVEL_STEP = 0.02  # g: the steer table's cornering levels


def steer_rows(car: phys.Car, path: phys.Path, m, limits: Failure):
    """Steer and body slip vs cornering level for each deceleration (LR 314 Fig. 14): levels 0,
    0.02, … and the limit, each state solved from its search's states nearby."""
    entries, levels, starts = [], [], []
    for i, mi in enumerate(m):
        if not limits.started[i]:
            continue
        top = float(limits.limit[i])
        for n in np.append(np.arange(0.0, top, LEVEL_STEP), top):
            entries.append(mi)
            levels.append(n)
            starts.append(state_at(car, path, limits, i, float(n)))
    if not entries:
        return []
    st = phys.solve(car, path, np.array(entries), np.array(levels), start=np.stack(starts, axis=1))
    phys.record(car, st)
    return [
        [
            entries[j],
            levels[j],
            float(st.delta[j]),
            float(st.beta_iso[j]),
            float(st.alpha_front[j]),
            float(st.alpha_rear[j]),
        ]
        for j in range(len(entries))
    ]


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): The LR 314 Fig. 13 envelope:
    maximum cornering acceleration vs deceleration, the limit points marked by how control is
    lost (spin or plough)."""
    fig, ax = panels(plt, ax, (1, 1), figsize=(7, 5))
    for r in results:
        d = r.plot_data
        if not d:
            continue
        m, n, why = d["decel"], d["n"], np.asarray(d["limit"])
        line = ax.plot(m, n, label=r.vehicle)[0]
        ax.fill_between(m, 0, n, color=line.get_color(), alpha=0.08)
        for kind, marker in (("spin", "x"), ("plough", "o")):
            pick = why == kind
            if np.any(pick):
                ax.scatter(
                    m[pick],
                    n[pick],
                    marker=marker,
                    color=line.get_color(),
                    s=22,
                    label=f"{r.vehicle}: {kind}",
                    facecolors="none" if marker == "o" else None,
                )
        radius = f"{in_display(d['radius'], 'distance', units):.3g} {display_unit('distance', units)}"
        ax.set_title(f"Braking in a turn, R = {radius} (LR 314 Fig. 13)")
    ax.set_xlabel("deceleration [g]")
    ax.set_ylabel("maximum cornering acceleration [g]")
    ax.text(
        0.98,
        0.97,
        "above the curve: control lost\nx spin (rear / eq 33), o plough (front)",
        transform=ax.transAxes,
        ha="right",
        va="top",
        fontsize=8,
    )
    ax.grid(True, alpha=0.3)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="lower left")
    return fig


CALCULATOR = Calculator(
    "combined-braking-envelope",
    combined_braking_envelope,
    options={
        "mu": MU,
        "radius": replace(
            RADIUS,
            default="45.8 m",
            help="Path radius, unit optional (bare numbers m; the paper's "
            "150 ft path is 45.8 m); at least 1 m and more than the "
            "wheelbase.",
        ),
        "decels": Option(
            "range",
            "acceleration",
            bounds=ACCELERATION,
            max_points=1001,
            metavar="RANGE",
            default_note="0:0.5:0.01, stopping where control is impossible",
            help="Decelerations, 0 to 3 g, at most 1001: list or START:STOP:STEP (bare numbers g).",
        ),
        "table": Option(
            "choice",
            choices=("envelope", "steer"),
            metavar="envelope|steer",
            default="envelope",
            help="Rows: envelope, or steer (steer and body slip vs cornering level, Fig. 14).",
        ),
    },
    needs=NEEDS,
    help="Maximum cornering while braking on a constant radius: four wheels, combined slip, spin or plough "
    "(LR 314 §4).",
    example="vdyn combined-braking-envelope vehicles/rrl-lr314-saloon.toml --plot envelope.png",
    figure=figure,
    slow=True,
)
