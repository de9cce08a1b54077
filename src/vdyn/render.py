"""One renderer for every command: a text table that fits the terminal, CSV or JSON Lines,
in SI or US units."""

from __future__ import annotations

import csv
import dataclasses
import io
import itertools
import json
import math
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, Literal, TextIO

import numpy as np

from vdyn.errors import one_line
from vdyn.resolution import resolution_decimals
from vdyn.result import NUMERIC_KINDS, Column, ColumnRows, Exact, Result, SweepResult
from vdyn.units import QUANTITIES

#: Points formatted at once (bounds the memory of a large sweep's text)
CHUNK = 20_000
_NULL = {"csv": "", "json": "null", "table": "—"}


def _six_digits(x: np.ndarray) -> np.ndarray:
    """Each finite ``v`` rounded to 6 significant digits as Python rounds it,
    ``float(f"{v:.6g}") + 0.0`` (no -0.0), computed on the whole array.

    ``m = rint(|v|·10^k)`` with ``k = 5 - floor(log10|v|)`` is the 6-digit mantissa and
    ``m / 10^k`` (or ``m · 10^-k``) the nearest float to it (one correctly rounded operation
    of exact operands for ``|k| <= 22``). Where that does not hold, or ``|v|·10^k`` lies
    within 1e-6 of a rounding tie (its error is below 1e-9), or ``log10`` was one off, Python
    rounds that value instead, so the digits are always Python's.
    """
    ax = np.abs(x)
    with np.errstate(divide="ignore"):
        k = 5.0 - np.floor(np.log10(np.where(ax > 0, ax, 1.0)))
    scale = 10.0 ** np.minimum(np.abs(k), 22.0)
    up = k >= 0
    with np.errstate(over="ignore", invalid="ignore"):  # |k| > 22 is recomputed below
        s = np.where(up, ax * scale, ax / scale)
        m = np.rint(s)
        y = np.copysign(np.where(up, m / scale, m * scale), x) + 0.0
        odd = (ax > 0) & ((np.abs(k) > 22) | (m < 1e5) | (m >= 1e6) | (np.abs(s - np.floor(s) - 0.5) < 1e-6))
    for i in np.flatnonzero(odd).tolist():
        y[i] = float(f"{x[i]:.6g}") + 0.0
    return y


def _repr_six_digits(x: np.ndarray) -> list[str]:
    """``repr(float(f"{v:.6g}"))`` of each finite ``v`` (no -0.0), from one ``%`` operation.

    That float's ``repr`` has the 6 digits of ``f"{v:.6g}"`` (15 significant digits tell
    doubles apart, so no shorter text reads back as it), laid out by ``repr``'s rules, which
    differ from ``%g``'s only for a whole number below 10^16: ``100.0`` and ``1234560.0``,
    not ``100`` and ``1.23456e+06``. A subnormal number (below 2.2e-308, with fewer digits of
    its own) is written by Python one at a time.
    """
    text = ("%.6g\0" * x.size % tuple(x.tolist())).split("\0")[:-1]
    y = _six_digits(x)
    whole = np.flatnonzero((y == np.floor(y)) & (np.abs(y) < 1e16))
    if whole.size:
        for i, t in zip(whole.tolist(), ("%d.0\0" * whole.size % tuple(y[whole].tolist())).split("\0"), strict=False):
            text[i] = t
    for i in np.flatnonzero((x != 0) & (np.abs(x) < np.finfo(float).tiny)).tolist():
        text[i] = repr(float(f"{x[i]:.6g}"))
    return text


def format_numbers(values: Any, kind: str, units: str = "si", style: str = "csv", exact: bool = False) -> list[str]:
    """The text of each SI number of ``values`` (None or NaN: not finite) in the display unit
    of ``kind`` (:data:`vdyn.units.QUANTITIES`): the one number formatter of every output.

    ``style`` "csv" and "json": 6 significant digits, written as Python writes that float
    (``repr(float(f"{v:.6g}"))``: ``0.5``, ``100.0``, ``1.5e-05``), a count as an integer;
    ``exact``: the float itself, ``repr(v)`` (every digit that tells it from its neighbours:
    it reads back as the same float); not finite: empty (CSV) or ``null`` (JSON). "table":
    people's text (thousands separators, 3 significant decimals), "—" where not finite.
    """
    size = QUANTITIES[kind].display(units).size
    shown = np.asarray(values, dtype=float).ravel()
    if size != 1.0:
        shown = shown / size
    finite = np.isfinite(shown)
    if kind == "count":
        text = [str(int(v)) for v in np.where(finite, shown, 0.0).tolist()]
    elif style == "table":
        text = table_numbers(shown, resolution_decimals(kind, units))
    elif exact:
        text = ("%r\0" * shown.size % tuple(np.where(finite, shown, 0.0).tolist())).split("\0")[:-1]
    else:
        text = _repr_six_digits(np.where(finite, shown, 0.0) + 0.0)
    if not finite.all():
        null = _NULL[style]
        for i in np.flatnonzero(~finite).tolist():
            text[i] = null
    return text


def _text(value: Any, style: str) -> str:
    """A value of a text or flag column (a text, boolean, None, or a number: an
    :class:`Exact` one in full, any other to 6 digits) as a CSV cell, JSON value or table cell."""
    if style == "table":
        return _pretty(value)
    if value is None:
        return _NULL[style]
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        if style == "json":
            return json.dumps(value)
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator="\n").writerow([value, ""])
        return buffer.getvalue()[:-2]
    if isinstance(value, int):
        return str(value)
    if isinstance(value, list):  # a list of numbers: a JSON array, else the numbers joined
        numbers = format_numbers(value, "number", style="json" if style == "json" else "csv")
        return "[" + ", ".join(numbers) + "]" if style == "json" else _text(" ".join(numbers), style)
    if isinstance(value, Exact):
        return repr(float(value)) if math.isfinite(value) else _NULL[style]
    return format_numbers([value], "number", style=style)[0]


def cells(column: Column, values: Any, units: str, style: str) -> list[str]:
    """The text of each value of one column (SI) in ``style`` ("csv", "json", "table")."""
    if column.kind in NUMERIC_KINDS:
        return format_numbers(values, column.kind, units, style, column.exact)
    known: dict[Any, str] = {}
    out = []
    for v in values:
        if isinstance(v, list):  # (unhashable: not cached)
            out.append(_text(v, style))
            continue
        key = (type(v), v)
        if key not in known:
            known[key] = _text(v, style)
        out.append(known[key])
    return out


def _pretty(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, list):
        return ", ".join(_pretty(x) for x in value)
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, str):
        return one_line(value)
    if isinstance(value, int):
        return str(value)
    x = float(value)
    if not math.isfinite(x):
        return "—"
    if x == 0:
        return "0"
    d = given_decimals(np.array([x]))
    if d is not None:
        return f"{x:,.{d}f}"
    mag = math.floor(math.log10(abs(x)))
    decimals = max(0, 3 - mag) if mag < 3 else 0
    text = f"{x:,.{min(decimals, 6)}f}"
    return "0" if text.lstrip("-").strip("0.,") == "" else text  # -0.0000 -> 0


#: Decimals and significant digits a value may have and still be one the user wrote (echoed
#: as given): a computed value has a double's 16
GIVEN_DECIMALS, GIVEN_DIGITS = 4, 6


def given_decimals(values: np.ndarray) -> int | None:
    """The fewest decimals (0 to :data:`GIVEN_DECIMALS`) that write every value of ``values``
    exactly (to 1e-9 of it: a unit conversion's last bits) in at most :data:`GIVEN_DIGITS`
    significant digits, or None: the values are not all short decimals such as a user's
    ``--ay 0.1`` or ``--speeds 0:200:10``."""
    for d in range(GIVEN_DECIMALS + 1):
        if np.all(np.abs(values - np.round(values, d)) <= 1e-9 * np.maximum(1.0, np.abs(values))):
            digits = max(len(f"{abs(v):.{d}f}".replace(".", "").lstrip("0")) for v in values.tolist())
            return d if digits <= GIVEN_DIGITS else None
    return None


def column_decimals(values: np.ndarray, resolution: int | None = None) -> int:
    """One decimal count for a table column of finite display values, so that its decimal
    points align: the values' own when they are all short decimals (the user's, as given),
    else enough for four significant digits of the largest (none from 1000 up), at most 6;
    with the ``resolution`` of the column's quantity (its decimals,
    :func:`vdyn.resolution.resolution_decimals`) never more than it, and more (up to it) where
    two different values would otherwise print alike."""
    d = given_decimals(values)
    if d is not None:
        return d
    largest = float(np.max(np.abs(values)))
    d = min(6, max(0, 3 - math.floor(math.log10(largest)))) if largest > 0 else 0
    if resolution is None:
        return d
    d = min(d, resolution)
    distinct = np.unique(values)
    while d < resolution and np.unique(np.round(distinct, d)).size < distinct.size:
        d += 1
    return d


def table_numbers(shown: np.ndarray, resolution: int | None = None) -> list[str]:
    """A table column's numbers (display units) with one decimal count
    (:func:`column_decimals`, within the quantity's ``resolution`` decimals), thousands
    separated, "—" where not finite, never ``-0``."""
    finite = np.isfinite(shown)
    if not finite.any():
        return ["—"] * shown.size
    d = column_decimals(shown[finite], resolution)
    zero = f"{0.0:,.{d}f}"
    text = []
    for v, ok in zip(shown.tolist(), finite.tolist(), strict=True):
        if not ok:
            text.append("—")
            continue
        s = f"{v:,.{d}f}"
        text.append(zero if s.lstrip("-") == zero else s)
    return text


def _cell(column: Column, value: Any, units: str) -> str:
    """One value's table cell."""
    return cells(column, [value], units, "table")[0]


def _label(column: Column, units: str) -> str:
    label = QUANTITIES[column.kind].display(units).label
    text = column.heading
    return f"{text} [{label}]" if label else text


def as_sweep(result: Result | SweepResult) -> SweepResult:
    """A one-off result as a sweep of one point (its numbers as arrays), so that a one-off and
    a sweep are written by the same code."""
    if isinstance(result, SweepResult):
        return result

    def numbers(values: list[Any]) -> np.ndarray:
        return np.array([np.nan if v is None else float(v) for v in values], dtype=float)

    def column(c: Column, values: list[Any]) -> Any:
        return numbers(values) if c.kind in NUMERIC_KINDS else values

    def numbers_of(c: Column, values: Any) -> Any:
        return np.asarray(values, dtype=float) if c.kind in NUMERIC_KINDS else list(values)

    if isinstance(result.rows, ColumnRows):  # a large table, held as its columns
        rows = [numbers_of(c, x) for c, x in zip(result.columns, result.rows.columns, strict=True)]
    else:
        rows = [column(c, [row[j] for row in result.rows]) for j, c in enumerate(result.columns)]
    return SweepResult(
        result.command,
        result.vehicle,
        result.source,
        1,
        [(c, column(c, [v])) for c, v in result.entries],
        result.columns,
        rows,
        len(result.rows),
        [(True, note) for note in result.notes],
        [(c, column(c, [v])) for c, v in result.context],
    )


class _Line:
    """A line of literal texts and fields, each field a column of cells, one per line."""

    def __init__(self) -> None:
        self.parts: list[Any] = [""]  # literal texts (str) and fields (list[str]), alternating

    def text(self, text: str) -> None:
        if isinstance(self.parts[-1], str):
            self.parts[-1] += text
        else:
            self.parts.append(text)

    def cells(self, cells: list[str]) -> None:
        if not isinstance(self.parts[-1], str):
            self.parts.append("")
        self.parts.append(cells)

    def lines(self, count: int) -> str:
        """The text of ``count`` lines, each ending in a newline."""
        self.text("\n")
        fields = [p for p in self.parts if not isinstance(p, str)]
        if not fields:
            return self.parts[0] * count
        assert all(len(f) == count for f in fields)
        columns = [itertools.repeat(p) if isinstance(p, str) else p for p in self.parts]
        return "".join(map("".join, zip(*columns, strict=False)))  # the literals repeat without end


def _row_cells(r: SweepResult, c: Column, v: Any, start: int, stop: int, units: str, style: str) -> list[str]:
    """A row column's cells for points start:stop, point by point and row by row within."""
    if _varies(v):
        return cells(c, v[start:stop].ravel(), units, style)
    return _constant_cells(c, v, units, style) * (stop - start)


def _varies(v: Any) -> bool:
    """A row column that differs between points: an array (points, rows), not (rows,) or (1, rows)."""
    return isinstance(v, np.ndarray) and v.ndim == 2 and v.shape[0] > 1


def _constant_cells(c: Column, v: Any, units: str, style: str) -> list[str]:
    """The cells of a row column the same at every point: one per row, formatted once."""
    return cells(c, v.ravel() if isinstance(v, np.ndarray) else list(v), units, style)


def _point_cells(r: SweepResult, c: Column, v: Any, start: int, stop: int, units: str, style: str) -> list[str]:
    return cells(c, r.per_point(v)[start:stop], units, style)


def csv_text(r: SweepResult, units: str, many: bool, start: int, stop: int) -> tuple[list[str], str]:
    """(header, lines) of points start:stop: a line per point and row (the summary as the row
    of a result without rows), a leading ``vehicle`` column when ``many``."""
    n = stop - start
    if r.columns:
        nrows = r.nrows
        row_columns = [
            (c, [x for x in _point_cells(r, c, v, start, stop, units, "csv") for _ in range(nrows)])
            for c, v in r.context
        ]
        row_columns += [
            (c, _row_cells(r, c, v, start, stop, units, "csv")) for c, v in zip(r.columns, r.rows, strict=True)
        ]
    else:
        nrows = 1
        row_columns = [(c, _point_cells(r, c, v, start, stop, units, "csv")) for c, v in r.context + r.summary]
    fields = [column for _, column in row_columns]
    if many:
        fields.insert(0, [_text(r.vehicle, "csv")] * (n * nrows))
    header = (["vehicle"] if many else []) + [c.key(units) for c, _ in row_columns]
    lines = "\n".join(map(",".join, zip(*fields, strict=True)))
    return header, lines + "\n" if lines else ""


def _object(line: _Line, entries: list[tuple[str, Any]]) -> None:
    """``{"key": value, ...}`` with a value a literal text or a column of cells; a key given
    twice keeps its first place and its last value (as a dict does)."""
    merged = dict(entries)
    line.text("{")
    for j, key in enumerate(merged):
        line.text((", " if j else "") + json.dumps(key) + ": ")
        value = merged[key]
        if isinstance(value, str):
            line.text(value)
        else:
            line.cells(value)
    line.text("}")


def json_text(r: SweepResult, units: str, start: int, stop: int) -> str:
    """The JSON Lines of points start:stop: one object per point (:meth:`Result.to_dict`)."""
    n = stop - start
    line = _Line()
    line.text(
        f'{{"command": {json.dumps(r.command)}, "vehicle": {json.dumps(r.vehicle)}, '
        f'"source": {json.dumps(r.source)}, "units": {json.dumps(units)}, "summary": '
    )
    _object(line, [(c.key(units), _point_cells(r, c, v, start, stop, units, "json")) for c, v in r.summary])
    context = [(c.key(units), _point_cells(r, c, v, start, stop, units, "json")) for c, v in r.context]
    line.text(', "rows": [')
    columns: list[tuple[Any, Any]] = [
        (v[start:stop].ravel(), None) if _varies(v) else (None, _constant_cells(c, v, units, "json"))
        for c, v in zip(r.columns, r.rows, strict=True)
    ]
    for row in range(r.nrows):
        line.text(", " if row else "")
        entries: list[tuple[str, Any]] = list(context)
        for c, (varying, constant) in zip(r.columns, columns, strict=True):
            here = cells(c, varying[row :: r.nrows], units, "json") if constant is None else constant[row]
            entries.append((c.key(units), here))
        _object(line, entries)
    line.text("]")
    if r.context:
        line.text(', "sweep": ')
        _object(line, context)
    dumped: dict[tuple[str, ...], str] = {}
    notes = []
    for t in map(tuple, r.point_notes(start, stop)):
        if t not in dumped:
            dumped[t] = json.dumps(list(t))
        notes.append(dumped[t])
    line.text(', "notes": ')
    line.cells(notes)
    line.text("}")
    return line.lines(n)


def as_json(result: Result, units: str) -> dict[str, Any]:
    """The object ``--format json`` prints for a one-off result: its line, read back."""
    return json.loads(json_text(as_sweep(result), units, 0, 1))


def write_bytes(out: TextIO, data: bytes) -> None:
    """Write UTF-8 ``data`` to the text stream ``out``: straight to its byte stream where it
    offers one (``write_bytes``, as the CLI's stdout does: a large sweep is not decoded and
    encoded again), else as text."""
    raw = getattr(out, "write_bytes", None)
    if raw is not None:
        raw(data)
    else:
        out.write(data.decode())


def _chunks(r: SweepResult) -> Iterator[tuple[int, int]]:
    per = max(1, CHUNK // max(r.nrows, 1))
    for start in range(0, r.points, per):
        yield start, min(start + per, r.points)


def _csv_parts(r: SweepResult) -> Iterator[tuple[SweepResult, int, int]]:
    """(result, start, stop): the points of ``r`` in chunks of about :data:`CHUNK` lines; a
    one-point result with more rows than that (``vdyn tire --points``) in slices of its rows,
    so that the text of a large table is never held at once."""
    if r.points != 1 or r.nrows <= CHUNK or r.context or not r.columns:
        for start, stop in _chunks(r):
            yield r, start, stop
        return

    def rows_of(v: Any, start: int, stop: int) -> Any:
        if isinstance(v, np.ndarray):
            return v.reshape(-1)[start:stop]
        return v[start:stop]

    for start in range(0, r.nrows, CHUNK):
        stop = min(start + CHUNK, r.nrows)
        rows = [rows_of(v, start, stop) for v in r.rows]
        yield dataclasses.replace(r, rows=rows, nrows=stop - start), 0, 1


def write_json(results: Sequence[Result | SweepResult], units: str, out: TextIO) -> None:
    for result in results:
        r = as_sweep(result)
        for start, stop in _chunks(r):
            write_bytes(out, json_text(r, units, start, stop).encode())


def write_notes(results: Sequence[Result | SweepResult], err: TextIO | None = None, color: bool | None = None) -> None:
    """Each note once per vehicle, one line each, on stderr (never in the table or CSV);
    ``color`` (the table format's, not None) dims them on a terminal (through rich). On a
    terminal a note longer than its width is wrapped at spaces, its further lines indented
    two spaces (the terminal would break it inside a word); a pipe or file gets one line."""
    err = err or sys.stderr
    seen: set[tuple[str, str]] = set()
    lines = []
    width = terminal_width(err) if _isatty(err) else None
    for r in results:
        for note in r.notes:
            if (r.vehicle, note) not in seen:
                seen.add((r.vehicle, note))
                line = one_line(f"note: {' '.join(r.vehicle.split())}: {' '.join(note.split())}")
                lines += _wrapped(line, width)
    try:
        if color is not None and lines and styled(err, color):
            write_blocks(err, [(line[:-1], "dim") for line in lines], color)
        else:
            err.write("".join(lines))
        err.flush()
    except (OSError, ValueError, AttributeError):
        pass  # stderr closed or full: the notes are information, the results still stand


def _wrapped(line: str, width: int | None) -> list[str]:
    """``line`` as lines of at most ``width`` characters (None: as it is), each ending in a
    newline: broken at spaces only (a word longer than the width stays whole)."""
    if width is None or len(line) <= width:
        return [line + "\n"]
    import textwrap

    parts = textwrap.wrap(line, width, subsequent_indent="  ", break_long_words=False, break_on_hyphens=False)
    return [part + "\n" for part in parts]


def write_csv(
    results: Sequence[Result | SweepResult],
    units: str,
    out: TextIO,
    err: TextIO | None = None,
    many: bool | None = None,
) -> None:
    """Rows with a header; a leading ``vehicle`` column when several SPECs were given."""
    if not results:
        return
    if many is None:
        many = len({(r.source, r.vehicle) for r in results}) > 1
    header_written = None
    for result in results:
        r = as_sweep(result)
        for part, start, stop in _csv_parts(r):
            header, text = csv_text(part, units, many, start, stop)
            if header != header_written:
                buffer = io.StringIO()
                csv.writer(buffer, lineterminator="\n").writerow(header)
                text = buffer.getvalue() + text
                header_written = header
            write_bytes(out, text.encode())
    write_notes(results, err)


# ---- plain-text tables that fit the terminal -------------------------------------------------

GAP = "  "
RULE = "─"


@dataclass
class GridColumn:
    """One column of a text table: header, cells (already formatted), alignment and, for a
    terminal, each cell's rich style ("" none)."""

    header: str
    cells: list[str]
    right: bool = True
    styles: list[str] | None = None

    def style(self, row: int) -> str:
        return self.styles[row] if self.styles else ""

    def width(self) -> int:
        words = [len(w) for w in self.header.split()] or [0]
        # at least the longest header word, and up to 12 columns of header: fewer header lines
        return max([max(words), min(len(self.header), 12), *(len(c) for c in self.cells), 1])


def terminal_width(out: TextIO, wide: bool = False) -> int | None:
    """Columns to fit: the terminal's (COLUMNS first) on a tty, else COLUMNS or 80; None = --wide."""
    import os
    import shutil

    if wide:
        return None
    if _isatty(out):
        return max(20, shutil.get_terminal_size((80, 24)).columns)
    env = os.environ.get("COLUMNS", "")
    return max(20, int(env)) if env.isdigit() and int(env) > 0 else 80


def _isatty(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def styled(stream: Any, color: bool = True) -> bool:
    """Whether text for ``stream`` gets styles (bold, dim, colours): only on a terminal, and
    never with ``--no-color`` (``color`` False) or a non-empty ``NO_COLOR`` (no-color.org)."""
    import os

    return color and not os.environ.get("NO_COLOR") and _isatty(stream)


@dataclass
class Grid:
    """A table to lay out (:func:`grid`): its columns, the width to fit, the key columns each
    column group repeats, and whether it has a header."""

    columns: list[GridColumn]
    width: int | None
    keys: int = 1
    header: bool = True


def _groups(columns: list[GridColumn], width: int | None, keys: int) -> tuple[list[int], list[int], list[list[int]]]:
    """(widths, key column indices, groups of the other columns' indices): when the table is
    wider than ``width`` the columns after the key columns are split into groups that fit,
    each shown with the key columns."""
    widths = [c.width() for c in columns]
    key_idx = list(range(min(keys, len(columns))))
    rest = list(range(len(key_idx), len(columns)))
    groups: list[list[int]] = []
    base = sum(widths[i] for i in key_idx) + len(GAP) * max(0, len(key_idx) - 1)
    current: list[int] = []
    used = base
    for j in rest:
        extra = widths[j] + (len(GAP) if (current or key_idx) else 0)
        if current and width is not None and used + extra > width:
            groups.append(current)
            current, used = [], base
            extra = widths[j] + (len(GAP) if key_idx else 0)
        current.append(j)
        used += extra
    if current or not groups:
        groups.append(current)
    return widths, key_idx, groups


def _headers(columns: list[GridColumn], idx: list[int], widths: list[int]) -> list[list[str]]:
    """Each column's header lines, wrapped at spaces within its width and padded at the top to
    the group's depth (headers sit on the rule)."""
    import textwrap

    wrapped = [textwrap.wrap(columns[i].header, widths[i], break_on_hyphens=False) or [""] for i in idx]
    depth = max(len(w) for w in wrapped)
    return [[""] * (depth - len(w)) + w for w in wrapped]


def grid(columns: list[GridColumn], width: int | None, keys: int = 1, header: bool = True) -> list[str]:
    """The plain lines of a table (what :func:`write_blocks` prints without styles): no value
    is ever wrapped or cut; column groups that fit ``width``, each repeating the key columns."""
    if not columns:
        return []
    widths, key_idx, groups = _groups(columns, width, keys)
    lines: list[str] = []
    nrows = len(columns[0].cells)
    for g, group in enumerate(groups):
        idx = key_idx + group
        if g:
            lines.append("")
        if header:
            heads = _headers(columns, idx, widths)
            for k in range(len(heads[0])):
                parts = [
                    h[k].rjust(widths[i]) if columns[i].right else h[k].ljust(widths[i])
                    for i, h in zip(idx, heads, strict=True)
                ]
                lines.append(GAP.join(parts).rstrip())
            lines.append(GAP.join(RULE * widths[i] for i in idx))
        cols = [(columns[i].cells, widths[i], columns[i].right) for i in idx]
        for r in range(nrows):
            lines.append(GAP.join(c[r].rjust(w) if right else c[r].ljust(w) for c, w, right in cols).rstrip())
    return lines


def _rich_tables(table: Grid) -> list[Any]:
    """The rich tables of one :class:`Grid`, a table per column group, laid out as
    :func:`grid` lays it out (each column its fixed width, two spaces between columns, the
    header rule under each column): header words bold, cells in their styles."""
    from rich.table import Table
    from rich.text import Text

    columns = table.columns
    if not columns:
        return []
    widths, key_idx, groups = _groups(columns, table.width, table.keys)
    out: list[Any] = []
    for g, group in enumerate(groups):
        idx = key_idx + group
        if g:
            out.append(Text(""))
        t = Table(box=None, show_header=table.header, header_style="", pad_edge=False, padding=(0, 1), show_edge=False)
        heads = _headers(columns, idx, widths) if table.header else [[] for _ in idx]
        for i, head in zip(idx, heads, strict=True):
            justify: Literal["right", "left"] = "right" if columns[i].right else "left"
            text = Text(no_wrap=True, justify=justify)
            for line in head:
                text.append(line, style="bold")
                text.append("\n")
            text.append(RULE * widths[i])
            w = widths[i]
            t.add_column(text, justify=justify, no_wrap=True, width=w, min_width=w, max_width=w)
        for r in range(len(columns[0].cells)):
            t.add_row(*(Text(columns[i].cells[r], style=columns[i].style(r)) for i in idx))
        out.append(t)
    return out


#: A block of table output: a line of text with its style, or a table
Block = tuple[str, str] | Grid


def write_blocks(out: TextIO, blocks: list[Block], color: bool = True) -> None:
    """Print ``blocks`` (text lines and tables): through rich, styled, on a terminal
    (:func:`styled`); otherwise the same text without escape codes, laid out by :func:`grid`
    (rich lays out about a thousand rows a second: a pipe of 10⁵ rows took a minute)."""
    style = styled(out, color)
    if not style:
        for block in blocks:
            if isinstance(block, Grid):
                lines = grid(block.columns, block.width, block.keys, block.header)
            else:
                lines = [block[0]]
            out.write("".join(line.rstrip() + "\n" for line in lines))
        return
    from rich.console import Console
    from rich.text import Text

    buffer = io.StringIO()
    console = Console(
        file=buffer,
        width=1_000_000,  # vdyn fits the tables itself (column groups): rich never wraps them
        color_system="standard",
        force_terminal=True,
        highlight=False,
        markup=False,
        emoji=False,
        legacy_windows=False,
        soft_wrap=True,
    )
    for block in blocks:
        if isinstance(block, Grid):
            for renderable in _rich_tables(block):
                console.print(renderable)
        else:
            text, how = block
            console.print(Text(text, style=how))
    out.write(buffer.getvalue())


def _summary_grid(r: Result, units: str, width: int | None) -> Grid:
    labels = GridColumn("", [_label(c, units) for c, _ in r.entries], right=False)
    values = GridColumn("", [_cell(c, v, units) for c, v in r.entries])
    return Grid([labels, values], width, header=False)


def _empty(values: list[Any]) -> bool:
    """A column with no value on any row (None or not finite everywhere)."""
    return all(v is None or (isinstance(v, float) and not math.isfinite(v)) for v in values)


def _row_grid(r: Result, units: str) -> list[GridColumn]:
    """The row table's columns, leaving out those empty on every row (CSV and JSON keep them)."""
    columns = []
    for j, c in enumerate(r.columns):
        values = [row[j] for row in r.rows]
        if j and _empty(values):
            continue
        columns.append(GridColumn(_label(c, units), cells(c, values, units, "table"), right=c.kind != "text"))
    return columns


def _same_rows(results: list[Result]) -> bool:
    """Several results whose row tables share their columns and first column's values."""
    first = results[0]
    return all(
        r.columns
        and [c.key() for c in r.columns] == [c.key() for c in first.columns]
        and [row[0] for row in r.rows] == [row[0] for row in first.rows]
        for r in results
    )


def _compared(results: list[Result], units: str, width: int | None) -> list[Block]:
    """Several specs of one command: the vehicles numbered, one summary table with a column per
    vehicle (a row per metric), then the rows, each quantity's values of the vehicles next to
    each other where the row tables share their first column, else one row table per vehicle."""
    blocks: list[Block] = [(f"{results[0].command}:", "bold")]
    blocks += [(f"  {i} = {one_line(r.vehicle)}", "") for i, r in enumerate(results, 1)]
    metrics: dict[str, Column] = {}
    for r in results:
        for c, _ in r.entries:
            metrics.setdefault(c.key(), c)
    if metrics:
        summary = [GridColumn("", [_label(c, units) for c in metrics.values()], right=False)]
        given = [{c.key(): v for c, v in r.entries} for r in results]
        # a metric's values of the vehicles formatted together: one decimal count per row
        by_metric = [cells(c, [g.get(k) for g in given], units, "table") for k, c in metrics.items()]
        for i in range(len(results)):
            summary.append(GridColumn(str(i + 1), [texts[i] for texts in by_metric]))
        blocks += [("", ""), Grid(summary, width)]
    if not any(r.columns for r in results):
        return blocks
    if not _same_rows(results):
        for i, r in enumerate(results, 1):
            if r.columns:
                blocks += [("", ""), (f"{i} = {one_line(r.vehicle)}", "bold"), Grid(_row_grid(r, units), width)]
        return blocks
    lead = results[0].columns[0]
    leading = cells(lead, [row[0] for row in results[0].rows], units, "table")
    table = [GridColumn(_label(lead, units), leading, right=lead.kind != "text")]
    for j, c in enumerate(results[0].columns[1:], 1):
        if all(_empty([row[j] for row in r.rows]) for r in results):
            continue
        for i, r in enumerate(results, 1):
            values = [row[j] for row in r.rows]
            table.append(
                GridColumn(f"{i}: {_label(c, units)}", cells(c, values, units, "table"), right=c.kind != "text")
            )
    blocks += [("", ""), Grid(table, width)]
    return blocks


def _sweep_summaries(results: list[Result], units: str, width: int | None) -> list[Block]:
    """After a sweep's points: per spec one table of the summary metrics, a row per point,
    the swept values leading."""
    blocks: list[Block] = []
    groups: dict[tuple[str, str], list[Result]] = {}
    for r in results:
        if r.context:
            groups.setdefault((r.source, r.vehicle), []).append(r)
    for (_, vehicle), points in groups.items():
        if len(points) < 2:
            continue
        first = points[0]
        columns = [
            GridColumn(_label(c, units), cells(c, [dict(p.context).get(c) for p in points], units, "table"))
            for c, _ in first.context
        ]
        for k, (c, _) in enumerate(first.entries):
            values = [p.entries[k][1] if k < len(p.entries) else None for p in points]
            columns.append(GridColumn(_label(c, units), cells(c, values, units, "table"), right=c.kind != "text"))
        title = f"{one_line(vehicle)} — {first.command}: the summary at each of the {len(points)} points"
        blocks += [("", ""), (title, "bold"), Grid(columns, width, keys=len(first.context))]
    return blocks


def table_blocks(results: list[Result], units: str, width: int | None) -> list[Block]:
    """People's output as blocks: per result a title, the summary, then the rows in column
    groups that fit ``width`` (None: one table); several specs compared (:func:`_compared`);
    a sweep closed by its summary per point (:func:`_sweep_summaries`)."""
    if len(results) > 1 and len({r.command for r in results}) == 1 and not any(r.context for r in results):
        return _compared(results, units, width)
    blocks: list[Block] = []
    for n, r in enumerate(results):
        title = f"{one_line(r.vehicle)} — {r.command}"
        if r.context:
            title += "  (" + ", ".join(f"{_label(c, units)} = {_cell(c, v, units)}" for c, v in r.context) + ")"
        if n:
            blocks.append(("", ""))
        blocks += [(title, "bold"), _summary_grid(r, units, width)]
        if r.columns:
            blocks += [("", ""), Grid(_row_grid(r, units), width)]
    return blocks + _sweep_summaries(results, units, width)


def write_table(
    results: list[Result],
    units: str,
    out: TextIO | None = None,
    *,
    wide: bool = False,
    err: TextIO | None = None,
    color: bool = True,
) -> None:
    """People's output (:func:`table_blocks`) through rich; notes to stderr, dim on a terminal."""
    out = out or sys.stdout
    write_blocks(out, table_blocks(results, units, terminal_width(out, wide)), color)
    write_notes(results, err, color=color)


def write_ggv(results: Sequence[Result], out: TextIO, err: TextIO | None = None) -> None:
    """``gg-diagram --format ggv``: the three-column g-g-V table trajectory optimisers read,
    ``v_mps,ax_max_mps2,ay_max_mps2`` (SI, full precision; one block per spec): the speed, the
    largest braking deceleration and the largest lateral acceleration at zero a_x."""
    lines = ["v_mps,ax_max_mps2,ay_max_mps2"]
    for r in results:
        t = r.table
        for v, ax, ay in zip(t["speed"], t["max_braking"], t["max_lateral_acceleration"], strict=True):
            lines.append(",".join("" if not math.isfinite(x) else repr(float(x)) for x in (v, ax, ay)))
    write_bytes(out, ("\n".join(lines) + "\n").encode())
    write_notes(results, err)


def render(
    results: list[Result],
    fmt: str,
    units: str,
    out: TextIO | None = None,
    *,
    many: bool | None = None,
    wide: bool = False,
    color: bool = True,
) -> None:
    out = out or sys.stdout
    if fmt == "json":
        write_json(results, units, out)
    elif fmt == "csv":
        write_csv(results, units, out, many=many)
    elif fmt == "ggv":
        write_ggv(results, out)
    else:
        write_table(results, units, out, wide=wide, color=color)


# ---- terminals that are not UTF-8 ------------------------------------------------------------

#: ASCII spellings of the characters vdyn's output uses, for a stream whose encoding lacks them
ASCII = {
    "—": "-",
    "–": "-",
    "−": "-",
    "─": "-",
    "·": "*",
    "×": "x",
    "÷": "/",
    "…": "...",
    "≤": "<=",
    "≥": ">=",
    "±": "+/-",
    "≈": "~",
    "→": "->",
    "←": "<-",
    "°": "deg",
    "½": "1/2",
    "√": "sqrt",
    "∞": "inf",
    "′": "'",
    "µ": "u",
}
_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺", "0123456789-+")


def ascii_spelling(text: str) -> str:
    """``text`` in ASCII: the spellings of :data:`ASCII`, a run of superscripts as a power
    (``m²`` -> ``m^2``, ``s⁻¹`` -> ``s^-1``), a Greek letter by its name (``ψ`` -> ``psi``), a
    letter without its accents (``é`` -> ``e``), else a ``\\u`` escape."""
    import unicodedata

    out: list[str] = []
    superscript = False
    for ch in text:
        if ch in "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺":
            out.append(("" if superscript else "^") + ch.translate(_SUPERSCRIPTS))
            superscript = True
            continue
        superscript = False
        if ch.isascii():
            out.append(ch)
        elif ch in ASCII:
            out.append(ASCII[ch])
        elif unicodedata.combining(ch):
            continue
        elif unicodedata.name(ch, "").startswith("GREEK"):
            name = unicodedata.name(ch).split(" LETTER ", 1)[-1].split()[0].lower()
            out.append(name.capitalize() if "CAPITAL" in unicodedata.name(ch) else name)
        else:
            plain = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode()
            out.append(plain or (f"\\u{ord(ch):04x}" if ord(ch) <= 0xFFFF else f"\\U{ord(ch):08x}"))
    return "".join(out)


def _ascii_errors(exc: UnicodeError) -> tuple[str, int]:
    """A codec error handler: the characters an encoding lacks, spelled in ASCII."""
    if not isinstance(exc, UnicodeEncodeError):
        raise exc
    return ascii_spelling(exc.object[exc.start : exc.end]), exc.end


def encodable(text: str, encoding: str) -> str:
    """``text`` as a stream in ``encoding`` can write it: what the encoding lacks in the ASCII
    spelling of :func:`ascii_spelling` (a terminal that is not UTF-8 gets ``deg``, ``-``,
    ``^2`` instead of an encoding error)."""
    import codecs

    try:
        text.encode(encoding)
        return text
    except UnicodeEncodeError:
        pass
    try:
        codecs.lookup_error("vdyn-ascii")
    except LookupError:
        codecs.register_error("vdyn-ascii", _ascii_errors)
    return text.encode(encoding, "vdyn-ascii").decode(encoding)
