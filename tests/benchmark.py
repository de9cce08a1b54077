"""``make bench``: time each command against ``python -c "import numpy"`` in the same run.

Every command runs as its own process (the way users run it), interleaved with the numpy
baseline so that a machine that speeds up or slows down affects both; the table gives the
median wall time, its ratio to the baseline's median, the peak RSS, the case's budget and
whether it holds. Not part of the test suite: timings belong here, not in tests. Nothing is
cached on disk between runs (issue 28): every run validates its spec and builds its vehicle.

Budgets (issue 28, ratios to the baseline's median): ``Nx`` a multiple of it, ``N s`` a wall
time, ``N s + start`` a wall time over the one-off ``traction`` CSV's (the start-up), ``N MB``
the peak RSS; a case may have several (``3.5x, 60 MB``), and ``pass`` means all hold.

The start-up breakdown times the phases of a one-off ``traction`` CSV in one process each
(import numpy, typer, pydantic, the spec models, ...; medians over the runs, interleaved with
the baseline), and pint's import and registry, which that run does not need (its spec is in
vdyn's own units, :mod:`vdyn.quantities`), for comparison.

The quasi-steady cornering rows (issue 27) also say what each adds to a closed-form one-off,
the ``traction`` CSV on the same machine in the same run: (median − traction's median) as a
multiple of the numpy baseline; ``--callgrind`` adds each such command's instruction count
(valgrind's callgrind, one run each, where valgrind is installed) and the same difference.

    python tests/benchmark.py [--runs N] [--callgrind]
"""

from __future__ import annotations

import argparse
import functools
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
VDYN = str(BIN / "vdyn")
VEHICLES = ROOT / "vehicles"


SLOW = 10.0  # s: a command whose first run takes longer is not repeated

#: A quasi-steady lap of the bundled Monza centre line at 5 m steps on an abstract point-mass
#: envelope (1.4 g lateral, 1.2 g drive, 1.6 g braking, 300 kW, drag): geometry and lap.
LAP = f"""
import numpy as np
from vdyn import G0
from vdyn.physics.ggv import EllipticEnvelope
from vdyn.physics.lap import quasi_steady_lap
from vdyn.physics.track import track_from_centreline
xy = np.loadtxt({str(VEHICLES / "tracks" / "monza.csv")!r}, delimiter=",", skiprows=1)
car = EllipticEnvelope(1.4 * G0, 1.2 * G0, 1.6 * G0, power=lambda v: 300e3 / (900 * np.maximum(v, 1e-9)),
                       resistance=lambda v: 0.6 * np.asarray(v) ** 2 / 900 + 0.012 * G0)
quasi_steady_lap(track_from_centreline(xy[:, 0], xy[:, 1], step=5.0), car)
"""

#: Issue 30: the Magic Formula evaluator on 10^6 combined-slip operating points with camber
#: (κ, α, γ, F_z random in the file's ranges), every channel; the function's budget is 1 s,
#: the row's adds the process start-up (imports, parsing, the random inputs).
MF_POINTS = """
import numpy as np
from vdyn.physics.tires.mf_outputs import tyre_outputs
from vdyn.spec.tir import read_tir
tir = read_tir({path!r}, {path!r})
rng = np.random.default_rng(1)
n = 10**6
tyre_outputs(tir, rng.uniform(1000.0, 8000.0, n), rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n),
             rng.uniform(-0.05, 0.05, n))
"""

#: Issue 30: the public function on the same points (its budget: 1 s over the start-up).
API_POINTS = """
import numpy as np
import vdyn
rng = np.random.default_rng(1)
n = 10**6
vdyn.tyre_outputs({path!r}, rng.uniform(1000.0, 8000.0, n), rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n),
                  rng.uniform(-0.05, 0.05, n))
"""


def points_csv(folder: Path) -> str:
    """A ``vdyn tire --points`` file of 10^6 combined-slip points with camber (F_z, κ, α, γ
    random in the bundled files' ranges, each number in full: 17 digits), written once, by a
    process of its own: the text of 10^6 lines grows this process by some 300 MB, and every
    process it starts afterwards would report that as its own peak RSS (``wait4``'s
    ``ru_maxrss`` counts the memory of the fork before its exec)."""
    path = folder / "points.csv"
    here = str(Path(__file__).parent)
    code = f"import sys; sys.path.insert(0, {here!r}); import benchmark; benchmark.write_points({str(path)!r})"
    subprocess.run([sys.executable, "-c", code], check=True)
    return str(path)


def write_points(path: str) -> None:
    """Write :func:`points_csv`'s file."""
    import numpy as np

    rng = np.random.default_rng(1)
    n = 10**6
    columns = (
        rng.uniform(1000.0, 8000.0, n),
        rng.uniform(-0.2, 0.2, n),
        rng.uniform(-11.0, 11.0, n),
        rng.uniform(-3.0, 3.0, n),
    )
    lines = "".join(f"{f!r},{k!r},{a!r},{g!r}\n" for f, k, a, g in zip(*(c.tolist() for c in columns), strict=True))
    Path(path).write_text("fz_n,kappa,alpha_deg,gamma_deg\n" + lines)


def run(argv: list[str]) -> tuple[float, float, int]:
    """(wall time s, peak RSS MB, exit status) of one process."""
    start = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
    _, status, usage = os.wait4(proc.pid, 0)
    elapsed = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1, 2):
        raise SystemExit(f"benchmark command failed (exit {code}): {' '.join(argv[:4])} …")
    return elapsed, usage.ru_maxrss / 1024, code


#: The rows of issue 27's budget: the time each adds to the traction CSV, × the numpy baseline.
CORNERING = {
    "combined-braking-envelope (saloon)": "≤ 1.0",
    "combined-braking-envelope (brush)": "≤ 1.0",
    "combined-braking-envelope (Burckhardt)": "≤ 1.0",
    "combined-braking-envelope (saloon, Dugoff)": "≤ 1.0",
    "combined-braking-envelope (saloon .tir)": "≤ 2.0",
    "handling-diagram (SAAB)": "≤ 0.5",
    "handling-diagram (saloon, drive force)": "≤ 0.5",
}


def instructions(argv: list[str]) -> int:
    """The instructions one run of ``argv`` executes (valgrind's callgrind, its summary line)."""
    import re

    out = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *argv],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    found = re.search(r"Collected : (\d+)", out.stderr)
    if found is None:
        raise SystemExit(f"callgrind gave no count for {' '.join(argv[:3])} …")
    return int(found[1])


#: bundled specs added after issue 27 set the 100-spec check budget (their laps, g-g-V and
#: truck checks are other work): the benchmark's 100 specs stay the cars it was set on
ADDED_AFTER_THE_BUDGET = {
    "tumftm-f1-2017",
    "tme102-problem4-truck",
    "tme102-problem4-articulated",
    "tme102-problem5",
}


def perturbed_specs(folder: Path, count: int) -> list[str]:
    """``count`` specs made from the bundled cars: each renamed, its first friction value
    raised by 0.1 % per copy (their own checks may then fail: the timing is what counts)."""
    import re

    sources = [p for p in sorted(VEHICLES.glob("*.toml")) if p.stem not in ADDED_AFTER_THE_BUDGET]
    shutil.copytree(VEHICLES / "tyres", folder / "tyres")  # the .tir files the specs name
    out = []
    for i in range(count):
        src = sources[i % len(sources)]
        text = src.read_text().replace('name = "', f'name = "#{i} ', 1)
        scale = 1 + 0.001 * i
        text = re.sub(r"(?m)^mu = ([0-9.]+)", lambda m, s=scale: f"mu = {float(m[1]) * s:.6g}", text, count=1)
        dest = folder / f"{src.stem}-{i:03d}.toml"
        dest.write_text(text)
        out.append(str(dest))
    return out


def sedan_through_pint(folder: Path, sedan: str) -> str:
    """The sedan with its CG height written as ``7/12 yd`` (21 in): the same car, whose start-up
    includes pint's import and registry (a yard is not one of vdyn's own units)."""
    text = Path(sedan).read_text()
    assert 'cg_height = "21 in"' in text
    dest = folder / "sedan-through-pint.toml"
    dest.write_text(text.replace('cg_height = "21 in"', 'cg_height = "7/12 yd"'))
    return str(dest)


#: One process: the phases of a one-off ``traction`` CSV (the same work as the CLI's, without
#: typer's command line), each timed; pint last, for comparison (that run never imports it).
PHASES = """
import io, json, sys, time
spec = sys.argv[1]
marks = [("", time.perf_counter())]
def mark(name):
    marks.append((name, time.perf_counter()))
import numpy; mark("import numpy")
import typer; mark("import typer")
import vdyn.cli; mark("import vdyn.cli (the command line)")
import pydantic; mark("import pydantic")
import vdyn.spec.models; mark("the spec models (pydantic's internals, class creation; building deferred)")
import vdyn.spec.loader, vdyn.vehicle; mark("import the loader and the vehicle model")
from vdyn.spec.loader import load_spec
loaded = load_spec(spec); mark("validate the spec (Spec's validator built, then TOML, units, rules)")
vehicle = vdyn.vehicle.Vehicle.from_spec(loaded); mark("build the vehicle")
from vdyn.runner import calculate
result = calculate("traction", vehicle); mark("run traction (with its imports)")
from vdyn.render import render
render([result], "csv", "si", io.StringIO()); mark("write the CSV")
out, sys.stdout = sys.stdout, io.StringIO()
vdyn.cli.run_cli(["traction", spec, "-f", "csv"])
sys.stdout = out; mark("the command line: typer's command and options, then the same run again (warm)")
import pint
pint.UnitRegistry(); mark("pint: import and registry (not part of this run)")
print(json.dumps({name: (t - marks[i][1]) * 1e3 for i, (name, t) in enumerate(marks[1:])}))
"""


def breakdown(spec: str, runs: int) -> tuple[dict[str, float], float]:
    """The median of each phase of :data:`PHASES` (ms) over ``runs`` processes, and the median
    numpy baseline (ms) of the runs interleaved with them."""
    import json

    phases: dict[str, list[float]] = {}
    base = []
    for _ in range(runs):
        base.append(run([sys.executable, "-c", "import numpy"])[0] * 1e3)
        out = subprocess.run([sys.executable, "-c", PHASES, spec], capture_output=True, text=True, check=True, cwd=ROOT)
        for name, ms in json.loads(out.stdout).items():
            phases.setdefault(name, []).append(ms)
    return {name: statistics.median(v) for name, v in phases.items()}, statistics.median(base)


@functools.cache
def _spec_uses_pint(spec: str) -> bool:
    probe = "import sys; from vdyn.spec.loader import load_spec; load_spec(sys.argv[1]); print('pint' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", probe, spec], capture_output=True, text=True, check=True, cwd=ROOT)
    return out.stdout.strip() == "True"


def uses_pint(argv: list[str]) -> bool:
    """Whether validating the spec of ``argv`` (its first ``.toml``; False without one) imports
    pint: a unit that is not one of vdyn's own (vdyn.quantities), so that its start-up includes
    pint's import and registry."""
    spec = next((a for a in argv if a.endswith(".toml")), None)
    return spec is not None and _spec_uses_pint(spec)


def verdict(budget: str, t: float, base: float, rss: float, start: float) -> str:
    """``pass`` where every budget of ``budget`` holds (see the module docstring), else ``FAIL``
    with the ones that do not; empty without a budget."""
    failed = []
    for part in filter(None, (p.strip() for p in budget.split(","))):
        number = float(part.split()[0].removesuffix("x"))
        if part.endswith("x"):
            ok = t / base <= number
        elif part.endswith("MB"):
            ok = rss <= number
        elif part.endswith("+ start"):
            ok = t - start <= number
        elif part.endswith(" s"):
            ok = t <= number
        else:
            raise SystemExit(f"unknown budget {part!r}")
        if not ok:
            failed.append(part)
    if not budget:
        return ""
    return "pass" if not failed else "FAIL (" + ", ".join(failed) + ")"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="runs of each command (median)")
    parser.add_argument("--callgrind", action="store_true", help="instruction counts of the cornering rows")
    parser.add_argument("--only", default="", help="comma-separated name prefixes: time only these cases")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="vdyn-bench-"))
    try:
        many = perturbed_specs(tmp, 100)
        points = points_csv(tmp)
        saloon_tir = str(VEHICLES / "rrl-lr314-saloon-tir.toml")
        saab, saloon, sedan = (
            str(VEHICLES / f"{n}.toml") for n in ("saab-9-3", "rrl-lr314-saloon", "gillespie-rwd-sedan")
        )
        through_pint_spec = sedan_through_pint(tmp, sedan)
        cases = [  # (name, argv, budgets: see the module docstring)
            ("vdyn --version", [VDYN, "--version"], "2x"),
            ("vdyn --help", [VDYN, "--help"], "2x"),
            ("traction, CSV", [VDYN, "traction", sedan, "-f", "csv"], "3.5x, 60 MB"),
            # the sedan with its CG height in yards, not one of vdyn's own units: pint imported, its registry built
            ("traction, CSV, units through pint", [VDYN, "traction", through_pint_spec, "-f", "csv"], ""),
            (
                "brake-efficiency, CSV",
                [VDYN, "brake-efficiency", str(VEHICLES / "gillespie-brake-example.toml"), "-f", "csv"],
                "3.5x, 60 MB",
            ),
            ("understeer, CSV", [VDYN, "understeer", saab, "-f", "csv"], "3.5x, 60 MB"),
            ("handling-diagram (SAAB)", [VDYN, "handling-diagram", saab, "-f", "csv"], "60 MB"),
            ("handling-diagram (saloon, drive force)", [VDYN, "handling-diagram", saloon, "-f", "csv"], "60 MB"),
            ("combined-braking-envelope (saloon)", [VDYN, "combined-braking-envelope", saloon, "-f", "csv"], "60 MB"),
            (
                "combined-braking-envelope (brush)",
                [VDYN, "combined-braking-envelope", str(VEHICLES / "rrl-lr314-brush.toml"), "-f", "csv"],
                "60 MB",
            ),
            (
                "combined-braking-envelope (Burckhardt)",
                [VDYN, "combined-braking-envelope", str(VEHICLES / "rrl-lr314-burckhardt.toml"), "-f", "csv"],
                "60 MB",
            ),
            (
                "combined-braking-envelope (saloon, Dugoff)",
                [VDYN, "combined-braking-envelope", saloon, "--set", 'tires.model="dugoff"', "-f", "csv"],
                "60 MB",
            ),
            (
                "combined-braking-envelope (saloon .tir)",
                [VDYN, "combined-braking-envelope", str(VEHICLES / "rrl-lr314-saloon-tir.toml"), "-f", "csv"],
                "60 MB",
            ),
            (
                "tire (saloon .tir), summary",
                [VDYN, "tire", str(VEHICLES / "rrl-lr314-saloon-tir.toml"), "--table", "summary", "-f", "csv"],
                "60 MB",
            ),
            (
                "acceleration (drivetrain problem)",
                [VDYN, "acceleration", str(VEHICLES / "bma4723-drivetrain-problem.toml"), "-f", "csv"],
                "3.5x, 60 MB",
            ),
            (
                "road-load (heavy truck)",
                [VDYN, "road-load", str(VEHICLES / "gillespie-heavy-truck.toml"), "-f", "csv"],
                "3.5x, 60 MB",
            ),
            ("stopping (saloon)", [VDYN, "stopping", saloon, "--decel", "0.5", "-f", "csv"], "3.5x, 60 MB"),
            ("ride", [VDYN, "ride", str(VEHICLES / "vdyn-ride-example.toml"), "-f", "csv"], "3.5x, 60 MB"),
            ("anti-squat", [VDYN, "anti-squat", str(VEHICLES / "vdyn-ride-example.toml"), "-f", "csv"], "3.5x, 60 MB"),
            ("rollover (saloon)", [VDYN, "rollover", saloon, "-f", "csv"], "3.5x, 60 MB"),
            ("transient (SAAB)", [VDYN, "transient", saab, "-f", "csv"], "3.5x, 60 MB"),
            (
                "traction sweep, 9001 points",
                [VDYN, "traction", sedan, "--sweep", "road.mu=0.1:1.0:0.0001", "-f", "csv"],
                "1 s + start",
            ),
            # sweeps evaluated as arrays (vdyn.batch): >= 10^5 points per second end to end
            *(
                (
                    f"{command} sweep, 90 001 points, {fmt.upper()}",
                    [VDYN, command, spec, "--sweep", "road.mu=0.1:1.0:0.00001", "-f", fmt],
                    "1 s + start" if command == "traction" else "",
                )
                for command, spec in (
                    ("traction", sedan),
                    ("brake-efficiency", str(VEHICLES / "gillespie-brake-example.toml")),
                    ("understeer", saab),
                )
                for fmt in ("csv", "json")
            ),
            (
                "traction sweep, 10^5 points (memory)",
                [VDYN, "traction", sedan, "--sweep", "road.mu=0.01:1.00999:0.00001", "-f", "csv"],
                "200 MB",
            ),
            (
                "check vehicles/*.toml",
                [VDYN, "check", *(str(p) for p in sorted(VEHICLES.glob("*.toml"))), "-f", "csv", "--jobs", "1"],
                "",
            ),
            # issue 31: the lap physics on its own, and the three limit commands
            ("lap physics, Monza 5.79 km at 5 m (process)", [sys.executable, "-c", LAP], "2 s"),
            (
                "yaw-moment-diagram, 2 601 (beta, delta) pairs",
                [VDYN, "yaw-moment-diagram", str(VEHICLES / "rrl-lr314-saloon.toml"), "--speed", "80"]
                + ["--betas", "-10:10:0.4", "--steers", "-10:10:0.4", "-f", "csv"],
                "1 s",
            ),
            (
                "gg-diagram, 20 speeds",
                [VDYN, "gg-diagram", str(VEHICLES / "tumftm-f1-2017.toml"), "--speeds", "20:305:15", "-f", "csv"],
                "2 s",
            ),
            (
                "lap, Monza 5.79 km at 5 m, F1",
                [VDYN, "lap", str(VEHICLES / "tumftm-f1-2017.toml"), str(VEHICLES / "tracks" / "monza.csv")]
                + ["-f", "csv"],
                "2 s",
            ),
            # issue 30: the MF evaluator's Python function (`vdyn tire --points` is not wired yet)
            (
                "MF evaluator, 10^6 combined-slip points, MF 6.1 (process)",
                [sys.executable, "-c", MF_POINTS.format(path=str(VEHICLES / "tyres" / "mf61-205-60r15.tir"))],
                "1.5 s",
            ),
            (
                "MF evaluator, 10^6 combined-slip points, MF 6.2 (process)",
                [sys.executable, "-c", MF_POINTS.format(path=str(VEHICLES / "tyres" / "mf62-255-55r20.tir"))],
                "1.5 s",
            ),
            # issue 30 item 6: 10^6 points through the command line (CSV in, CSV out) and the API
            *(
                (
                    f"tire --points, 10^6 combined-slip points, CSV in and out, {label}",
                    [VDYN, "tire", saloon_tir, "--set", f'tires.tir="tyres/{tir}"', "--points", points, "-f", "csv"],
                    "3 s",
                )
                for label, tir in (("MF 6.1", "mf61-205-60r15.tir"), ("MF 6.2", "mf62-255-55r20.tir"))
            ),
            (
                "vdyn.tyre_outputs, 10^6 combined-slip points, MF 6.2 (process)",
                [sys.executable, "-c", API_POINTS.format(path=str(VEHICLES / "tyres" / "mf62-255-55r20.tir"))],
                "1 s + start",
            ),
            (
                "check vehicles/*.toml, --jobs 2",
                [VDYN, "check", *(str(p) for p in sorted(VEHICLES.glob("*.toml"))), "-f", "csv", "--jobs", "2"],
                "",
            ),
            ("check, 100 specs, --jobs 1", [VDYN, "check", *many, "-f", "csv", "--jobs", "1"], "4 s"),
            ("check, 100 specs, --jobs 2", [VDYN, "check", *many, "-f", "csv", "--jobs", "2"], "2.5 s"),
        ]
        if args.only:
            keep = tuple(p.strip() for p in args.only.split(","))
            cases = [c for c in cases if c[0].startswith((*keep, "traction, CSV"))]
        baseline = [sys.executable, "-c", "import numpy"]
        times: dict[str, list[float]] = {name: [] for name, _, _ in cases}
        rss: dict[str, float] = {}
        refused: set[str] = set()
        base_times: list[float] = []
        for _run in range(args.runs):
            for name, argv, _ in cases:
                if times[name] and times[name][0] > SLOW:
                    continue  # timed once: its order of magnitude is the point, not its spread
                base_times.append(run(baseline)[0])
                t, mb, code = run(argv)
                if code == 2:  # refused before any work (the work budget): say so, not a time
                    refused.add(name)
                times[name].append(t)
                rss[name] = max(rss.get(name, 0.0), mb)
        base = statistics.median(base_times)
        print(
            f"machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}; "
            f"numpy baseline {base:.3f} s (median of {len(base_times)})\n"
        )
        one_off = statistics.median(times["traction, CSV"])
        argv_of = {name: argv for name, argv, _ in cases}
        print("| command | median | × baseline | peak RSS | pint | budget | |")
        print("|---|---|---|---|---|---|---|")
        for name, _, budget in cases:
            t = statistics.median(times[name])
            shown = "refused (work budget)" if name in refused else f"{t:.3f} s"
            if len(times[name]) == 1 and args.runs > 1:
                shown += " (1 run)"
            held = "" if name in refused else verdict(budget, t, base, rss[name], one_off)
            pint = "yes" if uses_pint(argv_of[name]) else ""
            print(f"| {name} | {shown} | {t / base:.2f} | {rss[name]:.0f} MB | {pint} | {budget} | {held} |")
        counts = {}
        if args.callgrind and shutil.which("valgrind"):
            rows = ("traction, CSV", "traction, CSV, units through pint", *CORNERING)
            counts = {name: instructions(argv_of[name]) for name in rows if name in argv_of}
            counts["numpy"] = instructions(baseline)
        print(
            "\nThe quasi-steady cornering solvers (issues 19, 27): the time each adds to a one-off traction CSV"
            " with the same start-up (a spec whose units go through pint: the pint row's).\n"
        )
        header = "| command | adds | × baseline | budget | |" + (" instructions | adds (× numpy's) |" if counts else "")
        print(header)
        print("|---|---|---|---|---|" + ("---|---|" if counts else ""))
        through_pint = statistics.median(times.get("traction, CSV, units through pint", [one_off]))
        for name in CORNERING:
            if name not in times:
                continue
            pint_start = uses_pint(argv_of[name])
            added = statistics.median(times[name]) - (through_pint if pint_start else one_off)
            held = "pass" if added / base <= float(CORNERING[name].removeprefix("≤ ")) else "FAIL"
            line = f"| {name} | {added:.3f} s | {added / base:.2f} | {CORNERING[name]} | {held} |"
            if counts:
                extra = counts[name] - counts["traction, CSV, units through pint" if pint_start else "traction, CSV"]
                line += f" {counts[name] / 1e6:.0f} M | {extra / 1e6:.0f} M ({extra / counts['numpy']:.2f}) |"
            print(line)
        phases, phase_base = breakdown(sedan, args.runs)
        print(
            "\nStart-up: the phases of a one-off traction CSV (gillespie-rwd-sedan), each in one process,"
            f" medians of {args.runs}; numpy baseline of these runs {phase_base:.0f} ms.\n"
        )
        print("| phase | ms | × baseline |")
        print("|---|---|---|")
        for name, ms in phases.items():
            print(f"| {name} | {ms:.1f} | {ms / phase_base:.2f} |")
        inside = sum(ms for name, ms in phases.items() if not name.startswith("pint"))
        print(
            f"| the rest of the process (interpreter start and exit, and the difference between the "
            f"processes): the traction CSV's median {one_off * 1e3:.0f} ms less these | {one_off * 1e3 - inside:.1f} | "
            f"{(one_off * 1e3 - inside) / phase_base:.2f} |"
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
