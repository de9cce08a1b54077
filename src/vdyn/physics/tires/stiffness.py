"""Tyre properties shared by the cornering calculators: the cornering stiffness at the
operating point, and the side force of a wheel that carries a longitudinal force.

**One cornering stiffness.** Every cornering command (``understeer``, ``transient``,
``handling-diagram``, ``tire --table summary``) takes a tyre's cornering stiffness from
:func:`cornering_stiffness_at`: ∂F_y/∂α at α = 0 (camber 0) at the wheel's static load,
including the shifts of the curve (a ``.tir`` file's S_Hy, S_Vy), and, for a wheel that
carries a steady drive or braking force, with that longitudinal force held.

**Combined slip.** A wheel carrying |F_x| = F_b runs at the longitudinal slip κ where the
tyre's braking force −F_x(κ, α) first reaches F_b going from κ = 0 toward locking (the
rising branch). The forces are those of the cornering commands' one combined-slip model
(:class:`vdyn.physics.tires.combined.CombinedCurve`): a tyre with a combined law of its own
(a ``.tir`` Magic Formula, ``combined_curve``) by its :meth:`~vdyn.physics.tires.base.Tire.forces`,
every other by the similarity method (:func:`vdyn.physics.tires.slip.similarity_forces`). A
drive force uses the braking side of the curve by its magnitude, as that model does.
Solving κ exactly here, rather than reading an interpolated curve, is what makes the
stability slopes of ``handling-diagram`` smooth in the lateral acceleration.
"""

from __future__ import annotations

import numpy as np

#: Models whose ``stiffness(fz)`` is the exact slope of their pure curve at α = 0 (the curve
#: has no shift): linear (C·α), Dugoff (C·tan α below sliding), magic formula (B·C·D), brush
#: (C_α), Burckhardt ((c1·c2 − c3)·F_z), measured curves (their first segment's slope).
ANALYTIC_MODELS = frozenset({"linear", "dugoff", "magic-formula", "brush", "burckhardt", "table"})

#: Slip-angle step (rad) of the central differences: truncation error (B·h)²/6 ≈ 2e-9
#: relative for a curve of shape factor B up to 30 /rad, rounding error about
#: 1e-16·|F_y|/h (1e-9 N/rad at 100 N of offset), both far below a stiffness's last digit.
SLIP_ANGLE_STEP = 1e-5
#: Bracket expansion of the longitudinal-slip solve: its first guess times this, each step.
EXPAND = 1.6
EXPANSIONS = 24
ILLINOIS_STEPS = 60
#: κ where a wheel locks, for models without a range of their own (κ = −1: the wheel stopped).
LOCKED_SLIP = -1.0 + 1e-9


def interp_extrapolate(x, xs, ys):
    """Piecewise-linear interpolation in ascending ``xs``, linear extrapolation beyond the ends."""
    x = np.asarray(x, dtype=float)
    xs = np.asarray(xs, dtype=float)
    ys = np.asarray(ys, dtype=float)
    y = np.interp(x, xs, ys)
    if x.size and xs[0] <= x.min() and x.max() <= xs[-1]:  # inside the table (no NaN): no extrapolation
        return y
    lo = (ys[1] - ys[0]) / (xs[1] - xs[0])
    hi = (ys[-1] - ys[-2]) / (xs[-1] - xs[-2])
    y = np.where(x < xs[0], ys[0] + lo * (x - xs[0]), y)
    return np.where(x > xs[-1], ys[-1] + hi * (x - xs[-1]), y)


def cornering_stiffness(load, constant=None, table=None):
    """Per-tyre cornering stiffness (N/rad) at per-tyre ``load``.

    A constant stiffness, or a table of (load, stiffness) pairs: piecewise linear, linearly
    extrapolated beyond its ends and never below zero (a stiffness cannot change sign).
    """
    if table is not None:
        loads, stiffness = np.asarray(table, dtype=float).T
        return np.maximum(interp_extrapolate(load, loads, stiffness), 0.0)
    return np.full(np.shape(load), constant, dtype=float)


def combined_forces(tire, alpha, kappa, fz):
    """(F_x, F_y) (N) of one tyre at slip angle ``alpha`` (rad), slip ratio ``kappa`` and load
    ``fz`` (N) by the cornering commands' combined-slip model (module docstring)."""
    if getattr(tire, "combined_curve", None) is not None:
        return tire.forces(alpha=alpha, kappa=kappa, fz=fz)
    from vdyn.physics.tires.slip import similarity_forces

    return similarity_forces(tire, alpha, kappa, fz)


def braking_slip(tire, alpha, fz, force, guess=None):
    """(κ, carried): the longitudinal slip (≤ 0) at which the tyre's braking force −F_x at
    slip angle ``alpha`` (rad) and load ``fz`` (N) first reaches ``force`` (N, ≥ 0), going
    from κ = 0 toward locking; ``carried`` is False where no κ on the rising branch does
    (the wheel locks). Arrays broadcast.

    The bracket: κ = 0, then a Newton step from κ = 0 on the slope there, expanded by
    :data:`EXPAND` until the braking force reaches the demand (or falls: the peak passed
    without reaching it); then the Illinois method to the last bit. With a ``guess`` (κ of a
    nearby state) Newton steps from it first; a state they do not settle on the rising branch
    is solved from κ = 0.
    """
    alpha, fz, force = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, fz, force)))
    shape = alpha.shape
    if guess is not None:
        guess = np.broadcast_to(np.asarray(guess, dtype=float), shape).ravel()
    kappa, carried = _braking_slip(tire, alpha.ravel(), fz.ravel(), force.ravel(), guess)
    return kappa.reshape(shape), carried.reshape(shape)


def _braking_slip(tire, alpha, fz, force, guess):
    """:func:`braking_slip` on flat arrays."""
    end = float(getattr(tire, "kappa_lock", LOCKED_SLIP))
    tol = 1e-13 * np.maximum(np.abs(force), 1.0)

    def excess_at(k):
        """−F_x − force at slips ``k`` (the states' shape plus a trailing axis): one evaluation."""
        return -combined_forces(tire, alpha[..., None], k, fz[..., None])[0] - force[..., None]

    def excess(k):
        return excess_at(k[..., None])[..., 0]

    free = force == 0  # free rolling: κ = 0, the pure curve
    if guess is not None:
        kappa, settled = _newton(excess_at, guess, tol, end)
        settled = settled | free
        kappa = np.where(free, 0.0, kappa)
        if settled.all():
            return kappa, settled
        rest = ~settled  # solved from κ = 0, alone
        kappa[rest], settled[rest] = _braking_slip(tire, alpha[rest], fz[rest], force[rest], None)
        return kappa, settled

    step = 1e-4 * end  # toward locking
    two = excess_at(np.broadcast_to([0.0, step], alpha.shape + (2,)))
    f0 = two[..., 0]
    slope = (two[..., 1] - f0) / step  # d(excess)/dκ < 0 on the rising branch
    with np.errstate(divide="ignore", invalid="ignore"):
        guess = np.where(slope < 0, -f0 / slope, step)
    hi = np.clip(guess, end, 0.5 * step)
    lo = np.zeros(alpha.shape)
    f_lo, f_hi = f0, excess(hi)
    done = free | (f0 >= 0)  # κ = 0 already carries the demand
    open_ = ~done & (f_hi < 0)
    fell_any = np.zeros(alpha.shape, dtype=bool)
    peak_lo, peak_hi = lo.copy(), hi.copy()
    for _ in range(EXPANSIONS):
        if not open_.any():
            break
        nxt = np.where(open_, np.maximum(hi * EXPAND, end), hi)
        f_nxt = excess(nxt)
        fell = open_ & (f_nxt < f_hi)  # past the peak of the braking force without reaching it
        fell_any |= fell
        peak_lo, peak_hi = np.where(fell, lo, peak_lo), np.where(fell, nxt, peak_hi)
        move = open_ & ~fell
        lo, f_lo = np.where(move, hi, lo), np.where(move, f_hi, f_lo)
        hi, f_hi = np.where(move, nxt, hi), np.where(move, f_nxt, f_hi)
        at_end = move & (nxt <= end) & (f_nxt < 0)
        open_ &= ~(fell | at_end) & (f_hi < 0)
    if fell_any.any():  # a peak between lo and the step that fell: its top may still carry the demand
        top_k, top_f = _peak_between(excess, peak_lo, peak_hi, fell_any)
        reach = fell_any & (top_f >= 0)
        hi, f_hi = np.where(reach, top_k, hi), np.where(reach, top_f, f_hi)
    carried = done | (f_hi >= 0)
    running = carried & ~done
    side = np.zeros(alpha.shape)
    # the answer: the bracket end nearer the root by its true (not Illinois-halved) value
    best = np.where(-f_lo < f_hi, lo, hi)
    best_f = np.minimum(-f_lo, f_hi)
    for _ in range(ILLINOIS_STEPS):
        if not running.any():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(f_hi != f_lo, hi - f_hi * (hi - lo) / (f_hi - f_lo), 0.5 * (lo + hi))
        x = np.clip(np.nan_to_num(x), np.minimum(lo, hi), np.maximum(lo, hi))
        fx = excess(x)
        closer = running & (np.abs(fx) < best_f)
        best, best_f = np.where(closer, x, best), np.where(closer, np.abs(fx), best_f)
        up = fx >= 0
        keep_lo, keep_hi = running & up, running & ~up
        f_lo = np.where(keep_lo & (side == 1), 0.5 * f_lo, f_lo)
        f_hi = np.where(keep_hi & (side == -1), 0.5 * f_hi, f_hi)
        hi, f_hi = np.where(keep_lo, x, hi), np.where(keep_lo, fx, f_hi)
        lo, f_lo = np.where(keep_hi, x, lo), np.where(keep_hi, fx, f_lo)
        side = np.where(running, np.where(up, 1, -1), side)
        running &= ~((np.abs(fx) <= tol) | (np.abs(hi - lo) <= 1e-15))
    kappa = np.where(done, 0.0, best)
    return kappa, carried


def _newton(excess_at, guess, tol, end, steps: int = 5, dk: float = -1e-7):
    """(κ, settled): Newton steps on the braking force's excess from ``guess``, each with its
    slope from a second point ``dk`` toward locking in the same evaluation; settled where
    |excess| ≤ ``tol`` on the rising branch (slope < 0, κ in [end, 0])."""
    kappa = np.array(guess, dtype=float)
    settled = np.zeros(kappa.shape, dtype=bool)
    for _ in range(steps):
        two = excess_at(np.stack([kappa, kappa + dk], axis=-1))
        f = two[..., 0]
        slope = (two[..., 1] - f) / dk
        rising = (slope < 0) & np.isfinite(f)
        settled = rising & (np.abs(f) <= tol)
        go = rising & ~settled
        if not go.any():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            kappa = np.where(go, np.clip(kappa - f / slope, end, 0.0), kappa)
    return kappa, settled


def _peak_between(excess, a, b, where, steps: int = 24):
    """(κ, excess) at the largest braking force between κ = a and b: golden-section search
    (one new evaluation per step) on the states ``where``, the bracket 0.618²⁴ ≈ 1e-5 of its
    width at the end (the top's value then exact to its curvature times that squared)."""
    ratio = 0.5 * (np.sqrt(5.0) - 1.0)
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = excess(c), excess(d)
    for _ in range(steps):
        left = where & (fc > fd)  # the top lies in [a, d]: d ← c, a new c
        right = where & ~left  # in [c, b]: c ← d, a new d
        a, b = np.where(right, c, a), np.where(left, d, b)
        c_new, d_new = b - ratio * (b - a), a + ratio * (b - a)
        x = np.where(left, c_new, d_new)
        fx = excess(x)
        d, fd = np.where(left, c, d), np.where(left, fc, fd)
        c, fc = np.where(right, d, c), np.where(right, fd, fc)
        c, fc = np.where(left, x, c), np.where(left, fx, fc)
        d, fd = np.where(right, x, d), np.where(right, fx, fd)
    best = np.where(fc >= fd, c, d)
    return best, np.maximum(fc, fd)


def side_force_at(tire, alpha, fz, force, guess=None):
    """(F_y, carried, κ): the side force (N) of a wheel at slip angle ``alpha`` (rad) and load
    ``fz`` (N) carrying a longitudinal force of magnitude ``force`` (N), and its slip
    (:func:`braking_slip`, from ``guess`` where given; the pure curve where ``force`` is 0);
    ``carried`` False where the wheel locks (F_y then that of the last κ tried: use the
    caller's locked-wheel law there)."""
    alpha, fz, force = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, fz, force)))
    kappa, carried = braking_slip(tire, alpha, fz, np.abs(force), guess)
    return combined_forces(tire, alpha, kappa, fz)[1], carried, kappa


def cornering_stiffness_at(tire, fz, longitudinal_force=0.0):
    """The cornering stiffness at the operating point (N/rad, per tyre): ∂F_y/∂α at α = 0,
    camber 0, load ``fz`` (N), with a longitudinal force of magnitude ``longitudinal_force``
    (N) held (module docstring), including the shifts of the curve.

    Free rolling, a model of :data:`ANALYTIC_MODELS` gives its exact slope ``stiffness(fz)``;
    otherwise (a ``.tir`` file, whose shifts move the curve, or a wheel carrying a
    longitudinal force) the central difference (F_y(h) − F_y(−h))/(2h) of the side force
    along the held longitudinal force, h = :data:`SLIP_ANGLE_STEP`, at most a thousandth of
    the slip κ the force needs: the side force bends on the scale of that slip (the combined
    slip's σ = u0 at α = 0), and the difference's error is (h/u0)² times a few thousandths.

    Parameters
    ----------
    tire : vdyn.physics.tires.base.Tire
        The tyre (per tyre, SI).
    fz : array_like
        Vertical load (N).
    longitudinal_force : array_like
        |F_x| the wheel carries (N), drive or braking.

    Returns
    -------
    numpy.ndarray
        N/rad; NaN where the wheel cannot carry the longitudinal force (it locks or spins).
    """
    fz, fb = np.broadcast_arrays(np.asarray(fz, dtype=float), np.abs(np.asarray(longitudinal_force, dtype=float)))
    free = fb == 0
    if free.all() and tire.model in ANALYTIC_MODELS:
        return np.asarray(tire.stiffness(fz), dtype=float)
    kappa, carried = braking_slip(tire, np.zeros(fz.shape), fz, fb)
    h = np.where(free, SLIP_ANGLE_STEP, np.clip(1e-3 * np.abs(kappa), 1e-9, SLIP_ANGLE_STEP))
    up, up_carried, _ = side_force_at(tire, h, fz, fb, kappa)
    down, down_carried, _ = side_force_at(tire, -h, fz, fb, kappa)
    slope = np.where(carried & up_carried & down_carried, (up - down) / (2.0 * h), np.nan)
    if tire.model in ANALYTIC_MODELS:
        slope = np.where(free, np.asarray(tire.stiffness(fz), dtype=float), slope)
    return slope
