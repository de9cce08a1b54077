"""The vectorised, bracketed root steps of the limit searches (vdyn.physics.solve): driven to
convergence here on functions whose roots are known, as a search would drive them."""

from __future__ import annotations

import numpy as np
import pytest

from vdyn.physics.solve import fold_step, level_step


def search(
    events, top: float, tol: float = 1e-12, rounds: int = 200, cap: float | None = None, bracketed=None, convex=None
):
    """The last value before the first root of any of ``events`` (functions of one value,
    positive before their root), by level_step as first_failure drives it: steps of at most
    ``cap`` (default a fifth of ``top``); the round in which a failing value is first known is
    appended to the list ``bracketed``, if given."""
    a, b, known = 0.0, top, False
    e_a = np.array([[f(a)] for f in events])
    p_prev, e_prev, e_hi = np.nan, np.full(e_a.shape, np.nan), np.full(e_a.shape, np.nan)
    kept = 0
    for count in range(1, rounds + 1):
        t = float(
            level_step(
                np.array([a]),
                np.array([b]),
                np.array([known]),
                e_a,
                np.array([p_prev]),
                e_prev,
                e_hi,
                np.array([kept]),
                np.array([0.2 * top if cap is None else cap]),
                convex=convex,
            )[0]
        )
        e_t = np.array([[f(t)] for f in events])
        if (e_t > 0).all():
            p_prev, e_prev, a, e_a, kept = a, e_a, t, e_t, kept + 1
        else:
            if not known and bracketed is not None:
                bracketed.append(count)
            b, known, e_hi, kept = t, True, e_t, 0
        if known and b - a <= tol:
            return a, b
    raise AssertionError("no convergence")


@pytest.mark.parametrize("root", [0.1234, 0.5, 0.987654321])
def test_a_smooth_event_is_bracketed_from_below_and_closed_on_its_root(root):
    a, b = search([lambda x: np.tanh(3 * (root - x)) + 0.1 * (root - x) ** 2 * np.sign(root - x)], 1.0)
    assert a <= root <= b and b - a <= 1e-12


def test_the_earliest_of_several_events_is_found():
    a, b = search([lambda x: 0.7 - x, lambda x: (0.35 - x) * (2 + x), lambda x: np.exp(0.9 - x) - 1], 1.0)
    assert a <= 0.35 <= b


def test_a_jump_is_closed_by_bisection():
    # an event that steps from positive to negative (a kink's slope): regula falsi alone would stall
    a, b = search([lambda x: 1.0 if x < 0.4321 else -1.0], 1.0, tol=1e-10)
    assert a <= 0.4321 <= b and b - a <= 1e-10


def test_fold_steps_find_the_apex_of_a_turning_branch():
    # the parameter p(ζ) = 1 − (ζ − 0.3)² turns at ζ = 0.3: dp/dζ = −2(ζ − 0.3)
    def rate(z):
        return -2 * (z - 0.3)

    z_lo, g_lo, z_hi, g_hi, z_prev, g_prev = 0.0, rate(0.0), np.nan, np.nan, np.nan, np.nan
    for _ in range(60):
        z = float(fold_step(*(np.array([v]) for v in (z_lo, g_lo, z_hi, g_hi, z_prev, g_prev, 0.2)))[0])
        g = rate(z)
        if g > 0:
            z_prev, g_prev, z_lo, g_lo = z_lo, g_lo, z, g
        else:
            z_hi, g_hi = z, g
        if np.isfinite(z_hi) and z_hi - z_lo < 1e-13:
            break
    assert z_lo <= 0.3 <= z_hi and z_hi - z_lo < 1e-12


def test_a_fold_just_inside_the_bracket_is_stepped_to_not_bisected():
    # dp/dζ = 1 − ζ/0.999999 falls linearly to its root at ζ = 0.999999, a millionth inside the
    # bracket [0, 1] whose high end is known past it: regula falsi puts the next trial at that
    # root; kept 0.1 % of the bracket from the end, it lands at 0.999 (before the fix: a
    # bisection, 0.5, which needs about ten more rounds to get there)
    def rate(z):
        return 1 - z / 0.999999

    z = float(fold_step(*(np.array([v]) for v in (0.0, rate(0.0), 1.0, rate(1.0), np.nan, np.nan, 0.2)))[0])
    assert 0.998 <= z < 0.999999


def test_a_convex_fold_event_is_bracketed_in_few_rounds():
    # an event linear in the parameter only near its root, as an axle's turn (dp/dζ)² is toward
    # a fold (on the SAAB 9-3 it falls as (p* − p)^q, q from 1.6 to 1.1 over the last 0.11 g):
    # the secants through passing values predict about half the remaining step, so that a run
    # of passing steps goes 50 % past its predictions (10 % only for the first of a run; 12
    # rounds before a failing value is known with 10 % throughout)
    root, c = 0.9729, 0.003

    def event(x):
        return (root - x) * (abs(root - x) + c) ** 0.6

    rounds: list[int] = []
    lo, hi = search([event], 3.0, cap=0.33, bracketed=rounds)
    assert lo <= root <= hi and rounds[0] <= 9
    lo, hi = search([event], 3.0)
    assert lo <= root <= hi


def test_a_short_failure_of_a_regular_event_is_not_stepped_over():
    # a regular event (eq. 33's margin) that fails from 0.5 to 0.52 only and holds again
    # beyond (the brush car's margin on the 300 m path fails over 0.01 g at m = 0.2038): the
    # secant through the start and the first step (5e-3) predicts 0.5 exactly; a step 10 % past
    # it lands at 0.5495, past the failure (and the search then never fails). Marked not convex,
    # the step goes at most 2.5e-3 past it.
    def event(x):
        return 0.5 - x + 2 * max(0.0, x - 0.51)

    lo, hi = search([event], 1.0, cap=0.6, convex=[False])
    assert lo <= 0.5 <= hi


def test_a_short_failure_just_above_the_start_is_not_bisected_over():
    # a regular event failing from 0.017 to 0.027 only (a search started just below a
    # neighbour's limit, under eq. 33's short failure), and a second event failing from 0.1 on:
    # a first step of the largest size (0.2) fails on the second; the bisection and regula falsi
    # after it then land on passing values above the short failure, which no secant has seen
    # yet. A first step of at most 5e-3 gives the secant that finds it.
    def short(x):
        return 0.017 - x + 2 * max(0.0, x - 0.022)

    lo, hi = search([short, lambda x: 0.1 - x], 1.0, convex=[False, False])
    assert lo <= 0.017 <= hi
