"""The work estimate: what a command will cost, priced before any calculator runs, and the
ceiling beyond which it is refused (``--max-seconds S``, default :data:`MAX_SECONDS`).

Every command and path is priced here, from the one table :data:`COSTS` (per command, and
per path where the path changes the cost: a ``.tir`` tyre, ``handling-diagram``'s drive
force, stops integrated numerically for a speed-dependent rolling resistance; envelope
decelerations beyond the road's friction cost less) and the shared costs below it. A run
is priced by the path it will take: one-off runs, point-by-point sweeps (each point
validated or built from the validated corners, then run), sweeps a calculator evaluates as
arrays (per point and row), ``check`` (each spec's distinct summary-only runs),
``snapshot`` (every calculator the spec has the data for), ``tire-fit`` (the CSV read, then
the least-squares fit). The memory a run holds at once is bounded alike.

How the costs were measured (``python tests/calibrate.py`` re-measures every number and
prints this table, and compares the estimates with measured times; ``make calibrate``):
CPU time (``time.process_time``) of runs in one process, the median of several after a
first one, through :func:`vdyn.cli.run_cli` with the output written to a discarded
stream, on the reference case of each entry (``tests/calibrate.py``: the bundled vehicle
and options); ``fixed`` and ``point`` are the intercept and slope over two sizes of the
command's range option (for the envelope, decelerations below the road's friction, and
``beyond`` the slope above it), ``summary`` the same for the summary alone (``check``'s
path), ``batch`` the slope of an array sweep per point and row, ``sweep`` the slope of a
point-by-point sweep per point, ``first`` the extra CPU time of the first run in a fresh
process over ``traction``'s (imports, tables built once), ``memory`` what one point of a
point-by-point sweep holds until written (``tracemalloc``: its result and its share of the
table rendered from the results), per row, ``batch_memory`` the peak of an array sweep per
point and row. Measured on the 2-core machine the budgets of ``make bench`` refer to (Python
3.11, other work running); a machine twice as slow takes twice the estimate. The envelope
and handling costs belong to the solver of the day: re-measure them when it changes.

The estimate is of serial CPU time: ``--jobs`` does not change what is refused, so a
command is refused or not whatever machine it runs on.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from vdyn.errors import OptionError, given

#: The default ceiling of the estimate (s): a run estimated to take longer is refused unless
#: ``--max-seconds`` lifts it.
MAX_SECONDS = 30.0
#: Largest ``--max-seconds`` (s): about 11 days; every run stays bounded.
LARGEST_MAX_SECONDS = 1e6
#: The memory ceiling (bytes) of the data a run holds at once (point-by-point sweep results,
#: array sweeps, tire-fit's points and Jacobian); not lifted by ``--max-seconds``.
MAX_MEMORY = 1024 * 2**20


@dataclass(frozen=True)
class Cost:
    """What one calculator costs (CPU ms, bytes) on the path its entry names (module docstring).

    One run with ``n`` range points (rows) costs ``fixed + point · n`` (``beyond`` for the
    points past the road's friction); the summary alone ``summary + summary_point · n``; an
    array sweep ``fixed + batch · points · rows``; a point-by-point sweep ``sweep`` per point
    at the default points, its run's difference elsewhere.
    """

    fixed: float  # ms: one run, CSV written, without its points
    point: float = 0.0  # ms per point of the range option
    summary: float | None = None  # ms: the summary alone (check, snapshot); None: as fixed
    summary_point: float | None = None  # ms per point for the summary alone; None: as point
    batch: float | None = None  # ms per sweep point and row of the array form; None: none
    sweep: float = 0.0  # ms per point of a point-by-point sweep at the default points
    beyond: float | None = None  # ms per point beyond the road's friction (no state to solve); None: point
    first: float = 0.0  # ms: the first run in a process (imports, tables built once)
    memory: float = 0.0  # bytes per point of a point-by-point sweep, per row
    batch_memory: float = 0.0  # bytes per sweep point and row of the array form

    def run(self, n: int, beyond: int = 0) -> float:
        """One run of ``n`` points, ``beyond`` of them past the road's friction."""
        past = self.point if self.beyond is None else self.beyond
        return self.fixed + self.point * (n - beyond) + past * beyond

    def summary_run(self, n: int) -> float:
        """The summary alone at ``n`` points (every metric: a calculator solves its whole summary)."""
        fixed = self.fixed if self.summary is None else self.summary
        return fixed + (self.point if self.summary_point is None else self.summary_point) * n


#: Per command (``command``) and path (``command@path``), measured as the module docstring says.
COSTS: dict[str, Cost] = {
    "traction": Cost(
        2.64, summary=0.218, summary_point=0, batch=0.00578, sweep=0.414, first=36.4, memory=4297, batch_memory=1100
    ),
    # batch: the R13-H assessment (1601 braking rates a point) made an array sweep's point 2.55x
    # as costly at the default 20 pressures (in-process, 500 and 4000 points, 12:00 UTC 2026-12-24:
    # 0.0361 -> 0.0919 ms a point), so 0.00129 -> 0.00328 per point and row
    # fixed and summary: + the R13-H assessment of one point, 0.22 ms measured on the loaded
    # machine (x 0.6 to this table's)
    # fixed, point: 2.59 -> 3.3, 0.0143 -> 0.0040 ms (measured 3.70 and 5.18 ms at 20 and 399
    # pressures on an idle machine: the column-wise CSV writer made each row cheaper)
    "brake-efficiency": Cost(
        3.3,
        0.0040,
        summary=0.306,
        summary_point=0.00246,
        batch=0.00328,
        sweep=0.682,
        first=32.8,
        memory=1028,
        batch_memory=186,
    ),
    "understeer": Cost(
        2.7,
        0.0125,
        summary=0.348,
        summary_point=0.00246,
        batch=0.0401,
        sweep=0.857,
        first=49.1,
        memory=2681,
        batch_memory=735,
    ),
    "handling-diagram": Cost(
        60.3,
        0.0232,
        summary=49.1,
        summary_point=0.00412,
        sweep=57,
        first=31.9,
        memory=1309,
    ),
    "handling-diagram@drive": Cost(
        74.7,
        summary=59.9,
        summary_point=0.0071,
        sweep=65.6,
        first=59.3,
        memory=1309,
    ),
    "handling-diagram@tir": Cost(
        122,
        0.0952,
        summary=84.5,
        summary_point=0.0091,
        sweep=126,
        first=102,
        memory=1309,
    ),
    "combined-braking-envelope": Cost(
        50.7,
        0.979,
        # the summary re-measured after spin-to-plough became a root (calibrate.py --only
        # combined-braking-envelope --runs 3, load average 6-13: 458 + 0.822/point before)
        summary=266,
        summary_point=0,
        sweep=159,
        beyond=0.596,
        first=100,
        memory=1051,
    ),
    "combined-braking-envelope@tir": Cost(
        54,
        0.81,
        summary=1.37e03,
        summary_point=7.04,
        sweep=94.8,
        beyond=0.551,
        first=68,
        memory=1051,
    ),
    "yaw-moment-diagram": Cost(23.5, 0.0475, first=40.0, memory=300),
    # measured in a fresh clone (probe-scaled): 164 and 463 ms at 2 and 11 speeds of the F1 car
    # (was 564 + 2.31 per point, measured on the loaded machine)
    "gg-diagram": Cost(100.0, 2.1, first=40.0, memory=300),
    "lap": Cost(1500.0, first=40.0, memory=300),
    "transient": Cost(4.74, 0.027, summary=2.17, summary_point=0.005, sweep=2.61, first=36.5, memory=2384),
    "tire": Cost(4.12, 0.00783, summary=1.4, summary_point=0.0019, sweep=3.6, first=41.6, memory=822),
    "tire@tir": Cost(17.6, 0.0195, summary=13.4, summary_point=0.0117, sweep=18.3, first=37, memory=822),
    # vdyn tire --points: per line of the points file, read, evaluated and written (measured by
    # hand on 10^5 and 3·10^5 combined-slip points, MF 6.1 0.0025 and MF 6.2 0.0035 ms a line)
    "tire@points": Cost(40.0, 0.003),
    # and with --precision full (each number its repr: MF 6.1 0.0098, MF 6.2 0.0137 ms a line)
    "tire@points-full": Cost(40.0, 0.012),
    # fixed, point 3.68 -> 6.0 ms, 0.0255 -> 0.0155 ms: measured 6.6 and 18.6 ms at 21 and 801
    # speeds in a fresh clone (probe-scaled)
    "acceleration": Cost(6.0, 0.0155, summary=0.946, summary_point=0.0152, sweep=2.14, first=41.8, memory=1317),
    "road-load": Cost(
        3.02,
        0.0177,
        summary=0.393,
        summary_point=0.00276,
        batch=0.00139,
        sweep=0.924,
        first=58.1,
        memory=1566,
        batch_memory=190,
    ),
    "road-load@integrated": Cost(
        4.0,
        0.0065,
        summary=0.396,
        summary_point=0.00361,
        batch=0.00137,
        sweep=0.949,
        first=54.1,
        memory=1566,
        batch_memory=188,
    ),
    "stopping": Cost(
        3.16,
        0.0178,
        summary=0.396,
        summary_point=0.00434,
        batch=0.00259,
        sweep=0.84,
        first=18.7,
        memory=1685,
        batch_memory=394,
    ),
    "stopping@integrated": Cost(
        3.03,
        0.138,
        summary=0.353,
        summary_point=0.121,
        batch=0.00661,
        sweep=1.93,
        first=44.9,
        memory=1685,
        batch_memory=394,
    ),
    "ride": Cost(
        2.38, summary=0.536, summary_point=0, batch=0.00991, sweep=0.863, first=45.7, memory=12130, batch_memory=1578
    ),
    "anti-squat": Cost(
        2.45, summary=0.351, summary_point=0, batch=0.0122, sweep=0.662, first=9.46, memory=11691, batch_memory=2049
    ),
    "steering-torque": Cost(
        2.11,
        0.0109,
        summary=0.108,
        summary_point=0.00208,
        batch=0.000198,
        sweep=0.616,
        first=40.5,
        memory=1080,
        batch_memory=133,
    ),
    "rollover": Cost(
        2.35,
        0.008,
        summary=0.212,
        summary_point=0.00178,
        batch=0.000634,
        sweep=0.59,
        first=39.6,
        memory=839,
        batch_memory=130,
    ),
    # measured in-process (tests/test_work.py's cpu(), the least of six warm runs) on a loaded machine
    # where transient took 10.97 ms fixed + 0.017 ms a speed against its entry's 4.74: scaled by
    # that 0.43 (articulation 5.92 + 0.0061 ms a speed, yaw-control 11.59 + 0.0163); the summary
    # path and the first run as transient's share of them
    "articulation": Cost(2.55, 0.0026, summary=1.17, summary_point=0.0005, sweep=1.4, first=36.5, memory=1500),
    "yaw-control": Cost(4.99, 0.0070, summary=2.28, summary_point=0.0013, sweep=2.75, first=36.5, memory=2384),
}
#: ms: the process itself (interpreter, vdyn's command line, the spec read), once per command
START = 260.0
#: ms per point of a point-by-point sweep validated point by point (a key that is not a plain
#: quantity), over one built from the validated corners
VALIDATED = 0.0
#: ms to read and validate one spec (``check``, ``snapshot``)
SPEC = 0.298
#: ms of starting the worker processes of ``--jobs`` (the fork server, its imports, the first
#: imports of each worker): parallel only where it pays (:mod:`vdyn.executor`)
WORKER_START = 303.0
#: tire-fit: ms of its first fit in a process (the least squares' imports: scipy.optimize)
FIT_FIRST = 275.0
#: tire-fit: ms per CSV line read; bytes per line read
FIT_READ, FIT_READ_MEMORY = 0.00153, 298.0
#: tire-fit: one evaluation of the formula (ms) = FIT_EVAL[0] + FIT_EVAL[1]·points + FIT_EVAL[2]·p,
#: p the parameters (4 + loads); an iteration of the least squares evaluates it p + 1 times
#: (the Jacobian by finite differences) and solves with the points × p Jacobian, FIT_SOLVE
#: ms per points·p²
FIT_EVAL = (0.0139, 1.67e-05, 0.00013)
FIT_SOLVE = 1.03e-06
#: tire-fit: iterations per start of a fit that converges (measured on the reference fits);
#: a fit of points the formula cannot follow takes up to the least squares' own limit, and
#: each start is cut to what the ceiling leaves (:func:`fit_evaluations`)
FIT_ITERATIONS = 26.1
#: tire-fit: bytes = points · (FIT_MEMORY[0] + FIT_MEMORY[1]·p)
FIT_MEMORY = (229.0, 79.1)

#: the range option whose points count, and its default number of points (None: no range)
RANGES: dict[str, tuple[str, int] | None] = {
    "traction": None,
    "brake-efficiency": ("pressures", 20),
    "understeer": ("speeds", 21),
    "handling-diagram": ("levels", 50),  # default: 0.02 g steps to the limit (about 1 g)
    "combined-braking-envelope": ("decels", 51),
    "transient": ("speeds", 20),
    "tire": ("slip_angles", 31),
    "acceleration": ("speeds", 45),  # default: to the redline speed in 5 km/h steps
    "road-load": ("speeds", 21),
    "stopping": ("speeds", 10),
    "ride": None,
    "anti-squat": None,
    "steering-torque": ("steer", 19),
    "rollover": ("speeds", 21),
    "yaw-moment-diagram": ("betas", 21),  # times the steers (21 by default): :func:`points`
    "lap": None,  # the track's length is not known before its file is read
    "gg-diagram": ("speeds", 5),  # times the angles (13 by default, and 0, 90, 180 deg): :func:`points`
    "articulation": ("speeds", 11),
    "yaw-control": ("speeds", 10),
}


def points(command: str, kwargs: Mapping[str, Any]) -> int:
    """The points (rows) one run of ``command`` with these options computes."""
    if command == "tire" and kwargs.get("points") is not None:  # the lines of the points file
        return points_file_lines(kwargs["points"])
    if command == "tire":  # per load: the slip-angle and slip-ratio sweeps, or their product
        loads = len(kwargs.get("loads") or ()) or 3
        angles, ratios = (len(kwargs.get(k) or ()) or d for k, d in (("slip_angles", 31), ("slip_ratios", 31)))
        per_load = angles * ratios if kwargs.get("table") == "combined" else angles + ratios
        return loads * per_load * (2 if kwargs.get("compare") else 1)
    if command == "yaw-moment-diagram":  # every body slip with every steer
        return (len(kwargs.get("betas") or ()) or 21) * (len(kwargs.get("steers") or ()) or 21)
    if command == "gg-diagram":  # every speed on every ray
        return (len(kwargs.get("speeds") or ()) or 5) * (len(kwargs.get("angles") or ()) or 13)
    spec = RANGES.get(command)
    if spec is None:
        return 0
    keyword, default = spec
    value = kwargs.get(keyword)
    return default if value is None else len(value)


def points_file_lines(path: str) -> int:
    """The lines of a ``tire --points`` file, counted before it is read (0 for standard input,
    read by the run, and for a file that cannot be read: the run says why)."""
    if path == "-":
        return 0
    lines = 0
    try:
        with open(path, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 22), b""):
                lines += block.count(b"\n")
    except (OSError, ValueError):
        return 0
    return lines


@dataclass(frozen=True)
class Facts:
    """What of a vehicle changes a calculator's path: a ``.tir`` tyre on an axle, a driven
    axle, a speed-dependent rolling resistance (stops integrated numerically), the road's
    friction (envelope decelerations beyond it have no state to solve), and the costly
    calculators it has the data for (``snapshot``; None: all)."""

    tir: bool = False
    driven: bool = False
    integrated: bool = False
    runs: frozenset[str] | None = None
    mu: float | None = None  # road.mu

    @staticmethod
    def of_spec(loaded: Any) -> Facts:
        """The facts of a validated spec (:class:`vdyn.spec.loader.LoadedSpec`)."""
        return Facts.of_values(loaded.value)

    @staticmethod
    def of_data(data: Mapping[str, Any]) -> Facts:
        """The facts of a spec's data not validated yet (a sweep validated point by point)."""

        def value(dotted: str) -> Any:
            node: Any = data
            for part in dotted.split("."):
                node = node.get(part) if isinstance(node, dict) else None
            return node

        return Facts.of_values(value)

    @staticmethod
    def of_values(value: Callable[[str], Any]) -> Facts:
        """The facts of a spec from its value at each dotted key (None where it has none)."""
        return Facts(
            tir=any(value(k) is not None for k in ("tires.tir", "tires.front.tir", "tires.rear.tir")),
            driven=value("driveline.driven") is not None,
            integrated=any(
                value(f"aero.rolling_resistance_{k}_coefficient") not in (None, 0, 0.0) for k in SPEED_TERMS
            ),
            mu=_number(value("road.mu")),
        )


#: the rolling-resistance terms that make f_r depend on speed (``aero.rolling_resistance_*_coefficient``)
SPEED_TERMS = ("linear", "speed")


#: the calculators whose cost :func:`facts_of` checks the data for (the rest cost milliseconds)
COSTLY = ("combined-braking-envelope", "handling-diagram")


def facts_of(vehicle: Any, costly: bool = False) -> Facts:
    """The :class:`Facts` of a :class:`vdyn.vehicle.Vehicle` (``costly``: also which of
    :data:`COSTLY` it has the data for, from each calculator's ``NEEDS`` table)."""
    tir = any(vehicle.axle(a).tire.tir is not None for a in ("front", "rear"))
    integrated = any(
        getattr(vehicle.road_load, f"rolling_resistance_{k}_coefficient") not in (None, 0, 0.0) for k in SPEED_TERMS
    )
    runs = None
    if costly:
        from vdyn.calculators import envelope, handling
        from vdyn.calculators.needs import missing

        can = {
            "combined-braking-envelope": not missing(vehicle, envelope.NEEDS)
            and getattr(vehicle.brakes.proportioning, "kind", None) == "fixed",
            "handling-diagram": not missing(vehicle, handling.NEEDS),
        }
        runs = frozenset(c for c, ok in can.items() if ok)
    return Facts(
        tir=tir, driven=vehicle.driveline.driven is not None, integrated=integrated, runs=runs, mu=vehicle.road_mu
    )


def cost_of(command: str, kwargs: Mapping[str, Any], facts: Facts) -> Cost:
    """The table entry of the path ``command`` takes on this vehicle with these options."""
    if command == "tire" and kwargs.get("points") is not None:
        return COSTS["tire@points-full" if kwargs.get("precision") == "full" else "tire@points"]
    if facts.tir and f"{command}@tir" in COSTS:
        return COSTS[f"{command}@tir"]
    if command == "handling-diagram" and facts.driven and kwargs.get("drive", True):
        return COSTS["handling-diagram@drive"]
    if f"{command}@integrated" in COSTS and (facts.integrated or kwargs.get("wind") not in (None, 0, 0.0)):
        return COSTS[f"{command}@integrated"]
    return COSTS[command]


def _number(value: Any) -> float | None:
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None


def beyond_friction(command: str, kwargs: Mapping[str, Any], facts: Facts) -> int:
    """The points of a run past the road's friction (``--mu``, else ``road.mu``): envelope
    decelerations above it, where no cornering state exists to solve."""
    if command != "combined-braking-envelope":
        return 0
    mu = kwargs.get("mu") if kwargs.get("mu") is not None else facts.mu
    if mu is None:
        return 0
    from vdyn import G0

    decels = kwargs.get("decels")
    values = [0.01 * i * G0 for i in range(51)] if decels is None else decels
    return sum(d > mu * G0 for d in values)


def first_runs(commands: Iterable[str]) -> float:
    """ms: the first run of each command in the process."""
    return sum(COSTS[c].first for c in set(commands))


@dataclass
class Estimate:
    """A run's estimated CPU time (ms) and the most memory it holds at once (bytes)."""

    ms: float = 0.0
    memory: float = 0.0

    def __add__(self, other: Estimate) -> Estimate:
        return Estimate(self.ms + other.ms, max(self.memory, other.memory))


def one_off(command: str, kwargs: Mapping[str, Any], facts: Facts) -> Estimate:
    """One run on one vehicle."""
    cost = cost_of(command, kwargs, facts)
    return Estimate(cost.run(points(command, kwargs), beyond_friction(command, kwargs, facts)))


def per_point_sweep(command: str, kwargs: Mapping[str, Any], facts: Facts, n: int, validated: bool) -> Estimate:
    """A sweep of ``n`` points run point by point (``validated``: each point validated)."""
    cost = cost_of(command, kwargs, facts)
    rows = points(command, kwargs)
    default = cost.run(points(command, {}), beyond_friction(command, {}, facts))
    each = max(cost.sweep + cost.run(rows, beyond_friction(command, kwargs, facts)) - default, 0.1 * cost.sweep)
    return Estimate(n * (each + VALIDATED * validated), n * max(rows, 1) * cost.memory)


def array_sweep(command: str, kwargs: Mapping[str, Any], facts: Facts, n: int) -> Estimate:
    """A sweep of ``n`` points evaluated as arrays by the calculator's batch form."""
    cost = cost_of(command, kwargs, facts)
    assert cost.batch is not None
    rows = max(points(command, kwargs), 1)
    return Estimate(cost.fixed + cost.batch * n * rows, cost.batch_memory * n * rows)


def summary_runs(runs: Iterable[tuple[str, Mapping[str, Any]]], facts: Facts) -> Estimate:
    """The summaries alone of these (command, options) runs on one vehicle (``check``,
    ``snapshot``)."""
    return Estimate(SPEC + sum(cost_of(c, k, facts).summary_run(points(c, k)) for c, k in runs))


def snapshot_runs(commands: Iterable[str], facts: Facts, defaults: Callable[[str], Mapping[str, Any]]) -> Estimate:
    """``snapshot``'s runs on one vehicle: each calculator at its defaults, the costly ones
    only where the vehicle has their data (``defaults``: a command's default options)."""
    runs = [c for c in commands if c not in COSTLY or facts.runs is None or c in facts.runs]
    return summary_runs([(c, defaults(c)) for c in runs], facts)


def fit_read(lines: int) -> Estimate:
    """tire-fit reading a CSV of ``lines`` lines."""
    return Estimate(FIT_READ * lines, FIT_READ_MEMORY * lines)


def fit_iteration(points: int, loads: int) -> float:
    """ms of one iteration of tire-fit's least squares."""
    p = 4 + loads
    return (p + 1) * (FIT_EVAL[0] + FIT_EVAL[1] * points + FIT_EVAL[2] * p) + FIT_SOLVE * points * p * p


def fit(points: int, loads: int) -> Estimate:
    """tire-fit's least squares over ``points`` points at ``loads`` distinct loads (a fit
    that converges: :data:`FIT_ITERATIONS` per start)."""
    from vdyn.physics.tires.fit import STARTS

    ms = len(STARTS) * FIT_ITERATIONS * fit_iteration(points, loads)
    return Estimate(ms, points * (FIT_MEMORY[0] + FIT_MEMORY[1] * (4 + loads)))


def fit_evaluations(points: int, loads: int, budget_ms: float) -> int:
    """The evaluations each start of the fit may take within ``budget_ms`` (at least the
    :data:`FIT_ITERATIONS` of a converging fit, at most the least squares' own limit)."""
    from vdyn.physics.tires.fit import MAX_EVALUATIONS, STARTS

    fits = budget_ms / (len(STARTS) * fit_iteration(points, loads))
    return int(min(MAX_EVALUATIONS, max(FIT_ITERATIONS, fits)))


# ---- the ceiling ----------------------------------------------------------------------------


def parse_max_seconds(text: str | None) -> float:
    """``--max-seconds S`` (default :data:`MAX_SECONDS`)."""
    if text is None:
        return MAX_SECONDS
    try:
        seconds = float(text)
    except ValueError:
        raise OptionError("max-seconds", f"not a number (given {given(text)}, expected seconds, e.g. 120)") from None
    if not (math.isfinite(seconds) and 0 < seconds <= LARGEST_MAX_SECONDS):
        raise OptionError(
            "max-seconds",
            f"out of range (given {given(text)}, expected seconds > 0 and at most {LARGEST_MAX_SECONDS:g})",
        )
    return seconds


def shown_seconds(ms: float) -> str:
    """An estimate for people: ``0.9 s``, ``48 s``."""
    s = ms / 1000
    return f"{s:.0f} s" if s >= 9.95 else f"{s:.2g} s"


def _suggested(ms: float) -> str:
    """A --max-seconds value that allows an estimate, rounded up."""
    s = ms / 1000 * 1.25
    step = 10.0 ** (math.floor(math.log10(s)) - 1)  # two significant digits
    return f"{round(math.ceil(s / step) * step, 10):g}"


def excess(estimate: Estimate, max_seconds: float, what: str, fewer: str) -> str | None:
    """Why the estimate is over the ceiling, or None: its time with the ``--max-seconds``
    that would allow it, or its memory. ``what`` names the run, ``fewer`` says how to make
    it smaller."""
    if estimate.ms > max_seconds * 1000:
        return (
            f"too much work: {what} is about {shown_seconds(estimate.ms)} (expected at most {max_seconds:g} s, "
            f"the --max-seconds ceiling: {fewer}, or --max-seconds {_suggested(estimate.ms)} to allow it)"
        )
    if estimate.memory > MAX_MEMORY:
        return (
            f"too much memory: {what} needs about {estimate.memory / 2**20:.0f} MB at once (expected at most "
            f"{MAX_MEMORY / 2**20:.0f} MB: {fewer})"
        )
    return None


def refuse(estimate: Estimate, max_seconds: float, option: str, what: str, fewer: str) -> None:
    """Raise (exit 2, before any work) where the estimate is over the ceiling (:func:`excess`),
    naming ``option``."""
    message = excess(estimate, max_seconds, what, fewer)
    if message is not None:
        raise OptionError(option, message)


#: tire-fit of a whole .tir tyre (:mod:`vdyn.calculators.tir_fit`): ms = TIR_FIT[0] +
#: TIR_FIT[1]·points for a fit that converges (its 17 least-squares fits, measured on the
#: round trip of docs/calculators/tire-fit.md on an idle machine: 250 ms in process with one
#: BLAS thread, about 0.8 s of CPU with the default pool); bytes per point held (the Jacobians)
TIR_FIT = (100.0, 0.2)
TIR_FIT_MEMORY = 2000.0
#: the iterations of the longest least-squares fit of a whole-tyre fit that converges
#: (measured on the same round trip); each fit's limit is this times the ceiling's share
TIR_FIT_ITERATIONS = 20


def tir_fit_cost(points: int) -> Estimate:
    """tire-fit of a whole ``.tir`` tyre to ``points`` measured points (a fit that converges)."""
    return Estimate(TIR_FIT[0] + TIR_FIT[1] * points, TIR_FIT_MEMORY * points)


def tir_fit_evaluations(points: int, budget_ms: float) -> int:
    """The evaluations (iterations) each least-squares fit of a whole-tyre fit may take
    within ``budget_ms``: :data:`TIR_FIT_ITERATIONS` times the budget over the cost of a
    converging fit, at least :data:`TIR_FIT_ITERATIONS`, at most the fit's own limit."""
    from vdyn.physics.tires.mf_fit import MAX_EVALUATIONS

    share = budget_ms / tir_fit_cost(points).ms
    return int(min(MAX_EVALUATIONS, max(TIR_FIT_ITERATIONS, TIR_FIT_ITERATIONS * share)))
