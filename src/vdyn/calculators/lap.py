"""``vdyn lap SPEC TRACK.csv``: quasi-steady lap time on the four-wheel model's g-g-V envelope
(Heilmeier, Geisslinger & Betz 2019: the forward/backward speed profile; physics:
:mod:`vdyn.physics.lap` on :class:`vdyn.physics.gg.FourWheelEnvelope`, the envelope of
``gg-diagram`` tabulated over speed)."""

from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path

import numpy as np

from vdyn.calculators.base import Calculator, Option
from vdyn.calculators.cornering import tir_notes
from vdyn.calculators.gg_diagram import NEEDS, limit_model
from vdyn.calculators.shared import MU
from vdyn.errors import InputError, OptionError, Problem, given
from vdyn.options import MAX_SPEED, Bounds
from vdyn.physics import gg
from vdyn.physics import lap as phys
from vdyn.physics import track as tracks
from vdyn.plots import panels
from vdyn.result import Column, Result, finite_or_none
from vdyn.units import display_unit, in_display
from vdyn.vehicle import Vehicle

COLUMNS = [
    Column("s", "length", "distance"),
    Column("speed", "speed"),
    Column("longitudinal_acceleration", "acceleration"),
    Column("lateral_acceleration", "acceleration"),
    Column("time", "time"),
    Column("gear", "count"),
]
#: the track CSV's column sets, optional columns, and columns read and ignored (TUMFTM files)
FORMS = (("s_m", "curvature_per_m"), ("x_m", "y_m"))
OPTIONAL = ("grade", "mu")
IGNORED = ("w_tr_right_m", "w_tr_left_m")
MIN_ROWS = {"s_m": 2, "x_m": 3}


def _resolve(track: str, vehicle: Vehicle) -> Path:
    """The track file: as given (relative to the working directory), else relative to the
    spec's directory (a ``[[checks]]`` entry's ``options.track``, as a ``.tir`` file)."""
    path = Path(track)
    if path.exists() or path.is_absolute() or vehicle.source in ("-", ""):
        return path
    near = Path(os.path.dirname(vehicle.source)) / path
    return near if near.exists() else path


def read_track(path: Path, *, closed: bool, step: float, smoothing: float) -> tracks.Track:
    """The track of a CSV file (docs/calculators/lap.md, "Track files"): every bad input one
    line naming the file, the row or column, what was given and what is expected."""
    name = str(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise InputError(name, [Problem("", f"cannot read the file ({exc.strerror or exc})")]) from None
    except UnicodeDecodeError:
        raise InputError(name, [Problem("", "not UTF-8 text (expected a CSV file)")]) from None
    rows = [r for r in csv.reader(io.StringIO(text)) if r and any(c.strip() for c in r)]
    if not rows:
        raise InputError(name, [Problem("", "empty (expected a header row and one row per point)")])
    header = [c.strip() for c in rows[0]]
    if header and header[0].startswith("#"):
        header[0] = header[0].lstrip("#").strip()
    form = next((f for f in FORMS if set(f) <= set(header)), None)
    known = {c for f in FORMS for c in f} | set(OPTIONAL) | set(IGNORED)
    if form is None:
        raise InputError(
            name,
            [
                Problem(
                    "",
                    f"no track columns in the header (given {given(','.join(header))}, expected s_m,curvature_per_m "
                    "or x_m,y_m, optionally grade and mu)",
                )
            ],
        )
    unknown = [c for c in header if c not in known]
    if unknown:
        raise InputError(
            name, [Problem(unknown[0], "unknown column (expected s_m, curvature_per_m or x_m, y_m; grade, mu)")]
        )
    columns: dict[str, list[float]] = {c: [] for c in header}
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(name, [Problem(f"row {i}", f"{len(row)} cells (expected {len(header)}, as the header)")])
        for c, cell in zip(header, row, strict=True):
            try:
                x = float(cell)
            except ValueError:
                raise InputError(name, [Problem(f"row {i}", f"{c}: not a number (given {given(cell)})")]) from None
            if not math.isfinite(x):
                raise InputError(name, [Problem(f"row {i}", f"{c}: not finite (given {given(cell)})")])
            columns[c].append(x)
    least = MIN_ROWS[form[0]] if closed or form[0] == "s_m" else 2
    if len(rows) - 1 < least:
        raise InputError(name, [Problem("", f"{len(rows) - 1} rows (expected at least {least})")])
    grade = np.array(columns["grade"]) if "grade" in columns else None
    mu = np.array(columns["mu"]) if "mu" in columns else None
    if mu is not None and np.any(mu <= 0):
        i = int(np.argmax(mu <= 0)) + 2
        raise InputError(
            name, [Problem(f"row {i}", f"mu: not positive (given {mu[i - 2]:g}, expected a friction scale > 0)")]
        )
    try:
        if form[0] == "s_m":
            return tracks.track_from_curvature(
                columns["s_m"], columns["curvature_per_m"], grade=grade, mu=mu, closed=closed, step=step
            )
        return tracks.track_from_centreline(
            columns["x_m"], columns["y_m"], step=step, closed=closed, grade=grade, mu=mu, smoothing=smoothing
        )
    except ValueError as exc:
        raise InputError(name, [Problem("", str(exc))]) from None


def lap(
    vehicle: Vehicle,
    *,
    track: str | None,
    step: float,
    sectors: list[float] | None,
    open_track: bool,
    top_speed: float | None,
    start_speed: float | None,
    end_speed: float | None,
    smoothing: float,
    mu: float | None,
) -> Result:
    """The lap's summary and speed trace (module docstring); SI keywords."""
    car, engine, notes = limit_model(vehicle, mu, "lap")
    if track is None:
        raise OptionError("track", "missing (expected the track's CSV file: vdyn lap SPEC TRACK.csv)")
    if not open_track and (start_speed is not None or end_speed is not None):
        flag = "start-speed" if start_speed is not None else "end-speed"
        raise OptionError(flag, "only for an open track (--open): a closed lap is periodic")
    path = _resolve(track, vehicle)
    line = read_track(path, closed=not open_track, step=step, smoothing=smoothing)
    # the envelope's speeds: to the top speed the engine allows (or a tyre-only ceiling)
    ceiling = float(top_speed) if top_speed is not None else _top(engine)
    table = gg.boundary(car, gg.speed_grid(ceiling), engine).tables()
    envelope = gg.FourWheelEnvelope(table, ceiling)
    try:
        result = phys.quasi_steady_lap(
            line,
            envelope,
            top_speed=top_speed if top_speed is not None else np.inf,
            start_speed=start_speed or 0.0,
            end_speed=end_speed,
            sectors=sectors or (),
        )
    except ValueError as exc:
        raise InputError(str(path), [Problem("", str(exc))]) from None
    gears = envelope.gear(result.speed)
    summary = [
        (Column("lap_time", "time"), float(result.lap_time)),
        (Column("min_speed", "speed"), float(result.min_speed)),
        (Column("max_speed", "speed"), float(result.max_speed)),
        (Column("full_throttle", "percent"), float(result.full_throttle_fraction)),
        (Column("braking", "percent"), float(result.braking_fraction)),
        (Column("sector_times", "time_list"), [float(t) for t in result.sector_times]),
        (Column("track_length", "length"), float(line.s[-1])),
    ]
    rows = [
        [
            float(result.s[i]),
            float(result.speed[i]),
            finite_or_none(result.longitudinal_acceleration[i]),
            finite_or_none(result.lateral_acceleration[i]),
            float(result.time[i]),
            None if gears is None else int(gears[i]),
        ]
        for i in range(result.s.size)
    ]
    if engine is None:
        notes.append("no [engine]: the gear column is empty")
    notes.extend(tir_notes(front=car.front, rear=car.rear))
    out = Result("lap", vehicle.name, vehicle.source, summary, COLUMNS, rows, notes)
    out.plot_data = {
        "s": result.s,
        "speed": result.speed,
        "limit": np.where(result.cornering_speed > 1.1 * np.max(result.speed), np.nan, result.cornering_speed),
        "sectors": np.asarray(sectors or [], dtype=float),
        "lap_time": float(result.lap_time),
    }
    return out


def _top(engine: gg.GearedEngine | None) -> float:
    """A speed (m/s) above which the car cannot go: beyond the top gear's redline no drive;
    without an engine the largest speed the options allow."""
    if engine is None:
        return MAX_SPEED
    return float(engine.car.speed_range(engine.car.gears - 1)[1]) * 1.02


LENGTH = Bounds(0.1, 100.0)


def figure(plt, results, units, ax=None):
    """The figure (``--plot``, :meth:`vdyn.result.Result.plot`): The lap's speed trace: speed
    against distance, the cornering limit dashed, the sector boundaries as vertical lines."""
    fig, ax = panels(plt, ax, (1, 1), figsize=(10, 4.5))
    for r in results:
        d = r.plot_data
        if not d:
            continue
        speed = in_display(np.asarray(d["speed"]), "speed", units)
        line = ax.plot(np.asarray(d["s"]), speed, lw=1.0, label=f"{r.vehicle}: {d['lap_time']:.3f} s")[0]
        limit = in_display(np.asarray(d["limit"]), "speed", units)
        ax.plot(
            np.asarray(d["s"]),
            np.where(np.isfinite(limit), limit, np.nan),
            ls="--",
            lw=0.6,
            color=line.get_color(),
            label=f"{r.vehicle}: cornering limit",
        )
        for b in np.asarray(d["sectors"]):
            ax.axvline(b, color="k", lw=0.6, ls=":")
    ax.set_xlabel("distance [m]")
    ax.set_ylabel(f"speed [{display_unit('speed', units)}]")
    ax.set_title("Quasi-steady lap: speed trace (dotted: sector boundaries)")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    return fig


CALCULATOR = Calculator(
    "lap",
    lap,
    options={
        "track": Option(
            "text",
            metavar="TRACK.csv",
            default_note="the CSV file after SPEC",
            help="Track file: columns s_m,curvature_per_m or x_m,y_m, optional grade and mu (relative to the "
            "working directory, else to the spec's).",
        ),
        "step": Option(
            "quantity",
            "length",
            bounds=LENGTH,
            metavar="LENGTH",
            default="5 m",
            help="Track step, 0.1 to 100 m (bare numbers m): the segments' length, a node on every apex.",
        ),
        "sectors": Option(
            "range",
            "length",
            bounds=Bounds(0.0, 1e6, low_open=True),
            metavar="RANGE",
            default_note="none",
            help="Sector boundaries from the start (bare numbers m), increasing inside the track.",
        ),
        "open": Option(
            "flag",
            keyword="open_track",
            default=False,
            help="An open stretch of road from the first row to the last (default: a closed, periodic lap).",
        ),
        "top-speed": Option(
            "quantity",
            "speed",
            keyword="top_speed",
            bounds=Bounds(0.0, MAX_SPEED, low_open=True),
            metavar="SPEED",
            default_note="the car's own",
            help="Speed cap (bare numbers km/h).",
        ),
        "start-speed": Option(
            "quantity",
            "speed",
            keyword="start_speed",
            bounds=Bounds(0.0, MAX_SPEED),
            metavar="SPEED",
            default_note="0, a standing start (--open only)",
            help="Speed at the first row of an open track (bare numbers km/h).",
        ),
        "end-speed": Option(
            "quantity",
            "speed",
            keyword="end_speed",
            bounds=Bounds(0.0, MAX_SPEED),
            metavar="SPEED",
            default_note="no limit (--open only)",
            help="Largest speed at the last row of an open track, 0 to stop there (bare numbers km/h).",
        ),
        "smoothing": Option(
            "quantity",
            "length",
            bounds=Bounds(0.0, 1000.0),
            metavar="LENGTH",
            default="20 m",
            help="Window of the curvature filter of an x_m,y_m track, 0 to 1000 m (0: the spline's own).",
        ),
        "mu": MU,
    },
    needs=NEEDS,
    help="Quasi-steady lap time on the four-wheel model's g-g-V envelope (forward/backward speed profile): lap "
    "and sector times, speeds, time on full throttle and braking, the speed trace.",
    example="vdyn lap vehicles/tumftm-f1-2017.toml vehicles/tracks/monza.csv --sectors 1700,3210 --plot lap.png",
    figure=figure,
)
