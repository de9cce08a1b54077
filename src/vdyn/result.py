"""Calculator results: a summary and rows whose columns declare their quantity kind.

Values are SI floats (or strings, booleans, ``None``); the renderer turns a kind into a
display unit and a key suffix, so no calculator ever formats a number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from vdyn.units import QUANTITIES


class Exact(float):
    """A float the renderer writes at full precision (a ``check`` value compared exactly),
    not rounded to the 6 significant digits of every other output number."""


def finite_or_none(x: Any) -> float | None:
    """A float, or ``None`` where it is not finite: what cannot be computed is null, never NaN."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class Column:
    """A named quantity: ``name`` without unit suffix, ``kind`` a key of :data:`vdyn.units.QUANTITIES`."""

    name: str
    kind: str = "number"

    def key(self, units: str = "si") -> str:
        suffix = QUANTITIES[self.kind].display(units).suffix
        return f"{self.name}_{suffix}" if suffix else self.name

    def display(self, value: Any, units: str = "si") -> Any:
        if value is None or self.kind in ("text", "flag"):
            return value
        if self.kind == "count":
            return int(value)
        x = QUANTITIES[self.kind].display(units).from_si(float(value))
        return x if math.isfinite(x) else None


@dataclass
class Result:
    """What a calculator returns for one spec."""

    command: str
    vehicle: str
    source: str
    summary: list[tuple[Column, Any]]
    columns: list[Column]
    rows: list[list[Any]]
    notes: list[str] = field(default_factory=list)  # reasons for nulls, assumptions
    context: list[tuple[Column, Any]] = field(default_factory=list)  # swept values, leading columns
    side_by_side: bool = False  # several specs share the first column: one table, a column group each
    plot_data: dict[str, Any] = field(default_factory=dict)  # SI arrays for --plot, never rendered

    def summary_si(self) -> dict[str, Any]:
        """Summary keyed by SI names (the metric names ``check`` uses)."""
        return {c.key("si"): c.display(v, "si") for c, v in self.summary}


class DeferredSummary(Result):
    """A :class:`Result` whose summary is solved when first read: given as a callable that
    returns the summary list. For a calculator whose summary costs as much as its rows,
    asked by a caller that may not read it (CSV writes the rows only); whoever reads it gets
    the same values, solved then."""

    @property
    def summary(self) -> list[tuple[Column, Any]]:
        value = self.__dict__["_summary"]
        if callable(value):
            value = self.__dict__["_summary"] = value()
        return value

    @summary.setter
    def summary(self, value) -> None:
        self.__dict__["_summary"] = value

    def __getstate__(self):
        self.summary  # noqa: B018 — solved before pickling (the callable is a closure)
        return self.__dict__
