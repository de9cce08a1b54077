"""``vdyn yaw-moment-diagram``: the Milliken yaw moment diagram at one speed on the
four-wheel quasi-steady model (Milliken & Milliken 1995 ch. 8; physics:
:mod:`vdyn.physics.yaw_moment`)."""

from __future__ import annotations

import numpy as np

from vdyn import G0
from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.cornering import tir_notes
from vdyn.calculators.limit_car import BRAKE_NEEDS, limit_car
from vdyn.calculators.limit_car import NEEDS as LIMIT_NEEDS
from vdyn.calculators.needs import Need
from vdyn.calculators.shared import MU, SIGNED_AY, SPEED
from vdyn.options import Bounds
from vdyn.physics import yaw_moment as phys
from vdyn.plots import panels
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_unit, from_display, in_display
from vdyn.vehicle import Vehicle

COLUMNS = [
    Column("body_slip_angle", "angle"),
    Column("steer_angle", "angle"),
    Column("lateral_acceleration", "acceleration"),
    Column("yaw_moment", "torque"),
    Column("yaw_moment_coefficient", "number", "yaw moment N/(W L)"),
]
#: the limit car's keys; braking (--ax below 0) needs the brakes' fixed share
NEEDS = LIMIT_NEEDS + tuple(
    Need(n.key, when=lambda v, o: (o.get("ax") or 0.0) < 0, why="with --ax below 0") for n in BRAKE_NEEDS
)
#: the largest |β| and |δ| of the grid (the small-angle model's reach, LR 314 §3.1)
MAX_ANGLE = 30.0  # deg


def yaw_moment_diagram(
    vehicle: Vehicle, *, speed: float, ax: float, betas: list[float], steers: list[float], mu: float | None
) -> Result:
    """Rows per (β, δ) pair (β outer, δ inner), the summary (module docstring of
    :mod:`vdyn.physics.yaw_moment`) and the figure's data; SI keywords."""
    car, notes = limit_car(vehicle, mu, "yaw-moment-diagram", brakes=ax < 0, needs=NEEDS, ax=ax)
    beta = np.asarray(betas, dtype=float)
    delta = np.asarray(steers, dtype=float)
    B, D = np.meshgrid(beta, delta, indexing="ij")
    states = phys.yaw_moments(car, speed, ax, B, D)
    ay, moment = states.lateral_acceleration, states.yaw_moment
    scale = car.weight * car.wheelbase
    n_delta, n_beta = phys.straight_ahead_derivatives(car, speed, ax)
    trim = phys.trim_lateral_acceleration(B, D, ay, moment)
    if not states.solved.all():
        notes.append(
            f"{int((~states.solved).sum())} of {states.solved.size} (beta, steer) pairs have no steady force "
            "balance (a driven or braked wheel cannot carry its longitudinal force there): left empty"
        )
    if not np.isfinite(trim):
        notes.append("the yaw moment does not change sign on the grid: no trimmed state, trim empty")
    if np.isfinite(moment).any():
        k = np.unravel_index(np.nanargmax(moment), moment.shape)
        peak: list = [float(moment[k]), float(B[k]), float(D[k]), float(ay[k])]
    else:
        peak = [None] * 4
    summary = [
        (Column("trim_lateral_acceleration", "acceleration"), finite_or_none(trim)),
        (Column("max_yaw_moment", "torque"), peak[0]),
        (Column("max_yaw_moment_body_slip_angle", "angle"), peak[1]),
        (Column("max_yaw_moment_steer_angle", "angle"), peak[2]),
        (Column("max_yaw_moment_lateral_acceleration", "acceleration"), peak[3]),
        (
            Column("control_moment_derivative", "roll_stiffness", "control moment derivative N_delta"),
            finite_or_none(n_delta),
        ),
        (
            Column("stability_moment_derivative", "roll_stiffness", "stability moment derivative N_beta"),
            finite_or_none(n_beta),
        ),
        (Column("speed", "speed"), speed),
        (Column("longitudinal_acceleration", "acceleration"), ax),
    ]
    rows = [
        [
            float(B[i, j]),
            float(D[i, j]),
            finite_or_none(ay[i, j]),
            finite_or_none(moment[i, j]),
            finite_or_none(moment[i, j] / scale),
        ]
        for i in range(beta.size)
        for j in range(delta.size)
    ]
    notes.extend(tir_notes(front=car.front, rear=car.rear))
    result = Result("yaw-moment-diagram", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
    result.plot_data = {
        "betas": beta,
        "steers": delta,
        "ay_g": ay / G0,
        "coefficient": moment / scale,
        "trim_g": trim / G0 if np.isfinite(trim) else None,
        "speed": speed,
    }
    return result


ANGLES = Bounds(-from_display(MAX_ANGLE, "angle"), from_display(MAX_ANGLE, "angle"))


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): The Milliken yaw moment
    diagram: yaw moment coefficient N/(W L) against lateral acceleration, lines of constant
    steer (solid) and of constant body slip (dashed)."""
    fig, ax = panels(plt, ax, (1, 1), figsize=(7, 5.5))
    for r in results:
        d = r.plot_data
        if not d:
            continue
        ay, cn = np.asarray(d["ay_g"]), np.asarray(d["coefficient"])
        betas, steers = in_display(np.asarray(d["betas"]), "angle"), in_display(np.asarray(d["steers"]), "angle")
        for j, steer in enumerate(steers):
            ax.plot(ay[:, j], cn[:, j], color="tab:blue", lw=1.2 if steer == 0 else 0.7)
        for i, beta in enumerate(betas):
            ax.plot(ay[i, :], cn[i, :], color="tab:red", ls="--", lw=1.2 if beta == 0 else 0.6)
        for j in (0, steers.size - 1):
            k = np.nanargmax(ay[:, j]) if np.isfinite(ay[:, j]).any() else None
            if k is not None:
                ax.annotate(f"δ {steers[j]:g}°", (ay[k, j], cn[k, j]), fontsize=7, color="tab:blue")
        for i in (0, betas.size - 1):
            k = np.nanargmax(cn[i, :]) if np.isfinite(cn[i, :]).any() else None
            if k is not None:
                ax.annotate(f"β {betas[i]:g}°", (ay[i, k], cn[i, k]), fontsize=7, color="tab:red")
        if d.get("trim_g") is not None:
            ax.axvline(d["trim_g"], color="k", lw=0.8, ls=":")
        speed = f"{in_display(d['speed'], 'speed', units):.4g} {display_unit('speed', units)}"
        ax.set_title(f"{r.vehicle}: yaw moment diagram at {speed}")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.plot([], [], color="tab:blue", label="constant steer δ")
    ax.plot([], [], color="tab:red", ls="--", label="constant body slip β")
    ax.set_xlabel("lateral acceleration [g]")
    ax.set_ylabel("yaw moment coefficient $N/(W\\,L)$")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return fig


CALCULATOR = Calculator(
    "yaw-moment-diagram",
    yaw_moment_diagram,
    options={
        "speed": Option(
            "quantity",
            "speed",
            bounds=SPEED.bounds,
            metavar="SPEED",
            default="100 km/h",
            help="Constant speed > 0, unit optional (bare numbers km/h).",
        ),
        "ax": Option(
            "quantity",
            "acceleration",
            bounds=SIGNED_AY,
            metavar="AX",
            default="0 g",
            help="Path acceleration, + forward (drive), - braking, -3 to 3 g (bare numbers g).",
        ),
        "betas": Option(
            "range",
            "angle",
            bounds=ANGLES,
            max_points=501,
            metavar="RANGE",
            default="-10:10:1 deg",
            help="Body slip angles (ISO 8855), -30 to 30 deg, at most 501: list or START:STOP:STEP (bare numbers deg).",
        ),
        "steers": Option(
            "range",
            "angle",
            bounds=ANGLES,
            max_points=501,
            metavar="RANGE",
            default="-10:10:1 deg",
            help="Road-wheel steer angles, -30 to 30 deg, at most 501: list or START:STOP:STEP (bare numbers deg).",
        ),
        "mu": MU,
    },
    needs=NEEDS,
    help="Milliken yaw moment diagram at a constant speed: lateral acceleration and yaw moment per body slip and "
    "steer on the four-wheel model; trim limit, control and stability derivatives (Milliken ch. 8).",
    example="vdyn yaw-moment-diagram vehicles/rrl-lr314-saloon.toml --speed 60 --plot ymd.png",
    figure=figure,
)
