"""vdyn — command-line calculators for road-vehicle dynamics."""

__version__ = "0.1.0"

#: Standard gravity (m/s^2). Axle loads given as masses are multiplied by it.
G0 = 9.80665
