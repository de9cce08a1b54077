"""One renderer for every command: rich table, CSV or JSON Lines, in SI or US units."""

from __future__ import annotations

import csv
import json
import math
import sys
from typing import Any, TextIO

from vdyn.result import Column, Result

_UNIT_LABEL = {
    "n": "N", "lbf": "lbf", "m": "m", "in": "in", "kph": "km/h", "mph": "mph", "kpa": "kPa",
    "psi": "psi", "nm": "N·m", "lbf_ft": "lbf·ft", "deg": "deg", "g": "g", "pct": "%",
    "deg_per_g": "deg/g", "n_per_deg": "N/deg", "lbf_per_deg": "lbf/deg", "g_per_deg": "g/deg",
    "per_s": "1/s",
}


def _plain(value: Any) -> Any:
    """A machine value: 6 significant digits, never NaN or infinity."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    x = float(value)
    if not math.isfinite(x):
        return None
    return float(f"{x:.6g}")


def _pretty(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, str):
        return value
    x = float(value)
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    decimals = max(0, 3 - mag) if mag < 3 else 0
    return f"{x:,.{min(decimals, 6)}f}"


def _label(column: Column, units: str) -> str:
    key = column.key(units)
    suffix = key[len(column.name) + 1 :] if key != column.name else ""
    text = column.name.replace("_", " ")
    return f"{text} [{_UNIT_LABEL.get(suffix, suffix)}]" if suffix else text


def _row_columns(result: Result) -> list[Column]:
    return [c for c, _ in result.context] + result.columns


def _row_values(result: Result, row: list[Any]) -> list[Any]:
    return [v for _, v in result.context] + list(row)


def _summary_as_row(result: Result) -> bool:
    return not result.columns


def as_json(result: Result, units: str) -> dict[str, Any]:
    cols = _row_columns(result)
    obj: dict[str, Any] = {
        "command": result.command,
        "vehicle": result.vehicle,
        "source": result.source,
        "units": units,
        "summary": {c.key(units): _plain(c.display(v, units)) for c, v in result.summary},
        "rows": [
            {c.key(units): _plain(c.display(v, units)) for c, v in zip(cols, _row_values(result, row), strict=True)}
            for row in result.rows
        ],
    }
    if result.context:
        obj["sweep"] = {c.key(units): _plain(c.display(v, units)) for c, v in result.context}
    obj["notes"] = list(result.notes)
    return obj


def write_json(results: list[Result], units: str, out: TextIO) -> None:
    for r in results:
        out.write(json.dumps(as_json(r, units), allow_nan=False) + "\n")


def _csv_cell(value: Any) -> Any:
    value = _plain(value)
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return value


def write_csv(results: list[Result], units: str, out: TextIO, err: TextIO | None = None) -> None:
    if not results:
        return
    many = len({(r.source, r.vehicle) for r in results}) > 1
    writer = csv.writer(out, lineterminator="\n")
    header_written = None
    for r in results:
        if _summary_as_row(r):
            cols = [c for c, _ in r.context] + [c for c, _ in r.summary]
            rows = [[v for _, v in r.context] + [v for _, v in r.summary]]
        else:
            cols = _row_columns(r)
            rows = [_row_values(r, row) for row in r.rows]
        header = (["vehicle"] if many else []) + [c.key(units) for c in cols]
        if header != header_written:
            writer.writerow(header)
            header_written = header
        for row in rows:
            cells = [_csv_cell(c.display(v, units)) for c, v in zip(cols, row, strict=True)]
            writer.writerow(([r.vehicle] if many else []) + cells)
        for note in r.notes:
            (err or sys.stderr).write(f"note: {r.vehicle}: {note}\n")


def write_table(results: list[Result], units: str, out: TextIO | None = None) -> None:
    from rich import box
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console(file=out or sys.stdout, highlight=False)
    for r in results:
        if r.columns:  # never truncate a cell: widen past the terminal if the table needs it
            cells = [[_pretty(c.display(v, units)) for c, v in zip(r.columns, row, strict=True)] for row in r.rows]
            need = 0
            for j, c in enumerate(r.columns):
                words = max((len(w) for w in _label(c, units).split()), default=1)
                need += max([words, *(len(row[j]) for row in cells)]) + 3
            console.width = max(console.width, need + 2)
        title = escape(f"{r.vehicle} — {r.command}")
        if r.context:
            title += escape("  (" + ", ".join(f"{_label(c, units)} = {_pretty(c.display(v, units))}" for c, v in r.context) + ")")
        summary = Table(title=title, box=box.SIMPLE_HEAVY, show_header=False, title_justify="left")
        summary.add_column(style="bold")
        summary.add_column(justify="right")
        for c, v in r.summary:
            summary.add_row(escape(_label(c, units)), _pretty(c.display(v, units)))
        console.print(summary)
        if r.columns:
            table = Table(box=box.SIMPLE, title=r.title or None, title_justify="left")
            for j, c in enumerate(r.columns):
                label = _label(c, units)
                width = max([max(len(w) for w in label.split()), *(len(row[j]) for row in cells)])
                table.add_column(escape(label), justify="left" if c.kind == "text" else "right", min_width=width)
            for row in cells:
                table.add_row(*(escape(x) for x in row))
            console.print(table)
        for note in r.notes:
            console.print(f"[dim]note: {escape(note)}[/dim]")
        console.print()


def render(results: list[Result], fmt: str, units: str, out: TextIO | None = None) -> None:
    out = out or sys.stdout
    if fmt == "json":
        write_json(results, units, out)
    elif fmt == "csv":
        write_csv(results, units, out)
    else:
        write_table(results, units, out)
