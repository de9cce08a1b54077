"""Quantities: unit strings or bare SI numbers, converted to SI floats once, at the boundary.

A unit string is read by vdyn's own grammar (:func:`parse_text`), then converted by one of
two paths that give the same factor:

* **vdyn's own units**: a unit that is exactly one of the kind's units in
  :data:`vdyn.units.QUANTITIES` (its SI unit, factor 1, or a display unit with its SI size;
  for an axle load also the display units of a mass, times standard gravity), or the SI unit
  with a decimal prefix on its first term (``kN``, ``mm``, ``kN/rad``, ``kN*m/rad``, ``MPa``)
  is converted with that factor (:func:`own_unit_factor`). ``tests/test_units.py`` checks
  every such factor against pint's, and the angle rule holds for them by the same test.
* **anything else** goes through pint (:func:`_unit_factor`), imported only then: its import
  and registry take about half a second, four times numpy's start.

So a spec written in bare SI numbers, in prefixed SI units or in vdyn's display units
(``"2100 lbf"``, ``"1150 lbf*ft/deg"``, ``"80 km/h"``, ``"4.5 kN"``, ``"25 cm"``) never
imports pint.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache

from vdyn.units import QUANTITIES, weight_of_mass


class QuantityError(ValueError):
    """A value that is not a quantity of the expected kind.

    ``problem`` says what is wrong ("wrong dimension"), ``expected`` what would be right.
    """

    def __init__(self, problem: str, expected: str = ""):
        super().__init__(problem)
        self.problem = problem
        self.expected = expected


@lru_cache(maxsize=1)
def _registry():
    import pint

    return pint.UnitRegistry()


_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")

#: Longest quantity string accepted, and the largest integer power in one.
MAX_LENGTH = 100
MAX_EXPONENT = 4

_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)|(?P<name>%|°\w*|[^\W\d]\w*)"
    r"|(?P<pow>\*\*|\^)|(?P<op>[*/·])|(?P<sign>[-+]))"
)


@dataclass(frozen=True)
class Parsed:
    """A quantity string read by the grammar: a number and a unit of (name, power) terms."""

    number: float
    units: tuple[tuple[str, int], ...]


def parse_text(text: str) -> Parsed:
    """Read ``NUMBER [(*|/) NUMBER ...] [UNIT]`` without evaluating anything.

    NUMBER is a decimal with an optional exponent (``1e2``), optionally raised to a small
    integer power (``2^3``); UNIT is unit names joined by ``*``, ``/``, ``·`` or a space, each
    optionally raised to a small integer power (``m^2``, ``s**-2``). Nothing else is
    accepted, so a string can never make the units library evaluate an expression.
    """
    if len(text) > MAX_LENGTH:
        raise QuantityError(f"too long: {len(text)} characters, at most {MAX_LENGTH}")
    tokens: list[tuple[str, str]] = []
    pos, stripped = 0, text.rstrip()
    while pos < len(stripped):
        m = _TOKEN.match(stripped, pos)
        if not m or m.end() == pos:
            bad = stripped[pos:].lstrip()[:1]
            raise QuantityError(f"not a number with a unit: unexpected {bad!r}")
        kind = m.lastgroup or ""
        tokens.append((kind, m[kind]))
        pos = m.end()
    i = 0

    def peek(k: int = 0) -> tuple[str, str]:
        return tokens[i + k] if i + k < len(tokens) else ("end", "")

    def power() -> int:
        nonlocal i
        if peek()[0] != "pow":
            return 1
        i += 1
        sign = 1
        if peek()[0] == "sign":
            sign = -1 if peek()[1] == "-" else 1
            i += 1
        kind, value = peek()
        if kind != "num" or not value.isdigit():
            raise QuantityError("not a number with a unit: a power must be a small integer")
        i += 1
        e = sign * int(value)
        if abs(e) > MAX_EXPONENT:
            raise QuantityError(f"power too large: {e}, at most {MAX_EXPONENT}")
        return e

    negative = False
    if peek()[0] == "sign":
        negative = peek()[1] == "-"
        i += 1
    if peek()[0] != "num":
        raise QuantityError("not a number" if peek()[0] == "name" else "not a number with a unit")
    number = float(peek()[1].strip())
    i += 1
    number = _pow(number, power())
    op = "*"
    while peek()[0] == "op" and peek(1)[0] == "num":  # 16.9 * 502.5 kg, 1/16 in
        op = peek()[1]
        factor = float(peek(1)[1])
        i += 2
        factor = _pow(factor, power())
        try:
            number = number / factor if op == "/" else number * factor
        except ZeroDivisionError:
            raise QuantityError("not a finite number") from None
    units: list[tuple[str, int]] = []
    sign = 1
    while peek()[0] != "end":
        kind, value = peek()
        if kind == "op":
            if not units and not tokens[i - 1][0] == "num":
                raise QuantityError("not a number with a unit")
            sign = -1 if value == "/" else 1
            i += 1
            kind, value = peek()
        if kind != "name":
            raise QuantityError("not a number with a unit: a unit name must follow")
        i += 1
        units.append((value, sign * power()))
        sign = 1
    if tokens and tokens[-1][0] in ("op", "pow", "sign"):
        raise QuantityError("not a number with a unit")
    return Parsed(-number if negative else number, tuple(units))


def _pow(x: float, e: int) -> float:
    try:
        return x**e
    except (OverflowError, ZeroDivisionError):
        return math.inf


def _convert(text: str, dimension: str) -> float:
    """A quantity string -> SI, via the SI factor of its unit: vdyn's own where the unit is one
    of the kind's units (:func:`own_unit_factor`), else pint's."""
    parsed = parse_text(text)
    if not parsed.units:
        return parsed.number  # "0.5" or "3 * 2": a plain number is SI
    factor = own_unit_factor(parsed.units, dimension)
    return parsed.number * (_unit_factor(parsed.units, dimension) if factor is None else factor)


Units = tuple[tuple[str, int], ...]


@lru_cache(maxsize=1)
def own_units() -> dict[tuple[str, Units], float]:
    """(kind, unit as read by :func:`parse_text`) -> SI factor, for the units of every kind of
    :data:`vdyn.units.QUANTITIES`: its SI unit (1) and its display units (their sizes); an axle
    load also takes the display units of a mass (a weight under standard gravity). Units the
    grammar does not read (``g/(100*deg)``), and ``g`` outside an acceleration (standard gravity
    in a display unit such as ``deg/g``, a gram to pint), are left to pint."""
    out: dict[tuple[str, Units], float] = {}

    def add(kind: str, unit: str, factor: float) -> None:
        try:
            units = parse_text(f"1 {unit}").units
        except QuantityError:
            return
        if units and (kind == "acceleration" or all(name != "g" for name, _ in units)):
            out.setdefault((kind, units), factor)  # elsewhere "g" is pint's gram: its path decides

    for kind, q in QUANTITIES.items():
        add(kind, q.si_unit, 1.0)
        for shown in (q.si, q.us):
            add(kind, shown.unit, shown.size)
    for shown in (QUANTITIES["mass"].si, QUANTITIES["mass"].us):
        add("axle_load", shown.unit, float(weight_of_mass(shown.size)))
    for kind, q in QUANTITIES.items():
        for units, factor in _prefixed(q.si_unit):
            out.setdefault((kind, units), factor)
    return out


#: The decimal prefixes of :func:`own_units`' prefixed SI units and their factors.
PREFIXES = {"M": 1e6, "k": 1e3, "c": 1e-2, "m": 1e-3}


def _prefixed(si_unit: str) -> list[tuple[Units, float]]:
    """The SI unit ``si_unit`` with each of :data:`PREFIXES` on its first term, and the SI factor
    of each (the prefix to that term's power: ``cm^2`` is 1e-4 m²); none where the grammar
    does not read the unit or its first term is the kilogram (already prefixed)."""
    try:
        units = parse_text(f"1 {si_unit}").units
    except QuantityError:
        return []
    if not units or units[0][0] == "kg":
        return []
    (name, power), rest = units[0], units[1:]
    return [(((p + name, power), *rest), size**power) for p, size in PREFIXES.items()]


def own_unit_factor(units: Units, dimension: str) -> float | None:
    """The SI factor of ``units`` where it is one of ``dimension``'s own units
    (:func:`own_units`), else None (pint converts it)."""
    return own_units().get((dimension, units))


@lru_cache(maxsize=512)
def _unit_factor(units: tuple[tuple[str, int], ...], dimension: str) -> float:
    """SI factor of a unit given as (name, power) terms; pint only looks names up and converts.

    The dimension is pint's, and the power of angle is checked apart from it (pint counts the
    radian as dimensionless): it must be the kind's (:attr:`vdyn.units.Quantity.angle`). Where
    the kind has an angle, a hertz is a cycle per second (``"15 Hz"`` = 900 rpm, not 15 rad/s).
    """
    import pint

    ureg = _registry()
    target = QUANTITIES[dimension]
    unit = ureg.Unit("")
    try:
        for name, power in units:
            if dimension == "acceleration" and name == "g":
                name = "g0"  # "0.4 g" means standard gravity here, never grams
            term = ureg.Unit(name)
            if target.angle and _is_cycle_rate(ureg.Quantity(1.0, term)):
                term = term * ureg.Unit("revolution")  # Hz, kHz: cycles per second
            unit = unit * term**power
    except pint.UndefinedUnitError as exc:
        names = ", ".join(exc.unit_names) if isinstance(exc.unit_names, (list, tuple)) else exc.unit_names
        raise QuantityError(f"unknown unit '{names}'") from None
    except Exception:
        raise QuantityError("not a number with a unit") from None
    q = ureg.Quantity(1.0, unit)
    try:
        if dimension == "axle_load" and q.check("[mass]"):
            factor = float(weight_of_mass(q.to("kg").magnitude))
        else:
            factor = float(q.to(target.si_unit or "dimensionless").magnitude)
        angle = _angle_power(q)
    except pint.DimensionalityError:
        raise QuantityError("wrong dimension") from None
    except Exception:
        raise QuantityError("not a number with a unit") from None
    if angle != target.angle:
        raise QuantityError(_angle_problem(angle, target.angle))
    return factor


def _angle_power(q) -> int:
    """The power of angle in a pint quantity's unit: of the radian among its root units."""
    return int(dict(q.to_root_units().unit_items()).get("radian", 0))


def _is_cycle_rate(q) -> bool:
    """A frequency unit without an angle (Hz, kHz), as opposed to rpm or rad/s."""
    return q.check("1/[time]") and _angle_power(q) == 0


def _angle_problem(given: int, expected: int) -> str:
    """What is wrong with a unit whose power of angle is ``given`` where ``expected`` belongs."""
    if given == 0:
        return "wrong dimension: the unit has no angle"
    if expected == 0:
        return "wrong dimension: the unit has an angle"
    return f"wrong dimension: the unit has angle^{given}, expected angle^{expected}"


def expected_text(dimension: str) -> str:
    target = QUANTITIES[dimension]
    return f"{target.noun}, e.g. {target.example}"


def to_si(value: object, dimension: str) -> float:
    """Convert a spec or option value to an SI float.

    A bare number is already SI (m, kg, N, N*m, Pa, rad); a string carries a unit that pint
    parses. Raises :class:`QuantityError` with a message that names what was expected.
    """
    expected = expected_text(dimension)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError("not a quantity", expected)
    if isinstance(value, str):
        number = None
        if _NUMBER.match(value):
            try:
                number = float(value)
            except ValueError:  # separators that re calls whitespace and float() does not
                pass
        if number is None:
            try:
                number = _convert(value, dimension)
            except QuantityError as exc:
                raise QuantityError(exc.problem, expected) from None
    else:
        try:
            number = float(value)
        except OverflowError:  # an integer beyond any float
            number = math.inf
    if not math.isfinite(number):
        raise QuantityError("not a finite number", expected)
    return number
