"""``--sweep KEY=START:STOP:STEP``: in-process parameter sweeps over spec values."""

from __future__ import annotations

import itertools
import re

from vdyn.errors import OptionError, given
from vdyn.result import Column

_SWEEP = re.compile(r"^(?P<key>[A-Za-z0-9_.-]+)=(?P<nums>[-+0-9.eE,:\s]*[0-9.])\s*(?P<unit>\S.*)?$")
MAX_COMBINATIONS = 100_000


def parse_sweep(text: str) -> tuple[str, list[object]]:
    """``mass.cg_height=0.4:0.7:0.1`` or ``mass.cg_height=15:25:5 in`` -> (key, TOML values).

    Bare numbers are SI, as in the spec; with a unit each value becomes a quantity string.
    """
    m = _SWEEP.match(text.strip())
    if not m:
        raise OptionError("sweep", f"not KEY=START:STOP:STEP (given {given(text)}, expected e.g. road.mu=0.3:0.9:0.1)")
    from vdyn.options import parse_range

    numbers = parse_range(m["nums"], "dimensionless", "--sweep")
    unit = (m["unit"] or "").strip()
    return m["key"], [f"{x:.12g} {unit}" if unit else x for x in numbers]


def combinations(sweeps: list[str]) -> list[list[tuple[str, object]]]:
    """The cartesian product of all sweeps, as lists of (key, value) overrides."""
    if not sweeps:
        return [[]]
    axes = [[(key, v) for v in values] for key, values in (parse_sweep(s) for s in sweeps)]
    total = 1
    for axis in axes:
        total *= len(axis)
    if total > MAX_COMBINATIONS:
        raise OptionError("sweep", f"too many combinations ({total}, expected at most {MAX_COMBINATIONS})")
    return [list(combo) for combo in itertools.product(*axes)]


def context_columns(loaded, combo: list[tuple[str, object]]) -> list[tuple[Column, object]]:
    """Leading columns for one combination: the swept values as the validated spec holds them (SI)."""
    from vdyn.spec.reference import dimension_of
    from vdyn.units import output_kind

    out = []
    for key, _ in combo:
        dimension = dimension_of(key)
        kind = output_kind(dimension) if dimension else "number"
        out.append((Column(key.replace(".", "_").replace("-", "_"), kind), loaded.value(key)))
    return out
