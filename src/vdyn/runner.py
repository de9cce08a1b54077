"""Runs a calculator: option values parsed once (from CLI text or TOML values), the checks
that depend on the spec, then the calculator's ``run``. The CLI, ``check``, ``snapshot``,
sweeps and the Python API all come through here."""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace
from typing import Any

from vdyn.calculators import CALCULATORS
from vdyn.errors import InputError, OptionError, Problem, given
from vdyn.options import parse_quantity, parse_range
from vdyn.progress import phases_shown
from vdyn.result import WANT_ALL

#: what a table or JSON run reads (no figure)
TABLE_AND_SUMMARY = frozenset({"rows", "summary"})


def _text(value: Any) -> str:
    if isinstance(value, list):
        return ",".join(_text(v) for v in value)
    return str(value)


def parse_options(command: str, raw: dict[str, Any], units: str = "si") -> dict[str, Any]:
    """Option values (CLI text, or TOML values from a check's ``options``) -> keyword arguments.

    Every option of the calculator gets its keyword: the value given, else its parsed
    default (with ``units`` "us" its US default where it has one: speed grids in mph), else
    ``None``. Unknown options raise :class:`OptionError`.
    """
    spec = CALCULATORS[command].options
    out: dict[str, Any] = {}
    unknown = [name for name in raw if name not in spec]
    if unknown:
        raise OptionError(
            f"options.{unknown[0]}", f"{command} has no option {unknown[0]!r} (expected one of {', '.join(spec)})"
        )
    for name, option in spec.items():
        value = raw.get(name)
        if value is None:
            value = option.default_us if units == "us" and option.default_us else option.default
        if value is None:
            out[option.keyword or name] = None
            continue
        flag = name
        if isinstance(value, bool) != (option.kind == "flag"):
            expected = "true or false" if option.kind == "flag" else f"a {option.kind}"
            raise OptionError(flag, f"not {expected} (given {given(value)})")
        if option.kind == "number":
            parsed: Any = _number(flag, option, value)
        elif option.kind == "quantity":
            parsed = parse_quantity(_text(value), option.dimension, flag, option.bounds)
        elif option.kind == "range":
            parsed = parse_range(_text(value), option.dimension, flag, option.bounds, option.max_points)
        elif option.kind == "flag":
            parsed = value
        elif option.kind == "text":
            parsed = str(value)
        else:
            if str(value) not in option.choices:
                raise OptionError(flag, f"not one of {', '.join(option.choices)} (given {given(value)})")
            parsed = str(value)
        out[option.keyword or name] = parsed
    return out


def _number(flag: str, option, value: Any) -> float:
    """The value of a number option, checked against its bounds."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise OptionError(flag, f"not a number (given {given(value)}, expected e.g. 0.8)") from None
    if not math.isfinite(x):
        raise OptionError(flag, f"not a finite number (given {given(value)}, expected e.g. 0.8)")
    return option.bounds.check(x, "dimensionless", flag, str(value)) if option.bounds else x


def precheck(command: str, vehicle, kwargs: dict[str, Any]) -> None:
    """Spec-dependent option limits and present-but-unusable spec values, before any work."""
    from vdyn.calculators.multi_axle import command_problem

    form = command_problem(command, vehicle)  # [[axles]] / [[units]]: only the commands that read them
    if form is not None:
        raise InputError(vehicle.source, [form])
    problems = []
    radius = kwargs.get("radius")
    wheelbase = vehicle.wheelbase
    if radius is not None and wheelbase is not None:
        import numpy as np

        # a sweep's wheelbase, or the API's radius, is an array (points, 1): the first point too long is named
        lengths, radii = np.broadcast_arrays(np.asarray(wheelbase, dtype=float), np.asarray(radius, dtype=float))
        short = np.ravel(lengths >= radii)
        if short.any():
            i = int(np.argmax(short))
            where = f" at point {i}" if short.size > 1 else ""
            problems.append(
                Problem(
                    "--radius",
                    f"smaller than the wheelbase (given {float(radii.ravel()[i]):g} m{where}, expected more than "
                    f"geometry.wheelbase = {float(lengths.ravel()[i]):g} m: no car follows a tighter path)",
                )
            )
    if command == "combined-braking-envelope":
        prop = vehicle.brakes.proportioning
        if prop is not None and prop.kind == "valve":
            problems.append(
                Problem(
                    "brakes.proportioning",
                    'a valve has no single front share (given kind = "valve", '
                    'expected { kind = "fixed", front_share = ... } for combined-braking-envelope)',
                )
            )
    if problems:
        raise InputError(vehicle.source, problems)


def _explain(exc: InputError) -> InputError:
    """Missing-key messages that say only "(expected a value)" get the key's kind and example."""
    from vdyn.quantities import expected_text
    from vdyn.spec.reference import dimension_of

    changed = False
    problems = []
    for p in exc.problems:
        if p.message.endswith("(expected a value)"):
            dim = dimension_of(p.key)
            if dim is not None:
                extra = ', or mass.yaw_radius_of_gyration = "1.25 m"' if p.key == "mass.yaw_inertia" else ""
                p = Problem(
                    p.key, p.message.removesuffix("(expected a value)") + f"(expected {expected_text(dim)}{extra})"
                )
                changed = True
        problems.append(p)
    return InputError(exc.source, problems) if changed else exc


def vehicle_of(spec_or_vehicle):
    """The :class:`vdyn.vehicle.Vehicle` of a loaded spec (built here), or the vehicle itself."""
    from vdyn.vehicle import Vehicle

    return spec_or_vehicle if isinstance(spec_or_vehicle, Vehicle) else Vehicle.from_spec(spec_or_vehicle)


def compute(command: str, vehicle, kwargs: dict[str, Any], *, want: Iterable[str] = TABLE_AND_SUMMARY):
    """Run one calculator on one vehicle (or loaded spec): spec-dependent checks first, clear
    messages after. ``want``: what the caller reads, of "rows", "summary" and "figure"
    (:data:`vdyn.result.WANT_ALL`; by default what a run without ``--plot`` prints); a slow
    calculator solves only that, the others solve everything (it costs them little)."""
    vehicle = vehicle_of(vehicle)
    precheck(command, vehicle, kwargs)
    calculator = CALCULATORS[command]
    if calculator.slow:
        kwargs = {**kwargs, "want": frozenset(want)}
    try:
        result = calculator.run(vehicle, **kwargs)
    except InputError as exc:
        raise _explain(exc) from None
    result.figure = calculator.figure
    return result


def calculate(command: str, vehicle, **kwargs: Any):
    """Run one calculator with SI keyword values on a vehicle (or loaded spec); the options not
    given take their registry defaults (for library use and tests; the CLI and ``check`` go
    through :func:`compute`)."""
    full = parse_options(command, {})
    full.update(kwargs)
    return compute(command, vehicle, full)


def _api_value(name: str, option, value: Any) -> Any:
    """A public function's value of option ``name`` (SI numbers, arrays of them for ranges)
    as the calculator's keyword value; text is read as the command line reads it."""
    if isinstance(value, str) or value is None or option.kind in ("flag", "choice", "text", "number"):
        return value
    if isinstance(value, bool):
        raise OptionError(name, f"not a {option.dimension} (given {given(value)})")
    if option.kind == "quantity":
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise OptionError(name, f"not a number (given {given(value)}, expected an SI {option.dimension})") from None
        if not math.isfinite(x):
            raise OptionError(name, f"not a finite number (given {given(value)})")
        return option.bounds.check(x, option.dimension, name, repr(x)) if option.bounds else x
    import numpy as np

    try:
        values = np.atleast_1d(np.asarray(value, dtype=float)).ravel().tolist()
    except (TypeError, ValueError):
        raise OptionError(name, f"not numbers (given {given(value)}, expected SI {option.dimension} values)") from None
    if len(values) > option.max_points:
        raise OptionError(name, f"too many points ({len(values)}, expected at most {option.max_points})")
    for x in values:
        if not math.isfinite(x):
            raise OptionError(name, f"not a finite number (given {given(value)})")
        if option.bounds:
            option.bounds.check(x, option.dimension, name, repr(x))
    return values


def run_calculator(command: str, car: Any, values: dict[str, Any], want: Iterable[str] = WANT_ALL):
    """The public function of calculator ``command`` (:mod:`vdyn.api`): ``car`` a
    :class:`~vdyn.vehicle.Vehicle` or the path of a spec; ``values`` its keyword values by
    Python name (``wind_angle``), each an SI number (or array, for a range), a string with a
    unit as on the command line, or None for the declared default; ``want``: what a slow
    calculator solves (:func:`compute`), by default everything, the figure's data included."""
    import os

    import numpy as np

    from vdyn import points
    from vdyn.vehicle import Vehicle

    decl = CALCULATORS[command]
    raw: dict[str, Any] = {}
    parsed: dict[str, Any] = {}
    for name, option in decl.options.items():
        given_value = values[name.replace("-", "_")]
        if option.kind in points.POINT_KINDS and points.is_points(given_value):  # one value per point
            parsed[option.keyword or name] = points.option_points(
                name, given_value, functools.partial(_api_scalar, name, option)
            )
            continue
        value = _api_value(name, option, given_value)
        if isinstance(value, str) or option.kind in ("flag", "choice", "text", "number") or value is None:
            raw[name] = value
        else:
            parsed[option.keyword or name] = value
    kwargs = {**parse_options(command, raw), **parsed}
    vehicle = Vehicle.from_toml(car) if isinstance(car, str | os.PathLike) else car
    sizes = {k: v.shape[0] for k, v in parsed.items() if isinstance(v, np.ndarray) and v.ndim == 2}
    if vehicle.points is None and not sizes:
        return compute(command, vehicle, kwargs, want=want)
    if decl.batch is None:
        raise OptionError(
            "",
            f"{command} has no array form (given values at several points; expected one value per option and "
            "spec key: run each point, vehicle.at(i))",
        )
    n = points.broadcast_points(vehicle.source, {"the vehicle": vehicle.points or 1, **sizes})
    one_by_one = [name for name, o in decl.options.items() if (o.keyword or name) in sizes and not o.broadcast]
    batch = None
    if not one_by_one:
        precheck(command, vehicle, kwargs)
        batch = decl.batch(vehicle, n, **kwargs)
    if batch is None:  # an option the array form takes one value of, or points it declines: each on its own
        return points.from_results([_at_point(command, vehicle, kwargs, i, want) for i in range(n)])
    return points.from_batch(batch)


def _at_point(command: str, vehicle, kwargs: dict[str, Any], i: int, want: Iterable[str]):
    """Point ``i`` of a run at several points, on its own; a refusal names the point."""
    from vdyn import points

    try:
        return compute(command, vehicle.at(i), points.at_point(kwargs, i), want=want)
    except InputError as exc:
        raise points.at_point_error(exc, i) from None


def _api_scalar(name: str, option, value: Any) -> float:
    """One point's value of a quantity or number option (an SI number, or a string as the
    command line reads it), checked as one call's would be."""
    if option.kind == "number" or isinstance(value, bool):
        return _number(name, option, value)
    if isinstance(value, str):
        return parse_quantity(value, option.dimension, name, option.bounds)
    return _api_value(name, option, value)


# ---- a command line's run: specs x sweep points x calculator -> results ----------------------


def run(
    command: str,
    sources: list[str],
    *,
    kwargs: dict[str, Any],
    overrides: list[str],
    axes: list[tuple[str, list[object]]],
    want: frozenset[str],
    arrays: tuple[str, str] | None,
    ceiling: float,
    jobs: int,
    scheduler: str | None = None,
) -> Iterator[Any]:
    """Every result of ``command`` on the specs ``sources`` (each with ``overrides`` and the
    sweep ``axes``), in spec order; a spec that cannot run gives its InputError in its place
    (its points before a bad one first). Each spec is loaded, and the whole run priced by the
    path each spec takes (:mod:`vdyn.work`: refused before any calculator runs); a sweep runs
    as arrays where the calculator has a batch form and ``arrays`` (the output's format and
    units: CSV or JSON, written from the arrays by :mod:`vdyn.render`) is given, else point by
    point (in worker processes with ``jobs``, or on the Dask cluster at ``scheduler``:
    :mod:`vdyn.executor`). The CLI renders what this yields."""
    from vdyn.sweep import grid_size

    points = grid_size(axes)
    as_arrays = bool(axes) and CALCULATORS[command].batch is not None and arrays is not None
    plans = [_plan(command, source, overrides, axes) for source in sources]
    _price(command, kwargs, plans, points, as_arrays, ceiling, bool(axes))
    for p in plans:  # the array forms first: one that declines runs point by point, priced again
        if as_arrays and p.prepared is not None:
            assert arrays is not None
            p.batch = _batch(command, p.prepared, kwargs, *arrays)
            if p.batch is None:
                p.declined = True
                _price(command, kwargs, plans, points, as_arrays, ceiling, True)
    with _sweep_points(command, kwargs, plans, axes, want, jobs, scheduler) as outcomes:
        for p in plans:
            try:
                if p.error is not None:
                    raise p.error
                if p.batch is not None:
                    yield p.batch
                elif not axes:  # one run: the vehicle validated before, or validated now
                    with phases_shown():  # (a long run's own bar: the envelope's phases)
                        one = compute(command, p.vehicle, kwargs, want=want)
                    yield one
                else:  # this spec's points, in order; those after a bad one are never read
                    for outcome in [next(outcomes) for _ in range(points)]:
                        yield outcome.result()
            except InputError as exc:
                yield exc


@dataclass
class _Plan:
    """One spec of a calculator run, loaded before any calculator runs: its vehicle (a
    one-off run), or its sweep (validated corners, or its data to validate point by point),
    or the error it gave."""

    source: str
    error: InputError | None = None
    vehicle: Any = None
    prepared: Any = None  # vdyn.spec.loader.SweepBase
    data: dict[str, Any] | None = None  # its data after --set, each point validated
    batch: Any = None  # the sweep evaluated as arrays (vdyn.result.SweepResult)
    declined: bool = False  # the array form declined the sweep: it runs point by point
    facts: Any = None  # what changes its cost (vdyn.work.Facts)


def _plan(command: str, source: str, overrides: list[str], axes: list) -> _Plan:
    from vdyn.work import Facts, facts_of

    plan = _Plan(source)
    try:
        if not axes:
            from vdyn.spec.loader import load_spec
            from vdyn.vehicle import Vehicle

            plan.vehicle = Vehicle.from_spec(load_spec(source, overrides))
            plan.facts = facts_of(plan.vehicle)
            return plan
        from vdyn.spec.loader import apply_overrides, parse_toml, prepare_sweep
        from vdyn.spec.source import read_source

        plan.prepared = prepare_sweep(source, overrides, axes)
        if plan.prepared is not None:
            plan.facts = Facts.of_spec(plan.prepared.corner())
        else:
            plan.data = apply_overrides(parse_toml(read_source(source), source), overrides, source)
            plan.facts = Facts.of_data(plan.data)
        mus = [v for key, values in axes if key == "road.mu" for v in values if isinstance(v, int | float)]
        if mus:  # priced at the largest swept friction (the most states to solve)
            plan.facts = replace(plan.facts, mu=float(max(mus)))
    except InputError as exc:
        plan.error = exc
    return plan


def _price(
    command: str, kwargs: dict[str, Any], plans: list[_Plan], points: int, as_arrays: bool, ceiling: float, swept: bool
) -> None:
    """Refuse, before the work, a run whose estimate (each spec priced by its path:
    :mod:`vdyn.work`) is over the ceiling; ``points``: the sweep's combinations."""
    from vdyn.work import RANGES, START, Estimate, array_sweep, first_runs, one_off, per_point_sweep, refuse
    from vdyn.work import points as range_points

    total = Estimate(START + first_runs([command]))
    for p in plans:
        if p.facts is None:  # a spec that did not load: reported when reached
            continue
        if not swept:
            total += one_off(command, kwargs, p.facts)
        elif as_arrays and p.prepared is not None and not p.declined:
            total += array_sweep(command, kwargs, p.facts, points)
        else:
            total += per_point_sweep(command, kwargs, p.facts, points, validated=p.data is not None)
    rows = range_points(command, kwargs)
    keyword = (RANGES.get(command) or ("", 0))[0]
    if command == "tire" and kwargs.get("points") is not None:  # priced by the lines of its file
        keyword = "points"
    flag = next((name for name, o in CALCULATORS[command].options.items() if (o.keyword or name) == keyword), None)
    runs = len(plans) * points
    detail = f"{runs} run{'s' if runs != 1 else ''}" + (f" × {rows} points" if keyword else "")
    option = "sweep" if swept else (flag or "max-seconds")
    refuse(total, ceiling, option, f"{command} {detail}", "fewer sweep steps, specs or points")


@contextlib.contextmanager
def _sweep_points(
    command: str,
    kwargs: dict[str, Any],
    plans: list[_Plan],
    axes: list,
    want: frozenset[str],
    jobs: int,
    scheduler: str | None = None,
):
    """The outcomes of every point of the specs swept point by point, in spec order
    (:func:`vdyn.executor.ordered_map`: in worker processes where it pays, ``--jobs``, or on
    the cluster at ``scheduler``, each task carrying the ``.tir`` files its specs name)."""
    from vdyn.executor import ordered_map
    from vdyn.sweep import PointSweeps, grid_size, sweep_point
    from vdyn.work import per_point_sweep

    swept = [p for p in plans if axes and p.error is None and p.batch is None]
    points = grid_size(axes) if axes else 1
    bases = [p.prepared if p.prepared is not None else (p.source, p.data) for p in swept]
    sweeps = PointSweeps(command, kwargs, want, axes, bases)
    items = [(s, k) for s in range(len(swept)) for k in range(points)]
    weights = [
        per_point_sweep(command, kwargs, p.facts, 1, validated=p.data is not None).ms
        for p in swept
        for _ in range(points)
    ]

    def files() -> dict[str, bytes]:
        from vdyn.spec.tir import files_of, files_of_data

        sent: dict[str, bytes] = {}
        for p in swept:
            sent.update(files_of(p.prepared) if p.prepared is not None else files_of_data(p.source, p.data, axes))
        return sent

    from vdyn.progress import Progress, counted

    local = "figure" in want  # (the figure's data stays in this process)
    with (
        Progress(len(items), "sweep") as progress,
        ordered_map(
            sweep_point,
            items,
            jobs=1 if local else jobs,
            weights=weights,
            shared=sweeps,
            preload=["vdyn.sweep"],
            scheduler=None if local else scheduler,
            files=files,
        ) as outcomes,
    ):
        yield counted(outcomes, progress)


def _batch(command: str, prepared, kwargs: dict[str, Any], fmt: str, units: str):
    """A whole sweep in one call of the calculator's batch form (a
    :class:`~vdyn.result.SweepResult`), or None where the per-point path must run instead: a
    point the calculator refuses (an InputError: the per-point path reports it where it comes,
    after the points before it, as a serial run does). Any other exception is a bug and
    propagates.
    """
    from vdyn.sweep import batch_context
    from vdyn.vehicle import Vehicle

    batch = CALCULATORS[command].batch
    assert batch is not None
    try:
        vehicle = Vehicle.from_spec(prepared.arrays())
        precheck(command, vehicle, kwargs)
        result = batch(vehicle, prepared.points, **kwargs)
    except InputError:
        return None
    if result is None:  # the batch form declines this sweep (it says why in its docstring)
        return None
    result.context = batch_context(prepared.keys, prepared.grid())
    return result
