"""Non-linear steady-state handling: Harris & Riley's psi–alpha method (RRL LR 314, section 3).

psi_F(alpha) = front axle side force / static front axle load (eq. 3), likewise psi_R; in a
steady turn psi_F = psi_R = a_y/g (eq. 4). Solvers work on whole grids of slip angle and
lateral-acceleration level at once (numpy broadcasting), then refine by vectorised
bracketing steps (Illinois, golden section) — no per-point scipy calls.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from vdyn import G0

#: psi(alpha, y) -> psi, broadcasting alpha (rad) against level y (a_y/g)
PsiFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]

ALPHA_MAX = np.radians(30.0)  # the small-angle theory ends well before this
ALPHA_GRID = np.linspace(0.0, ALPHA_MAX, 601)  # 0.05 deg steps: brackets only, Illinois refines


def rising_branch_slip(psi: PsiFunction, levels, *, grid=ALPHA_GRID, iterations: int = 64, tol: float = 1e-13):
    """Slip angle where psi(alpha, y) first reaches y, searching up from alpha = 0.

    The first crossing on the grid brackets the root; the Illinois method (modified regula
    falsi, superlinear) then refines every level at once, each level until its ψ is within
    ``tol`` of y — a few steps where bisection needed 32. The bracket is kept, and a step
    that has not halved it over two steps is followed by a bisection, so that a curve with
    a kink or a jump inside the bracket (saturation, a wheel locking) still converges at
    least as bisection does, to the crossing. Returns NaN for levels the curve never
    reaches (beyond the axle's limit).
    """
    y = np.atleast_1d(np.asarray(levels, dtype=float))
    values = psi(grid[None, :], y[:, None])
    reached = values >= y[:, None]
    reached[:, 0] |= y <= 0
    ok = reached.any(axis=1)
    j = np.argmax(reached, axis=1)
    rows = np.arange(y.size)
    lo, hi = grid[np.maximum(j - 1, 0)], grid[j]
    f_lo = values[rows, np.maximum(j - 1, 0)] - y
    f_hi = values[rows, j] - y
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


def peak_psi(psi: PsiFunction, levels, *, grid=ALPHA_GRID, iterations: int = 40, tol: float = 1e-8):
    """The highest psi each curve reaches, per level: the grid maximum, refined by a
    vectorised golden-section search between its neighbours (never above the true peak),
    at most ``iterations`` steps, until every bracket is narrower than ``tol`` (rad: the
    peak's value is then exact to about psi''·tol², far below 1e-12)."""
    y = np.atleast_1d(np.asarray(levels, dtype=float))
    values = psi(grid[None, :], y[:, None])
    i = np.argmax(values, axis=1)
    a = grid[np.maximum(i - 1, 0)]
    b = grid[np.minimum(i + 1, grid.size - 1)]
    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = psi(c, y), psi(d, y)
    for _ in range(iterations):
        left = fc > fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        d_new = np.where(left, c, a + ratio * (b - a))
        c_new = np.where(left, b - ratio * (b - a), d)
        f_new = psi(np.where(left, c_new, d_new), y)  # the one new point of each level
        fc_new = np.where(left, f_new, fd)
        fd = np.where(left, fc, f_new)
        fc, c, d = fc_new, c_new, d_new
        if np.all(b - a <= tol):
            break
    return np.maximum(values[np.arange(y.size), i], np.maximum(fc, fd))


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
