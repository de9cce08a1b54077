"""Sweeps evaluated as arrays: one calculator call for every point, written as CSV or JSON
Lines without building a :class:`~vdyn.result.Result` per point.

A calculator's batch form (``Calculator.batch`` in :mod:`vdyn.commands`) takes a vehicle
whose swept values are arrays of shape (points, 1) and returns a :class:`BatchResult`: its
columns as arrays over (point, row). The writers produce exactly the text of
:func:`vdyn.render.write_csv` and :func:`vdyn.render.write_json` for the per-point results:
each number rounded to 6 significant digits as :func:`vdyn.render._plain` does, then written
as Python writes that float (``repr``), empty (CSV) or null (JSON) where it is not finite.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np

from vdyn.result import Column
from vdyn.units import QUANTITIES

#: Lines formatted at once (bounds the memory of a large sweep).
CHUNK = 20_000
#: Kinds a batch column may hold: numbers (float arrays, NaN = null) or text (str or None).
NUMERIC_KINDS = frozenset(k for k in QUANTITIES if k not in ("text", "flag", "count"))


@dataclass
class BatchResult:
    """What a calculator's batch form returns for every point of a sweep.

    ``summary`` values and ``context`` values: float arrays of shape (points,) (NaN where the
    per-point value is None) or, for a text column, one value for every point or a sequence of
    (points,) values. ``rows``: one entry per column, a float array (points, rows), or for a
    text column a sequence of ``rows`` values the same at every point. ``notes``: (mask over
    points, text) in the order the per-point calculator adds them.
    """

    command: str
    vehicle: str
    source: str
    points: int
    summary: list[tuple[Column, Any]]
    columns: list[Column]
    rows: list[Any]
    nrows: int
    note_masks: list[tuple[Any, str]] = field(default_factory=list)
    context: list[tuple[Column, Any]] = field(default_factory=list)

    @property
    def notes(self) -> list[str]:
        """Each note once, in the order the per-point results first give it (:func:`vdyn.render.write_notes`)."""
        first = []
        for i, (mask, text) in enumerate(self.note_masks):
            m = np.broadcast_to(np.asarray(mask, dtype=bool).ravel(), (self.points,))
            if m.any():
                first.append((int(np.argmax(m)), i, text))
        out: list[str] = []
        for _, _, text in sorted(first):
            if text not in out:
                out.append(text)
        return out

    def point_notes(self, start: int, stop: int) -> list[list[str]]:
        """The notes of each point in ``start:stop``, in the per-point order."""
        n = stop - start
        masks = [np.broadcast_to(np.asarray(m, dtype=bool).ravel(), (self.points,))[start:stop] for m, _ in self.note_masks]
        if not masks:
            return [[] for _ in range(n)]
        code = np.zeros(n, dtype=np.int64)
        for i, m in enumerate(masks):
            code |= m.astype(np.int64) << i
        sets = {c: [t for i, (_, t) in enumerate(self.note_masks) if c >> i & 1] for c in np.unique(code).tolist()}
        return [sets[c] for c in code.tolist()]


# ---- formatting whole columns ---------------------------------------------------------------


def rounded(x: np.ndarray) -> np.ndarray:
    """``float(f"{v:.6g}") + 0.0`` of every finite ``v``, computed with numpy.

    The mantissa is found in floating point; where it lies within 1e-6 of a rounding tie,
    or the exponent is outside the range where powers of ten are exact, the value is
    rounded by Python's formatting instead, so the result is always the same float.
    """
    ax = np.abs(x)
    with np.errstate(all="ignore"):
        e = np.floor(np.log10(ax))
        k = 5.0 - e
        exact = np.abs(k) <= 22
        kk = np.where(exact, k, 0.0)
        p = 10.0 ** np.abs(kk)
        s = np.where(kk >= 0, ax * p, ax / p)
        m = np.rint(s)
        y = np.where(kk >= 0, m / p, m * p)
        bad = ~exact | (ax == 0) | (s < 1e5) | (s >= 999999.5) | (np.abs(s - np.floor(s) - 0.5) < 1e-6)
    y = np.copysign(y, x) + 0.0
    for i in np.flatnonzero(bad).tolist():
        y[i] = float(f"{x[i]:.6g}") + 0.0
    return y


_FIXED, _GENERAL = b"%.1f", b"%.6g"
_NULL = {"csv": (b"%.0s", ""), "json": (b"%.4s", "null")}
_TEXT = b"%-0s"  # "%s", 4 characters wide as every other value's conversion


def number_part(si: np.ndarray, column: Column, units: str, style: str) -> tuple[np.ndarray, np.ndarray]:
    """(conversions, values) of a column of SI numbers: the ``%`` conversion of each cell
    (4 bytes) and the value it formats."""
    shown = np.asarray(si, dtype=float) / QUANTITIES[column.kind].display(units).size
    finite = np.isfinite(shown)
    y = rounded(np.where(finite, shown, 1.0))
    fixed = (y == np.floor(y)) & (np.abs(y) < 1e16)
    null_code, null_value = _NULL[style]
    codes = np.where(finite, np.where(fixed, _FIXED, _GENERAL), null_code)
    values = y.astype(object)
    values[~finite] = null_value
    return codes, values


def _escape(text: str, style: str) -> str:
    if style == "json":
        return json.dumps(text)
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow([text, ""])
    return buffer.getvalue()[:-2]


def text_part(values: list[Any], style: str) -> tuple[np.ndarray, np.ndarray]:
    """(conversions, values) of a column of texts (None: empty or null)."""
    null_code, null_value = _NULL[style]
    cache: dict[Any, str] = {}
    out = np.empty(len(values), dtype=object)
    codes = np.empty(len(values), dtype="S4")
    for i, v in enumerate(values):
        if v is None:
            codes[i], out[i] = null_code, null_value
        else:
            if v not in cache:
                cache[v] = _escape(v, style)
            codes[i], out[i] = _TEXT, cache[v]
    return codes, out


def literal(text: str) -> str:
    return text.replace("%", "%%")


class Template:
    """Lines built column by column: literal text and (conversion, value) parts, formatted by
    one ``%`` operation per chunk."""

    def __init__(self, lines: int):
        self.lines = lines
        self.parts: list[np.ndarray] = []  # (lines, width) uint8
        self.values: list[np.ndarray] = []  # (lines,) object

    def text(self, text: str) -> None:
        if text:
            raw = np.frombuffer(literal(text).encode(), dtype=np.uint8)
            self.parts.append(np.broadcast_to(raw, (self.lines, raw.size)))

    def field(self, codes: np.ndarray, values: np.ndarray) -> None:
        self.parts.append(np.asarray(codes, dtype="S4").view(np.uint8).reshape(self.lines, 4))
        self.values.append(values)

    def render(self) -> str:
        fmt = np.hstack(self.parts).tobytes().decode()
        if not self.values:
            return fmt
        return fmt % tuple(np.stack(self.values, axis=1).ravel().tolist())


def _cell(template: Template, value: Any, column: Column, units: str, style: str) -> None:
    """One cell per line: ``value`` an array over the lines (numbers), or a text per line."""
    if column.kind in NUMERIC_KINDS:
        template.field(*number_part(value, column, units, style))
    else:
        template.field(*text_part(list(value), style))


def _per_point(value: Any, points: int) -> Any:
    """A summary or context value over the points: a float array (points,) or a list of texts."""
    if isinstance(value, np.ndarray) or isinstance(value, float | int) and not isinstance(value, bool):
        return np.broadcast_to(np.asarray(value, dtype=float).ravel(), (points,))
    if isinstance(value, list | tuple):
        return list(value)
    return [value] * points


def csv_chunks(r: BatchResult, units: str, many: bool):
    """(header, text) per chunk of points: the rows of :func:`vdyn.render.write_csv`."""
    cols = [c for c, _ in r.context] + r.columns
    header = (["vehicle"] if many else []) + [c.key(units) for c in cols]
    per = max(1, CHUNK // max(r.nrows, 1))
    context = [(c, _per_point(v, r.points)) for c, v in r.context]
    name = _escape(r.vehicle, "csv") + "," if many else ""
    for start in range(0, r.points, per):
        stop = min(start + per, r.points)
        n = (stop - start) * r.nrows
        t = Template(n)
        t.text(name)
        for j, (c, v) in enumerate(context):
            t.text("," if j else "")
            if isinstance(v, np.ndarray):
                _cell(t, np.repeat(v[start:stop], r.nrows), c, units, "csv")
            else:
                _cell(t, [x for x in v[start:stop] for _ in range(r.nrows)], c, units, "csv")
        for j, (c, v) in enumerate(zip(r.columns, r.rows, strict=True)):
            t.text("," if j or context else "")
            if isinstance(v, np.ndarray):
                _cell(t, np.broadcast_to(v, (r.points, r.nrows))[start:stop].ravel(), c, units, "csv")
            else:
                _cell(t, list(v) * (stop - start), c, units, "csv")
        t.text("\n")
        yield header, t.render()


def _dumps(text: str) -> str:
    return json.dumps(text)


def json_chunks(r: BatchResult, units: str):
    """Text per chunk of points: the lines of :func:`vdyn.render.write_json`."""
    per = max(1, CHUNK // max(r.nrows, 1))
    context = [(c, _per_point(v, r.points)) for c, v in r.context]
    summary = [(c, _per_point(v, r.points)) for c, v in r.summary]
    head = (
        f'{{"command": {_dumps(r.command)}, "vehicle": {_dumps(r.vehicle)}, "source": {_dumps(r.source)}, '
        f'"units": {_dumps(units)}, "summary": {{'
    )

    def put(t: Template, c: Column, v: Any, start: int, stop: int, first: bool, row: int | None = None) -> None:
        t.text(("" if first else ", ") + _dumps(c.key(units)) + ": ")
        if row is not None:
            if isinstance(v, np.ndarray):
                _cell(t, np.broadcast_to(v, (r.points, r.nrows))[start:stop, row], c, units, "json")
            else:
                _cell(t, [v[row]] * (stop - start), c, units, "json")
        elif isinstance(v, np.ndarray):
            _cell(t, v[start:stop], c, units, "json")
        else:
            _cell(t, v[start:stop], c, units, "json")

    for start in range(0, r.points, per):
        stop = min(start + per, r.points)
        t = Template(stop - start)
        t.text(head)
        for j, (c, v) in enumerate(summary):
            put(t, c, v, start, stop, j == 0)
        t.text('}, "rows": [')
        for row in range(r.nrows):
            t.text(", {" if row else "{")
            for j, (c, v) in enumerate(context):
                put(t, c, v, start, stop, j == 0)
            for j, (c, v) in enumerate(zip(r.columns, r.rows, strict=True)):
                put(t, c, v, start, stop, j == 0 and not context, row)
            t.text("}")
        t.text("]")
        if context:
            t.text(', "sweep": {')
            for j, (c, v) in enumerate(context):
                put(t, c, v, start, stop, j == 0)
            t.text("}")
        notes = [json.dumps(n) for n in map(list, r.point_notes(start, stop))]
        t.text(', "notes": ')
        t.field(np.full(stop - start, _TEXT, dtype="S4"), np.asarray(notes, dtype=object))
        t.text("}\n")
        yield t.render()


def unique_keys(r: BatchResult, units: str) -> bool:
    """No JSON object of the result would repeat a key (a dict keeps only the last one)."""
    rows = [c.key(units) for c, _ in r.context] + [c.key(units) for c in r.columns]
    summary = [c.key(units) for c, _ in r.summary]
    return len(set(rows)) == len(rows) and len(set(summary)) == len(summary)


def write_batch_json(r: BatchResult, units: str, out: TextIO) -> None:
    for text in json_chunks(r, units):
        out.write(text)
