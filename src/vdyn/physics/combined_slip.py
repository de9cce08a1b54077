"""Combined slip: the side force a tyre gives at a slip angle while carrying a demanded
braking force (braking-force coefficient BFC = B/F_z), and when the wheel locks.

``dugoff``
    Combined by construction (Dugoff, Fancher & Segel 1970). With theoretical slips
    σ_x = κ/(1 − κ), σ_y = tan α/(1 − κ): F_x = C_x·σ_x·f(λ), F_y = C_α·σ_y·f(λ),
    λ = mu·F_z / (2·sqrt((C_x σ_x)² + (C_α σ_y)²)). The longitudinal slip κ is solved for
    the demanded force; the most the tyre can give at α is the κ → 1 limit,
    mu·F_z·C_x/sqrt(C_x² + C_α² tan² α), which falls as α grows.
every other model
    Friction-ellipse scaling of the pure lateral curve: F_y = F_y0(α)·sqrt(1 − (F_x/(mu·F_z))²),
    which keeps the resultant inside mu·F_z. The braking force the tyre can give at α is the
    same lock-onset limit as Dugoff's, mu·F_z·C_x/sqrt(C_x² + (C_α tan α)²) with
    C_x = ``longitudinal_stiffness`` (default 15·F_z per unit slip): mu·F_z at α = 0,
    falling as α grows.

A demand above what the tyre can give at its slip angle locks the wheel: it slides with
resultant ``sliding_mu``·F_z against the sliding velocity, F_x = mu_s·F_z·cos α,
F_y = mu_s·F_z·sin α — the sudden loss of side force of LR 314 §4.2 (Fig. 12b).
BFC = 0 is the pure lateral curve.
"""

from __future__ import annotations

import numpy as np

from vdyn.physics.tire_models import Tyre

#: Longitudinal slip stiffness when the spec gives none: 15 N per N of load per unit slip
#: (a typical passenger-car value; C_x/F_z of 10–20 is usual).
DEFAULT_LONGITUDINAL_STIFFNESS_PER_LOAD = 15.0


def available_braking(tyre: Tyre, alpha, fz):
    """Largest braking force (N) the tyre can carry at slip angle ``alpha`` without locking."""
    return _available(tyre, np.abs(np.asarray(alpha, dtype=float)), tyre.prepare(fz))


def _available(tyre: Tyre, alpha, prepared):
    """cap·C_x/sqrt(C_x² + (C_α·tan α)²): the braking force at the onset of lock (Dugoff's
    κ → 1 limit, used for every model): mu·F_z at α = 0, falling as α grows."""
    fz, c, cap = prepared
    if cap is None:  # measured curves: their own peak and initial slope
        cap = tyre.mu_at(fz) * fz
        c = tyre.stiffness(fz)
    cx = _cx(tyre, fz)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        denom = np.hypot(cx, c * np.tan(alpha))
        return np.where(np.isfinite(denom) & (denom > 0), cap * cx / denom, 0.0)


def _cx(tyre: Tyre, fz):
    if tyre.longitudinal_stiffness is not None:
        return float(tyre.longitudinal_stiffness)  # broadcasts in the arithmetic
    return DEFAULT_LONGITUDINAL_STIFFNESS_PER_LOAD * np.asarray(fz, dtype=float)


def combined_lateral(tyre: Tyre, alpha, fz, bfc, prepared=None):
    """(F_y, locked): side force (N) at ``alpha`` with a braking demand of ``bfc``·F_z.

    Vectorised over broadcast arrays; ``prepared`` = ``tyre.prepare(fz)`` may be passed in
    when the same loads are evaluated at many slip angles. ``locked`` is True where the
    wheel slides. A negative ``bfc`` (drive force) uses friction the same way.
    """
    prepared = tyre.prepare(fz) if prepared is None else prepared
    fz = prepared[0]
    alpha = np.asarray(alpha, dtype=float)
    demand = np.abs(np.asarray(bfc, dtype=float)) * fz
    available = _available(tyre, np.abs(alpha), prepared)
    locked = (demand > available) & (demand > 0)
    sliding = tyre.sliding * fz * np.sin(np.abs(alpha)) * np.sign(alpha)
    carried = np.minimum(demand, available)
    if tyre.model == "dugoff":
        fy = _dugoff_lateral(tyre, alpha, prepared, carried)
    else:
        cap = prepared[2] if prepared[2] is not None else tyre.mu_at(fz) * fz
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(cap > 0, np.minimum(carried / cap, 1.0), 0.0)
        fy = tyre.lateral_at(alpha, prepared) * np.sqrt(1.0 - ratio**2)
    return np.where(locked, sliding, fy), locked


def _dugoff_lateral(tyre: Tyre, alpha, prepared, fx, iterations: int = 30):
    """Dugoff side force with the longitudinal slip κ solved (bisection) for braking ``fx``."""
    fz, ca, cap = prepared
    cx = _cx(tyre, fz)
    t = np.tan(np.abs(alpha))

    def forces(sx):
        sy = t * (1.0 + sx)  # σ_y = tan α/(1 − κ) and 1/(1 − κ) = 1 + σ_x
        norm = np.sqrt((cx * sx) ** 2 + (ca * sy) ** 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = np.where(norm > 0, cap / (2.0 * norm), np.inf)
        f = np.where(lam < 1.0, lam * (2.0 - lam), 1.0)
        return cx * sx * f, ca * sy * f

    shape = np.broadcast(fx, t).shape
    lo, hi = np.zeros(shape), np.ones(shape)
    for _ in range(iterations):  # bisection on κ in [0, 1): F_x rises with κ
        kappa = 0.5 * (lo + hi)
        high = forces(kappa / (1.0 - kappa))[0] >= fx
        hi, lo = np.where(high, kappa, hi), np.where(high, lo, kappa)
    kappa = 0.5 * (lo + hi)
    sx = kappa / (1.0 - kappa)
    return np.sign(alpha) * forces(sx)[1]
