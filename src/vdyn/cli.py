"""The ``vdyn`` command line. Each command wires spec -> calculator -> renderer in a few lines."""

from __future__ import annotations

import sys
from collections.abc import Callable
from enum import StrEnum
from typing import Annotated

import typer

from vdyn import __version__
from vdyn.errors import InputError

app = typer.Typer(
    name="vdyn",
    help="Road-vehicle dynamics calculators: exact textbook physics on TOML vehicle specs.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


class Format(StrEnum):
    table = "table"
    csv = "csv"
    json = "json"


class Units(StrEnum):
    si = "si"
    us = "us"


SpecsArg = Annotated[list[str], typer.Argument(help="Vehicle spec files (.toml), or - for stdin.", metavar="SPEC...")]
FormatOpt = Annotated[Format, typer.Option("--format", "-f", help="Output format.")]
UnitsOpt = Annotated[Units, typer.Option("--units", help="Display units.")]
SetOpt = Annotated[list[str] | None, typer.Option("--set", help="Override a spec value: KEY=VALUE (dotted key, TOML value). Repeatable.", metavar="KEY=VALUE")]
MuOpt = Annotated[float | None, typer.Option("--mu", help="Road peak friction; overrides road.mu.", min=1e-9, max=3.0)]
DebugOpt = Annotated[bool, typer.Option("--debug", help="Show Python tracebacks for errors.")]


def _fail(lines: list[str]) -> None:
    for line in lines:
        sys.stderr.write(line + "\n")


def run(specs: list[str], overrides: list[str] | None, fmt: Format, units: Units, debug: bool,
        compute: Callable, prepare: Callable[[], dict] | None = None, plot: str | None = None) -> None:
    """Load each spec, run ``compute(loaded, **options)``, render all results; exit 2 on bad input."""
    from vdyn.render import render
    from vdyn.spec.loader import load_spec

    try:
        options = prepare() if prepare else {}
    except InputError as exc:
        _fail(exc.lines)
        raise typer.Exit(2) from None
    results, bad = [], False
    for source in specs:
        try:
            results.append(compute(load_spec(source, overrides), **options))
        except InputError as exc:
            if debug:
                raise
            _fail(exc.lines)
            bad = True
    render(results, fmt.value, units.value)
    if plot and results:
        from vdyn.plots import write_plot

        try:
            write_plot(results, plot, units.value)
        except InputError as exc:
            _fail(exc.lines)
            raise typer.Exit(2) from None
    if bad:
        raise typer.Exit(2)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"vdyn {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")] = False,
) -> None:
    """Road-vehicle dynamics calculators. Run `vdyn COMMAND --help` for examples."""


@app.command()
def validate(specs: SpecsArg, overrides: SetOpt = None, debug: DebugOpt = False) -> None:
    """Validate specs: print OK or every problem, one line each.

    Example: vdyn validate vehicles/*.toml
    """
    from vdyn.spec.loader import load_spec

    bad = False
    for source in specs:
        try:
            loaded = load_spec(source, overrides)
            typer.echo(f"{source}: OK ({loaded.name})")
        except InputError as exc:
            if debug:
                raise
            _fail(exc.lines)
            bad = True
    if bad:
        raise typer.Exit(2)


@app.command()
def traction(specs: SpecsArg, fmt: FormatOpt = Format.table, units: UnitsOpt = Units.si,
             overrides: SetOpt = None, mu: MuOpt = None, debug: DebugOpt = False) -> None:
    """Traction-limited acceleration and gradeability per drive configuration (Gillespie 2-23…2-26).

    Example: vdyn traction vehicles/gillespie-rwd-sedan.toml --mu 0.8 --format csv
    """
    from vdyn.calculators.traction import traction as compute

    run(specs, overrides, fmt, units, debug, compute, lambda: {"mu": mu})


@app.command("brake-efficiency")
def brake_efficiency(
    specs: SpecsArg, fmt: FormatOpt = Format.table, units: UnitsOpt = Units.si, overrides: SetOpt = None,
    mu: MuOpt = None, debug: DebugOpt = False,
    pressures: Annotated[str | None, typer.Option("--pressures", help="Front application pressures: list or START:STOP:STEP, unit optional (default kPa; default range 500:10000:500 kPa).")] = None,
) -> None:
    """Proportioning, braking coefficients, efficiency and first lockup (Gillespie 3-21…3-33).

    Example: vdyn brake-efficiency vehicles/gillespie-brake-example.toml --pressures 100:700:100psi --mu 0.81
    """
    from vdyn.calculators.brake_efficiency import brake_efficiency as compute
    from vdyn.options import parse_range

    run(specs, overrides, fmt, units, debug, compute,
        lambda: {"mu": mu, "pressures": parse_range(pressures, "pressure", "--pressures") if pressures else None})


PlotOpt = Annotated[str | None, typer.Option("--plot", help="Write a figure (.png or .svg); needs the plot extra.", metavar="FILE")]
RadiusOpt = Annotated[str | None, typer.Option("--radius", help='Turn radius, unit optional (default m), e.g. "100 ft".')]


@app.command()
def understeer(
    specs: SpecsArg, fmt: FormatOpt = Format.table, units: UnitsOpt = Units.si, overrides: SetOpt = None,
    debug: DebugOpt = False, plot: PlotOpt = None,
    radius: RadiusOpt = None,
    speeds: Annotated[str | None, typer.Option("--speeds", help="Speeds: list or START:STOP:STEP, unit optional (default km/h; default 0:200:10).")] = None,
    ay: Annotated[str | None, typer.Option("--ay", help="Lateral acceleration for the load-transfer term (default 0.4 g).")] = None,
) -> None:
    """Linear steady-state cornering: understeer gradient and its budget, speeds, gains (Gillespie ch. 6).

    Example: vdyn understeer vehicles/bma4723-course-car.toml vehicles/saab-9-3.toml --radius 220 --speeds 0:150:10
    """
    from vdyn.calculators.understeer import understeer as compute
    from vdyn.options import parse_quantity, parse_range

    run(specs, overrides, fmt, units, debug, compute, lambda: {
        "radius": parse_quantity(radius, "length", "--radius") if radius else None,
        "speeds": parse_range(speeds, "speed", "--speeds") if speeds else None,
        "ay": parse_quantity(ay, "acceleration", "--ay") if ay else None,
    }, plot=plot)


class PsiTable(StrEnum):
    handling = "handling"
    psi = "psi"


@app.command("handling-diagram")
def handling_diagram(
    specs: SpecsArg, fmt: FormatOpt = Format.table, units: UnitsOpt = Units.si, overrides: SetOpt = None,
    mu: MuOpt = None, debug: DebugOpt = False, plot: PlotOpt = None, radius: RadiusOpt = None,
    speed: Annotated[str | None, typer.Option("--speed", help='Constant speed instead of a radius, unit optional (default km/h), e.g. 80mph.')] = None,
    ay: Annotated[str | None, typer.Option("--ay", help="Lateral-acceleration levels: list or START:STOP:STEP (default g; default 0.02 g steps to the limit).")] = None,
    table: Annotated[PsiTable, typer.Option("--table", help="Rows: the handling table, or the psi–alpha curves.")] = PsiTable.handling,
) -> None:
    """Non-linear steady-state handling: psi–alpha curves, limit, plough or spin (Harris & Riley LR 314 §3).

    Example: vdyn handling-diagram vehicles/saab-9-3.toml --radius 100 --plot psi.png
    """
    from vdyn.calculators.handling import handling_diagram as compute
    from vdyn.errors import OptionError
    from vdyn.options import parse_quantity, parse_range

    def options():
        if radius and speed:
            raise OptionError("--speed", "give --radius or --speed, not both")
        return {"mu": mu, "radius": parse_quantity(radius, "length", "--radius") if radius else None,
                "speed": parse_quantity(speed, "speed", "--speed") if speed else None,
                "levels": parse_range(ay, "acceleration", "--ay") if ay else None, "table": table.value}

    run(specs, overrides, fmt, units, debug, compute, options, plot=plot)


class EnvelopeTable(StrEnum):
    envelope = "envelope"
    steer = "steer"


@app.command("combined-braking-envelope")
def combined_braking_envelope(
    specs: SpecsArg, fmt: FormatOpt = Format.table, units: UnitsOpt = Units.si, overrides: SetOpt = None,
    mu: MuOpt = None, debug: DebugOpt = False, plot: PlotOpt = None,
    radius: Annotated[str | None, typer.Option("--radius", help='Path radius, unit optional (default m; default 45.8 m, the paper\'s 150 ft).')] = None,
    decels: Annotated[str | None, typer.Option("--decels", help="Decelerations: list or START:STOP:STEP (default g; default 0:0.5:0.01, stopping where control is impossible).")] = None,
    table: Annotated[EnvelopeTable, typer.Option("--table", help="Rows: the envelope, or steer and body slip vs cornering level (Fig. 14).")] = EnvelopeTable.envelope,
) -> None:
    """Maximum cornering while braking on a constant radius: four wheels, combined slip, spin or plough (LR 314 §4).

    Example: vdyn combined-braking-envelope vehicles/rrl-lr314-saloon.toml --plot envelope.png
    """
    from vdyn.calculators.envelope import combined_braking_envelope as compute
    from vdyn.options import parse_quantity, parse_range

    run(specs, overrides, fmt, units, debug, compute, lambda: {
        "mu": mu, "radius": parse_quantity(radius, "length", "--radius") if radius else None,
        "decels": parse_range(decels, "acceleration", "--decels") if decels else None, "table": table.value,
    }, plot=plot)


def main() -> None:
    """Console-script entry point: no tracebacks for bad input unless --debug."""
    debug = "--debug" in sys.argv
    try:
        app()
    except InputError as exc:
        if debug:
            raise
        _fail(exc.lines)
        sys.exit(2)
    except KeyboardInterrupt:
        sys.exit(130)
    except BrokenPipeError:
        sys.exit(0)
    except Exception as exc:  # a bug: say so in one line; --debug shows the traceback
        if debug:
            raise
        sys.stderr.write(f"vdyn: internal error: {type(exc).__name__}: {exc} (run with --debug for the traceback)\n")
        sys.exit(3)
