"""Calculators: a validated spec plus options in, a :class:`~vdyn.result.Result` out.

Each module holds one command. It gathers what the command needs from the spec (reporting
every missing key at once), calls the physics and declares the kind of every output.
"""
