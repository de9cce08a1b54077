"""The ``vdyn`` command line. Each command wires spec -> calculator -> renderer in a few lines."""

import errno
import functools
import inspect
import sys
from typing import Annotated, Any

import typer
from typer.core import TyperCommand, TyperGroup

from vdyn.errors import InputError, OptionError, OutputError, Problem, given, one_line

#: The options every calculator shares: listed after a command's own in ``--help`` (in a section,
#: or on a terminal typer's rich panel, of their own)
SHARED_PANEL = "Shared options"
_SHARED = {"fmt", "units", "overrides", "sweeps", "debug", "wide", "no_color", "jobs", "max_seconds", "plot"}

#: ``--no-color`` on the command line being run (:func:`run_cli`): its help is plain text
_NO_COLOR_ARG = [False]


def _rich_help() -> bool:
    """Whether ``--help`` is typer's rich help: on a terminal only, never with ``NO_COLOR`` or
    ``--no-color`` (then, and on a pipe, click's plain text: no escape codes, and rich is not
    imported)."""
    import os

    try:
        tty = sys.stdout.isatty()
    except (AttributeError, ValueError, OSError):
        tty = False
    return tty and not os.environ.get("NO_COLOR") and not _NO_COLOR_ARG[0]


def _rich_format_help(command: Any, ctx: Any, formatter: Any, plain_format_help: Any) -> None:
    """Typer's rich help of ``command`` on a terminal (help texts escaped, so that a TOML name
    such as ``[[checks]]`` is shown, not read as a rich style), else click's plain help."""
    if not _rich_help():
        command.rich_markup_mode = None
        plain_format_help(ctx, formatter)
        return
    from rich.markup import escape

    texts = [command, *command.get_params(ctx)]
    saved = [(item, item.help) for item in texts]
    command.rich_markup_mode = "rich"
    try:
        for item, text in saved:
            if text:
                item.help = escape(_example_lines(text) if item is command else text)
        plain_format_help(ctx, formatter)
    finally:
        for item, text in saved:
            item.help = text
        command.rich_markup_mode = None


def _example_lines(text: str, width: int = 72) -> str:
    """A help text for rich, which reflows nothing but wraps at the terminal: click's ``\\b``
    markers dropped and an example command line longer than ``width`` continued on the next
    line with a shell ``\\`` (so that it still runs when pasted)."""
    lines: list[str] = []
    for line in text.replace("\n\b\n", "\n").split("\n"):
        indent = line[: len(line) - len(line.lstrip())]
        while len(line) > width and indent and line.lstrip().startswith("vdyn "):
            cut = line.rfind(" ", len(indent) + 1, width - 2)
            if cut < 0:
                break
            lines.append(line[:cut] + " \\")
            line = indent + "    " + line[cut + 1 :]
        lines.append(line)
    return "\n".join(lines)


class _Command(TyperCommand):
    """A vdyn command whose help lists its own options, then (a calculator's) the shared ones
    in a section of their own (a panel of their own in typer's rich help)."""

    shared = False

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        for param in self.params:
            if self.shared and param.name in _SHARED:
                param.rich_help_panel = SHARED_PANEL  # type: ignore[attr-defined]

    def format_help(self, ctx: Any, formatter: Any) -> None:
        _rich_format_help(self, ctx, formatter, super().format_help)

    def format_options(self, ctx: Any, formatter: Any) -> None:
        sections: dict[str, list] = {"Arguments": [], "Options": [], SHARED_PANEL: []}
        for param in self.get_params(ctx):
            record = param.get_help_record(ctx)
            if record is None:
                continue
            if param.param_type_name == "argument":
                sections["Arguments"].append(record)
            elif self.shared and param.name in _SHARED:
                sections[SHARED_PANEL].append(record)
            else:
                sections["Options"].append(record)
        for title, records in sections.items():
            if records:
                with formatter.section(title):
                    formatter.write_dl(records)


class _Calculator(_Command):
    shared = True


class _Group(TyperGroup):
    """The ``vdyn`` group: the calculators (listed first, each built by typer when it is
    looked up, click's documented lazy-loading pattern; ``vdyn --help`` lists them from the
    index, importing none) and the tools typer built with ``app``."""

    _listing = False

    def list_commands(self, ctx: Any) -> list[str]:
        from vdyn.calculators import INDEX

        return [*INDEX, *super().list_commands(ctx)]

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        from vdyn.calculators import INDEX

        if cmd_name in INDEX:
            if self._listing:  # its one line only
                return TyperCommand(cmd_name, short_help=self._listed(INDEX[cmd_name][1]))
            return _calculator_click_command(cmd_name)
        command = super().get_command(ctx, cmd_name)
        if self._listing and self.rich_markup_mode and command is not None:
            return TyperCommand(cmd_name, short_help=self._listed(command.short_help or ""))
        return command

    def _listed(self, short_help: str) -> str:
        """A command's line in the listing, escaped for rich's markup in the rich help."""
        if not self.rich_markup_mode:
            return short_help
        from rich.markup import escape

        return escape(short_help)

    def format_help(self, ctx: Any, formatter: Any) -> None:
        self._listing = True  # plain and rich help alike list the commands from the index
        try:
            _rich_format_help(self, ctx, formatter, super().format_help)
        finally:
            self._listing = False


#: the context of every command, the group's and (run directly, :func:`_dispatch`) a calculator's
_CONTEXT = {"help_option_names": ["-h", "--help"], "max_content_width": 100}

app = typer.Typer(
    cls=_Group,
    name="vdyn",
    help="Road-vehicle dynamics calculators: exact textbook physics on TOML vehicle specs.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings=_CONTEXT,
)


FORMATS = ("table", "csv", "json")
#: formats one calculator writes besides these (``gg-diagram --format ggv``: the v, ax, ay table)
OWN_FORMATS = {"ggv": "gg-diagram"}
UNITS = ("si", "us")


def _choice(value: str, choices: tuple[str, ...], flag: str) -> str:
    if value not in choices:
        raise OptionError(flag, f"not one of {', '.join(choices)} (given {given(value)})")
    return value


SpecsArg = Annotated[
    list[str], typer.Argument(help="Vehicle spec files (.toml), or - for stdin.", metavar="SPEC", show_default=False)
]
FormatOpt = Annotated[
    str,
    typer.Option("--format", "-f", help="Output format: table, csv or json (gg-diagram also ggv).", metavar="FORMAT"),
]
UnitsOpt = Annotated[str, typer.Option("--units", help="Display units: si or us.", metavar="si|us")]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set", help="Override a spec value: KEY=VALUE (dotted key, TOML value). Repeatable.", metavar="KEY=VALUE"
    ),
]
SweepOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--sweep",
        help="Sweep a spec value: KEY=START:STOP:STEP [unit] (bare numbers SI). Repeatable: cartesian product.",
        metavar="KEY=RANGE",
    ),
]
SweepFileOpt = Annotated[
    str | None,
    typer.Option(
        "--sweep-file",
        help="Evaluate a table of variants: a CSV with a header of spec keys and one row per variant "
        "(vdyn sample writes one), each row validated like a --sweep point.",
        metavar="FILE",
        show_default=False,
    ),
]
MuOpt = Annotated[
    str | None, typer.Option("--mu", help="Road peak friction, 0 < mu <= 3; overrides road.mu.", metavar="MU")
]
DebugOpt = Annotated[bool, typer.Option("--debug", help="Show Python tracebacks for errors.")]
OutputOpt = Annotated[
    str | None, typer.Option("--output", "-o", help="Write to FILE instead of stdout.", metavar="FILE")
]
PlotOpt = Annotated[
    list[str] | None,
    typer.Option("--plot", help="Write a figure (.png or .svg); needs the plot extra.", metavar="FILE"),
]
RadiusOpt = Annotated[
    str | None,
    typer.Option(
        "--radius",
        help='Turn radius, unit optional (default m), e.g. "100 ft"; at least 1 m and more than the wheelbase.',
        metavar="RADIUS",
    ),
]
WideOpt = Annotated[bool, typer.Option("--wide", help="Table: one full-width table instead of fitting the terminal.")]
NoColorOpt = Annotated[
    bool, typer.Option("--no-color", help="Table: plain text without styles (as with NO_COLOR=1 or a pipe).")
]
JobsOpt = Annotated[
    str | None,
    typer.Option(
        "--jobs",
        help="Worker processes for check, snapshot and point-by-point sweeps (default: the number of cores; "
        "1 = serial); the output is the same.",
        metavar="N",
        show_default=False,
    ),
]
SchedulerOpt = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        envvar="VDYN_SCHEDULER",
        help="Run check, snapshot and point-by-point sweeps on the Dask cluster at ADDRESS (e.g. "
        "tcp://10.0.0.5:8786; needs the dask extra); the output is the same. Default: $VDYN_SCHEDULER.",
        metavar="ADDRESS",
        show_default=False,
        show_envvar=False,
    ),
]
MaxSecondsOpt = Annotated[
    str | None,
    typer.Option(
        "--max-seconds",
        help="Refuse a run whose estimated work is longer than S seconds (default 30).",
        metavar="S",
        show_default=False,
    ),
]


def _err(text: str) -> None:
    """Write to stderr; if even that fails there is nowhere left to report, so go on."""
    try:
        sys.stderr.write(text)
        sys.stderr.flush()
    except (OSError, ValueError, AttributeError):
        pass


def _fail(lines: list[str]) -> None:
    _err("".join(line + "\n" for line in lines))


def _check_sweeps(
    sweeps: list[str], overrides: list[str], options: dict[str, Any], keys: list[str] | None = None
) -> None:
    """Sweeps that would be mislabelled: a key swept twice, also --set, or road.mu with --mu
    (``keys``: the swept keys, when the sweeps are parsed already)."""
    if not sweeps:
        return
    from vdyn.spec.loader import parse_override
    from vdyn.sweep import parse_sweep

    keys = [parse_sweep(s)[0] for s in sweeps] if keys is None else keys
    set_keys = {".".join(parse_override(o)[0]) for o in overrides}
    seen: set[str] = set()
    for key, text in zip(keys, sweeps, strict=True):
        if key in seen:
            raise OptionError("sweep", f"{key} is swept twice (given {given(text)}, expected one --sweep per key)")
        seen.add(key)
        if any(key == k or key.startswith(k + ".") or k.startswith(key + ".") for k in set_keys):
            raise OptionError(
                "sweep",
                f"{key} is also given by --set (given {given(text)}, expected either --set or --sweep for a key)",
            )
        if key == "road.mu" and options.get("mu") is not None:
            raise OptionError(
                "sweep",
                f"road.mu is overridden by --mu (given {given(text)} and --mu {options['mu']}, "
                "expected --sweep road.mu=... without --mu)",
            )


def _variants(path: str, sweeps: list[str], overrides: list[str], options: dict[str, Any]):
    """The ``--sweep-file`` table (:func:`vdyn.sweep.read_sweep_file`), its keys checked as
    :func:`_check_sweeps` checks swept keys; not with ``--sweep`` (a table is its own points)."""
    from vdyn.sweep import read_sweep_file

    if sweeps:
        raise OptionError(
            "sweep-file",
            f"given with --sweep (given {given(path)} and --sweep {sweeps[0]}, expected one of them: the file "
            "lists every variant)",
        )
    table = read_sweep_file(path)
    _check_sweeps([f"{key}=(column of {path})" for key, _ in table], overrides, options, [k for k, _ in table])
    return table


def _check_plot(plot: str) -> None:
    """A figure that cannot be written is refused before any work (and any output): the file
    is opened for appending (nothing written; a file that did not exist is removed again)."""
    import importlib.util
    import os

    if not plot.strip():
        raise OptionError("plot", f"empty file name (given {given(plot)}, expected a .png or .svg file)")
    if os.path.splitext(plot)[1].lower() not in (".png", ".svg"):
        raise OptionError("plot", f"unsupported file type (given {given(plot)}, expected a .png or .svg file)")
    if importlib.util.find_spec("matplotlib") is None:
        raise OptionError("plot", "needs matplotlib (install the plot extra: pip install 'vdyn[plot]')")
    expected = "expected a file in an existing, writable folder"
    if os.path.exists(plot) and not os.path.isfile(plot):  # a folder, a device, a FIFO (opening one would block)
        raise OptionError("plot", f"cannot write {given(plot)}: not a regular file ({expected})")
    existed = os.path.lexists(plot)
    try:
        with open(plot, "ab"):
            pass
    except OSError as exc:
        raise OptionError("plot", f"cannot write {given(plot)}: {exc.strerror or exc} ({expected})") from None
    if not existed:
        try:
            os.remove(plot)
        except OSError:
            pass


def _one_plot(plots: list[str] | None) -> str | None:
    """The ``--plot`` file, or None; given twice is refused (one figure per run)."""
    if not plots:
        return None
    if len(plots) > 1:
        shown = ", ".join(given(p) for p in plots)
        raise OptionError("plot", f"given {len(plots)} times (given {shown}, expected one --plot FILE per run)")
    return plots[0]


def run(
    command: str,
    specs: list[str],
    *,
    fmt: str,
    units: str,
    overrides: list[str] | None,
    sweeps: list[str] | None,
    debug: bool,
    options: dict[str, Any],
    plot: str | None = None,
    wide: bool = False,
    jobs: str | None = None,
    max_seconds: str | None = None,
    no_color: bool = False,
    scheduler: str | None = None,
    sweep_file: str | None = None,
) -> None:
    """Load each spec (and prepare its sweep), price the run by the path each spec takes
    (:mod:`vdyn.work`: refused before any calculator runs), run the calculator (sweep points
    in worker processes with ``--jobs``, :mod:`vdyn.executor`), render all results in spec
    order; exit 2 on bad input, each bad spec reported where the serial loop reaches it.

    Every option and sweep is checked before the first spec is read.
    """
    from vdyn import runner
    from vdyn.calculators import CALCULATORS
    from vdyn.executor import parse_jobs
    from vdyn.render import render
    from vdyn.sweep import grid_size, sweep_axes
    from vdyn.work import parse_max_seconds

    if command == "lap":  # vdyn lap SPEC TRACK.csv: the .csv argument is the track
        track_files = [x for x in specs if x.lower().endswith(".csv")]
        if track_files:
            if len(track_files) > 1 or options.get("track") is not None:
                raise OptionError("track", f"given more than once (given {', '.join(map(given, track_files))})")
            specs = [x for x in specs if x not in track_files]
            options = {**options, "track": track_files[0]}
    fmt = fmt if fmt in OWN_FORMATS else _choice(fmt, FORMATS, "--format")
    if fmt in OWN_FORMATS and OWN_FORMATS[fmt] != command:
        raise OptionError(
            "format", f"{fmt} is {OWN_FORMATS[fmt]}'s format (given {given(fmt)}, expected table, csv or json)"
        )
    units = _choice(units, UNITS, "--units")
    kwargs = runner.parse_options(command, options, units)
    if fmt == "ggv":  # the per-speed limits, in SI
        kwargs, units = {**kwargs, "table": "speeds"}, "si"
    ceiling = parse_max_seconds(max_seconds)
    workers = parse_jobs(jobs)
    address = _scheduler(scheduler)
    axes = sweep_axes(sweeps or [])
    grid_size(axes)
    _check_sweeps(sweeps or [], overrides or [], options, [key for key, _ in axes])
    if sweep_file is not None:
        axes = _variants(sweep_file, sweeps or [], overrides or [], options)
    if plot is not None:
        _check_plot(plot)
    # CSV writes a result's rows (its summary only where it has none: not a slow calculator)
    want = frozenset({"rows"} if fmt == "csv" else {"rows", "summary"}) | ({"figure"} if plot else set())
    arrays = fmt in ("csv", "json") and plot is None  # the array writers write CSV and JSON only
    results: list[Any] = []
    bad = False
    outcomes = runner.run(
        command,
        specs,
        kwargs=kwargs,
        overrides=overrides or [],
        axes=axes,
        want=want,
        arrays=(fmt, units) if arrays else None,
        ceiling=ceiling,
        jobs=workers,
        scheduler=address,
    )
    for outcome in outcomes:
        if isinstance(outcome, InputError):
            if debug:
                raise outcome
            _fail(outcome.lines)
            bad = True
        else:
            results.append(outcome)
    render(results, fmt, units, many=len(specs) > 1, wide=wide, color=not no_color)
    if plot is not None and results:
        from vdyn.plots import write_plot

        write_plot(results, plot, units, CALCULATORS[command].figure)
    if bad:
        raise typer.Exit(2)


def _scheduler(text: str | None) -> str | None:
    """``--scheduler`` (or ``VDYN_SCHEDULER``) as an address, or None (:mod:`vdyn.cluster`,
    imported only when one is given)."""
    if text is None or not text.strip():
        return None
    from vdyn.cluster import parse_scheduler

    return parse_scheduler(text)


def _version(value: bool) -> None:
    if value:
        from vdyn import __version__

        sys.stdout.write(f"vdyn {__version__}\n")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Road-vehicle dynamics calculators. Run `vdyn COMMAND --help` for examples."""


# ---- calculators ----------------------------------------------------------------------------
# One typer command per calculator, generated from its declaration (the CALCULATOR of its
# module, vdyn.calculators) when it is first looked up (_Group): the declaration owns each
# option's name, default, range, unit kind and help. Help texts: click
# rewraps paragraphs; a paragraph that starts with "\b" is printed as is, so an example
# command line is never broken at a hyphen.

_COMMON = (
    ("specs", SpecsArg, inspect.Parameter.empty),
    ("fmt", FormatOpt, "table"),
    ("units", UnitsOpt, "si"),
    ("overrides", SetOpt, None),
    ("sweeps", SweepOpt, None),
    ("debug", DebugOpt, False),
    ("wide", WideOpt, False),
    ("no_color", NoColorOpt, False),
    ("jobs", JobsOpt, None),
    ("max_seconds", MaxSecondsOpt, None),
    ("scheduler", SchedulerOpt, None),
    ("sweep_file", SweepFileOpt, None),
)


def _option_parameter(name: str, option) -> inspect.Parameter:
    """The typer parameter of one registry option (every value arrives as text, or a bool)."""
    help_text = option.help_text()
    if option.kind == "flag":
        info = typer.Option(f"--{name}/--no-{name}", help=help_text)
        return inspect.Parameter(
            _identifier(name),
            inspect.Parameter.KEYWORD_ONLY,
            default=bool(option.default),
            annotation=Annotated[bool, info],
        )
    metavar = option.metavar or ("|".join(option.choices) if option.choices else name.upper())
    info = typer.Option(f"--{name}", help=help_text, metavar=metavar, show_default=False)
    return inspect.Parameter(
        _identifier(name), inspect.Parameter.KEYWORD_ONLY, default=None, annotation=Annotated[str | None, info]
    )


def _identifier(name: str) -> str:
    """The Python parameter name of option ``name`` (``wind-angle`` -> ``wind_angle``)."""
    return name.replace("-", "_")


def _calculator_command(command: str, calculator) -> Any:
    """A function typer can read (signature and annotations) that runs ``command``."""
    params = [inspect.Parameter(n, inspect.Parameter.KEYWORD_ONLY, default=d, annotation=a) for n, a, d in _COMMON]
    if calculator.plot:
        params.append(inspect.Parameter("plot", inspect.Parameter.KEYWORD_ONLY, default=None, annotation=PlotOpt))
    params += [_option_parameter(name, option) for name, option in calculator.options.items()]
    names = set(calculator.options)

    def command_function(**kw: Any) -> None:
        options = {name: kw[_identifier(name)] for name in names}
        run(
            command,
            kw["specs"],
            fmt=kw["fmt"],
            units=kw["units"],
            overrides=kw["overrides"],
            sweeps=kw["sweeps"],
            debug=kw["debug"],
            options=options,
            plot=_one_plot(kw.get("plot")),
            wide=kw["wide"],
            jobs=kw["jobs"],
            max_seconds=kw["max_seconds"],
            no_color=kw["no_color"],
            scheduler=kw["scheduler"],
            sweep_file=kw["sweep_file"],
        )

    command_function.__signature__ = inspect.Signature(params)  # type: ignore[attr-defined]
    command_function.__annotations__ = {p.name: p.annotation for p in params}
    command_function.__name__ = command.replace("-", "_")
    example = f"\n\n\b\nExample:\n  {calculator.example}" if calculator.example else ""
    command_function.__doc__ = calculator.help + example
    return command_function


def _calculator_click_command(command: str) -> Any:
    """The click command of calculator ``command``, built by typer as a one-command app with the
    settings of ``app`` and its context's (-h/--help, the help width): the same command whether
    it runs alone (:func:`_dispatch`) or is looked up in the group."""
    from vdyn.calculators import CALCULATORS

    calculator = CALCULATORS[command]
    single = typer.Typer(
        add_completion=False, pretty_exceptions_enable=False, rich_markup_mode=None, context_settings=_CONTEXT
    )
    single.command(command, cls=_Calculator, short_help=calculator.summary)(_calculator_command(command, calculator))
    return typer.main.get_command(single)


# ---- tools ---------------------------------------------------------------------------------


@app.command(cls=_Command, short_help="Validate specs: OK or every problem.")
def validate(
    specs: SpecsArg, overrides: SetOpt = None, debug: DebugOpt = False, max_seconds: MaxSecondsOpt = None
) -> None:
    """Validate specs: print OK or every problem, one line each.

    \b
    Example:
      vdyn validate vehicles/*.toml
    """
    from vdyn.spec.loader import load_spec

    _price_tool("validate", max_seconds, len(specs))
    bad = False
    for source in specs:
        try:
            loaded = load_spec(source, overrides)
            sys.stdout.write(one_line(f"{source}: OK ({loaded.name})") + "\n")
        except InputError as exc:
            if debug:
                raise
            _fail(exc.lines)
            bad = True
    if bad:
        raise typer.Exit(2)


@app.command(cls=_Command, short_help="Run [[checks]]: exit 1 if one fails.")
def check(
    specs: SpecsArg,
    fmt: FormatOpt = "table",
    overrides: SetOpt = None,
    debug: DebugOpt = False,
    baseline: Annotated[
        str | None,
        typer.Option(
            "--baseline",
            help="A TOML file of [[checks]] naming their spec (spec = path relative to the baseline file, or vehicle "
            "= name); entries for specs not given are skipped.",
            metavar="FILE",
        ),
    ] = None,
    junit: Annotated[
        str | None,
        typer.Option(
            "--junit",
            help="Also write JUnit XML, one testcase per check, named command.metric (replaced by every run, "
            "atomically; never an input file).",
            metavar="FILE",
        ),
    ] = None,
    failures_only: Annotated[
        bool, typer.Option("--failures-only", help="Table: list only the checks that did not pass (and the counts).")
    ] = False,
    wide: WideOpt = False,
    no_color: NoColorOpt = False,
    jobs: JobsOpt = None,
    max_seconds: MaxSecondsOpt = None,
    scheduler: SchedulerOpt = None,
    sweep_file: SweepFileOpt = None,
) -> None:
    """Evaluate the [[checks]] of each spec (and of a baseline file): exit 1 if any fails.

    \b
    Example:
      vdyn check vehicles/*.toml --baseline baseline.toml --junit vdyn-checks.xml
    """
    from vdyn.checks import JUnitFile, run_checks

    report = JUnitFile(junit, [*specs, *([baseline] if baseline else [])])  # refused before anything runs
    with report:  # from here on, whatever fails, a JUnit file of an earlier run is replaced
        from vdyn.executor import parse_jobs
        from vdyn.work import parse_max_seconds

        fmt = _choice(fmt, FORMATS, "--format")
        workers, ceiling, address = parse_jobs(jobs), parse_max_seconds(max_seconds), _scheduler(scheduler)
        variants = None if sweep_file is None else _variants(sweep_file, [], overrides or [], {})
        code = run_checks(
            specs,
            overrides or [],
            baseline,
            report,
            fmt,
            wide=wide,
            jobs=workers,
            max_seconds=ceiling,
            color=not no_color,
            failures_only=failures_only,
            scheduler=address,
            variants=variants,
        )
    raise typer.Exit(code)


@app.command(cls=_Command, short_help="Print a baseline pinning every summary metric.")
def snapshot(
    specs: SpecsArg,
    overrides: SetOpt = None,
    debug: DebugOpt = False,
    rel_tolerance: Annotated[
        str,
        typer.Option("--rel-tolerance", help="Relative tolerance written into each numeric check, >= 0.", metavar="X"),
    ] = "1e-6",
    commands: Annotated[
        list[str] | None,
        typer.Option(
            "--commands",
            help="Calculators to pin (repeatable; default every one the spec has the data for).",
            metavar="COMMAND",
        ),
    ] = None,
    jobs: JobsOpt = None,
    max_seconds: MaxSecondsOpt = None,
    scheduler: SchedulerOpt = None,
) -> None:
    """Print [[checks]] TOML pinning every summary metric at its current value (a baseline).

    \b
    Example:
      vdyn snapshot vehicles/*.toml > baseline.toml
      vdyn check vehicles/*.toml --baseline baseline.toml
    """
    import math

    from vdyn.checks import snapshot_toml

    try:
        tolerance = float(rel_tolerance)
    except ValueError:
        raise OptionError("rel-tolerance", f"not a number (given {given(rel_tolerance)}, expected e.g. 1e-6)") from None
    if not (math.isfinite(tolerance) and tolerance >= 0):
        raise OptionError(
            "rel-tolerance", f"out of range (given {given(rel_tolerance)}, expected a finite number >= 0)"
        )
    from vdyn.executor import parse_jobs
    from vdyn.work import parse_max_seconds

    workers, ceiling, address = parse_jobs(jobs), parse_max_seconds(max_seconds), _scheduler(scheduler)
    text = snapshot_toml(
        specs, overrides or [], tolerance, commands, jobs=workers, max_seconds=ceiling, scheduler=address
    )
    sys.stdout.write(text)


def _price_tool(name: str, max_seconds: str | None, specs: int = 0) -> None:
    """The estimate of a tool that reads ``specs`` specs (:mod:`vdyn.work`), refused beyond
    ``--max-seconds`` like any command's."""
    from vdyn.work import SPEC, START, Estimate, parse_max_seconds, refuse

    what = f"{name} of {specs} spec{'s' if specs != 1 else ''}" if specs else name
    refuse(Estimate(START + SPEC * specs), parse_max_seconds(max_seconds), "max-seconds", what, "fewer specs")


@app.command(cls=_Command, short_help="Write a table of spec variants (CSV) for --sweep-file.")
def sample(
    spec: Annotated[
        str,
        typer.Argument(help="The spec the variants vary (.toml), or - for stdin.", metavar="SPEC", show_default=False),
    ],
    vary: Annotated[
        list[str] | None,
        typer.Option(
            "--vary",
            help="A spec value to vary: KEY=LOW:HIGH [unit] (bare numbers SI). Repeatable: one column each.",
            metavar="KEY=LOW:HIGH",
        ),
    ] = None,
    n: Annotated[
        str,
        typer.Option("--n", help="Variants (lhs; a power of 2 for sobol), or levels per key (grid).", metavar="N"),
    ] = "100",
    method: Annotated[
        str, typer.Option("--method", help="lhs (Latin hypercube), sobol (scrambled Sobol') or grid.", metavar="METHOD")
    ] = "lhs",
    seed: Annotated[
        str, typer.Option("--seed", help="Seed of lhs and sobol (same seed, same table).", metavar="S")
    ] = "0",
    output: OutputOpt = None,
    debug: DebugOpt = False,
    max_seconds: MaxSecondsOpt = None,
) -> None:
    """Write a table of spec variants (CSV: a column per --vary key, a row per variant) for --sweep-file: a Latin
    hypercube, a scrambled Sobol' sequence (scipy.stats.qmc) or a full factorial grid over the ranges given.

    \b
    Example:
      vdyn sample car.toml --vary mass.cg_height=0.45:0.6 --vary road.mu=0.6:1.0 --n 1000 -o variants.csv
      vdyn combined-braking-envelope car.toml --sweep-file variants.csv -f csv
    """
    from vdyn.sample import sample_csv

    _price_tool("sample", max_seconds, 1)
    _write(sample_csv(spec, vary or [], n, method, seed), output, force=True)


@app.command(cls=_Command, short_help="Print the JSON Schema of the spec format.")
def schema(max_seconds: MaxSecondsOpt = None) -> None:
    """Print the JSON Schema of the spec format (for TOML editors: #:schema ./vdyn.schema.json).

    \b
    Example:
      vdyn schema > vdyn.schema.json
    """
    import json

    from vdyn.spec.schema import spec_schema

    _price_tool("schema", max_seconds)
    sys.stdout.write(json.dumps(spec_schema(), indent=2) + "\n")


@app.command(cls=_Command, short_help="Write a commented starter spec.")
def new(
    template: Annotated[
        str, typer.Option("--template", "-t", help="Starter: sedan, fwd-hatch or rwd-sports.", metavar="NAME")
    ] = "sedan",
    output: Annotated[
        str | None,
        typer.Option(
            "--output",
            "-o",
            help="Write to FILE instead of stdout (never over an existing file without --force).",
            metavar="FILE",
        ),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing --output file.")] = False,
    max_seconds: MaxSecondsOpt = None,
) -> None:
    """Write a commented starter spec that validates and runs every calculator.

    \b
    Example:
      vdyn new --template rwd-sports -o my-car.toml
    """
    from vdyn.templates import template_text

    _price_tool("new", max_seconds)
    _write(template_text(template), output, force=force)


@app.command(cls=_Command, short_help="Rewrite a spec in SI or US units.")
def convert(
    spec: Annotated[str, typer.Argument(help="Spec file (.toml), or - for stdin.", metavar="SPEC", show_default=False)],
    units: Annotated[
        str, typer.Option("--units", help="Unit system to write every quantity in: si or us.", metavar="si|us")
    ] = "si",
    output: OutputOpt = None,
    debug: DebugOpt = False,
    max_seconds: MaxSecondsOpt = None,
) -> None:
    """Rewrite a spec with every quantity in one unit system (comments are not kept).

    \b
    Example:
      vdyn convert vehicles/gillespie-rwd-sedan.toml --units si -o rwd-si.toml
    """
    from vdyn.convert import convert_spec
    from vdyn.spec.source import same_file

    _price_tool("convert", max_seconds, 1)
    if output == "":
        raise OptionError("output", 'empty (given "", expected a file name, or no --output for stdout)')
    if output is not None and spec != "-" and same_file(output, spec):
        raise OptionError(
            "output",
            f"the input itself (given {given(output)}, the same file as {spec}; expected another file: "
            "the original's comments are not kept)",
        )
    _write(convert_spec(spec, _choice(units, UNITS, "--units")), output, force=True)


def _write(text: str, output: str | None, *, force: bool) -> None:
    import os

    from vdyn.errors import Problem

    if output is None:
        sys.stdout.write(text)
        return
    if not force and os.path.exists(output):
        raise InputError(output, [Problem("", "exists already (expected a new file name, or --force to overwrite it)")])
    try:
        with open(output, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        raise InputError(output, [Problem("", f"cannot write the file ({exc.strerror or exc})")]) from None


@app.command(
    "tire-fit", cls=_Command, short_help="Fit the magic formula (or a whole .tir tyre) to measured tyre points."
)
def tire_fit_command(
    csv_file: Annotated[
        str,
        typer.Argument(
            help="Measured points: a CSV with load_n (or load_lbf), slip_angle_deg and "
            "lateral_force_n (or lateral_force_lbf) columns; or, for a whole .tir tyre, the columns of "
            "tire --points (fz_n, kappa, alpha_deg or alpha_rad, optional gamma_deg, pressure_pa, vx_mps) "
            "with measured fx_n, fy_n, mz_nm; - for stdin.",
            metavar="CSV",
            show_default=False,
        ),
    ],
    output: Annotated[
        str | None,
        typer.Option(
            "--output",
            "-o",
            help="Write the [tires] block (or the fitted .tir file) to FILE and print the fit report instead.",
            metavar="FILE",
        ),
    ] = None,
    tir: Annotated[
        str | None,
        typer.Option(
            "--tir",
            help="A whole-tyre fit's starting .tir file (MF 6.1/6.2): its values start the fit and fill every "
            "coefficient not fitted (default: vdyn's documented defaults).",
            metavar="START.tir",
        ),
    ] = None,
    fmt: FormatOpt = "table",
    units: UnitsOpt = "si",
    debug: DebugOpt = False,
    max_seconds: MaxSecondsOpt = None,
) -> None:
    """Fit vdyn's magic formula (mu, load_sensitivity, shape, curvature and the cornering stiffness at each load) to
    measured (load, slip angle, lateral force) points by least squares, and print the [tires] block that reproduces
    the fit, its RMS residual in comment lines. With --output (or --format csv|json) the report of the fit (residuals,
    parameters, stiffness per load) goes to stdout.

    A CSV with the columns of tire --points (fz_n, kappa, alpha_deg, ...) and measured fx_n, fy_n, mz_nm fits a whole
    MF 6.1/6.2 tyre instead: the pure-slip F_x0, F_y0, M_z0 families (load, camber, pressure), then the combined-slip
    weights, in stages by bounded least squares, from --tir START.tir (or vdyn's defaults), and writes the .tir file
    (to --output, else stdout); the report gives the residuals per channel and load.

    \b
    Examples:
      vdyn tire-fit vehicles/lr314-brush-tire.csv
      vdyn tire-fit vehicles/tyres/mf61-205-60r15-rig.csv --output fitted.tir
    """
    from vdyn.calculators.tire_fit import tire_fit
    from vdyn.render import render
    from vdyn.spec.source import read_source
    from vdyn.work import FIT_FIRST, START, Estimate, excess, fit, fit_evaluations, fit_read, parse_max_seconds

    fmt = _choice(fmt, FORMATS, "--format")
    units = _choice(units, UNITS, "--units")
    ceiling = parse_max_seconds(max_seconds)
    data = read_source(csv_file, "a CSV file")

    def refuse(estimate, what: str) -> None:
        message = excess(estimate, ceiling, what, "fewer points or loads")
        if message is not None:
            raise InputError(csv_file, [Problem("", message)])

    lines = data.count(b"\n") + 1
    refuse(fit_read(lines) + Estimate(START), f"reading {lines} lines")  # before the points are read
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(
            csv_file,
            [
                Problem(
                    "",
                    f"not a UTF-8 text file (given byte 0x{data[exc.start]:02x} at offset {exc.start}, "
                    "expected a CSV file)",
                )
            ],
        ) from None

    from vdyn.calculators.tir_fit import is_whole_tyre_layout

    if is_whole_tyre_layout(text):
        _tir_fit(csv_file, text, tir, output, fmt, units, lines, ceiling, refuse)
        return
    if tir is not None:
        raise OptionError(
            "tir",
            f"only for a whole-tyre fit (given {given(tir)}; expected the CSV columns fz_n, kappa, alpha_deg, "
            "fx_n, fy_n, mz_nm, or no --tir for a CSV of load_n, slip_angle_deg, lateral_force_n)",
        )

    def price(points: int, loads: int) -> int:
        """Refuse the fit beyond the ceiling; else the evaluations each start may take in it."""
        before = fit_read(lines) + Estimate(START + FIT_FIRST)
        refuse(before + fit(points, loads), f"a fit of {points} points at {loads} loads")
        return fit_evaluations(points, loads, ceiling * 1000 - before.ms)

    result, block = tire_fit(csv_file, text, price)
    s = result.summary_si()
    header = (
        f"# vdyn tire-fit {csv_file}: RMS residual {s['rms_residual_n']:.4g} N, largest "
        f"{s['max_residual_n']:.4g} N, over {s['points']} points\n"
    )
    if output is None and fmt == "table":
        sys.stdout.write(header + block)
        for note in result.notes:
            sys.stderr.write(one_line(f"note: {csv_file}: {note}") + "\n")
        return
    if output is not None:
        _write(header + block, output, force=True)
    render([result], fmt, units)


def _tir_fit(csv_file: str, text: str, tir, output, fmt: str, units: str, lines: int, ceiling, refuse) -> None:
    """``tire-fit`` of a whole ``.tir`` tyre (:mod:`vdyn.calculators.tir_fit`): without
    ``--output`` in a table the fitted file goes to stdout and the notes to stderr; else the
    report (residuals per channel and load) to stdout and the file to ``--output``."""
    from vdyn.calculators.tir_fit import tir_fit
    from vdyn.render import render
    from vdyn.work import FIT_FIRST, START, Estimate, fit_read, tir_fit_cost, tir_fit_evaluations

    if output == "":
        raise OptionError("output", 'empty (given "", expected a file name, or no --output for stdout)')

    def price(points: int) -> int:
        """Refuse the fit beyond the ceiling; else the evaluations each least-squares fit may take."""
        before = fit_read(lines) + Estimate(START + FIT_FIRST)
        refuse(before + tir_fit_cost(points), f"a whole-tyre fit of {points} points")
        return tir_fit_evaluations(points, ceiling * 1000 - before.ms)

    result, text_out = tir_fit(csv_file, text, tir, price, output)
    if output is None and fmt == "table":
        sys.stdout.write(text_out)
        for note in result.notes:
            sys.stderr.write(one_line(f"note: {csv_file}: {note}") + "\n")
        return
    if output is not None:
        _write(text_out, output, force=True)
    render([result], fmt, units)


# ---- entry point ---------------------------------------------------------------------------


def _narrow_encoding(stream) -> str | None:
    """The encoding of a text stream that cannot write every character (``ascii``,
    ``latin-1``: a terminal that is not UTF-8), else None."""
    import codecs

    encoding = getattr(stream, "encoding", None)
    if not isinstance(encoding, str):
        return None
    try:
        name = codecs.lookup(encoding).name
    except LookupError:
        return None
    return None if name.startswith("utf") else name


class _Stderr:
    """stderr for one run: on a terminal that is not UTF-8, what it cannot show is written in
    ASCII (:func:`vdyn.render.encodable`) instead of as escapes."""

    def __init__(self, stream):
        self._stream = stream
        self._encoding = _narrow_encoding(stream)

    def write(self, text: str) -> int:
        if self._encoding is not None:
            from vdyn.render import encodable

            text = encodable(text, self._encoding)
        return self._stream.write(text)

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


class _Stdout:
    """stdout for one run: a failed write (closed, full disk, broken pipe) becomes an
    :class:`OutputError` instead of an OSError, which click would turn into exit 1; on a
    terminal that is not UTF-8 what it cannot show is written in ASCII (``deg``, ``-``)."""

    def __init__(self, stream):
        self._stream = stream
        self._encoding = _narrow_encoding(stream)

    def _call(self, name: str, *args, stream=None):
        """``name(*args)`` of the text stream (or of ``stream``), its failures as OutputError."""
        if self._stream is None:
            raise OutputError(errno.EBADF, "standard output is closed")
        try:
            return getattr(self._stream if stream is None else stream, name)(*args)
        except OSError as exc:
            raise OutputError(exc.errno, exc.strerror or str(exc)) from None
        except ValueError as exc:  # I/O operation on closed file
            raise OutputError(errno.EBADF, str(exc)) from None

    def write(self, text: str) -> int:
        if self._encoding is not None:
            from vdyn.render import encodable

            text = encodable(text, self._encoding)
        return self._call("write", text)

    def write_bytes(self, data: bytes) -> None:
        """UTF-8 bytes straight to the byte stream under the text one (flushed first, so the
        order of the output is kept); as text where there is none."""
        buffer = getattr(self._stream, "buffer", None)
        if buffer is None or (getattr(self._stream, "encoding", None) or "").lower().replace("-", "") != "utf8":
            self.write(data.decode())
            return
        self._call("flush")
        self._call("write", data, stream=buffer)

    def flush(self) -> None:
        self._call("flush")

    def isatty(self) -> bool:
        try:
            return self._stream is not None and self._stream.isatty()
        except (OSError, ValueError):
            return False

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def _usage(exc) -> int:
    """A click usage error as one line; the help text for a bare ``vdyn``."""
    ctx = getattr(exc, "ctx", None)
    if type(exc).__name__ == "NoArgsIsHelpError":
        sys.stdout.write(exc.format_message() + "\n")
        return 0
    where = ctx.command_path if ctx is not None else "vdyn"
    message = " ".join(exc.format_message().split())
    _err(f"vdyn: {message} (see '{where} --help')\n")
    return 2


def _output_failed(exc: OutputError) -> int:
    """Output that cannot be written. A reader that went away (``| head``) is not an error:
    stop quietly with 0, like other Unix filters; a full disk or closed stdout is exit 2."""
    import os

    try:  # later flushes (at interpreter exit too) go nowhere instead of failing again
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, 1)
        os.close(fd)
    except OSError:
        pass
    if exc.errno == errno.EPIPE:
        return 0
    _err(f"vdyn: cannot write the output ({exc.strerror})\n")
    return 2


@functools.cache
def _click_command() -> Any:
    """The click group typer builds from ``app``, once per process; its calculators are built
    when looked up (:class:`_Group`)."""
    return typer.main.get_command(app)


def _calculator_of(args: list[str]) -> Any:
    """The click command of the calculator ``args[0]`` names, or None (a tool, or the group's own
    option): a calculator's command line is parsed by its own command, so the group's other
    commands, typer's and the tools', are never built (about 0.1x numpy's start-up)."""
    import os

    from vdyn.calculators import INDEX

    if args and args[0] in INDEX and "_VDYN_COMPLETE" not in os.environ:  # completion: the group's
        return _calculator_click_command(args[0])
    return None


def run_cli(argv: list[str] | None = None) -> int:
    """Run one command line in this process and return its exit status (never raises).

    0 success, 1 a check failed, 2 bad input or unwritable output, 3 an internal error (a bug),
    130 interrupted. Used by :func:`main` and by the in-process tests.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    source = sys.modules.get("vdyn.spec.source")  # not imported for --help or --version
    if source is not None:
        source.reset_stdin()
    saved, saved_err = sys.stdout, sys.stderr
    _NO_COLOR_ARG[0] = "--no-color" in args
    sys.stdout = _Stdout(saved)
    if _narrow_encoding(saved_err) is not None:
        sys.stderr = _Stderr(saved_err)
    try:
        try:
            code = _dispatch(args, "--debug" in args)
            sys.stdout.flush()
        except OutputError as exc:  # also when printing help or an error's own output failed
            code = _output_failed(exc)
    finally:
        sys.stdout, sys.stderr = saved, saved_err
    return code


def _unit_words(args: list[str]) -> list[str]:
    """``--speeds 30,60 mph`` as the docs write it: a calculator's quantity or range option
    whose value ends in a number, followed by a word that is a unit of the option's quantity
    and names no file, takes the word as its unit (``--speeds "30,60 mph"``); every other
    argument is left as it is (a file of that name stays a spec)."""
    import os

    from vdyn.calculators import INDEX

    if not args or args[0] not in INDEX:
        return args
    from vdyn.calculators import CALCULATORS
    from vdyn.options import unit_of

    options = CALCULATORS[args[0]].options
    out: list[str] = []
    i = 0
    while i < len(args):
        arg = args[i]
        name, eq, inline = arg[2:].partition("=") if arg.startswith("--") else ("", "", "")
        option = options.get(name)
        dimension = option.dimension if option is not None and option.kind in ("quantity", "range") else ""
        if eq:
            value, word, taken = inline, args[i + 1] if i + 1 < len(args) else "", 1
        else:
            value = args[i + 1] if i + 1 < len(args) else ""
            word, taken = (args[i + 2] if i + 2 < len(args) else ""), 2
        if (
            dimension
            and value[-1:].isdigit()
            and word
            and not word.startswith("-")
            and not os.path.exists(word)
            and unit_of(word, dimension)
        ):
            out += [f"{arg} {word}"] if eq else [arg, f"{value} {word}"]
            i += taken + 1
            continue
        out.append(arg)
        i += 1
    return out


def _dispatch(args: list[str], debug: bool) -> int:
    """The command line's exit status; every exception becomes one, except output errors."""
    import traceback

    try:
        args = _unit_words(args)
        calculator = _calculator_of(args)
        if calculator is not None:
            result = calculator.main(args=args[1:], prog_name=f"vdyn {args[0]}", standalone_mode=False)
        else:
            result = _click_command().main(args=args, prog_name="vdyn", standalone_mode=False)
        return result if isinstance(result, int) else 0
    except OutputError:
        raise
    except InputError as exc:
        if debug:
            _err(traceback.format_exc())
        _fail(exc.lines)
        return 2
    except typer.Abort:
        return 130
    except typer.TyperException as exc:  # click usage errors: unknown option, missing argument
        return _usage(exc)
    except KeyboardInterrupt:
        return 130
    except Exception as exc:  # a bug: say so in one line; --debug shows the traceback
        if debug:
            _err(traceback.format_exc())
        _err(f"vdyn: internal error: {type(exc).__name__}: {exc} (run with --debug for the traceback)\n")
        return 3


def main() -> None:
    """Console-script entry point: the exit status of :func:`run_cli`."""
    import os

    if sys.stderr is None:  # stderr closed: nowhere to report, but never crash on it
        sys.stderr = open(os.devnull, "w")  # noqa: SIM115
    sys.exit(run_cli())
