"""End to end through the installed ``vdyn`` console script."""

from __future__ import annotations

import csv
import io
import json
import re
import subprocess
import sys

import pytest

from conftest import LBF, VEHICLES, vdyn, vdyn_fast
from vdyn.calculators import CALCULATORS
from vdyn.spec.loader import load_spec

RWD = "vehicles/gillespie-rwd-sedan.toml"
FWD = "vehicles/bma4723-fwd-car.toml"
BRAKE = "vehicles/gillespie-brake-example.toml"
RIDE = "vehicles/vdyn-ride-example.toml"
ANSI = "\x1b["


def test_installed_entry_point_smoke():
    """The one subprocess run of the console script; every other CLI test runs in process."""
    assert vdyn("--version", check=True).stdout.startswith("vdyn ")
    proc = vdyn("traction", RWD, "-f", "csv", check=True)
    assert proc.stdout.startswith("configuration,") and proc.stderr == ""


def test_version_and_help():
    out = vdyn_fast("--version", check=True).stdout
    assert out.startswith("vdyn ")
    for command in ("traction", "brake-efficiency", "validate"):
        text = vdyn_fast(command, "--help", check=True).stdout
        assert re.search(r"Example:\s*\n\s+vdyn ", text), text
        assert "\x1b" not in text  # a pipe: no escape codes


def test_help_lists_a_commands_own_options_before_the_shared_ones():
    """Option groups in --help (issue 29 item 1): the calculator's options, then a section of the
    shared ones; a tool (check) has no shared section."""
    text = vdyn_fast("traction", "--help", check=True).stdout
    panel = text.index("\nShared options:\n")
    assert text.index("\n  --mu MU") < panel < text.index("\n  -f, --format") < text.index("\n  --no-color")
    assert "Shared options" not in vdyn_fast("check", "--help", check=True).stdout


def test_traction_csv_is_plain_and_exact():
    proc = vdyn_fast("traction", RWD, "--format", "csv", check=True)
    assert ANSI not in proc.stdout
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    assert [r["configuration"] for r in rows] == ["rwd-solid-open", "rwd-locked", "fwd-solid-open", "fwd-locked", "awd"]
    assert list(rows[0]) == [
        "configuration",
        "max_tractive_force_n",
        "max_acceleration_g",
        "drive_axle_load_n",
        "gradeability_pct",
    ]
    locked = 0.62 * 1850 / (1 - 0.62 * 21 / 108) * LBF  # Gillespie eq 2-24
    assert float(rows[1]["max_tractive_force_n"]) == pytest.approx(locked, rel=1e-5)


def test_traction_json_lines_one_per_spec():
    proc = vdyn_fast("traction", RWD, FWD, "-f", "json", check=True)
    lines = proc.stdout.splitlines()
    assert len(lines) == 2
    first, second = (json.loads(line) for line in lines)
    assert first["command"] == "traction" and first["source"] == RWD and first["units"] == "si"
    assert first["vehicle"] == "Gillespie RWD sedan" and second["vehicle"] == "BMA4723 FWD car"
    assert set(first["summary"]) >= {"configuration", "max_tractive_force_n", "max_acceleration_g", "mu"}
    assert second["summary"]["configuration"] == "fwd-solid-open"
    assert first["summary"]["max_acceleration_g"] == pytest.approx(0.3040, abs=1e-4)


def test_us_units_change_values_and_suffixes():
    si = json.loads(vdyn_fast("traction", RWD, "-f", "json", check=True).stdout)
    us = json.loads(vdyn_fast("traction", RWD, "-f", "json", "--units", "us", check=True).stdout)
    assert us["units"] == "us"
    assert us["summary"]["max_tractive_force_lbf"] == pytest.approx(
        si["summary"]["max_tractive_force_n"] / LBF, rel=1e-5
    )
    assert "drive_axle_load_lbf" in us["rows"][0]
    brake = json.loads(
        vdyn_fast(
            "brake-efficiency", BRAKE, "-f", "json", "--units", "us", "--pressures", "100,400psi", check=True
        ).stdout
    )
    assert [r["front_pressure_psi"] for r in brake["rows"]] == pytest.approx([100, 400])
    assert brake["rows"][1]["rear_pressure_psi"] == pytest.approx(323)


def test_several_specs_csv_gets_a_vehicle_column():
    proc = vdyn_fast("traction", RWD, FWD, "--format", "csv", check=True)
    rows = list(csv.reader(io.StringIO(proc.stdout)))
    assert rows[0][0] == "vehicle" and len(rows) == 11
    assert rows[1][0] == "Gillespie RWD sedan" and rows[-1][0] == "BMA4723 FWD car"


def test_set_and_mu_options():
    base = json.loads(vdyn_fast("traction", RWD, "-f", "json", check=True).stdout)
    changed = json.loads(vdyn_fast("traction", RWD, "-f", "json", "--set", "road.mu=0.8", check=True).stdout)
    assert changed["summary"]["mu"] == 0.8
    assert changed["summary"]["max_tractive_force_n"] > base["summary"]["max_tractive_force_n"]
    quoted = json.loads(vdyn_fast("traction", RWD, "-f", "json", "--set", "mass.cg_height=0.6 m", check=True).stdout)
    assert quoted["summary"]["max_tractive_force_n"] != base["summary"]["max_tractive_force_n"]
    mu = json.loads(vdyn_fast("traction", RWD, "-f", "json", "--set", "road.mu=0.8", "--mu", "0.5", check=True).stdout)
    assert mu["summary"]["mu"] == 0.5


def test_stdin_spec():
    text = (VEHICLES / "gillespie-rwd-sedan.toml").read_text()
    proc = vdyn_fast("traction", "-", "-f", "json", stdin=text, check=True)
    assert json.loads(proc.stdout)["source"] == "-"
    proc = vdyn_fast(
        "brake-efficiency", "-", "-f", "csv", stdin=(VEHICLES / "gillespie-brake-example.toml").read_text(), check=True
    )
    assert proc.stdout.startswith("front_pressure_kpa,rear_pressure_kpa,")


def test_table_output_has_summary_and_rows():
    out = vdyn_fast("brake-efficiency", BRAKE, "--pressures", "100:700:100psi", "--units", "us", check=True).stdout
    assert "first lockup axle" in out and "front" in out
    assert "lockup pressure [psi]" in out and "691.8" in out


@pytest.mark.parametrize(
    ("args", "stdin", "expected"),
    [
        (("traction", "nope.toml"), None, "nope.toml: cannot read the file (No such file or directory)"),
        (("traction", "-"), b"\x00\xff not toml [[[", "-: not a UTF-8 text file"),
        (("traction", "-"), "vdyn = 1\nname = = 2\n", "-: TOML syntax error at line 2, column 8: Invalid value"),
        (("traction", "-"), 'vdyn = 1\nname = "x"\n', "-: mass.front_axle_load: missing; traction needs it"),
        (("traction", RWD, "--set", "mass.cg_height=3 kg"), None, f"{RWD}: mass.cg_height: wrong dimension"),
        (("traction", RWD, "--set", "nonsense"), None, "vdyn: --set: not KEY=VALUE"),
        (("brake-efficiency", BRAKE, "--pressures", "1:x:3"), None, "vdyn: --pressures: not a range"),
        (("brake-efficiency", BRAKE, "--pressures", "100:700:100 psx"), None, "vdyn: --pressures: unknown unit 'psx'"),
        (("brake-efficiency", RWD), None, f"{RWD}: brakes.front_gain: missing; brake-efficiency needs it"),
        (("traction", RWD, "--format", "xml"), None, 'vdyn: --format: not one of table, csv, json (given "xml")'),
    ],
)
def test_bad_input_exits_2_with_one_line_and_no_traceback(args, stdin, expected):
    proc = vdyn_fast(*args, stdin=stdin)
    assert proc.returncode == 2, proc.stderr
    assert expected in proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout


def test_missing_keys_are_listed_together():
    proc = vdyn_fast("brake-efficiency", "-", stdin='vdyn = 1\nname = "x"\n')
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) >= 8
    assert all(line.startswith("-: ") for line in lines)


def test_one_bad_spec_does_not_hide_the_good_ones():
    proc = vdyn_fast("traction", RWD, "nope.toml", "-f", "json")
    assert proc.returncode == 2
    assert json.loads(proc.stdout)["vehicle"] == "Gillespie RWD sedan"


def test_debug_shows_the_traceback():
    proc = vdyn_fast("traction", "nope.toml", "--debug")
    assert proc.returncode != 0 and "Traceback" in proc.stderr


def test_validate():
    ok = vdyn_fast("validate", RWD, FWD, BRAKE, check=True)
    assert ok.stdout.count(": OK") == 3
    bad = vdyn_fast("validate", RWD, "-", stdin='vdyn = 1\nname = "x"\n[mass]\ncg_heigth = 1\n')
    assert bad.returncode == 2
    assert "-: mass.cg_heigth: unknown key (did you mean 'cg_height'?)" in bad.stderr
    assert f"{RWD}: OK" in bad.stdout


def _after_a_csv_run(command: str, spec: str, then: str) -> subprocess.CompletedProcess:
    """A fresh interpreter that runs ``vdyn COMMAND SPEC -f csv`` through ``vdyn.cli.main``,
    then the code ``then`` (which reports on stderr what the run left in the process)."""
    code = (
        f"import sys; from vdyn.cli import main; sys.argv = ['vdyn', {command!r}, {spec!r}, '-f', 'csv']\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n" + then
    )
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=VEHICLES.parent)


@pytest.mark.parametrize(
    ("command", "spec"),
    [("traction", RWD), ("brake-efficiency", BRAKE), ("understeer", "vehicles/bma4723-course-car.toml")],
)
def test_heavy_modules_are_not_imported(command, spec):
    """A closed-form CSV run imports neither scipy, matplotlib nor rich (tables only), nor pint
    for a spec in vdyn's own units (vdyn.quantities), nor numpy.ma (~20 ms, which ``np.unique``
    pulls in), nor dask (only for --scheduler, vdyn.cluster)."""
    proc = _after_a_csv_run(
        command,
        spec,
        "heavy = ('scipy', 'matplotlib', 'rich', 'pint', 'numpy.ma', 'dask', 'distributed')\n"
        "heavy = sorted(m for m in heavy if m in sys.modules)\n"
        "print('HEAVY', heavy, file=sys.stderr)",
    )
    assert "HEAVY []" in proc.stderr.splitlines(), proc.stderr


@pytest.mark.parametrize(
    ("command", "spec"),
    [("traction", RWD), ("brake-efficiency", BRAKE), ("ride", RIDE), ("anti-squat", RIDE)],
)
def test_one_off_builds_only_what_it_runs(command, spec):
    """A one-off closed-form CSV run (issue 28's 3.5x budget) builds neither the ``vdyn`` group
    nor its tools' commands (the calculator's own command parses the line), builds Spec's
    validator only (no section's own: pydantic's deferred building), and imports no plot helper."""
    proc = _after_a_csv_run(
        command,
        spec,
        "import pydantic, vdyn.cli, vdyn.spec.models as m\n"
        "built = sorted(n for n, c in vars(m).items() if isinstance(c, type) and issubclass(c, pydantic.BaseModel)"
        " and c.__pydantic_complete__)\n"
        "group = vdyn.cli._click_command.cache_info().currsize\n"
        "print('BUILT', built, group, 'vdyn.plots' in sys.modules, file=sys.stderr)",
    )
    assert "BUILT ['Spec'] 0 False" in proc.stderr.splitlines(), proc.stderr


@pytest.mark.parametrize("flag", ["--version", "--help"])
def test_version_and_help_import_neither_numpy_nor_pydantic_nor_pint(flag):
    """Start-up alone (issue 28's 2x budget): typer and the command names, no spec models."""
    code = (
        f"import sys; from vdyn.cli import main; sys.argv = ['vdyn', {flag!r}]\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "heavy = sorted(m for m in ('numpy', 'pydantic', 'pint') if m in sys.modules)\n"
        "print('HEAVY', heavy, file=sys.stderr)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=VEHICLES.parent)
    assert "HEAVY []" in proc.stderr.splitlines(), proc.stderr


COURSE = "vehicles/bma4723-course-car.toml"
SAAB = "vehicles/saab-9-3.toml"


def test_understeer_several_specs_side_by_side_and_stacked():
    table = vdyn_fast("understeer", COURSE, SAAB, "--speeds", "0:100:50", check=True).stdout
    assert "1 = BMA4723 cornering problem car" in table and "2 = SAAB 9-3" in " ".join(table.split())
    assert "2: steer" in table and "oversteer" in table and "understeer" in table
    rows = list(
        csv.DictReader(
            io.StringIO(vdyn_fast("understeer", COURSE, SAAB, "--speeds", "0:100:50", "-f", "csv", check=True).stdout)
        )
    )
    assert [r["vehicle"] for r in rows] == ["BMA4723 cornering problem car"] * 3 + ["SAAB 9-3 (TME102 exam data)"] * 3
    lines = vdyn_fast("understeer", COURSE, SAAB, "-f", "json", check=True).stdout.splitlines()
    summary = json.loads(lines[1])["summary"]
    assert summary["steer_class"] == "understeer"
    keys = {
        "understeer_gradient_deg_per_g",
        "steer_class",
        "characteristic_speed_kph",
        "critical_speed_kph",
        "static_margin",
        "neutral_steer_point_behind_cg_m",
        "front_cornering_stiffness_n_per_deg",
        "rear_cornering_stiffness_n_per_deg",
        "gradient_tires_deg_per_g",
        "gradient_camber_deg_per_g",
        "gradient_roll_steer_deg_per_g",
        "gradient_load_transfer_deg_per_g",
        "gradient_compliance_steer_deg_per_g",
        "gradient_aligning_torque_deg_per_g",
        "roll_gradient_deg_per_g",
    }
    assert keys <= set(summary)
    assert list(json.loads(lines[0])["rows"][0]) == [
        "speed_kph",
        "steer_angle_deg",
        "ackermann_angle_deg",
        "lateral_acceleration_g",
        "lateral_acceleration_gain_g_per_deg",
        "yaw_velocity_gain_per_s",
        "sideslip_angle_deg",
        "handwheel_angle_deg",
        "steering_sensitivity_g_per_100deg",
        "understeer_gradient_deg_per_g",
        "beyond_grip",
    ]


def test_understeer_options_with_units():
    si = json.loads(
        vdyn_fast("understeer", SAAB, "-f", "json", "--radius", "100 ft", "--speeds", "0,50 mph", check=True).stdout
    )
    assert si["summary"]["radius_m"] == pytest.approx(30.48)
    assert [r["speed_kph"] for r in si["rows"]] == pytest.approx([0, 80.4672])
    us = json.loads(vdyn_fast("understeer", SAAB, "-f", "json", "--units", "us", check=True).stdout)
    assert us["summary"]["front_cornering_stiffness_lbf_per_deg"] == pytest.approx(
        si["summary"]["front_cornering_stiffness_n_per_deg"] / LBF, rel=1e-5
    )
    assert "speed_mph" in us["rows"][0]


def test_understeer_plot(tmp_path):
    out = tmp_path / "u.png"
    vdyn_fast("understeer", COURSE, SAAB, "--plot", str(out), "-f", "csv", check=True)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bad = vdyn_fast("understeer", SAAB, "--plot", str(tmp_path / "u.gif"))
    assert bad.returncode == 2 and "expected a .png or .svg file" in bad.stderr


LR314 = "vehicles/rrl-lr314-saloon.toml"


def test_handling_diagram_outputs():
    obj = json.loads(vdyn_fast("handling-diagram", SAAB, "-f", "json", check=True).stdout)
    assert set(obj["summary"]) >= {
        "max_lateral_acceleration_g",
        "limit_axle",
        "limit_behaviour",
        "linear_understeer_gradient_deg_per_g",
    }
    assert set(obj["rows"][0]) >= {
        "lateral_acceleration_g",
        "front_slip_angle_deg",
        "rear_slip_angle_deg",
        "slip_angle_difference_deg",
        "understeer_gradient_deg_per_g",
        "critical_speed_kph",
        "steer_angle_deg",
        "stable",
    }
    assert obj["rows"][1]["lateral_acceleration_g"] == pytest.approx(0.02)
    psi = list(
        csv.DictReader(
            io.StringIO(vdyn_fast("handling-diagram", SAAB, "--table", "psi", "-f", "csv", check=True).stdout)
        )
    )
    assert list(psi[0]) == ["slip_angle_deg", "front_psi", "rear_psi"]
    speed = json.loads(
        vdyn_fast("handling-diagram", SAAB, "-f", "json", "--speed", "80 km/h", "--ay", "0.2,0.4", check=True).stdout
    )
    assert speed["rows"][0]["radius_m"] == pytest.approx((80 / 3.6) ** 2 / (0.2 * 9.80665), rel=1e-5)
    both = vdyn_fast("handling-diagram", SAAB, "--speed", "80", "--radius", "50")
    assert both.returncode == 2 and "--radius or --speed" in both.stderr


def test_handling_diagram_plot(tmp_path):
    # timings belong to the benchmark, not to the tests
    out = tmp_path / "psi.svg"
    vdyn_fast("handling-diagram", SAAB, LR314, "--plot", str(out), "-f", "csv", check=True)
    assert out.read_text().lstrip().startswith("<?xml")


def test_combined_braking_envelope_outputs(tmp_path, shared_compute):
    obj = json.loads(vdyn_fast("combined-braking-envelope", LR314, "-f", "json", check=True).stdout)
    assert set(obj["summary"]) >= {
        "max_lateral_acceleration_g",
        "max_deceleration_g",
        "deceleration_at_10pct_lateral_loss_g",
    }
    row = obj["rows"][0]
    for key in (
        "deceleration_g",
        "max_lateral_acceleration_g",
        "max_speed_kph",
        "limit",
        "steer_angle_deg",
        "body_slip_angle_deg",
        "front_slip_angle_deg",
        "rear_slip_angle_deg",
        "load_front_outer_n",
        "load_rear_inner_n",
        "bfc_front_outer",
        "bfc_rear_inner",
    ):
        assert key in row
    assert row["limit"] in ("spin", "plough", "none")
    steer = vdyn_fast(
        "combined-braking-envelope", LR314, "--table", "steer", "--decels", "0,0.1,0.2", "-f", "csv", check=True
    )
    header = steer.stdout.splitlines()[0]
    assert header.startswith("deceleration_g,lateral_acceleration_g,steer_angle_deg,body_slip_angle_deg")
    out = tmp_path / "env.png"
    vdyn_fast("combined-braking-envelope", LR314, "--decels", "0:0.4:0.1", "--plot", str(out), "-f", "csv", check=True)
    assert out.stat().st_size > 1000
    missing = vdyn_fast("combined-braking-envelope", SAAB)
    assert missing.returncode == 2 and "brakes.proportioning: missing" in missing.stderr


#: options a command cannot run without, and the envelope on three levels (not 51: no NaN is the point)
REQUIRED = {
    "stopping": ("--decel", "0.5"),
    "combined-braking-envelope": ("--decels", "0,0.15,0.3"),
    "lap": ("--track", str(VEHICLES / "tracks" / "norisring.csv")),
}


@pytest.mark.parametrize("command", sorted(CALCULATORS))
def test_every_calculator_on_every_bundled_vehicle(command, tmp_path, shared_compute):
    """Each bundled vehicle (so every tyre model) either runs (valid JSON, no NaN) or names
    what the command lacks."""
    import glob
    import importlib

    from vdyn.calculators.needs import missing
    from vdyn.runner import parse_options
    from vdyn.vehicle import Vehicle

    module = {"handling-diagram": "handling", "combined-braking-envelope": "envelope"}.get(command, command)
    needs = importlib.import_module(f"vdyn.calculators.{module.replace('-', '_')}").NEEDS
    options = dict(zip(REQUIRED.get(command, ())[::2], REQUIRED.get(command, ())[1::2], strict=True))
    kwargs = parse_options(command, {k.removeprefix("--"): v for k, v in options.items()})
    from vdyn.templates import template_text

    sedan = tmp_path / "template-sedan.toml"  # the one car with steering-axis geometry
    sedan.write_text(template_text("sedan"))
    ran = 0
    extra = [str(sedan)] if command == "steering-torque" else []  # the one command that needs it
    for path in [*sorted(glob.glob(str(VEHICLES / "*.toml"))), *extra]:
        lacking = missing(Vehicle.from_spec(load_spec(path)), needs, kwargs)  # what its NEEDS table says
        proc = vdyn_fast(command, path, "-f", "json", *REQUIRED.get(command, ()))
        assert "Traceback" not in proc.stderr and "Warning" not in proc.stderr, (command, path, proc.stderr)
        if lacking:  # refused with exactly the table's keys
            assert proc.returncode == 2, (command, path, proc.stderr)
            named = [line.split(": ")[1] for line in proc.stderr.splitlines() if "needs it" in line]
            prechecked = not named and "a valve has no single front share" in proc.stderr  # refused before
            prechecked |= not named and ("needs a two-axle vehicle" in proc.stderr or "reads a rigid" in proc.stderr)
            assert named == lacking or prechecked, (command, path, proc.stderr)
        elif proc.returncode == 0:
            assert "NaN" not in proc.stdout and "Infinity" not in proc.stdout
            json.loads(proc.stdout)
            ran += 1
        else:  # has every key, but a value the command cannot use
            assert proc.returncode == 2 and "needs it" not in proc.stderr, (command, path, proc.stderr)
            assert any(
                text in proc.stderr
                for text in ("a valve has no single front share", "missing", "two-axle vehicle", "reads a rigid")
            ), proc.stderr
    assert ran, f"{command} runs on no bundled vehicle"


def test_the_installed_metadata_has_the_packages_version():
    # one source: pyproject.toml reads vdyn.__version__, so the installed metadata agrees
    from importlib.metadata import version

    import vdyn

    assert version("vdyn") == vdyn.__version__


def test_option_errors_carry_the_plain_name_and_the_cli_writes_the_flag():
    from vdyn.errors import OptionError
    from vdyn.runner import parse_options

    with pytest.raises(OptionError) as exc:
        parse_options("understeer", {"radius": "-5 m"})
    assert exc.value.option == "radius" and exc.value.problems[0].key == "radius"
    assert exc.value.lines[0].startswith("vdyn: --radius: ")


def _help_on_a_terminal(args: list[str], columns: int = 80, **env: str) -> str:
    """What ``vdyn ARGS`` writes to a terminal (a pseudo-terminal ``columns`` wide)."""
    import fcntl
    import os
    import pty
    import struct
    import termios

    main_fd, terminal = pty.openpty()
    fcntl.ioctl(terminal, termios.TIOCSWINSZ, struct.pack("HHHH", 60, columns, 0, 0))
    environ = {k: v for k, v in os.environ.items() if k not in ("NO_COLOR", "COLUMNS", "FORCE_COLOR")}
    proc = subprocess.Popen(
        [sys.executable, "-c", "from vdyn.cli import main; main()", *args],
        stdout=terminal,
        stderr=terminal,
        env={**environ, "TERM": "xterm-256color", **env},
        cwd=VEHICLES.parent,
    )
    os.close(terminal)
    chunks = []
    while True:
        try:
            chunk = os.read(main_fd, 65536)
        except OSError:  # the terminal's other end closed
            break
        if not chunk:
            break
        chunks.append(chunk)
    proc.wait(timeout=60)
    os.close(main_fd)
    return b"".join(chunks).decode().replace("\r\n", "\n")


def test_help_on_a_terminal_is_typers_rich_help_with_the_shared_options_last():
    """Issue 29 item 1: on a terminal, rich panels, the command's own options before a "Shared
    options" panel; TOML names shown as written; an example fits 80 columns."""
    text = _help_on_a_terminal(["combined-braking-envelope", "--help"])
    assert "\x1b[" in text
    plain = "\n".join(line.rstrip() for line in re.sub(r"\x1b\[[0-9;]*m", "", text).splitlines())
    assert plain.index("╭─ Options") < plain.index("--radius") < plain.index("╭─ Shared options")
    assert plain.index("╭─ Shared options") < plain.index("--format") < plain.index("--no-color")
    assert max(len(line) for line in plain.splitlines()) <= 80
    assert "vehicles/rrl-lr314-saloon.toml \\\n     --plot envelope.png\n" in plain
    top = re.sub(r"\x1b\[[0-9;]*m", "", _help_on_a_terminal(["--help"]))
    assert "│ check " in top and "Run [[checks]]: exit 1 if one fails." in top
    assert "A TOML file of [[checks]]" in re.sub(r"\x1b\[[0-9;]*m", "", _help_on_a_terminal(["check", "--help"], 100))


@pytest.mark.parametrize(("args", "env"), [(["--no-color"], {}), ([], {"NO_COLOR": "1"})])
def test_help_with_no_color_is_plain_text_on_a_terminal(args, env):
    text = _help_on_a_terminal(["traction", "--help", *args], **env)
    assert "\x1b" not in text and "╭" not in text
    assert "\nShared options:\n" in text


def test_a_one_off_csv_run_imports_neither_rich_nor_typers_rich_help():
    """The one-off budget (3.5x numpy): rich is for tables and the terminal's help only."""
    code = (
        "import sys; from vdyn.cli import run_cli\n"
        f"code = run_cli(['traction', {str(VEHICLES / 'rrl-lr314-saloon.toml')!r}, '-f', 'csv'])\n"
        "rich = sorted(m for m in ('rich', 'typer.rich_utils') if m in sys.modules)\n"
        "print('RICH', code, rich, file=sys.stderr)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=VEHICLES.parent)
    assert "RICH 0 []" in proc.stderr.splitlines(), proc.stderr
