"""``vdyn tire``: one axle's tyre curves, whatever its model — F_y against slip angle,
F_x against slip ratio, the combined grid, and per load the cornering stiffness at zero
slip, the peaks and the slips where they are (physics/tires/slip.py).

Rows (``--table curves``): for each load the lateral sweep (``--slip-angles`` at κ = 0) and
the longitudinal sweep (``--slip-ratios`` at α = 0), marked by ``sweep``; ``--table
combined``: every slip angle with every slip ratio; ``--table summary``: one row per load.
The command summary (the ``[[checks]]`` metrics) is the summary row at the nominal load: the
axle's static wheel load when ``--loads`` is not given, else the first load given.
``--compare SPEC2`` adds the same axle's tyre of a second spec at the same loads and slips;
every row then names its vehicle.

``--side`` (``.tir`` tyres; :mod:`vdyn.physics.tires.tir_tire`): ``as-written`` (default), the
file on its own TYRESIDE; ``left``/``right``, the wheel on that side of the car (the mirror
image on the side the file was not measured on); ``axle``, the mean of the two wheels. A
note says which. Every other model is the same on both sides.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.cornering import friction_notes, friction_scale
from vdyn.calculators.needs import Need, require
from vdyn.calculators.shared import MU
from vdyn.errors import OptionError
from vdyn.options import Bounds
from vdyn.physics.tires.brush import BrushTire
from vdyn.physics.tires.slip import (
    cornering_stiffness_at_zero,
    longitudinal_stiffness_at_zero,
    tire_forces,
)
from vdyn.physics.tires.tir_tire import TirTire
from vdyn.plots import panels
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import from_display, in_display, quantity
from vdyn.vehicle import Vehicle
from vdyn.vehicle.tires import AxleTires

DEFAULT_SLIP_ANGLES = from_display(np.arange(0.0, 15.0 + 1e-9, 0.5), "angle")  # 0 … 15 deg
DEFAULT_SLIP_RATIOS = np.round(np.arange(-0.3, 0.3 + 1e-9, 0.02), 12)
DEFAULT_LOAD_FACTORS = (0.5, 1.0, 1.5)  # × the static wheel load

CURVE_COLUMNS = [
    Column("sweep", "text"),
    Column("load", "force"),
    Column("slip_angle", "angle"),
    Column("slip_ratio", "number"),
    Column("camber", "angle"),
    Column("lateral_force", "force"),
    Column("longitudinal_force", "force"),
    Column("aligning_moment", "torque"),
]
SUMMARY_COLUMNS = [
    Column("load", "force"),
    Column("cornering_stiffness", "cornering_stiffness"),
    Column("peak_lateral_force", "force"),
    Column("slip_angle_at_peak", "angle"),
    Column("peak_lateral_mu", "number"),
    Column("longitudinal_stiffness", "force"),
    Column("peak_longitudinal_mu", "number"),
]
VEHICLE = Column("vehicle", "text")


def _tires(v: Vehicle, options) -> AxleTires:
    return v.axle(options.get("axle") or "front").tires


def _table(v: Vehicle, options) -> bool:
    return _tires(v, options).model_name == "table"


def _axle_is(axle: str):
    return lambda v, options: (
        (options.get("axle") or "front") == axle and options.get("loads") is None and options.get("points") is None
    )


#: Of the chosen axle's tyres (the ``axle`` option): measured curves for a table, else a
#: cornering stiffness; the road friction where the tyre has none of its own; the axle load
#: (half of it is the static wheel load) where --loads is not given.
NEEDS = (
    Need("tires.curves", when=lambda v, o: _table(v, o) and not _tires(v, o).has_stiffness),
    Need("tires.cornering_stiffness", when=lambda v, o: not _table(v, o) and not _tires(v, o).has_stiffness),
    Need(
        "road.mu",
        when=lambda v, o: (t := _tires(v, o)).params["mu"] is None and not t.own_friction,
        option="mu",
    ),
    *(Need(f"mass.{axle}_axle_load", when=_axle_is(axle)) for axle in ("front", "rear")),
)


class AxleTire:
    """One axle's tyre of one spec, with the values the command reports on."""

    def __init__(self, vehicle: Vehicle, axle: str, mu: float | None, loads, side: str = "as-written"):
        require(vehicle, "tire", NEEDS, axle=axle, mu=mu, loads=loads)
        self.vehicle = vehicle
        tires = vehicle.axle(axle).tires
        self.model_name = tires.model_name
        road_mu = mu if mu is not None else vehicle.road_mu
        static = vehicle.axle(axle).static_load
        self.static_wheel_load = None if static is None else static / 2
        weight = vehicle.weight
        nominal = weight / 4 if weight is not None else (self.static_wheel_load or float(np.asarray(loads)[0]))
        # nominal load W/4; a friction of the tyres' own scaled to --mu's road (cornering.friction_scale)
        self.tire = tires.model(
            road_mu=road_mu, weight=4 * nominal, friction_scale=friction_scale(vehicle, axle, road_mu)
        )
        self.trail = tires.pneumatic_trail or 0.0
        self.notes: list[str] = []
        if isinstance(self.tire, TirTire):
            self.tire = self.tire.mounted(side)
            self.notes.append(self.tire.side_note())
        elif side != "as-written":
            self.notes.append(f"--side does not apply to the {self.model_name} model: it is the same on both sides")
        if isinstance(self.tire, BrushTire) and self.tire.half_length() is None:
            self.notes.append(
                "aligning moment is 0: the brush model needs tires.contact_length (or "
                "tires.pneumatic_trail, a third of the half length) for its moment"
            )
        elif self.model_name not in ("brush", "tir"):
            self.notes.append(
                f"aligning moment = pneumatic trail x F_y: the {self.model_name} model has no moment of "
                "its own" + ("" if self.trail else " (and tires.pneumatic_trail is not given: 0)")
            )
        self.notes += friction_notes(vehicle, mu, (axle,))

    def forces(self, alpha, kappa, fz, camber):
        return tire_forces(self.tire, alpha, kappa, fz, camber, self.trail)

    def summary(self, fz: float, alphas, kappas, camber: float) -> tuple[list, list[str]]:
        """The summary row at one load and the notes it needs."""
        notes = []
        fy = np.abs(self.forces(alphas, 0.0, fz, camber)[1])
        fx = np.abs(self.forces(0.0, kappas, fz, camber)[0])
        i = int(np.argmax(fy >= fy.max() * (1 - 1e-12)))  # the first of equal maxima (a held curve)
        if i == len(alphas) - 1 and len(alphas) > 1 and fy[-1] > fy[-2] * (1 + 1e-9):
            notes.append(
                f"at {fz:.6g} N the lateral force still rises at the last slip angle "
                f"({in_display(alphas[-1], 'angle'):g} deg): the peak lies beyond the sweep"
            )
        with np.errstate(divide="ignore", invalid="ignore"):
            row = [
                fz,
                float(cornering_stiffness_at_zero(self.tire, fz)),
                float(fy[i]),
                float(alphas[i]),
                float(fy[i] / fz),
                float(longitudinal_stiffness_at_zero(self.tire, fz)),
                float(np.max(fx) / fz),
            ]
        return [finite_or_none(x) for x in row], notes


def tire(
    vehicle: Vehicle,
    axle: str = "front",
    loads=None,
    slip_angles=None,
    slip_ratios=None,
    camber: float | None = None,
    table: str = "curves",
    compare: str | None = None,
    mu: float | None = None,
    side: str = "as-written",
    points: str | None = None,
    precision: str = "6",
    axes: str | None = None,
    alpha_star: str | None = None,
    gamma_star: str | None = None,
    limits: bool = True,
    equations: str | None = None,
    turn_slip_form: str | None = None,
) -> Result:
    """The tyre curves and their summary (module docstring); with ``points`` every Magic
    Formula output at each operating point of that CSV (:mod:`vdyn.calculators.tire_points`)."""
    conventions = {
        "axes": axes,
        "alpha_star": alpha_star,
        "gamma_star": gamma_star,
        "equations": equations,
        "turn_slip_form": turn_slip_form,
    }
    if points is not None:
        grid = {
            "loads": loads is not None,
            "slip-angles": slip_angles is not None and not np.array_equal(slip_angles, DEFAULT_SLIP_ANGLES),
            "slip-ratios": slip_ratios is not None and not np.array_equal(slip_ratios, DEFAULT_SLIP_RATIOS),
            "camber": bool(camber),
            "table": table != "curves",
            "compare": compare is not None,
            "mu": mu is not None,
        }
        for flag, given_ in grid.items():
            if given_:
                raise OptionError(
                    flag,
                    "not with --points (given both; the points file gives every operating point"
                    + (", and a .tir tyre's friction is its own (LMUX, LMUY)" if flag == "mu" else "")
                    + f": expected --points or --{flag})",
                )
        return _points(vehicle, axle, side, points, precision, limits, conventions)
    for option, value in {
        **conventions,
        "no-limits": None if limits else True,
        "precision": None if precision == "6" else precision,
    }.items():
        if value is not None:
            raise OptionError(
                option.replace("_", "-"), "applies to --points only (given without --points, expected --points FILE)"
            )
    alphas = np.asarray(DEFAULT_SLIP_ANGLES if slip_angles is None else slip_angles, dtype=float)
    kappas = np.asarray(DEFAULT_SLIP_RATIOS if slip_ratios is None else slip_ratios, dtype=float)
    gamma = 0.0 if camber is None else float(camber)
    main = AxleTire(vehicle, axle, mu, loads, side)
    if loads is None:
        wheel = main.static_wheel_load
        assert wheel is not None  # required when --loads is not given
        load_list = sorted(f * wheel for f in DEFAULT_LOAD_FACTORS)
        nominal = wheel
    else:
        load_list = [float(x) for x in loads]
        nominal = load_list[0]
    specs = [(vehicle, main)]
    if compare is not None:
        from vdyn.spec.loader import load_spec

        other = Vehicle.from_spec(load_spec(compare))
        specs.append((other, AxleTire(other, axle, mu, load_list, side)))
    notes = list(main.notes)
    for _, t in specs[1:]:
        notes += [f"{t.vehicle.name}: {n}" for n in t.notes]

    rows, summary_rows, plot = [], [], []
    for _, t in specs:
        name = [t.vehicle.name] if compare is not None else []
        entry: dict[str, Any] = {
            "vehicle": t.vehicle.name,
            "model": t.model_name,
            "loads": load_list,
            "alpha": alphas,
            "kappa": kappas,
            "fy": [],
            "fx": [],
            "grid_fx": [],
            "grid_fy": [],
            # the figure samples its curves densely itself (only when it is drawn): the forces
            "forces": t.forces,
            "camber": gamma,
        }
        for fz in load_list:
            fx_a, fy_a, mz_a = t.forces(alphas, 0.0, fz, gamma)
            fx_k, fy_k, mz_k = t.forces(0.0, kappas, fz, gamma)
            gfx, gfy, gmz = t.forces(alphas[:, None], kappas[None, :], fz, gamma)
            entry["fy"].append(fy_a)
            entry["fx"].append(fx_k)
            entry["grid_fx"].append(gfx)
            entry["grid_fy"].append(gfy)
            if table == "curves":
                rows += [
                    [*name, "lateral", fz, a, 0.0, gamma, y, x, m]
                    for a, x, y, m in zip(alphas, fx_a, fy_a, mz_a, strict=True)
                ]
                rows += [
                    [*name, "longitudinal", fz, 0.0, k, gamma, y, x, m]
                    for k, x, y, m in zip(kappas, fx_k, fy_k, mz_k, strict=True)
                ]
            elif table == "combined":
                for i, a in enumerate(alphas):
                    rows += [
                        [*name, "combined", fz, a, k, gamma, gfy[i, j], gfx[i, j], gmz[i, j]]
                        for j, k in enumerate(kappas)
                    ]
            row, row_notes = t.summary(fz, alphas, kappas, gamma)
            summary_rows.append([*name, *row])
            notes += [f"{t.vehicle.name}: {n}" if compare is not None else n for n in row_notes]
        plot.append(entry)

    first, _ = main.summary(nominal, alphas, kappas, gamma)
    for _, t in specs:  # a .tir file's ranges that the rows and summary went beyond
        if isinstance(t.tire, TirTire):
            notes += [f"{t.vehicle.name}: {n}" if compare is not None else n for n in t.tire.range_notes()]
    summary = list(zip(SUMMARY_COLUMNS, first, strict=True)) + [
        (Column("model", "text"), main.model_name),
        (Column("axle", "text"), axle),
    ]
    prefix = [VEHICLE] if compare is not None else []
    if table == "summary":
        columns, out_rows = prefix + SUMMARY_COLUMNS, summary_rows
    else:
        columns = prefix + CURVE_COLUMNS
        out_rows = [[finite_or_none(v) if isinstance(v, (float, np.floating)) else v for v in r] for r in rows]
    return Result(
        command="tire",
        vehicle=main.vehicle.name,
        source=vehicle.source,
        entries=summary,
        columns=columns,
        rows=out_rows,
        notes=list(dict.fromkeys(notes)),
        plot_data={"tires": plot, "axle": axle},
    )


def _points(vehicle: Vehicle, axle: str, side: str, source: str, precision: str, limits: bool, conventions) -> Result:
    """``--points``: the axle's .tir tyre at each operating point of the file ``source``."""
    from vdyn.calculators import tire_points
    from vdyn.physics.tires import mf_outputs

    tires = vehicle.axle(axle).tires
    if tires.tir_tire is None:
        raise OptionError(
            "points",
            f"needs a .tir tyre (given the {axle} axle's {tires.model_name} model, expected tires.tir or "
            f"tires.{axle}.tir in the spec)",
        )
    if source == "-" and vehicle.source == "-":
        raise OptionError("points", "reads standard input, which holds the spec (given -, expected a file)")
    defaults = {
        "axes": mf_outputs.AXES[0],
        "alpha_star": mf_outputs.ALPHA_STARS[0],
        "gamma_star": mf_outputs.GAMMA_STARS[0],
        "equations": mf_outputs.EQUATIONS[0],
        "turn_slip_form": mf_outputs.TURN_SLIP_FORMS[0],
    }
    chosen = {k: defaults[k] if v is None else v for k, v in conventions.items()}
    points = tire_points.read_points(tire_points.read_bytes(source), source)
    return tire_points.points_result(
        vehicle, tires.tir_tire.tir, points, axle, side, precision, {**chosen, "limits": limits}
    )


MAX_SLIP_ANGLE = 89.0 * math.pi / 180  # rad: tan(alpha) stays finite

LINESTYLES = ("-", "--", ":", "-.")
#: Points of each drawn curve: the table's rows (31 by default) made kinks at the peaks
DENSE = 201


def _dense(entry, i):
    """(slip angles, slip ratios, F_y(α), F_x(κ), (F_x, F_y) per row slip angle over the slip
    ratios) at load ``i``, sampled at :data:`DENSE` points between the rows' first and last
    slips by the tyre's own force function, SI."""
    load, forces, camber = entry["loads"][i], entry["forces"], entry["camber"]
    alphas, kappas = np.asarray(entry["alpha"], dtype=float), np.asarray(entry["kappa"], dtype=float)
    alpha = np.linspace(alphas.min(), alphas.max(), DENSE)
    kappa = np.linspace(kappas.min(), kappas.max(), DENSE)
    fy = forces(alpha, 0.0, load, camber)[1]
    fx = forces(0.0, kappa, load, camber)[0]
    grid = forces(alphas[:, None], kappa[None, :], load, camber)[:2]
    return alpha, kappa, fy, fx, grid


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): Tyre curves: F_y against slip
    angle per load, F_x against slip ratio, and the combined F_x–F_y diagram (lines of constant
    slip angle over the slip-ratio sweep)."""
    force, angle = quantity("force").display(units), quantity("angle").display(units)
    fu, af, ff = force.label, 1 / angle.size, 1 / force.size
    own = ax is None
    fig, (lat, lon, comb) = panels(plt, ax, (1, 3), figsize=(14, 5.4))
    entries = [e for r in results for e in r.plot_data.get("tires", [])]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, entry in enumerate(entries):
        style = LINESTYLES[k % len(LINESTYLES)]
        label = f"{entry['vehicle']} ({entry['model']})"
        for i, load in enumerate(entry["loads"]):
            colour = colours[i % len(colours)]
            tag = f"{load * ff:.4g} {fu}" + (f", {label}" if len(entries) > 1 else "")
            alpha, kappa, fy, fx, grid = _dense(entry, i)
            lat.plot(np.asarray(alpha) * af, np.asarray(fy) * ff, style, color=colour, label=tag)
            lon.plot(kappa, np.asarray(fx) * ff, style, color=colour, label=tag)
            gfx, gfy = np.asarray(grid[0]) * ff, np.asarray(grid[1]) * ff
            last = i == len(entry["loads"]) - 1 and k == 0
            for n, j in enumerate(
                np.unique(np.linspace(0, gfx.shape[0] - 1, min(gfx.shape[0], 8)).round().astype(int))
            ):
                comb.plot(gfx[j], gfy[j], style, color=colour, linewidth=0.8, label=tag if n == 0 else None)
                if last and entry["alpha"][j] != 0:  # the largest load's lines named at their driving end
                    a = entry["alpha"][j] * af
                    text = f"$\\alpha$ = {a:.3g}" + ("°" if angle.label == "deg" else f" {angle.label}")
                    comb.annotate(
                        text, (gfx[j][-1], gfy[j][-1]), xytext=(3, 0), textcoords="offset points", fontsize=6,
                        color=colour, va="center",
                    )  # fmt: skip
    lat.set_xlabel(f"slip angle $\\alpha$ [{angle.label}]")
    lat.set_ylabel(f"lateral force $F_y$ [{fu}]")
    lat.set_title("$F_y$ against slip angle (slip ratio 0)")
    lon.set_xlabel("slip ratio $\\kappa$")
    lon.set_ylabel(f"longitudinal force $F_x$ [{fu}]")
    lon.set_title("$F_x$ against slip ratio (slip angle 0)")
    comb.set_xlabel(f"longitudinal force $F_x$ [{fu}]")
    comb.set_ylabel(f"lateral force $F_y$ [{fu}]")
    comb.set_title("combined slip: lines of constant slip angle")
    for ax in (lat, lon, comb):
        ax.grid(True, alpha=0.3)
    # one legend (the panels share their lines' colours and styles), under the panels: clear of
    # every curve (in a caller's axes, under the middle one)
    handles, labels = lat.get_legend_handles_labels()
    columns = min(3, max(1, len(labels)))
    if own:
        fig.set_layout_engine("constrained")
        fig.legend(handles, labels, fontsize=7, loc="outside lower center", ncol=columns)
    else:
        lon.legend(handles, labels, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=columns)
    comb.margins(x=0.15)  # room for the slip-angle names at the lines' ends
    title = results[0].vehicle if len(entries) == 1 else "tyre comparison"
    fig.suptitle(f"{title}: {results[0].plot_data.get('axle', 'front')} tyre")
    return fig


CALCULATOR = Calculator(
    "tire",
    tire,
    options={
        "axle": Option(
            "choice", choices=("front", "rear"), metavar="front|rear", default="front", help="Which axle's tyre."
        ),
        "loads": Option(
            "range",
            "force",
            bounds=Bounds(0.0, 1e6, low_open=True),
            max_points=50,
            metavar="RANGE",
            default_note="the axle's static wheel load x 0.5, 1, 1.5",
            help="Wheel loads > 0: list or START:STOP:STEP, unit optional (bare numbers N); the summary "
            "is at the first.",
        ),
        "slip-angles": Option(
            "range",
            "angle",
            keyword="slip_angles",
            bounds=Bounds(-MAX_SLIP_ANGLE, MAX_SLIP_ANGLE),
            max_points=2001,
            metavar="RANGE",
            default="0:15:0.5 deg",
            help="Slip angles, -89 to 89 deg: list or START:STOP:STEP (bare numbers deg).",
        ),
        "slip-ratios": Option(
            "range",
            keyword="slip_ratios",
            bounds=Bounds(-1.0, 10.0, low_open=True),
            max_points=2001,
            metavar="RANGE",
            default="-0.3:0.3:0.02",
            help="Slip ratios (wr - v)/v, more than -1 (locked) and at most 10: list or START:STOP:STEP.",
        ),
        "camber": Option(
            "quantity",
            "angle",
            bounds=Bounds(-math.pi / 6, math.pi / 6),
            metavar="ANGLE",
            default="0 deg",
            help="Camber angle, -30 to 30 deg (bare numbers deg), + leaning toward the outside of the turn; "
            "adds camber thrust.",
        ),
        "table": Option(
            "choice",
            choices=("curves", "combined", "summary"),
            metavar="curves|combined|summary",
            default="curves",
            help="Rows: curves (slip-angle and slip-ratio sweeps), combined (every slip angle with every "
            "slip ratio) or summary (one row per load).",
        ),
        "compare": Option(
            "text",
            metavar="SPEC2",
            help="A second spec whose tyre on the same axle is added at the same loads and slips "
            "(rows name their vehicle).",
        ),
        "side": Option(
            "choice",
            choices=("as-written", "left", "right", "axle"),
            metavar="as-written|left|right|axle",
            default="as-written",
            help="A .tir tyre: as the file describes it (its own TYRESIDE), on the left or right of the car "
            "(mirrored on the side it was not measured on), or the axle's mean of the two.",
        ),
        "mu": MU,
        "points": Option(
            "text",
            metavar="FILE|-",
            help="A CSV of operating points (fz_n, kappa, alpha_deg or alpha_rad, optional gamma_deg, pressure_pa, "
            "vx_mps, phit_per_m; - for stdin): every Magic Formula output of the axle's .tir tyre at each "
            "(docs/tyres.md).",
        ),
        "precision": Option(
            "choice",
            choices=("6", "full"),
            metavar="6|full",
            default="6",
            help="--points: CSV and JSON numbers to 6 significant digits, or in full (repr: they read back as "
            "the same floats).",
        ),
        "axes": Option(
            "choice",
            choices=("vdyn", "tydex", "adapted-sae"),
            metavar="vdyn|tydex|adapted-sae",
            default_note="vdyn",
            help="--points: the signs of alpha, F_y, M_y, M_z, M_zr and K_y: vdyn (ISO 8855 with turns taken as "
            "positive), tydex (ISO 8855 / TYDEX-W, as the .tir file and MFeval) or adapted-sae (Pacejka's).",
        ),
        "alpha-star": Option(
            "choice",
            keyword="alpha_star",
            choices=("alpha", "tan"),
            metavar="alpha|tan",
            default_note="alpha",
            help="--points: the slip angle of the Magic Formula, alpha* = alpha (TNO, MFeval) or tan(alpha) "
            "(Pacejka 4.E3).",
        ),
        "gamma-star": Option(
            "choice",
            keyword="gamma_star",
            choices=("gamma", "sin"),
            metavar="gamma|sin",
            default_note="gamma",
            help="--points: the camber of the Magic Formula, gamma* = gamma (TNO, MFeval) or sin(gamma) "
            "(Pacejka 4.E4).",
        ),
        "limits": Option(
            "flag",
            default=True,
            help="--points: the file's ranges applied (inputs clamped, as the TNO solver's limit mode; a note names "
            "the rows); --no-limits: every point evaluated as given.",
        ),
        "equations": Option(
            "choice",
            choices=("tno", "book"),
            metavar="tno|book",
            default_note="tno",
            help="--points: where Pacejka (2012) and Besselink et al. (2010) differ, the TNO solver's forms or the "
            "book's.",
        ),
        "turn-slip-form": Option(
            "choice",
            keyword="turn_slip_form",
            choices=("book", "mfeval"),
            metavar="book|mfeval",
            default_note="book",
            help="--points with phit_per_m: Pacejka's eqs 4.76, 4.93, 4.99 as printed, or MFeval's reading.",
        ),
    },
    needs=NEEDS,
    help="One axle's tyre, any model: lateral force against slip angle, longitudinal force against slip ratio, "
    "combined slip, aligning moment; per load the cornering stiffness at zero slip and the peaks.",
    example="vdyn tire vehicles/rrl-lr314-brush.toml --compare vehicles/rrl-lr314-saloon.toml --table summary",
    figure=figure,
)
