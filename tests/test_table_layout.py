"""Tables that scan (issue 29 items 2 and 3): one decimal count per column so decimal points
align, the user's values echoed as given, columns empty on every row left out (CSV and JSON
keep them), headings a person wrote with one spelling of each unit, and every command's
default table within 80 and 100 columns."""

from __future__ import annotations

import csv
import io
import math
import os
import re

import numpy as np
import pytest

from conftest import G0, LBF, VEHICLES, cli

SAAB = str(VEHICLES / "saab-9-3.toml")

#: Every calculator's default table on a bundled vehicle (as `make demo` runs them)
DEFAULTS = [
    ("traction", "gillespie-rwd-sedan.toml"),
    ("brake-efficiency", "gillespie-brake-example.toml"),
    ("understeer", "saab-9-3.toml"),
    ("handling-diagram", "saab-9-3.toml"),
    ("combined-braking-envelope", "rrl-lr314-saloon.toml"),
    ("transient", "saab-9-3.toml"),
    ("tire", "rrl-lr314-brush.toml"),
    ("acceleration", "bma4723-drivetrain-problem.toml"),
    ("road-load", "gillespie-heavy-truck.toml"),
    ("stopping", "rrl-lr314-saloon.toml", "--decel", "0.25"),
    ("ride", "vdyn-ride-example.toml"),
    ("anti-squat", "vdyn-ride-example.toml"),
    ("rollover", "gillespie-rwd-sedan.toml"),
    ("steering-torque", "saab-9-3.toml", "--set", 'steering.kingpin_inclination="12 deg"', "--set",
     'steering.kingpin_offset="0.05 m"', "--set", 'steering.caster="4 deg"'),
]  # fmt: skip


def table(*args: str, columns: int = 80) -> str:
    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(columns)
    try:
        code, out, err, _ = cli(*args)
    finally:
        if saved is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = saved
    assert code == 0, err
    return out


def default_args(case: tuple[str, ...]) -> list[str]:
    command, spec, *rest = case
    return [command, str(VEHICLES / spec), *rest]


def decimals(cell: str) -> int | None:
    """The decimals of a number cell, None for any other cell."""
    if not re.fullmatch(r"-?[\d,]+(\.\d+)?", cell):
        return None
    return len(cell.split(".")[1]) if "." in cell else 0


# ---- numbers -----------------------------------------------------------------------------------


def test_one_decimal_count_per_column():
    """The issue's column, shown 0.3403 / 1.054 / 11.04 (4 significant digits each), becomes
    0.34 / 1.05 / 11.04: the largest value's four digits set the decimals. Short decimals (a
    user's values) keep theirs."""
    from vdyn.render import table_numbers

    assert table_numbers(np.array([0.340312, 1.05399, 11.0412])) == ["0.34", "1.05", "11.04"]
    assert table_numbers(np.array([5341.3389, 10893.712])) == ["5,341", "10,894"]
    assert table_numbers(np.array([0.1, 0.25, 2.0])) == ["0.10", "0.25", "2.00"]
    assert table_numbers(np.array([-0.00001234, 0.512345, np.nan])) == ["0.0000", "0.5123", "—"]  # never -0


def test_a_column_prints_no_finer_than_its_quantity_resolves():
    """(Values with more digits than a user writes: those are echoed as given.) Four
    significant digits of 12.35 N would print 0.01 N, finer than a force is resolved
    (1 N; 0.1 lbf in US units); an angle of 0.0001234 deg prints to 0.001 deg, a length of
    0.01234 m to 1 mm, an acceleration to 0.0001 g."""
    from vdyn.render import format_numbers

    assert format_numbers([12.345678, 15.78912], "force", "si", "table") == ["12", "16"]
    assert format_numbers([12.345678 * LBF, 15.78912 * LBF], "force", "us", "table") == ["12.3", "15.8"]
    assert format_numbers([math.radians(0.0001234), math.radians(0.0421)], "angle", "si", "table") == [
        "0.000",
        "0.042",
    ]
    assert format_numbers([0.0123456, 0.0234567], "length", "si", "table") == ["0.012", "0.023"]
    assert format_numbers([0.0123456 * G0, 0.0345678 * G0], "acceleration", "si", "table") == ["0.0123", "0.0346"]


def test_a_column_prints_the_decimals_its_values_need_to_differ_within_its_resolution():
    """123.41 and 123.44 km/h are 123.4 both at four significant digits: the column takes the
    speed's resolution, 0.01 km/h, so that they differ; 1234.2 and 1234.4 N stay 1,234 (a
    force resolves 1 N)."""
    from vdyn.render import format_numbers

    kph = 1 / 3.6
    assert format_numbers([123.41234 * kph, 123.44321 * kph, 80.5 * kph], "speed", "si", "table") == [
        "123.41",
        "123.44",
        "80.50",
    ]
    assert format_numbers([1234.23456, 1234.43456], "force", "si", "table") == ["1,234", "1,234"]


def test_a_metric_compared_across_vehicles_has_one_decimal_count():
    """In the comparison summary a row is a metric: its vehicles' values share their decimals
    (the cornering problem car's rear stiffness printed 817.3 next to the SAAB's 1,415, its
    equivalent wheelbase 2.56 next to 2.675)."""
    out = table("understeer", str(VEHICLES / "bma4723-course-car.toml"), SAAB)
    rows = [line.rsplit(None, 2) for line in out.splitlines() if "[" in line and not line.startswith(" ")]
    compared = [(r[0], decimals(r[1]), decimals(r[2])) for r in rows if len(r) == 3]
    numeric = [(name, a, b) for name, a, b in compared if a is not None and b is not None and r"—" not in name]
    assert len(numeric) >= 8
    assert [(name, a, b) for name, a, b in numeric if a != b and not (a == 0 == b)] == []
    assert ("rear cornering stiffness [N/deg]", 0, 0) in numeric and ("equivalent wheelbase [m]", 3, 3) in numeric


def test_every_numeric_kind_has_a_resolution_in_both_unit_systems():
    from vdyn.resolution import RESOLUTION, resolution_decimals
    from vdyn.result import NUMERIC_KINDS

    assert NUMERIC_KINDS <= set(RESOLUTION)
    for kind, steps in RESOLUTION.items():
        for units, step in zip(("si", "us"), steps, strict=True):
            assert 10.0 ** -resolution_decimals(kind, units) == pytest.approx(step), kind


@pytest.mark.parametrize("case", DEFAULTS, ids=[c[0] for c in DEFAULTS])
def test_every_default_table_fits_and_its_decimal_points_align(case):
    """Under 80 and 100 columns: no line wider than the terminal (so none wraps), and every
    number of a column has the same decimals — its decimal points in one line."""
    for width in (80, 100):
        out = table(*default_args(case), columns=width)
        assert "kph" not in out and not re.search(r"\b[a-z]+_[a-z_]+\b", out), out  # headings in words
        lines = out.splitlines()
        assert max(len(line) for line in lines) <= width, case
        # a row block: the lines after a rule, up to the next blank line
        for k, line in enumerate(lines):
            if not line or set(line) - {"─", " "}:
                continue
            starts = [m.start() for m in re.finditer("─+", line)]
            ends = [m.end() for m in re.finditer("─+", line)]
            rows = []
            for row in lines[k + 1 :]:
                if not row.strip():
                    break
                rows.append(row)
            for a, b in zip(starts, ends, strict=True):
                found = {decimals(r[a:b].strip()) for r in rows} - {None}
                assert len(found) <= 1, (case, width, line[a:b], [r[a:b] for r in rows])
            kinds = [[decimals(r[a:b].strip()) for a, b in zip(starts, ends, strict=True)] for r in rows]
            assert kinds, case


def test_the_users_values_are_echoed_as_given():
    out = table("handling-diagram", SAAB, "--ay", "0.1,0.25")
    rows = [line.split()[0] for line in out.splitlines() if re.match(r"\s+0\.\d", line)]
    assert rows[:2] == ["0.10", "0.25"]  # one decimal count: 0.1 as 0.10 beside 0.25
    out = table("handling-diagram", SAAB, "--ay", "0.1")
    assert {line.split()[0] for line in out.splitlines() if re.match(r"\s+0\.1", line)} == {"0.1"}
    out = table("understeer", SAAB, "--speeds", "0:200:50")
    assert re.search(r"^\s+50\s", out, re.M) and not re.search(r"^\s+50\.0", out, re.M)
    assert re.search(r"^radius \[m\]\s+100$", out, re.M)  # the default radius: 100, not 100.0
    out = table("traction", str(VEHICLES / "gillespie-rwd-sedan.toml"), "--mu", "0.62")
    assert re.search(r"^μ\s+0\.62$", out, re.M)  # not 0.6200


def test_columns_empty_on_every_row_are_left_out_of_tables_only():
    """The SAAB has no steering.ratio: its handwheel angle and steering sensitivity are empty."""
    out = table("understeer", SAAB)
    assert "handwheel" not in out.split("\n\n", 1)[1] and "sensitivity" not in out
    code, text, _, _ = cli("understeer", SAAB, "-f", "csv")
    header = next(csv.reader(io.StringIO(text)))
    assert "handwheel_angle_deg" in header and "steering_sensitivity_g_per_100deg" in header


# ---- headings ----------------------------------------------------------------------------------


def test_headings_a_person_wrote():
    out = table("acceleration", str(VEHICLES / "bma4723-drivetrain-problem.toml"))
    assert "0–100 km/h time [s]" in out and "80–120 km/h time [s]" in out and "400 m time [s]" in out
    out = table("transient", SAAB, "--wide")
    assert "rise time (10–90 %) [s]" in out
    out = table("combined-braking-envelope", str(VEHICLES / "rrl-lr314-saloon.toml"), "--wide")
    assert "coefficient," in out and "bfc" not in out
    from vdyn.result import Column

    assert Column("bfc_front_outer").heading == "braking force coefficient, front outer"


@pytest.mark.parametrize("case", DEFAULTS, ids=[c[0] for c in DEFAULTS])
def test_no_us_table_spells_a_unit_as_a_key_suffix_or_a_name_with_underscores(case):
    out = table(*default_args(case), "--units", "us", "--wide")
    assert "kph" not in out and "_mph" not in out and not re.search(r"\b[a-z]+_[a-z_]+\b", out), out


# ---- comparing cars, sweeps --------------------------------------------------------------------

RWD, FWD = str(VEHICLES / "gillespie-rwd-sedan.toml"), str(VEHICLES / "bma4723-fwd-car.toml")


def test_several_specs_compare_in_one_summary_and_side_by_side_rows():
    """Gillespie's sedan (rear drive) and the BMA4723 front-drive car: the summary a row per
    metric with a column per car; each row quantity's two values next to each other."""
    out = table("traction", RWD, FWD)
    lines = out.splitlines()
    assert lines[:3] == ["traction:", "  1 = Gillespie RWD sedan", "  2 = BMA4723 FWD car"]
    assert re.match(r"^configuration\s+rwd-solid-open\s+fwd-solid-open$", out.split("\n\n")[1].splitlines()[2])
    assert len([line for line in lines if line.startswith("max acceleration [g]")]) == 1  # one summary
    header = "\n".join(lines[lines.index("") + 1 :])
    first, second = header.index("1: max"), header.index("2: max")
    assert first < second < header.index("1: drive")  # the quantity's two vehicles, then the next
    assert re.search(r"^rwd-solid-open\s+5,341\s+3,411\s+0\.3040\s+0\.2472$", out, re.M)


def test_a_sweep_table_ends_with_a_row_per_point_of_the_summary():
    out = table("traction", RWD, "--sweep", "road.mu=0.5,0.7", "--sweep", "mass.cg_height=0.5,0.6")
    tail = out.split("the summary at each of the 4 points\n", 1)[1].splitlines()
    assert "road.mu" in " ".join(tail[:4]) and "mass.cg_height" in " ".join(tail[:4])
    points = [line.split()[:2] for line in tail if re.match(r"^\s+0\.\d", line)]
    assert points == [["0.5", "0.5"], ["0.5", "0.6"], ["0.7", "0.5"], ["0.7", "0.6"]]


def test_several_specs_with_different_rows_get_a_row_table_each():
    """handling-diagram's rows run to each car's own limit, so they are not side by side."""
    out = table("handling-diagram", SAAB, str(VEHICLES / "rrl-lr314-saloon.toml"))
    assert "\n1 = SAAB 9-3 (TME102 exam data)\n" in out and "\n2 = RRL LR 314 saloon\n" in out
    assert "1: " not in out
