"""Non-linear steady-state handling: Harris & Riley's psi–alpha method (RRL LR 314, section 3).

psi_F(alpha) = front axle side force / static front axle load (eq. 3), likewise psi_R; in a
steady turn psi_F = psi_R = a_y/g (eq. 4). Solvers work on whole grids of slip angle and
lateral-acceleration level at once (numpy broadcasting), then refine by vectorised
bracketing steps (Illinois, golden section) — no per-point scipy calls.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from vdyn import G0

#: psi(alpha, y) -> psi, broadcasting alpha (rad) against level y (a_y/g)
PsiFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]

ALPHA_MAX = np.radians(30.0)  # the small-angle theory ends well before this
ALPHA_GRID = np.linspace(0.0, ALPHA_MAX, 601)  # 0.05 deg steps: brackets only, Illinois refines


#: Every COARSE-th point of a slip-angle grid brackets first (0.5 deg on ALPHA_GRID); only the
#: cell found is then searched on the full grid — the same cell as a full scan finds wherever the
#: curve does not rise above the level and fall back again within one coarse cell.
COARSE = 10


def coarse_indices(size: int, step: int = COARSE) -> np.ndarray:
    """Indices of every ``step``-th point of a grid of ``size`` points, and its last point."""
    idx = np.arange(0, size, step)
    return idx if idx[-1] == size - 1 else np.append(idx, size - 1)  # (np.unique would import numpy.ma)


def rising_branch_slip(psi: PsiFunction, levels, *, grid=ALPHA_GRID, iterations: int = 64, tol: float = 1e-13):
    """Slip angle where psi(alpha, y) first reaches y, searching up from alpha = 0.

    The first crossing on the grid brackets the root — found on every :data:`COARSE`-th
    point, then within that coarse cell on the full grid (levels the coarse points never
    reach, next to the coarse maximum on the full grid, so that a narrow peak above the
    level is still found); the Illinois method (modified regula falsi, superlinear) then refines every
    level at once, each level until its ψ is within ``tol`` of y — a few steps where
    bisection needed 32. The bracket is kept, and a step that has not halved it over two
    steps is followed by a bisection, so that a curve with a kink or a jump inside the
    bracket (saturation, a wheel locking) still converges at least as bisection does, to
    the crossing. Returns NaN for levels the curve never reaches (beyond the axle's limit).
    """
    y = np.atleast_1d(np.asarray(levels, dtype=float))
    j, f_lo, f_hi, ok = _first_reached(psi, y, grid)
    lo, hi = grid[np.maximum(j - 1, 0)], grid[j]
    side = np.zeros(y.size)
    running = ok & (j > 0)
    done = np.zeros(y.size, dtype=bool)
    alpha = 0.5 * (lo + hi)
    widths = [hi - lo, hi - lo]  # the bracket two steps ago and one step ago
    halve = np.zeros(y.size, dtype=bool)
    for _ in range(iterations):
        if not running.any():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(f_hi != f_lo, hi - f_hi * (hi - lo) / (f_hi - f_lo), 0.5 * (lo + hi))
        x = np.where(halve, 0.5 * (lo + hi), np.minimum(np.fmax(x, lo), hi))
        fx = psi(x, y) - y
        up = fx >= 0
        # Illinois: halve the stale end's value when the same end is kept twice
        keep_lo, keep_hi = up & running, ~up & running
        f_lo = np.where(keep_lo & (side == 1), 0.5 * f_lo, f_lo)
        f_hi = np.where(keep_hi & (side == -1), 0.5 * f_hi, f_hi)
        lo, f_lo = np.where(keep_hi, x, lo), np.where(keep_hi, fx, f_lo)
        hi, f_hi = np.where(keep_lo, x, hi), np.where(keep_lo, fx, f_hi)
        side = np.where(running, np.where(up, 1, -1), side)
        solved = running & (np.abs(fx) <= tol)
        alpha = np.where(solved, x, alpha)
        done |= solved
        running &= ~solved
        width = hi - lo
        halve = width > 0.5 * widths[0]
        widths = [widths[1], width]
    alpha = np.where(done, alpha, 0.5 * (lo + hi))  # unsolved (a jump): the bracket's middle
    alpha = np.where(j == 0, 0.0, alpha)
    return np.where(ok, alpha, np.nan)


def _first_reached(psi: PsiFunction, y: np.ndarray, grid: np.ndarray):
    """(j, ψ(grid[j−1]) − y, ψ(grid[j]) − y, reached): per level, the first grid index where
    ψ ≥ y (0 for levels ≤ 0), by the coarse points, then the coarse cell on the full grid;
    a level no coarse point reaches is searched on the full grid next to the coarse
    maximum (the two coarse cells beside it), where a peak narrower than a coarse cell, or
    a wheel locking between two coarse points, lies."""
    n = grid.size
    idx = coarse_indices(n)
    coarse = psi(grid[idx][None, :], y[:, None])
    reached = coarse >= y[:, None]
    reached[:, 0] |= y <= 0
    ok = np.asarray(reached.any(axis=1))
    jc = np.argmax(reached, axis=1)
    # the cell before each level's first coarse point reached (levels never reached: any cell)
    first = idx[np.maximum(jc - 1, 0)]
    window = np.minimum(first[:, None] + np.arange(COARSE + 1), n - 1)
    values = psi(grid[window], y[:, None])  # the same levels: the same wheel curves
    reached = values >= y[:, None]
    reached[:, 0] |= y <= 0
    rows = np.arange(y.size)
    k = np.argmax(reached, axis=1)
    j = np.where(jc == 0, 0, window[rows, k])
    f_hi = values[rows, k] - y
    f_lo = values[rows, np.maximum(k - 1, 0)] - y
    if not ok.all():  # a peak above the level may lie between two coarse points: next to the coarse maximum
        top = idx[np.maximum(np.argmax(coarse, axis=1) - 1, 0)]
        window = np.minimum(top[:, None] + np.arange(2 * COARSE + 1), n - 1)
        near = psi(grid[window], y[:, None])  # all levels: the same wheel curves again
        miss = np.nonzero(~ok)[0]
        hit = near[miss] >= y[miss, None]
        km = np.argmax(hit, axis=1)
        ok[miss] = hit.any(axis=1)
        j[miss] = window[miss, km]
        f_hi[miss] = near[miss, km] - y[miss]
        f_lo[miss] = near[miss, np.maximum(km - 1, 0)] - y[miss]
    return j, f_lo, f_hi, ok


def peak_psi(psi: PsiFunction, levels, *, grid=ALPHA_GRID, points: int = 48, iterations: int = 12, tol: float = 1e-8):
    """The highest psi each curve reaches, per level: the grid maximum (found on every
    :data:`COARSE`-th point, then on the full grid next to the coarse maximum), refined
    between its neighbours by a vectorised zoom — ``points`` equally spaced points across the
    bracket per step, the bracket then the two cells beside the best of them (24.5 times
    narrower for 48 points) — at most ``iterations`` steps, until every bracket is narrower
    than ``tol`` (rad: the peak's value is then exact to about psi''·tol², far below 1e-12).
    Never above the true peak: the answer is the largest value evaluated."""
    y = np.atleast_1d(np.asarray(levels, dtype=float))
    n = grid.size
    rows = np.arange(y.size)
    idx = coarse_indices(n)
    values = psi(grid[idx][None, :], y[:, None])
    first = idx[np.maximum(np.argmax(values, axis=1) - 1, 0)]
    window = np.minimum(first[:, None] + np.arange(2 * COARSE + 1), n - 1)
    values = psi(grid[window], y[:, None])
    k = np.argmax(values, axis=1)
    best = values[rows, k]
    i = window[rows, k]
    a = grid[np.maximum(i - 1, 0)]
    b = grid[np.minimum(i + 1, n - 1)]
    fractions = np.linspace(0.0, 1.0, points + 2)
    for _ in range(iterations):
        if np.all(b - a <= tol):
            break
        cell = (b - a) / (points + 1)
        x = a[:, None] + (b - a)[:, None] * fractions
        values = psi(x, y[:, None])
        k = np.argmax(values, axis=1)
        best = np.maximum(best, values[rows, k])
        a, b = a + cell * np.maximum(k - 1, 0), a + cell * np.minimum(k + 1, points + 1)
    return best


def fixed_point_level(
    psi_of_level: Callable[[np.ndarray], np.ndarray],
    start,
    *,
    passes: int = 30,
    settle: float = 1e-4,
    tol: float = 1e-15,
):
    """y = ψ(y) at every point (ψ evaluated for all points at once): the level at which a
    point of a ψ–α curve carries its own load transfer.

    Plain passes y_{n+1} = ψ(y_n) from ``start`` (which fixed point they reach is theirs
    to choose: ψ may jump where a wheel locks), at most ``passes`` of them, stopping once
    every point has moved less than ``tol``. Once every point moves less than ``settle`` —
    well inside the basin of its fixed point — secant steps on F(y) = ψ(y) − y through
    the last two levels, y_{n+1} = y_n − F_n·(y_n − y_{n−1})/(F_n − F_{n−1}), replace the
    plain passes (superlinear where these converge at the rate dψ/dy only), each point
    keeping the plain pass where the secant slope is not that of a contraction (F′ outside
    (−100, −0.01)). Returns ψ at the last level of each point.
    """
    y = np.asarray(start, dtype=float)
    out = np.asarray(psi_of_level(y), dtype=float)
    previous = None  # (level, F) of the pass before
    for _ in range(passes - 1):
        f = out - y
        moved = np.abs(np.nan_to_num(f))
        if np.all(moved <= tol):
            break
        step = out
        if previous is not None and np.all(moved <= settle):
            y0, f0 = previous
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                slope = (f - f0) / (y - y0)
                secant = y - f / slope
            use = np.isfinite(secant) & (slope > -100.0) & (slope < -0.01) & (moved > tol)
            step = np.where(use, secant, out)
        previous = (y, f)
        y = step
        out = np.asarray(psi_of_level(y), dtype=float)
    return out


def last_passing_level(
    margin: Callable[[np.ndarray], np.ndarray],
    lo: float,
    hi: float,
    *,
    steps: int = 200,
    chunk: int = 0,
    rounds: int = 5,
    refine: int = 48,
    iterations: int = 200,
    enough: float | None = None,
) -> float | None:
    """The last level in [lo, hi] before the vectorised ``margin`` turns negative (or NaN),
    or None where it never does: the answer of :func:`vdyn.physics.solve.first_failure`
    with the predicate ``margin >= 0``, found with far fewer evaluations of the margin.

    The grid of ``steps + 1`` levels is scanned ``chunk`` levels per call (all at once for
    0) up to its first failing level. That cell is then narrowed as ``first_failure`` does
    — ``rounds`` times to the first failing one of ``refine`` levels across it — but
    without evaluating those levels: the Illinois method on the margin (continuous where it
    is finite; one level per call, a bisection after a step that has not halved the
    bracket over two steps) narrows a bracket [p, q] of the crossing, margin(p) ≥ 0 >
    margin(q), until the crossing is known to a thousandth of the last round's spacing;
    then the one level of the last round just above p is evaluated: where it fails, the
    levels up to p pass and those from it on fail — every round's cell is then known, as
    it is for a margin that crosses zero once in the cell. Where the failing end's margin
    is not finite (no value to interpolate) a round's levels are evaluated, in one call, as
    ``first_failure`` does. Returns the last passing level of the last round.

    A caller that needs the answer only below ``enough`` gets, once the margin is known to
    pass at or above it (the scan's last passing level, or one evaluation at the level of
    the last round just above ``enough``), that level instead: a passing level at or above
    ``enough`` and at or below the answer.
    """
    grid = np.linspace(lo, hi, steps + 1)
    size = chunk or grid.size
    a: float | None = None
    fa = 0.0
    for start in range(0, grid.size, size):
        part = grid[start : start + size]
        m = np.asarray(margin(part), dtype=float)
        bad = np.nonzero(~(m >= 0))[0]
        if bad.size:
            k = int(bad[0])
            if k > 0:
                a, fa = float(part[k - 1]), float(m[k - 1])
            elif a is None:
                return float(grid[0])
            b, fb = float(part[k]), float(m[k])
            break
        a, fa = float(part[-1]), float(m[-1])
    else:
        return None
    assert a is not None  # the first level failing returned above

    def at(x: float) -> float:
        return float(np.asarray(margin(np.array([x])), dtype=float)[0])

    def rounds_from(a: float, b: float, p: float, n: int) -> tuple[float, float]:
        """The cell of ``n`` more rounds where the levels up to p pass and those above fail."""
        for _ in range(n):
            inner = np.linspace(a, b, refine + 2)[1:-1]
            k = int(np.searchsorted(inner, p, side="right"))  # the first inner level above p
            a = float(inner[k - 1]) if k > 0 else a
            b = float(inner[k]) if k < refine else b
        return a, b

    left = rounds
    p, fp, q, fq = a, fa, b, fb  # the bracket of the crossing: margin(p) >= 0 > margin(q)
    if enough is not None and enough <= a:
        return float(a)
    if enough is not None and a <= enough < b:
        floor = rounds_from(a, b, enough, rounds)[1]
        if floor < b:
            m_floor = at(floor)
            if m_floor >= 0:
                return floor
            q, fq = floor, m_floor  # the crossing is below it
    while left and not math.isfinite(fq):  # no value to interpolate: the round's levels, as first_failure
        inner = np.linspace(a, b, refine + 2)[1:-1]
        m = np.asarray(margin(inner), dtype=float)
        bad = np.nonzero(~(m >= 0))[0]
        k = int(bad[0]) if bad.size else refine
        if k > 0:
            a, p, fp = float(inner[k - 1]), float(inner[k - 1]), float(m[k - 1])
        if k < refine:
            b = float(inner[k])
            if b <= q:
                q, fq = b, float(m[k])
        left -= 1
    if not left:
        return float(a)
    resolution = (b - a) / (refine + 1) ** left  # the spacing of the last round's levels
    side = 0
    widths = [math.inf, q - p]  # the bracket two steps ago and one step ago
    halve = probed = False
    for _ in range(iterations):
        # Illinois steps until the crossing is known to a small part of the last round's spacing
        if q - p <= resolution or fp == 0:
            sharp = q - p <= resolution or not probed  # a margin of 0 passing on after a probe: bisect
        else:
            sharp = math.isfinite(fq) and fp * (q - p) / (fp - fq) < 1e-3 * resolution
        if sharp:
            last, above = rounds_from(a, b, p, left)
            if above >= q:
                return last
            fx = at(above)  # the level just above p of the last round decides every round
            if not fx >= 0:
                return last
            p, fp, side, halve, probed = above, fx, 0, False, True
            continue
        probed = False
        x = 0.5 * (p + q)
        if not halve and math.isfinite(fq) and fp != fq:
            falsi = p + fp * (q - p) / (fp - fq)
            if p < falsi < q:
                x = falsi
        fx = at(x)
        if fx >= 0:
            p, fp = x, fx
            if side == 1:
                fq *= 0.5  # Illinois: the failing end was kept twice
            side = 1
        else:
            q, fq = x, fx
            if side == -1:
                fp *= 0.5
            side = -1
        width = q - p
        halve = width > 0.5 * widths[0]
        widths = [widths[1], width]
    return rounds_from(a, b, p, left)[0]  # out of steps: the levels up to p are known to pass


def path_radius(speed, level_g, g=G0):
    """Radius (m) of the steady turn at ``speed`` (m/s) and lateral acceleration ``level_g``
    (in g): R = V²/(y·g).
    """
    return speed**2 / (level_g * g)


def critical_speed_squared(wheelbase, dadpsi_front, dadpsi_rear, g=G0):
    """V_c² = g·L / ((dα/dψ)_R − (dα/dψ)_F) (eq. 13) where positive (local oversteer), else NaN."""
    denom = np.asarray(dadpsi_rear) - np.asarray(dadpsi_front)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denom > 0, g * wheelbase / denom, np.nan)


def stability_margins(a, b, k, wheelbase, speed_squared, dadpsi_front, dadpsi_rear, g=G0):
    """The two stability conditions of LR 314 appendix 6.2 (eqs 16–17 of the main text).

    From the 2-DOF perturbation equations at constant speed and steer, with axle slopes
    psi' = dψ/dα (derived here again because the OCR of eqs 21–22 is garbled)::

        S1 = (k² + a²)·b·psi'_F + (k² + b²)·a·psi'_R                > 0   (16)
        S2 = g·L·psi'_F·psi'_R / V² − psi'_F + psi'_R               > 0   (17)

    For positive slopes S2 > 0 is eq. 17, (dα/dψ)_F − (dα/dψ)_R + g·L/V² > 0. ``k`` may
    be None: on the rising branch both slopes are positive and S1 holds for any k.
    Returns (S1, S2) with S1 = +1 where it cannot be evaluated but must hold.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        pf = 1.0 / np.asarray(dadpsi_front)
        pr = 1.0 / np.asarray(dadpsi_rear)
        if k is None:
            s1 = np.where((pf > 0) & (pr > 0), 1.0, np.nan)
        else:
            s1 = (k**2 + a**2) * b * pf + (k**2 + b**2) * a * pr
        s2 = g * wheelbase * pf * pr / np.asarray(speed_squared) - pf + pr
    return s1, s2


def slope_along_solution(partial_alpha, partial_level, required_rate):
    """Slope of an axle's side force against its slip angle along the steady-state solution.

    The one stability slope of every command. At a steady state the axle gives the side
    force it must, S(α, y) = S_req(y); as the level y (lateral acceleration in g) grows its
    wheel loads and longitudinal forces move with it, so the slip angle of the solution
    grows at dα/dy = (dS_req/dy − ∂S/∂y)/(∂S/∂α), and::

        dS_req/dα = (∂S/∂α) · (dS_req/dy) / (dS_req/dy − ∂S/∂y)

    This is the slope of the ψ–α curve as LR 314 draws it (each point at the load
    transfer of its own ψ, §3.4.3), the (dψ/dα) of its stability conditions (eqs 16–17,
    33). ``handling-diagram`` uses it with ψ = S/W_axle (dS_req/dy = 1),
    ``combined-braking-envelope`` with forces in N.

    Parameters
    ----------
    partial_alpha : array_like
        ∂S/∂α at fixed loads and longitudinal forces (force per rad).
    partial_level : array_like
        ∂S/∂y at fixed slip angle (force per unit level).
    required_rate : array_like
        dS_req/dy (force per unit level).

    Returns
    -------
    numpy.ndarray
        dS/dα along the solution (force per rad); infinite where the loads alone supply
        the extra force, negative where the solution turns back.
    """
    denom = np.asarray(required_rate, dtype=float) - np.asarray(partial_level, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(denom != 0, np.asarray(partial_alpha) * np.asarray(required_rate) / denom, np.inf)


def steady_drive_force(
    weight, front_axle_load, level, delta, beta_iso, front_rolling_drag, rear_rolling_drag, aero_drag, drive_front_share
):
    """Drive force (N, both driven axles together) that holds the speed in a steady turn.

    LR 314 appendix 6.4, eq. 42 at zero deceleration (m = 0), solved for the brake force
    B = −(drive): with the front side force S_F = W_f·y of the ψ–α method, steer δ and the
    paper's body slip β_p = −β (nose toward the centre; ``beta_iso`` is ISO 8855's β)::

        −B·(φ cos δ + 1 − φ) = W·y·sin β_p + S_F sin δ + D_F cos δ + D_R + D_A cos β_p

    φ = ``drive_front_share``. The first term is the component of the centripetal force
    along the body (the "power needed at the rear wheels" of §4.2); the second is the drag
    of the steered front side force.

    Parameters
    ----------
    weight, front_axle_load : float
        W and the static front axle load W_f (N).
    level : array_like
        Lateral acceleration y = a_y/g (-).
    delta, beta_iso : array_like
        Steer angle and ISO body slip angle (rad).
    front_rolling_drag, rear_rolling_drag, aero_drag : array_like
        Rolling drags of the axles and aerodynamic drag (N).
    drive_front_share : float
        Share of the drive force on the front axle (0 rear drive, 1 front drive).
    """
    beta_p = -np.asarray(beta_iso, dtype=float)
    delta = np.asarray(delta, dtype=float)
    side_front = front_axle_load * np.asarray(level, dtype=float)
    need = (
        weight * np.asarray(level) * np.sin(beta_p)
        + side_front * np.sin(delta)
        + front_rolling_drag * np.cos(delta)
        + rear_rolling_drag
        + aero_drag * np.cos(beta_p)
    )
    return need / (drive_front_share * np.cos(delta) + 1.0 - drive_front_share)
