"""Command-line quantities and ranges, parsed in one place.

A bare number is in the SI display unit of its quantity (m, km/h, kPa, g); a unit may follow.
Ranges are a comma list or ``START:STOP:STEP`` (STOP included when reached), e.g.
``100:700:100psi``, ``0,50,100 km/h``, ``0:0.3:0.01``.
"""

from __future__ import annotations

import math
import re

from vdyn import G0
from vdyn.errors import OptionError, given
from vdyn.quantities import QuantityError, to_si

#: SI factor of the display unit a bare number means, per dimension.
DISPLAY_FACTOR = {
    "length": 1.0,
    "speed": 1 / 3.6,
    "pressure": 1e3,
    "acceleration": G0,
    "angle": math.pi / 180,
    "dimensionless": 1.0,
}
DISPLAY_UNIT = {"length": "m", "speed": "km/h", "pressure": "kPa", "acceleration": "g", "angle": "deg", "dimensionless": ""}

_SPLIT = re.compile(r"^\s*(?P<nums>[-+0-9.,:eE\s]*?[0-9.])\s*(?P<unit>[A-Za-z%°][A-Za-z0-9_/*^.\s°%-]*)?\s*$")
MAX_POINTS = 100_000


def _unit_factor(unit: str | None, dimension: str, option: str, text: str) -> float:
    if not unit:
        return DISPLAY_FACTOR[dimension]
    try:
        return to_si(f"1 {unit}", dimension)
    except QuantityError as exc:
        raise OptionError(option, f"{exc.problem} (given {given(text)}, expected {exc.expected})") from None


def _number(part: str, option: str, text: str) -> float:
    try:
        x = float(part)
    except ValueError:
        raise OptionError(option, f"not a number: {part!r} (given {given(text)})") from None
    if not math.isfinite(x):
        raise OptionError(option, f"not a finite number (given {given(text)})")
    return x


def parse_quantity(text: str, dimension: str, option: str) -> float:
    """One quantity, e.g. ``--radius "100 ft"`` -> SI float."""
    m = _SPLIT.match(text)
    unit_hint = DISPLAY_UNIT[dimension]
    if not m or "," in m["nums"] or ":" in m["nums"]:
        raise OptionError(option, f"not a quantity (given {given(text)}, expected a number, optionally with a unit, e.g. 100 {unit_hint})")
    return _number(m["nums"].strip(), option, text) * _unit_factor(m["unit"], dimension, option, text)


def parse_range(text: str, dimension: str, option: str) -> list[float]:
    """A list or ``START:STOP:STEP`` range -> SI floats."""
    m = _SPLIT.match(text)
    unit_hint = DISPLAY_UNIT[dimension]
    expected = f"a comma list or START:STOP:STEP, optionally with a unit, e.g. 0:100:10 {unit_hint}".rstrip()
    if not m:
        raise OptionError(option, f"not a range (given {given(text)}, expected {expected})")
    nums = m["nums"].replace(" ", "")
    factor = _unit_factor(m["unit"], dimension, option, text)
    if ":" in nums:
        parts = nums.split(":")
        if len(parts) != 3:
            raise OptionError(option, f"not START:STOP:STEP (given {given(text)}, expected {expected})")
        start, stop, step = (_number(p, option, text) for p in parts)
        if step <= 0 or stop < start:
            raise OptionError(option, f"empty range (given {given(text)}, expected STEP > 0 and STOP >= START)")
        count = math.floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1
        if count > MAX_POINTS:
            raise OptionError(option, f"too many points ({count}) (given {given(text)}, expected at most {MAX_POINTS})")
        values = [start + i * step for i in range(count)]
    else:
        values = [_number(p, option, text) for p in nums.split(",") if p != ""]
        if not values:
            raise OptionError(option, f"empty list (given {given(text)}, expected {expected})")
    return [v * factor for v in values]
