"""Vectorised, bracketed root steps shared by the limit searches
(:mod:`vdyn.physics.envelope_limits`): every function here takes arrays over searches and
returns the next trial of each, so that one solve serves every search of a round.

A limit is the first root of one of several events (functions of the search's parameter,
positive while control holds), known only at the values the search has solved. Before a
failing value is known, the next trial is 10 % past the earliest root the secants of the
events through the last two passing values predict, 50 % past it from the second of a run of
passing values on (:data:`OVERSHOOT`; at most a step); once one is, regula
falsi toward the failing value's events (the Illinois weighting once the low end has moved
twice in a row), bisection where a prediction leaves the bracket. Through a fold of the
branch the parameter itself turns: :func:`fold_step` follows it in a coordinate that grows
through the fold and finds where dp/dζ = 0.
"""

from __future__ import annotations

import numpy as np

#: How far past the earliest predicted root a search steps while no failing value is known, as
#: a multiple of the predicted step: the first step from a passing value, and each later one
#: of a run of passing values (the low end moved at least twice in a row). A fold event such as
#: an axle's turn, (dp/dζ)², is linear in p only near its root: on the SAAB 9-3's front turn it
#: falls as (p* − p)^q with q from 1.6 down to 1.1 over the last 0.11 g, so that each secant
#: through two passing values predicted about half the remaining step (eleven rounds from rest
#: to the fold at 1.1, seven at 1.5). Not where a wheel is near its lock (the limit searches pass
#: ``stretch`` False there): a longer step may then land on another branch of the solutions.
OVERSHOOT = (1.1, 1.5)
#: The most a step goes past a regular event's predicted root, in the parameter's units (g in
#: the limit searches): such an event (eq. 33's margin, an axle's slope along the solution) can
#: fail over a short range only and hold again beyond it (the brush car's margin on the 300 m
#: path fails over 0.01 g at m = 0.2038), which a longer step past its root would cross.
#: Half the reference solution's scan step (tests/reference_envelope.py, 0.005 g).
REGULAR_PAST = 2.5e-3
#: The largest first step of a search (no secant yet), in the parameter's units (g in the limit
#: searches): from a start near a short failure of a regular event (a search started just below
#: a neighbour's limit), a longer step and the bisection after it can land past that failure on
#: a passing state. The reference solution's scan step.
FIRST_STEP = 5e-3


def level_step(a, b, known, e_lo, p_prev, e_prev, e_hi, kept, max_step, stretch=True, convex=None):
    """The next value of each search's parameter in its bracket [a, b] (``known``: b fails; else
    b is only the search's top): the earliest root its events predict (``e_lo`` (k, N) the
    events' values at a, positive while they pass; ``e_prev`` at the passing value ``p_prev``
    before it; ``e_hi`` at b) — regula falsi toward a known failing state's values (Illinois:
    halved for each round past the first that the low end has moved in a row), else the secant
    through the last two passing states — kept inside the bracket (bisection where a prediction
    leaves it), at most ``max_step`` above ``a`` while no failure is known (the first step,
    with no ``p_prev``, at most :data:`FIRST_STEP`).

    ``stretch`` (per search) False keeps every step 10 % past its prediction
    (:data:`OVERSHOOT`); an earliest root predicted by an event that is not ``convex`` ((k,)
    per event, default every one) is stepped 10 % past, at most :data:`REGULAR_PAST`."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        weight = 0.5 ** np.maximum(kept - 1, 0)
        falsi = np.where(
            known & (e_hi < 0) & np.isfinite(e_hi) & (e_lo > 0) & np.isfinite(e_lo),
            a + e_lo * (b - a) / (e_lo - e_hi * weight),
            np.inf,
        )
        slope_ok = np.isfinite(p_prev) & (e_prev > e_lo) & np.isfinite(e_prev) & np.isfinite(e_lo)
        secant = np.where(slope_ok, a + e_lo * (a - p_prev) / (e_prev - e_lo), np.inf)
        roots = np.minimum(falsi, secant)
        guess = roots.min(axis=0)
        earliest = roots.argmin(axis=0)
    # no failing state known yet: 10 % past the prediction, so that the next round has a bracket;
    # 50 % past it from the second passing step in a row on where ``stretch`` (the fold events
    # are convex in the parameter away from their roots, so that the secant falls short: OVERSHOOT)
    # (a regular event's at most REGULAR_PAST past it)
    convex = np.ones(len(e_lo), dtype=bool) if convex is None else np.asarray(convex, dtype=bool)[earliest]
    past = np.where((kept >= 2) & stretch & convex, OVERSHOOT[1], OVERSHOOT[0])
    ahead = np.where(convex, past * (guess - a), np.minimum(past * (guess - a), guess - a + REGULAR_PAST))
    # (the first step, without a secant, at most FIRST_STEP)
    step = np.where(np.isfinite(p_prev), max_step, np.minimum(max_step, FIRST_STEP))
    free = np.minimum(np.where(guess > a, np.minimum(a + ahead, a + step), a + step), b)
    # a prediction inside the bracket is kept at least 0.2 % of it from either end (so that the
    # bracket shrinks by at least that much each round), bisection where it leaves the bracket
    width = b - a
    inside = np.isfinite(guess) & (guess > a) & (guess < b)
    bounded = np.where(inside, np.clip(guess, a + 2e-3 * width, b - 2e-3 * width), 0.5 * (a + b))
    return np.where(known, bounded, free)


def fold_step(z_lo, g_lo, z_hi, g_hi, z_prev, g_prev, gap):
    """The next coordinate ζ of each search through a fold (the parameter p as a function of a
    coordinate ζ of the branch that grows through the fold; the fold where dp/dζ = 0, ``g`` its
    values at the ends ζ_lo before the fold and ζ_hi past it, NaN while unknown): regula falsi
    on dp/dζ between the two ends once
    a coordinate past the fold is known (bisection where its value is unknown), else the
    secant of dp/dζ through the last two coordinates before it, else ζ_lo + gap/(dp/dζ) (the
    tangent's step to the level bracket's top ``gap`` above it; a parabola through the low
    end with its apex there puts the fold at twice that)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        known = np.isfinite(z_hi)
        falsi = np.where(np.isfinite(g_hi), z_lo + g_lo * (z_hi - z_lo) / (g_lo - g_hi), 0.5 * (z_lo + z_hi))
        secant = np.where(
            np.isfinite(z_prev) & (g_prev > g_lo), z_lo + g_lo * (z_lo - z_prev) / (g_prev - g_lo), np.nan
        )
        start = z_lo + np.maximum(gap, 1e-9) / g_lo
        ahead = np.where(np.isfinite(secant), 1.2 * secant - 0.2 * z_lo, start)
    # a prediction inside the bracket is kept at least 0.1 % of it from either end (a fold just
    # inside an end is then bracketed by the next trial), bisection where it leaves the bracket
    width = z_hi - z_lo
    with np.errstate(invalid="ignore"):
        inside = (falsi - z_lo) * (z_hi - falsi) > 0
        margin = 1e-3 * np.abs(width)
        low, high = np.minimum(z_lo, z_hi) + margin, np.maximum(z_lo, z_hi) - margin
        step = np.where(inside, np.clip(falsi, low, high), 0.5 * (z_lo + z_hi))
    out = np.where(known, step, ahead)
    return np.where(np.isfinite(out), out, z_lo + 1e-3)
