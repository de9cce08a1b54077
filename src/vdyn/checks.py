"""``vdyn check`` and ``vdyn snapshot``: regression checks of vehicle specs for CI."""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass
from typing import Any

from vdyn.commands import CALCULATORS, parse_options
from vdyn.errors import InputError, Problem
from vdyn.result import Column, Result
from vdyn.spec.loader import LoadedSpec, load_spec, parse_toml, read_source
from vdyn.spec.models import Check


@dataclass
class Outcome:
    spec: str  # source path
    vehicle: str
    metric: str
    value: Any
    expected: str
    passed: bool
    message: str


def expected_text(c: Check) -> str:
    if c.equals is not None:
        return f"== {c.equals}"
    if c.value is not None:
        if c.tolerance is not None:
            return f"{c.value:g} ± {c.tolerance:g}"
        if c.rel_tolerance is not None:
            return f"{c.value:g} ± {c.rel_tolerance:g} rel"
        return f"{c.value:g}"
    parts = []
    if c.min is not None:
        parts.append(f">= {c.min:g}")
    if c.max is not None:
        parts.append(f"<= {c.max:g}")
    return " and ".join(parts)


def passes(c: Check, value: Any) -> bool:
    """min/max inclusive; value within max(tolerance, rel_tolerance·|value|) (exact to 1e-9
    relative when neither is given); equals compares strings."""
    if c.equals is not None:
        return value is not None and str(value) == c.equals
    if value is None or isinstance(value, (str, bool)):
        return False
    if c.value is not None:
        allowed = max(c.tolerance or 0.0, (c.rel_tolerance or 0.0) * abs(c.value))
        if c.tolerance is None and c.rel_tolerance is None:
            allowed = 1e-9 * abs(c.value)
        return abs(value - c.value) <= allowed
    return (c.min is None or value >= c.min) and (c.max is None or value <= c.max)


class Evaluator:
    """Runs each calculator at most once per spec and option set."""

    def __init__(self):
        self._cache: dict[tuple, dict[str, Any]] = {}

    def summary(self, loaded: LoadedSpec, command: str, options: dict[str, Any]) -> dict[str, Any]:
        key = (id(loaded), command, tuple(sorted((k, repr(v)) for k, v in options.items())))
        if key not in self._cache:
            kwargs = parse_options(command, options)
            self._cache[key] = CALCULATORS[command].function(loaded, **kwargs).summary_si()
        return self._cache[key]


def _metric_problem(metric: str, known: dict[str, Any] | None, where: str) -> Problem:
    if known is None:
        return Problem(where, f"unknown command in metric {metric!r} (expected <command>.<key>, commands: {', '.join(CALCULATORS)})")
    return Problem(where, f"unknown metric {metric!r} (valid: {', '.join(metric.split('.')[0] + '.' + k for k in known)})")


def evaluate(loaded: LoadedSpec, checks: list[tuple[int, Check]], evaluator: Evaluator, source: str) -> list[Outcome]:
    """Outcomes of ``checks`` (index in their file, check) on one spec; bad metrics or options
    are input errors of ``source`` (the spec, or the baseline file)."""
    out, problems = [], []
    for i, c in checks:
        command, _, key = c.metric.partition(".")
        label = f"checks[{i}].metric"
        if command not in CALCULATORS:
            problems.append(_metric_problem(c.metric, None, label))
            continue
        try:
            summary = evaluator.summary(loaded, command, c.options)
        except InputError as exc:
            if exc.source == "vdyn":  # a bad option value of this check
                problems += [Problem(f"checks[{i}].options.{p.key.lstrip('-').removeprefix('options.')}", p.message)
                             for p in exc.problems]
                continue
            raise
        if key not in summary:
            problems.append(_metric_problem(c.metric, summary, label))
            continue
        value = summary[key]
        ok = passes(c, value)
        shown = "null" if value is None else (value if isinstance(value, str) else f"{value:.6g}")
        out.append(Outcome(loaded.source, loaded.name, c.metric, value, expected_text(c), ok,
                           "" if ok else f"{c.metric} = {shown}, expected {expected_text(c)}"))
    if problems:
        raise InputError(source, problems)
    return out


def load_baseline(path: str) -> list[Check]:
    from pydantic import TypeAdapter, ValidationError

    from vdyn.spec.loader import problems_from

    data = parse_toml(read_source(path), path)
    unknown = [k for k in data if k != "checks"]
    if unknown:
        raise InputError(path, [Problem(k, "unknown key (a baseline holds only [[checks]])") for k in unknown])
    try:
        checks = TypeAdapter(list[Check]).validate_python(data.get("checks", []))
    except ValidationError as exc:
        raise InputError(path, [Problem("checks" + p.key if p.key.startswith("[") else f"checks.{p.key}", p.message)
                                for p in problems_from(exc)]) from None
    for i, c in enumerate(checks):
        if c.spec is None and c.vehicle is None:
            raise InputError(path, [Problem(f"checks[{i}]", 'names no spec (expected spec = "path" or vehicle = "name")')])
    return checks


def _same_path(a: str, b: str) -> bool:
    return a == b or (a != "-" and b != "-" and os.path.normpath(os.path.abspath(a)) == os.path.normpath(os.path.abspath(b)))


def run_checks(specs: list[str], overrides: list[str], baseline: str | None, junit: str | None, fmt: str) -> int:
    """Evaluate every check; render the outcomes; return the exit code (0 pass, 1 a failure)."""
    from vdyn.render import render

    loaded = [load_spec(s, overrides) for s in specs]
    base = load_baseline(baseline) if baseline else []
    used = [False] * len(base)
    evaluator = Evaluator()
    outcomes: list[Outcome] = []
    for spec in loaded:
        outcomes += evaluate(spec, list(enumerate(spec.spec.checks)), evaluator, spec.source)
        mine = [i for i, c in enumerate(base) if (c.spec and _same_path(c.spec, spec.source)) or
                (c.vehicle is not None and c.vehicle == spec.name)]
        for i in mine:
            used[i] = True
        if mine:
            outcomes += evaluate(spec, [(i, base[i]) for i in mine], evaluator, baseline)
    stray = [i for i, u in enumerate(used) if not u]
    if stray:
        raise InputError(baseline, [Problem(f"checks[{i}]", f"names a spec not given on the command line ({base[i].spec or base[i].vehicle})")
                                    for i in stray])
    render([_as_result(outcomes)], fmt, "si")
    if junit:
        write_junit(outcomes, junit)
    failed = sum(not o.passed for o in outcomes)
    if fmt == "table":
        sys.stdout.write(f"{len(outcomes) - failed} passed, {failed} failed\n")
    return 1 if failed else 0


def _as_result(outcomes: list[Outcome]) -> Result:
    columns = [Column("spec", "text"), Column("vehicle", "text"), Column("metric", "text"), Column("value", "text"),
               Column("expected", "text"), Column("result", "text")]
    rows = [[o.spec, o.vehicle, o.metric, o.value if isinstance(o.value, str) or o.value is None else float(o.value),
             o.expected, "PASS" if o.passed else "FAIL"] for o in outcomes]
    failed = sum(not o.passed for o in outcomes)
    summary = [(Column("checks", "number"), len(outcomes)), (Column("failed", "number"), failed)]
    return Result("check", "all specs", "-", summary, columns, rows)


def write_junit(outcomes: list[Outcome], path: str) -> None:
    """JUnit XML: one testsuite per spec, one testcase per check, failures with the message."""
    from xml.etree import ElementTree as ET

    root = ET.Element("testsuites", name="vdyn check", tests=str(len(outcomes)),
                      failures=str(sum(not o.passed for o in outcomes)))
    by_spec: dict[str, list[Outcome]] = {}
    for o in outcomes:
        by_spec.setdefault(o.spec, []).append(o)
    for spec, items in by_spec.items():
        suite = ET.SubElement(root, "testsuite", name=spec, tests=str(len(items)),
                              failures=str(sum(not o.passed for o in items)))
        for o in items:
            case = ET.SubElement(suite, "testcase", classname=o.vehicle, name=f"{o.metric} {o.expected}")
            if not o.passed:
                ET.SubElement(case, "failure", message=o.message, type="CheckFailed").text = o.message
    ET.indent(root)
    try:
        ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    except OSError as exc:
        raise InputError(path, [Problem("", f"cannot write the file ({exc.strerror or exc})")]) from None


def snapshot_toml(specs: list[str], overrides: list[str], rel_tolerance: float, commands: list[str] | None) -> str:
    """[[checks]] pinning every summary metric of the chosen calculators (default: all that run)."""
    import tomli_w

    chosen = commands or list(CALCULATORS)
    unknown = [c for c in chosen if c not in CALCULATORS]
    if unknown:
        raise InputError("--commands", [Problem("", f"unknown command {c!r} (expected one of {', '.join(CALCULATORS)})") for c in unknown])
    entries = []
    for source in specs:
        loaded = load_spec(source, overrides)
        for command in chosen:
            try:
                summary = CALCULATORS[command].function(loaded).summary_si()
            except InputError:
                if commands:  # asked for explicitly: say why it cannot run
                    raise
                continue
            for key, value in summary.items():
                entry: dict[str, Any] = {"spec": source, "metric": f"{command}.{key}"}
                if value is None:
                    continue  # null cannot be pinned
                if isinstance(value, str):
                    entry["equals"] = value
                elif value == 0 or not math.isfinite(value):
                    entry |= {"value": float(value), "tolerance": 1e-12}
                else:
                    entry |= {"value": float(value), "rel_tolerance": rel_tolerance}
                entries.append(entry)
    header = "# vdyn snapshot: a baseline for `vdyn check SPEC... --baseline FILE`\n"
    return header + tomli_w.dumps({"checks": entries})
