"""The work estimate (issue 27, item 6; issue 26, item 12): honest per command and path,
refused only beyond the ceiling, ``--max-seconds S`` on every calculator and tool, and every
path priced by the path it takes, before the work.

How the estimate is compared with measured time here: the CPU time (``time.process_time``)
of warm runs in this process (the least of two, after a first one), at two sizes of each command's range (or
sweep); the estimate must follow the measured *scaling* and the measured time within
:data:`FACTOR` (generous: a loaded test machine; ``tests/calibrate.py`` holds the
table to 2× on a quiet one).
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from conftest import VEHICLES, cli
from vdyn import work
from vdyn.calculators import CALCULATORS
from vdyn.runner import parse_options
from vdyn.spec.loader import load_spec

FACTOR = 3.0
RWD = str(VEHICLES / "gillespie-rwd-sedan.toml")
SAAB = str(VEHICLES / "saab-9-3.toml")
SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")
SALOON_TIR = str(VEHICLES / "rrl-lr314-saloon-tir.toml")
TRUCK = str(VEHICLES / "gillespie-heavy-truck.toml")
RIDE = str(VEHICLES / "vdyn-ride-example.toml")


def _least_cpu(*args: str) -> float:
    """Least CPU ms of the warm runs of ``vdyn ARGS`` in this process (after a first one): at
    least two, and up to eight while they add up to less than 100 ms (a run of a few ms is
    easily doubled by a garbage collection or a busy neighbour); the least, so that such a
    hit does not count."""
    serial = () if args[0] == "tire-fit" else ("--jobs", "1")
    warm: list[float] = []
    for k in range(9):
        start = time.process_time()
        code, _, err, _ = cli(*args, *serial, "--max-seconds", "1e6")
        ms = (time.process_time() - start) * 1000
        assert code == 0, err
        if k:
            warm.append(ms)
        if len(warm) >= 2 and sum(warm) >= 100:
            break
    return min(warm)


#: the probe of the machine's speed now: a one-off traction CSV, whose estimate is work.py's
PROBE = ("traction", RWD, "-f", "csv")


def cpu(*args: str) -> float:
    """:func:`_least_cpu` of ``vdyn ARGS`` on the scale of work.py's table: divided by how much
    slower than its estimate the probe (:data:`PROBE`) runs at the same moment, so that a
    loaded or slower test machine (other xdist workers, a CI runner) does not fail an estimate
    that ``tests/calibrate.py`` holds to 2x on the machine it was measured on."""
    probe = _least_cpu(*PROBE)
    measured = _least_cpu(*args)
    slowdown = probe / work.one_off("traction", {}, facts(RWD)).ms
    return measured / max(slowdown, 1.0)


def facts(spec: str) -> work.Facts:
    return work.Facts.of_spec(load_spec(spec))


def options(command: str, raw: dict[str, str]) -> dict:
    return parse_options(command, raw)


#: (command, spec, fixed options, range option, small, large): small one-off cases
ONE_OFF = [
    (
        "brake-efficiency",
        str(VEHICLES / "gillespie-brake-example.toml"),
        {},
        "pressures",
        "500:10000:500",
        "50:10000:25",
    ),
    ("understeer", SAAB, {}, "speeds", "0:200:10", "0:200:0.5"),
    ("handling-diagram", SAAB, {}, "ay", "0:0.8:0.1", "0:0.8:0.002"),
    ("combined-braking-envelope", SALOON, {}, "decels", "0:0.1:0.05", "0:0.2:0.02"),
    ("transient", str(VEHICLES / "tme102-problem3.toml"), {}, "speeds", "10:200:10", "10:200:1"),
    ("tire", str(VEHICLES / "rrl-lr314-brush.toml"), {}, "slip-angles", "0:15:0.5", "0:15:0.05"),
    ("acceleration", str(VEHICLES / "bma4723-drivetrain-problem.toml"), {}, "speeds", "0:200:10", "0:200:0.25"),
    ("road-load", TRUCK, {}, "speeds", "0:200:10", "0:200:0.5"),
    ("stopping", SALOON, {"decel": "0.5"}, "speeds", "20:200:20", "20:200:1"),
    ("steering-torque", "template:sedan", {}, "steer", "-45:45:5", "-45:45:0.25"),
    ("rollover", RWD, {}, "speeds", "0:200:10", "0:200:0.5"),
    ("yaw-moment-diagram", SALOON, {}, "betas", "-10:10:2", "-10:10:0.5"),
    ("gg-diagram", str(VEHICLES / "tumftm-f1-2017.toml"), {}, "speeds", "100,200", "50:300:25"),
    ("articulation", str(VEHICLES / "tme102-problem4-articulated.toml"), {}, "speeds", "0:150:10", "0:150:0.5"),
    ("yaw-control", str(VEHICLES / "tme102-problem5.toml"), {"kp": "0.05"}, "speeds", "10:250:10", "10:250:0.5"),
]


def argv(command: str, spec: str, raw: dict[str, str]) -> list[str]:
    return [command, spec, "-f", "csv", *[x for k, v in raw.items() for x in (f"--{k}", v)]]


@pytest.mark.parametrize(("command", "spec", "fixed", "option", "small", "large"), ONE_OFF, ids=[c[0] for c in ONE_OFF])
def test_one_off_estimate_follows_the_measured_time(command, spec, fixed, option, small, large, tmp_path):
    """Per command: the estimate of a run at two sizes of its range against the measured time."""
    if spec.startswith("template:"):
        from vdyn.templates import template_text

        (tmp_path / "template.toml").write_text(template_text(spec.partition(":")[2]))
        spec = str(tmp_path / "template.toml")
    estimates, measured = [], []
    for size in (small, large):
        raw = {**fixed, option: size}
        estimates.append(work.one_off(command, options(command, raw), facts(spec)).ms)
        measured.append(cpu(*argv(command, spec, raw)))
    for e, m in zip(estimates, measured, strict=True):
        assert 1 / FACTOR <= e / m <= FACTOR, (command, estimates, measured)
    scaling = (estimates[1] / estimates[0]) / (measured[1] / measured[0])
    assert 1 / FACTOR <= scaling <= FACTOR, (command, estimates, measured)


#: commands without a range, and the array path: sweeps of two sizes
SWEEPS = [
    ("traction", RWD, "road.mu=0.5:0.9:0.0008", "road.mu=0.5:0.9:0.0001"),
    ("ride", RIDE, "mass.cg_height=0.5:0.6:0.0002", "mass.cg_height=0.5:0.6:0.000025"),
    ("anti-squat", RIDE, "mass.cg_height=0.5:0.6:0.0002", "mass.cg_height=0.5:0.6:0.000025"),
    (  # (the key tests/calibrate.py prices: a road.mu sweep is about 3x cheaper per point)
        "brake-efficiency",
        str(VEHICLES / "gillespie-brake-example.toml"),
        "mass.cg_height=0.5:0.6:0.0002",
        "mass.cg_height=0.5:0.6:0.000025",
    ),
    ("understeer", SAAB, "road.mu=0.5:0.9:0.0008", "road.mu=0.5:0.9:0.0001"),
    ("rollover", RWD, "mass.cg_height=0.5:0.6:0.0002", "mass.cg_height=0.5:0.6:0.000025"),
]


@pytest.mark.parametrize(("command", "spec", "small", "large"), SWEEPS, ids=[c[0] for c in SWEEPS])
def test_array_sweep_estimate_follows_the_measured_time(command, spec, small, large):
    from vdyn.sweep import grid_size, sweep_axes

    kwargs = options(command, {})
    estimates, measured = [], []
    for sweep in (small, large):
        n = grid_size(sweep_axes([sweep]))
        estimates.append(work.array_sweep(command, kwargs, facts(spec), n).ms)
        measured.append(cpu(command, spec, "--sweep", sweep, "-f", "csv"))
    for e, m in zip(estimates, measured, strict=True):
        assert 1 / FACTOR <= e / m <= FACTOR, (command, estimates, measured)
    assert 1 / FACTOR <= (estimates[1] / estimates[0]) / (measured[1] / measured[0]) <= FACTOR


def test_point_by_point_sweep_estimate_follows_the_measured_time():
    kwargs = options("handling-diagram", {"ay": "0:0.8:0.1"})
    estimates, measured = [], []
    for n, sweep in ((3, "mass.cg_height=0.5:0.52:0.01"), (12, "mass.cg_height=0.5:0.61:0.01")):
        estimates.append(work.per_point_sweep("handling-diagram", kwargs, facts(SAAB), n, validated=False).ms)
        measured.append(cpu("handling-diagram", SAAB, "--ay", "0:0.8:0.1", "--sweep", sweep, "-f", "csv"))
    for e, m in zip(estimates, measured, strict=True):
        assert 1 / FACTOR <= e / m <= FACTOR, (estimates, measured)
    assert 1 / FACTOR <= (estimates[1] / estimates[0]) / (measured[1] / measured[0]) <= FACTOR


def test_check_estimate_follows_the_measured_time(tmp_path):
    from vdyn.checks import _check_work

    specs = [RWD, SAAB, RIDE]
    estimate = sum(_check_work(load_spec(s), load_spec(s).checks, 1e6) for s in specs)
    measured = cpu("check", *specs, "-f", "csv")
    assert 1 / FACTOR <= estimate / measured <= FACTOR, (estimate, measured)


def fit_csv(path: Path, loads: int, per_load: int, noise: float = 0.0) -> Path:
    """The reference tyre CSV of ``tests/calibrate.py`` (:func:`calibrate.fit_csv`), at ``path``."""
    import calibrate

    calibrate.fit_csv(path, loads, per_load, noise)
    return path


def test_tire_fit_estimate_follows_the_measured_time(tmp_path):
    estimates, measured = [], []
    for loads, per_load in ((3, 31), (20, 15)):
        csv = fit_csv(tmp_path / f"fit-{loads}.csv", loads, per_load, noise=2.0)
        estimates.append((work.fit_read(loads * per_load + 2) + work.fit(loads * per_load, loads)).ms)  # (warm)
        measured.append(cpu("tire-fit", str(csv)))
    for e, m in zip(estimates, measured, strict=True):
        assert 1 / FACTOR <= e / m <= FACTOR, (estimates, measured)
    assert 1 / FACTOR <= (estimates[1] / estimates[0]) / (measured[1] / measured[0]) <= FACTOR


# ---- the issue's cases: honest, refused only beyond the ceiling --------------------------------


def calculator_ran(code: int, err: str) -> bool:
    """The run got past the estimate: the first calculator call failed (no_calculator_runs)."""
    return code == 3 and "a calculator ran before the input was refused" in err


@pytest.mark.parametrize(
    "args",
    [
        ("handling-diagram", SAAB, "--sweep", "road.mu=0.3:1.0:0.01"),  # "about 48 s", 0.9 s in fact
        ("combined-braking-envelope", SALOON, "--sweep", "mass.cg_height=0.4:0.6:0.01"),  # "36 s", 2.5 s
    ],
)
def test_runs_of_seconds_are_not_refused(args, no_calculator_runs):
    code, _, err, _ = cli(*args, "-f", "csv", "--jobs", "1")
    assert calculator_ran(code, err), err


def test_the_estimates_of_the_issues_sweeps_are_seconds():
    # measured CPU on the converged solver (tests/calibrate.py, 2 cores): the μ sweep 4.1 s
    # (0.9 s before it, when each limit was a grid scan), the cg-height sweep 3.2 s
    mu = work.per_point_sweep("handling-diagram", options("handling-diagram", {}), facts(SAAB), 71, False)
    cg = work.per_point_sweep(
        "combined-braking-envelope", options("combined-braking-envelope", {}), facts(SALOON), 21, False
    )
    assert 2 < mu.ms / 1000 < 8 and 1.6 < cg.ms / 1000 < 6.4


def test_max_seconds_lowers_the_ceiling_and_the_message_states_the_estimate(no_calculator_runs):
    code, out, err, _ = cli("handling-diagram", SAAB, "--sweep", "road.mu=0.3:1.0:0.01", "--max-seconds", "0.2")
    assert code == 2 and out == ""
    assert re.fullmatch(
        r"vdyn: --sweep: too much work: handling-diagram 71 runs × 50 points is about [0-9.]+ s \(expected at most "
        r"0\.2 s, the --max-seconds ceiling: fewer sweep steps, specs or points, or --max-seconds [0-9.]+ to allow "
        r"it\)\n",
        err,
    ), err


def test_max_seconds_lifts_the_ceiling(no_calculator_runs):
    # 71 runs of 1001 decelerations: about a minute (one run: 0.6 s of CPU)
    args = ("combined-braking-envelope", SALOON, "--decels", "0:0.5:0.0005", "--sweep", "road.mu=0.3:1:0.01")
    code, _, err, _ = cli(*args)
    assert code == 2 and "vdyn: --sweep: too much work" in err and "expected at most 30 s" in err
    suggested = re.search(r"--max-seconds ([0-9.]+) to allow it", err)
    assert suggested
    code, _, err, _ = cli(*args, "--max-seconds", suggested[1], "--jobs", "1")
    assert calculator_ran(code, err), err


TOOLS = [
    ("validate", RWD),
    ("check", RWD),
    ("snapshot", RWD),
    ("convert", RWD),
    ("schema",),
    ("new",),
    ("tire-fit", str(VEHICLES / "lr314-brush-tire.csv")),
]


@pytest.mark.parametrize("args", [(c, RWD) for c in CALCULATORS] + TOOLS, ids=lambda a: a[0])
def test_every_calculator_and_tool_takes_max_seconds(args):
    code, out, err, _ = cli(*args, "--max-seconds", "0")
    assert code == 2 and "vdyn: --max-seconds: out of range" in err, (args, err)


def test_max_seconds_is_a_positive_finite_number():
    assert work.parse_max_seconds(None) == work.MAX_SECONDS == 30 and work.parse_max_seconds("120") == 120
    for bad, expected in (("-5", "out of range"), ("soon", "not a number"), ("inf", "out of range"), ("nan", "out")):
        with pytest.raises(work.OptionError, match=expected):
            work.parse_max_seconds(bad)


# ---- issue 26, item 12: priced by the path taken ------------------------------------------------


@pytest.mark.parametrize("key", ["road.grade=0:0.05:0.000001", "aero.air_temperature=250:300:0.001"])
def test_road_load_sweeps_run_point_by_point_are_priced_so(key, no_calculator_runs):
    """These keys are validated point by point (not plain quantities), so the sweep runs per
    point, not as arrays: 50 001 points are about 50 s, refused before any work."""
    code, out, err, _ = cli("road-load", TRUCK, "--sweep", key, "-f", "csv")
    assert code == 2 and out == "" and "vdyn: --sweep: too much work: road-load 50001 runs" in err, err


def test_point_by_point_sweeps_are_bounded_in_memory(no_calculator_runs):
    """The results of a point-by-point sweep are held until written: bounded whatever the ceiling."""
    code, _, err, _ = cli(
        "understeer", SAAB, "--speeds", "0:999.99:0.01", "--sweep", "road.mu=0.5:0.9:0.02", "--max-seconds", "1e6"
    )
    assert code == 2 and "vdyn: --sweep: too much memory: understeer 21 runs × 100000 points needs about" in err, err


@pytest.fixture
def no_fit(monkeypatch):
    """Make tire-fit's least squares (and, with ``read``, its reading) fail the test."""
    from vdyn.calculators import tire_fit
    from vdyn.physics.tires import fit

    def forbidden(*args, **kwargs):
        raise AssertionError("tire-fit fitted before the run was refused")

    monkeypatch.setattr(fit, "fit_magic_formula", forbidden)
    return lambda: monkeypatch.setattr(tire_fit, "read_points", forbidden)


def test_tire_fit_is_priced_before_the_fit(tmp_path, no_fit):
    """1000 loads × 3 points: a least squares in 1004 parameters (past a minute), priced and
    refused at the default ceiling before it starts."""
    csv = fit_csv(tmp_path / "fit.csv", 1000, 3)
    code, out, err, _ = cli("tire-fit", str(csv))
    assert code == 2 and out == ""
    assert re.search(rf"{re.escape(str(csv))}: too much work: a fit of 3000 points at 1000 loads is about \d+ s", err)
    assert "--max-seconds" in err


def test_tire_fit_is_priced_before_the_points_are_read(tmp_path, no_fit):
    no_read = no_fit
    no_read()
    csv = fit_csv(tmp_path / "big.csv", 3, 40_000)
    code, _, err, _ = cli("tire-fit", str(csv), "--max-seconds", "0.3")
    assert code == 2 and f"{csv}: too much work: reading 120002 lines is about" in err, err


def test_tire_fit_is_bounded_in_memory(tmp_path, no_fit):
    """10 000 loads: the Jacobian alone would be 30 000 × 10 004 numbers."""
    csv = fit_csv(tmp_path / "loads.csv", 10_000, 3)
    code, _, err, _ = cli("tire-fit", str(csv), "--max-seconds", "1e6")
    assert code == 2 and "too much memory: a fit of 30000 points at 10000 loads needs about" in err, err


def test_memory_bound_holds_at_the_input_limit():
    """The largest CSV tire-fit reads (10 MB: about 360 000 points) fits under the ceiling
    at a few loads (README, "Reliability": the bound)."""
    points = 10_000_000 // 27
    assert (work.fit_read(points) + work.fit(points, 3)).memory < work.MAX_MEMORY


def test_tire_points_estimate_follows_the_measured_time(tmp_path):
    """``tire --points``: priced per line of the file, against the measured time at two sizes
    and with ``--precision full``."""
    import numpy as np

    rng = np.random.default_rng(2)
    estimates, measured = [], []
    for n, precision in ((20000, "6"), (60000, "6"), (20000, "full")):
        path = tmp_path / f"points-{n}.csv"
        rows = zip(
            rng.uniform(1000, 8000, n).tolist(),
            rng.uniform(-0.2, 0.2, n).tolist(),
            rng.uniform(-10, 10, n).tolist(),
            strict=True,
        )
        path.write_text("fz_n,kappa,alpha_deg\n" + "".join(f"{f!r},{k!r},{a!r}\n" for f, k, a in rows))
        raw = {"points": str(path), "precision": precision}
        estimates.append(work.one_off("tire", options("tire", raw), facts(SALOON_TIR)).ms)
        measured.append(cpu("tire", SALOON_TIR, "--points", str(path), "--precision", precision, "-f", "csv"))
    for e, m in zip(estimates, measured, strict=True):
        assert 1 / FACTOR <= e / m <= FACTOR, (estimates, measured)


def test_a_large_points_file_is_refused_before_it_is_read(tmp_path, monkeypatch):
    from vdyn.calculators import tire_points

    def forbidden(*args, **kwargs):
        raise AssertionError("the points were read before the run was refused")

    monkeypatch.setattr(tire_points, "read_points", forbidden)
    path = tmp_path / "points.csv"
    path.write_text("fz_n,kappa,alpha_deg\n" + "4000,0.01,2\n" * 300000)
    code, out, err, _ = cli("tire", SALOON_TIR, "--points", str(path), "--max-seconds", "0.5")
    assert code == 2 and out == "", err
    assert re.match(r"vdyn: --points: too much work: tire 1 run × 300001 points is about [0-9.]+ s \(", err), err
