"""Every calculator's figure as a report author reads it (issue 29 item 7): text in words or
mathtext (no raw key names), a unit in brackets on every axis that has one, legends clear of
the data, curves drawn densely where the physics is a curve, and the lines a title names."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import pytest

from conftest import VEHICLES

pytest.importorskip("matplotlib")

import vdyn  # noqa: E402


def car(name: str) -> vdyn.Vehicle:
    return vdyn.Vehicle.from_toml(VEHICLES / name)


def sedan() -> vdyn.Vehicle:
    """The sedan template (``vdyn new``): its steering data is what steering-torque needs."""
    import tomllib

    from vdyn.templates import template_text

    return vdyn.Vehicle.from_dict(tomllib.loads(template_text("sedan")), source="sedan.toml")


#: command -> a run of it (one spec; small grids where the default is slow)
RUNS = {
    "understeer": lambda: vdyn.understeer(car("saab-9-3.toml"), radius="220 m", speeds="0:150:10 km/h"),
    "handling-diagram": lambda: vdyn.handling_diagram(car("saab-9-3.toml"), radius="100 m"),
    "combined-braking-envelope": lambda: vdyn.combined_braking_envelope(
        car("rrl-lr314-saloon.toml"), decels="0:0.3:0.05 g", want={"rows", "figure"}
    ),
    "transient": lambda: vdyn.transient(car("tme102-problem3.toml"), speeds="20:200:20 km/h"),
    "tire": lambda: vdyn.tire(car("rrl-lr314-brush.toml"), compare=str(VEHICLES / "rrl-lr314-saloon.toml")),
    "acceleration": lambda: vdyn.acceleration(car("bma4723-drivetrain-problem.toml")),
    "ride": lambda: vdyn.ride(car("vdyn-ride-example.toml")),
    "anti-squat": lambda: vdyn.anti_squat(car("vdyn-ride-example.toml")),
    "steering-torque": lambda: vdyn.steering_torque(sedan(), steer="-30:30:10 deg", ay="0.3 g"),
    "rollover": lambda: vdyn.rollover(
        car("gillespie-rwd-sedan.toml"), speed="60 mph", radius="300 ft", cross_slope="3 deg", speeds="0:160:10 km/h"
    ),
    "road-load": lambda: vdyn.road_load(car("gillespie-heavy-truck.toml"), speeds="0:200:50 km/h"),
    "yaw-moment-diagram": lambda: vdyn.yaw_moment_diagram(
        car("rrl-lr314-saloon.toml"), speed="60 km/h", betas="-8:8:2 deg", steers="-8:8:2 deg"
    ),
    "gg-diagram": lambda: vdyn.gg_diagram(car("tumftm-f1-2017.toml"), speeds="100:300:100 km/h", angles="0:180:30 deg"),
    "lap": lambda: vdyn.lap(car("tumftm-f1-2017.toml"), track=VEHICLES / "tracks" / "norisring.csv", step="50 m"),
}


def texts(fig) -> list[tuple[str, str]]:
    """(where, text) of every title, axis label and legend entry of ``fig``."""
    out = [("suptitle", fig.get_suptitle())]
    for k, ax in enumerate(fig.axes):
        out += [(f"axes {k} title", ax.get_title()), (f"axes {k} x", ax.get_xlabel()), (f"axes {k} y", ax.get_ylabel())]
        legend = ax.get_legend()
        if legend is not None:
            out += [(f"axes {k} legend", t.get_text()) for t in legend.get_texts()]
    return [(where, text) for where, text in out if text]


def _points_inside(ax, box) -> int:
    """The points of ``ax``'s curves (their vertices and along their segments) and markers that
    lie inside ``box`` (a Path, display units)."""
    inside = 0
    for line in ax.get_lines():
        x, y = (np.asarray(a, dtype=float) for a in line.get_data())
        if x.size <= 2 and line.get_marker() in (None, "None", "", " "):
            continue  # an axhline / axvline spans the axes: no data of its own
        pts = line.get_transform().transform(np.column_stack([x, y]))
        if line.get_linestyle() not in ("None", "", " ") and len(pts) > 1:  # the segments too, 16 points each
            t = np.linspace(0.0, 1.0, 16, endpoint=False)[:, None, None]
            pts = np.concatenate([(pts[:-1] + t * (pts[1:] - pts[:-1])).reshape(-1, 2), pts[-1:]])
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if pts.size:
            inside += int(np.count_nonzero(box.contains_points(pts)))
    for coll in ax.collections:
        offsets = np.asarray(coll.get_offsets(), dtype=float)
        if offsets.size and len(coll.get_paths()) <= 1:  # markers (a scatter), not a filled area
            inside += int(np.count_nonzero(box.contains_points(coll.get_offset_transform().transform(offsets))))
    return inside


def under_legends(fig) -> list[tuple[int, int]]:
    """(axes, vertices of its data under its legend) of every axes with a legend of ``fig``, drawn."""
    from matplotlib.path import Path

    renderer = fig.canvas.get_renderer()
    out = []
    for k, ax in enumerate(fig.axes):
        legend = ax.get_legend()
        if legend is not None:
            box = legend.get_window_extent(renderer)
            corners = Path([(box.x0, box.y0), (box.x1, box.y0), (box.x1, box.y1), (box.x0, box.y1), (box.x0, box.y0)])
            out.append((k, _points_inside(ax, corners)))
    return out


@dataclass
class Audit:
    """What the rules read of one figure, drawn (the figure itself closed)."""

    texts: list[tuple[str, str]]
    axis_labels: list[tuple[int, str]]
    under_legends: list[tuple[int, int]]


@pytest.fixture(scope="module")
def audits() -> dict[str, Audit]:
    """command -> the audit of its figure, drawn (so that text and legends have their places)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = {}
    for command, run in RUNS.items():
        fig = run().plot()
        fig.canvas.draw()
        labels = [(k, label) for k, ax in enumerate(fig.axes) for label in (ax.get_xlabel(), ax.get_ylabel()) if label]
        out[command] = Audit(texts(fig), labels, under_legends(fig))
        plt.close(fig)
    return out


@pytest.fixture(autouse=True)
def _closed():
    """No figure left open (pyplot warns from 20 open figures on, and other tests' figures
    may be open in this process)."""
    import matplotlib.pyplot as plt

    plt.close("all")
    yield
    plt.close("all")


def test_every_calculator_with_a_figure_is_audited():
    from vdyn.calculators import CALCULATORS

    assert {name for name, c in CALCULATORS.items() if c.figure is not None} == set(RUNS)


def outside_mathtext(text: str) -> str:
    return re.sub(r"\$[^$]*\$", "", text)


@pytest.mark.parametrize("command", list(RUNS))
def test_no_figure_text_has_an_underscore_outside_mathtext(audits, command):
    """ψ_F is $\\psi_F$, never psi_F; a key name (road_load_power) is never a label."""
    bad = [(where, text) for where, text in audits[command].texts if "_" in outside_mathtext(text)]
    assert not bad, bad


@pytest.mark.parametrize("command", list(RUNS))
def test_every_axis_label_has_a_unit_in_brackets_or_is_declared_dimensionless(audits, command):
    """One unit style, ``[N]``: no ``(N)``, no bare unit; a ratio's axis is declared so
    (:data:`vdyn.plots.DIMENSIONLESS`)."""
    from vdyn.plots import DIMENSIONLESS

    for k, label in audits[command].axis_labels:
        assert re.search(r"\[[^\]]+\]", label) or label in DIMENSIONLESS, (command, k, label)
        assert not re.search(r"\((N|m|s|deg|g|km/h|mph|lbf|kW|hp|Hz)\)", label), (command, k, label)


@pytest.mark.parametrize("command", list(RUNS))
def test_every_legend_is_clear_of_the_data(audits, command):
    """No curve (vertex or segment) or marker of an axes passes under that axes' legend."""
    assert [(k, n) for k, n in audits[command].under_legends if n] == []


def test_the_acceleration_curves_are_dense():
    """Each gear's tractive force is drawn at 200 speeds or more, whatever the table's rows."""
    fig = vdyn.acceleration(car("bma4723-drivetrain-problem.toml"), speeds="0:200:50 km/h").plot()
    curves = [line for line in fig.axes[0].get_lines() if np.asarray(line.get_xdata()).size > 2]
    assert len(curves) >= 5 and all(line.get_xdata().size >= 200 for line in curves)


def test_the_road_load_curves_are_dense_and_the_grade_line_is_drawn_when_the_title_names_it():
    """Five rows (0:200:50 km/h) drew the quadratic drag as four straight segments; the curves
    are now drawn at 200 speeds or more; on a 3 % grade the title names the dash-dot grade
    line and the figure has it: the truck's 72 500 lbf times sin(atan 0.03) at every speed."""
    from conftest import LBF

    data = car("gillespie-heavy-truck.toml")
    fig = vdyn.road_load(data.with_values({"road.grade": "3 %"}), speeds="0:200:50 km/h").plot()
    top = fig.axes[0]
    assert all(line.get_xdata().size >= 200 for line in top.get_lines())
    assert "dash-dot: grade" in top.get_title()
    (grade,) = [line for line in top.get_lines() if line.get_linestyle() == "-."]
    assert np.allclose(grade.get_ydata(), 72_500 * LBF * np.sin(np.arctan(0.03)), rtol=1e-9)
    drag = [line for line in top.get_lines() if line.get_linestyle() == "--"][0]
    v, f = np.asarray(drag.get_xdata()) / 3.6, np.asarray(drag.get_ydata())
    assert np.allclose(f[1:] / v[1:] ** 2, f[-1] / v[-1] ** 2)  # D = q C_D A: one parabola through 0
    level = vdyn.road_load(data, speeds="0:200:50 km/h").plot()
    assert "grade" not in level.axes[0].get_title()
    assert not [line for line in level.axes[0].get_lines() if line.get_linestyle() == "-."]


def test_a_radius_in_a_title_is_in_metres_or_feet():
    """With --units us the radius of a turn is in ft (a length's US unit, in, printed
    'R = 3600 in' for 300 ft); in SI in m."""
    sedan_car = car("gillespie-rwd-sedan.toml")
    on = {"speed": "60 mph", "radius": "300 ft", "cross_slope": "3 deg"}
    assert "R = 300 ft" in vdyn.rollover(sedan_car, **on).plot(units="us").axes[0].get_title()
    assert "R = 91.44 m" in vdyn.rollover(sedan_car, **on).plot().axes[0].get_title()
    under = vdyn.understeer(car("saab-9-3.toml"), radius="300 ft", speeds="0:100:10 mph").plot(units="us")
    assert "R = 300 ft" in under.axes[0].get_title()
    envelope = vdyn.combined_braking_envelope(car("rrl-lr314-saloon.toml"), radius="150 ft", decels="0:0.2:0.1 g")
    assert "R = 150 ft" in envelope.plot(units="us").axes[0].get_title()


def test_the_rollover_side_loads_are_dense_up_to_the_rollover_speed():
    """The rows every 10 km/h ended the side loads at 130 km/h, the rollover at 135: drawn at
    301 speeds, the inner side's load falls to under 1 % of its value at rest within one step
    below the rollover speed (where that load is zero by definition)."""
    result = vdyn.rollover(
        car("gillespie-rwd-sedan.toml"), speed="60 mph", radius="300 ft", cross_slope="3 deg", speeds="0:160:10 km/h"
    )
    (outer, inner) = [line for line in result.plot().axes[0].get_lines() if np.asarray(line.get_xdata()).size > 2]
    v, f = np.asarray(inner.get_xdata(), dtype=float), np.asarray(inner.get_ydata(), dtype=float)
    assert v.size >= 200
    last = v[np.isfinite(f)][-1]
    roll = result.summary["rollover_speed"] * 3.6
    assert roll - 160 / 300 <= last <= roll and f[np.isfinite(f)][-1] < 0.01 * f[0]


def test_the_tractive_effort_corners_are_at_the_engine_maps_points():
    """The torque table is linear between its points (contract §6), so each gear's curve has
    corners there; first gear's peak is the table's 272.6 N·m at 4400 rpm, 272.6 × 4.28 × 2.92
    × 0.966 × 0.99 / 0.3198 = 10 188 N at 4400 rpm × 2π/60 × 0.3198 m / (4.28 × 2.92) = 42.45
    km/h (Gillespie's 2290 lb at 26.4 mph): the curve passes through it, not a sample beside it."""
    fig = vdyn.acceleration(car("bma4723-drivetrain-problem.toml")).plot()
    first = [line for line in fig.axes[0].get_lines() if np.asarray(line.get_xdata()).size > 2][0]
    v, f = np.asarray(first.get_xdata(), dtype=float), np.asarray(first.get_ydata(), dtype=float)
    peak = 272.6 * 4.28 * 2.92 * 0.966 * 0.99 / 0.3198
    at = 4400 * 2 * np.pi / 60 * 0.3198 / (4.28 * 2.92) * 3.6
    k = int(np.nanargmax(f))
    assert f[k] == pytest.approx(peak, rel=1e-9) and v[k] == pytest.approx(at, rel=1e-9)
