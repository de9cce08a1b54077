"""The resolution of each quantity kind in its display unit: the smallest step a table shows.

A table column prints one decimal count (:func:`vdyn.render.column_decimals`): enough for
four significant digits of its largest value, more where two of its values would otherwise
print alike, but never finer than its quantity's resolution here (a force to 1 N, an angle to
0.001 deg, an acceleration to 0.0001 g). Tables only: CSV and JSON keep six significant digits
(or every digit, for an exact value). The steps are what a vehicle-dynamics report reads and
what the models resolve (their inputs are rarely known to more than three or four digits);
docs/usage.md lists them.
"""

from __future__ import annotations

import math

#: kind -> (SI step, US step), in the kind's display unit (:data:`vdyn.units.QUANTITIES`):
#: each a power of ten
RESOLUTION: dict[str, tuple[float, float]] = {
    "length": (0.001, 0.01),  # m (1 mm); in
    "distance": (0.01, 0.01),  # m; ft
    "force": (1.0, 0.1),  # N; lbf (0.44 N)
    "axle_load": (1.0, 0.1),  # N; lbf
    "mass": (0.1, 0.1),  # kg; lb
    "angle": (0.001, 0.001),  # deg
    "pressure": (0.1, 0.01),  # kPa; psi
    "dynamic_pressure": (0.1, 0.001),  # Pa; lbf/ft²
    "speed": (0.01, 0.01),  # km/h; mph
    "acceleration": (0.0001, 0.0001),  # g
    "acceleration_g": (0.0001, 0.0001),  # g
    "accel_si": (0.001, 0.001),  # m/s²; ft/s²
    "area": (0.0001, 0.001),  # m²; ft²
    "density": (0.0001, 0.00001),  # kg/m³; lb/ft³
    "inertia": (0.001, 0.001),  # kg·m²; slug·ft²
    "roll_stiffness": (0.1, 0.01),  # N·m/deg; lbf·ft/deg
    "cornering_stiffness": (0.1, 0.01),  # N/deg; lbf/deg
    "compliance": (0.0001, 0.000001),  # deg/kN; deg/lbf
    "brake_gain": (0.001, 0.001),  # N·m/bar; lbf·in/psi
    "torque": (0.01, 0.01),  # N·m; lbf·ft
    "spring_rate": (0.001, 0.01),  # N/mm; lbf/in
    "damping": (0.1, 0.001),  # N·s/m; lbf·s/in
    "time": (0.001, 0.001),  # s
    "frequency": (0.001, 0.001),  # Hz
    "power": (0.01, 0.01),  # kW; hp
    "energy": (0.01, 1.0),  # kJ; ft·lbf
    "rotational_speed": (0.1, 0.1),  # rpm
    "yaw_rate": (0.001, 0.001),  # deg/s
    "per_angle": (0.00001, 0.00001),  # 1/deg
    "gradient_g": (0.001, 0.001),  # deg/g
    "gradient": (0.001, 0.001),  # deg/g
    "accel_gain": (0.0001, 0.0001),  # g/deg
    "steering_sensitivity": (0.0001, 0.0001),  # g/100deg
    "rate_gain": (0.001, 0.001),  # 1/s
    "rate_squared": (0.001, 0.001),  # 1/s²
    "percent": (0.01, 0.01),  # %
    "dimensionless": (0.0001, 0.0001),  # a ratio, a coefficient
    "number": (0.0001, 0.0001),  # a ratio, a coefficient
    "count": (1.0, 1.0),  # a whole number
}


def resolution_decimals(kind: str, units: str = "si") -> int:
    """The decimals of the resolution of ``kind`` in ``units`` ("si" or "us"): 3 for 0.001."""
    step = RESOLUTION[kind][1 if units == "us" else 0]
    return max(0, round(-math.log10(step)))
