"""Axle loads: static distribution and longitudinal load transfer (Gillespie ch. 1)."""

from __future__ import annotations

import numpy as np


def cg_to_front_axle(front_axle_load, rear_axle_load, wheelbase):
    """Distance a from the front axle to the CG: a = L·W_r/W (moments about the front axle)."""
    return wheelbase * rear_axle_load / (front_axle_load + rear_axle_load)


def cg_to_rear_axle(front_axle_load, rear_axle_load, wheelbase):
    """Distance b from the CG to the rear axle: b = L·W_f/W."""
    return wheelbase * front_axle_load / (front_axle_load + rear_axle_load)


def longitudinal_transfer(weight, cg_height, wheelbase, ax_g):
    """Load moved from the rear to the front axle by a deceleration of ``ax_g`` (in g).

    Gillespie eqs 3-21/3-22: W_f = W_fs + (h/L)·W·D_x/g. Negative ``ax_g`` (acceleration)
    moves load rearward (eq. 1-7).
    """
    return np.asarray(weight) * np.asarray(cg_height) / np.asarray(wheelbase) * np.asarray(ax_g)
