"""Quantities: unit strings or bare SI numbers, converted to SI floats once, at the boundary.

pint is imported only when a string with a unit appears, so a spec written in bare SI
numbers never pays for it.
"""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass
from functools import lru_cache

from vdyn import G0


class QuantityError(ValueError):
    """A value that is not a quantity of the expected kind.

    ``problem`` says what is wrong ("wrong dimension"), ``expected`` what would be right.
    """

    def __init__(self, problem: str, expected: str = ""):
        super().__init__(problem)
        self.problem = problem
        self.expected = expected


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a spec key or option can take."""

    si_unit: str  # pint expression of the SI unit the value is converted to
    noun: str  # "a length", used in messages
    example: str  # an example input, used in messages


DIMENSIONS: dict[str, Dimension] = {
    "length": Dimension("m", "a length", '"2.7 m"'),
    "force": Dimension("N", "a force", '"4500 N"'),
    "mass": Dimension("kg", "a mass", '"1500 kg"'),
    "axle_load": Dimension("N", "a force or a mass", '"952 kg" or "2100 lbf"'),
    "angle": Dimension("rad", "an angle", '"2 deg"'),
    "pressure": Dimension("Pa", "a pressure", '"500 psi"'),
    "speed": Dimension("m/s", "a speed", '"80 km/h"'),
    "acceleration": Dimension("m/s^2", "an acceleration", '"0.4 g"'),
    "area": Dimension("m^2", "an area", '"1.86 m^2"'),
    "density": Dimension("kg/m^3", "a density", '"1.225 kg/m^3"'),
    "inertia": Dimension("kg*m^2", "a moment of inertia", '"2500 kg*m^2"'),
    "roll_stiffness": Dimension("N*m/rad", "a torque per angle", '"1150 lbf*ft/deg"'),
    "cornering_stiffness": Dimension("N/rad", "a force per angle", '"300 lbf/deg"'),
    "compliance": Dimension("rad/N", "an angle per force", '"0.2 deg/kN"'),
    "brake_gain": Dimension("N*m/Pa", "a torque per pressure", '"20 lbf*in/psi"'),
    "dimensionless": Dimension("", "a plain number", "0.5"),
}


@lru_cache(maxsize=1)
def _registry():
    # pint's top-level `import scipy` costs time and is never needed here; hide scipy while
    # pint initialises, then let later code import it normally.
    hidden = "scipy" not in sys.modules
    if hidden:
        sys.modules["scipy"] = None  # type: ignore[assignment]
    try:
        import pint

        try:
            ureg = pint.UnitRegistry(cache_folder=":auto:")
        except Exception:  # an unwritable cache folder must not break unit parsing
            ureg = pint.UnitRegistry()
    finally:
        if hidden and sys.modules.get("scipy") is None:
            del sys.modules["scipy"]
    return ureg


_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")
_NUMBER_UNIT = re.compile(r"^\s*(?P<num>[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)\s*(?P<unit>(?!\*\*)[A-Za-z_°%*/(].*?)\s*$")


class _FactorCache:
    """SI factors of unit expressions that pint has converted before, kept on disk.

    pint costs ~0.15 s to import; a one-off command on a spec whose units were seen before
    skips it. The cache holds only what pint itself computed, keyed by vdyn version, and is
    ignored if it cannot be read or written (``VDYN_NO_CACHE=1`` turns it off).
    """

    def __init__(self):
        self._data: dict[str, float] | None = None

    @property
    def path(self) -> str:
        import os

        from vdyn import __version__

        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        return os.path.join(base, "vdyn", f"unit-factors-{__version__}.json")

    def _load(self) -> dict[str, float]:
        if self._data is None:
            import json
            import os

            self._data = {}
            if os.environ.get("VDYN_NO_CACHE"):
                return self._data
            try:
                with open(self.path, encoding="utf-8") as fh:
                    raw = json.load(fh)
                self._data = {k: float(v) for k, v in raw.items() if isinstance(v, (int, float))}
            except (OSError, ValueError, AttributeError):
                pass
        return self._data

    def get(self, key: str) -> float | None:
        return self._load().get(key)

    def put(self, key: str, factor: float) -> None:
        import json
        import os
        import tempfile

        data = self._load()
        data[key] = factor
        if os.environ.get("VDYN_NO_CACHE"):
            return
        try:
            os.makedirs(os.path.dirname(self.path), exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=os.path.dirname(self.path), suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                json.dump(data, fh)
            os.replace(tmp, self.path)
        except OSError:
            pass


_factors = _FactorCache()


def _convert(text: str, dimension: str) -> float:
    """A "number unit" string via a cached unit factor; anything else straight through pint."""
    m = _NUMBER_UNIT.match(text)
    if not m:
        return _parse(text, dimension)
    key = f"{dimension}|{m['unit']}"
    factor = _factors.get(key)
    if factor is None:
        factor = _parse(f"1 {m['unit']}", dimension)
        _factors.put(key, factor)
    return float(m["num"]) * factor


@lru_cache(maxsize=512)
def _parse(text: str, dimension: str) -> float:
    import pint

    ureg = _registry()
    target = DIMENSIONS[dimension]
    if dimension == "acceleration":
        # "0.4 g" means standard gravity here, never grams.
        text = re.sub(r"(?<![A-Za-z_])g(?![A-Za-z_0-9])", "g0", text)
    try:
        q = ureg.Quantity(text)
    except pint.UndefinedUnitError as exc:
        names = ", ".join(exc.unit_names) if isinstance(exc.unit_names, (list, tuple)) else exc.unit_names
        raise QuantityError(f"unknown unit '{names}'") from None
    except Exception:
        raise QuantityError("not a number with a unit") from None
    if not isinstance(q, ureg.Quantity):  # a plain number in a string, e.g. "0.5"
        return float(q)
    try:
        if dimension == "axle_load" and q.check("[mass]"):
            return float(q.to("kg").magnitude) * G0
        if dimension == "dimensionless":
            return float(q.to("dimensionless").magnitude)
        return float(q.to(target.si_unit).magnitude)
    except pint.DimensionalityError:
        raise QuantityError("wrong dimension") from None


def expected_text(dimension: str) -> str:
    target = DIMENSIONS[dimension]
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
        if _NUMBER.match(value):
            number = float(value)
        else:
            try:
                number = _convert(value.strip(), dimension)
            except QuantityError as exc:
                raise QuantityError(exc.problem, expected) from None
    else:
        number = float(value)
    if not math.isfinite(number):
        raise QuantityError("not a finite number", expected)
    return number
