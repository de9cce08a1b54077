"""The Burckhardt friction law (M. Burckhardt, *Fahrwerktechnik: Radschlupf-Regelsysteme*,
Vogel 1993; as given by U. Kiencke & L. Nielsen, *Automotive Control Systems*, Springer,
ch. "Tire models"): the friction coefficient of a slip s ∈ [0, 1]::

    μ(s) = c1·(1 − exp(−c2·s)) − c3·s

TME102 exam 2015, problem 1a, writes it for the lateral force against slip angle and finds
the cornering stiffness C = dF/ds at 0 = c1·c2 − c3 (per unit load here), the slip of the
peak s* = ln(c1·c2/c3)/c2 and the peak μ* = c1 − (c3/c2)·(1 + ln(c1·c2/c3)) (its eqs 4–6,
written there with the exponent's sign folded into c2).

Surfaces (:data:`SURFACES`, Kiencke & Nielsen's table of Burckhardt's values): c1 is about
the friction the curve approaches, c2 how fast it gets there, c3 the fall beyond the peak.

Slips (Kiencke & Nielsen's definitions, so that the published surface curves are the pure
curves): longitudinal s_x = (v − ωr)/v = −κ braking, (ωr − v)/(ωr) = κ/(1 + κ) driving;
lateral s_y = sin α (the side-slip velocity over the wheel's speed). Combined slip uses
the resultant slip: s = sqrt(s_x² + s_y²), F = μ(min(s, 1))·F_z along the slip vector,
F_x = F·s_x/s, F_y = F·s_y/s (:meth:`BurckhardtTire.forces`). Beyond s = 1 the law is held
at μ(1), the locked-wheel (full sliding) value: the formula is fitted on s ∈ [0, 1] only.

In the cornering commands the lateral curve F_y(α) = μ(sin α)·F_z is the master curve of
vdyn's one combined-slip method (:mod:`vdyn.physics.tires.combined`) with C_x = C_α
(isotropic, as the resultant-slip law is): the same peak, the same pure curves, and the
same sharing along the slip vector as the native law to first order in slip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdyn.physics.tires.base import NEAR_HALF_PI, Tire

#: (c1, c2, c3) per surface: Burckhardt (1993) via Kiencke & Nielsen, *Automotive Control
#: Systems*, table of tyre-road friction parameters. The dry-asphalt triple is checked
#: against a public implementation (rdanielsn/abs-simulation, braking_model.py).
SURFACES: dict[str, tuple[float, float, float]] = {
    "dry-asphalt": (1.2801, 23.99, 0.52),
    "wet-asphalt": (0.857, 33.822, 0.347),
    "cobblestone": (1.3713, 6.4565, 0.6691),  # dry cobblestone
    "snow": (0.1946, 94.129, 0.0646),
    "ice": (0.05, 306.39, 0.001),
}


def friction_coefficient(slip, c1, c2, c3):
    """μ(s) = c1(1 − e^(−c2·s)) − c3·s of a slip magnitude ``slip`` (held at s = 1 beyond it).

    Parameters
    ----------
    slip : slip magnitude s ≥ 0 (-); c1, c2, c3 : Burckhardt's coefficients (-).
    """
    s = np.minimum(np.abs(np.asarray(slip, dtype=float)), 1.0)
    return c1 * (1.0 - np.exp(-c2 * s)) - c3 * s


def initial_slope(c1, c2, c3):
    """dμ/ds at s = 0 = c1·c2 − c3 (TME102 2015, problem 1a, eq 4): the cornering (and
    longitudinal) stiffness per unit load."""
    return c1 * c2 - c3


def peak_slip(c1, c2, c3):
    """s* = ln(c1·c2/c3)/c2 (TME102 2015, problem 1a, eq 5), limited to the law's range
    [0, 1] (c3 = 0: the curve rises to s = 1)."""
    with np.errstate(divide="ignore"):
        s = np.log(c1 * c2 / c3) / c2 if c3 > 0 else np.inf
    return float(np.clip(s, 0.0, 1.0))


def peak_friction(c1, c2, c3):
    """μ* = μ(s*) = c1 − (c3/c2)(1 + ln(c1·c2/c3)) for s* in (0, 1) (TME102 2015, problem 1a,
    eq 6), else μ at the limited s*."""
    return float(friction_coefficient(peak_slip(c1, c2, c3), c1, c2, c3))


def longitudinal_slip(kappa):
    """Burckhardt's longitudinal slip s_x (signed like κ): κ braking (|κ| = (v − ωr)/v),
    κ/(1 + κ) driving ((ωr − v)/(ωr)); κ = (ωr − v)/v is the SAE slip ratio."""
    kappa = np.asarray(kappa, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(kappa < 0, np.maximum(kappa, -1.0), kappa / (1.0 + np.maximum(kappa, 0.0)))


def branch_slip(target, rising: bool, c1, c2, c3, iterations: int = 6):
    """The slip s where μ(s) = ``target`` on the rising (s ≤ s*) or the falling (s* ≤ s ≤ 1)
    branch of the law, in closed form up to a Lambert-W root (derived here).

    With u = c1·e^(−c2·s) the law reads u = c1 − t − c3·s; put y = c2·u/c3, then
    y − ln y = −L with L = ln(c1·c2/c3) − c2·(c1 − t)/c3, and s = (c1 − t)/c3 − y/c2. At the
    peak y = 1 (μ'(s*) = 0 ⇔ c1·c2·e^(−c2·s*) = c3); the rising branch has y ≥ 1 (the W₋₁
    branch), the falling one y ≤ 1 (W₀, solved in w = ln y). Newton from the asymptotic
    starts (y ≈ −L + ln(−L); w ≈ L) or, near the peak, from y ≈ 1 ± sqrt(2(−L − 1)),
    converges to rounding in a few steps. ``c3 = 0``: s = −ln(1 − t/c1)/c2, no falling branch.

    Parameters
    ----------
    target : array_like
        μ to reach (-), between 0 and the peak (rising) or μ(1) and the peak (falling).
    rising : bool
        Which branch.
    c1, c2, c3 : float
        Burckhardt's coefficients (-).
    """
    t = np.asarray(target, dtype=float)
    if c3 <= 0:
        with np.errstate(divide="ignore"):
            s = -np.log1p(-np.minimum(t / c1, 1.0)) / c2 if rising else np.ones_like(t)
        return np.clip(s, 0.0, 1.0)
    s_peak = peak_slip(c1, c2, c3)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a tiny c3: the fallback below
        L = np.log(c1 * c2 / c3) - c2 * (c1 - t) / c3
        m = np.maximum(-L - 1.0, 0.0)  # 0 at the peak
        near = np.sqrt(2.0 * m)
    if rising:
        with np.errstate(invalid="ignore", over="ignore"):
            y = np.where(m < 1.0, 1.0 + near, -L + np.log(np.maximum(-L, 1.0)))
        for _ in range(iterations):
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                step = (y - np.log(y) + L) / (1.0 - 1.0 / y)
            y = np.maximum(y - np.where(np.isfinite(step), step, 0.0), 1.0)
    else:
        w = np.where(m < 1.0, np.log(np.maximum(1.0 - near, 1e-12)), L)
        for _ in range(iterations):
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                step = (np.exp(w) - w + L) / (np.exp(w) - 1.0)
            w = np.minimum(w - np.where(np.isfinite(step), step, 0.0), 0.0)
        y = np.exp(w)
    with np.errstate(invalid="ignore", over="ignore"):
        s = (c1 - t) / c3 - y / c2
        s = np.clip(s, 0.0, s_peak) if rising else np.clip(s, s_peak, 1.0)
        # where the closed form loses its digits (c3 far below c1·c2: y and (c1 − t)/c3 cancel)
        # or the level is out of the branch's reach, bisection decides
        bad = ~(np.abs(friction_coefficient(s, c1, c2, c3) - t) <= 1e-9)
    if np.any(bad):
        lo, hi = (0.0, s_peak) if rising else (s_peak, 1.0)
        s = np.where(bad, _bisect_slip(t, lo, hi, c1, c2, c3), s)
    return s


def _bisect_slip(target, lo, hi, c1, c2, c3, iterations: int = 48):
    lo, hi = np.broadcast_arrays(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))
    lo, hi = lo.copy(), hi.copy()
    rising = friction_coefficient(hi, c1, c2, c3) >= friction_coefficient(lo, c1, c2, c3)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        below = (friction_coefficient(mid, c1, c2, c3) < target) == rising
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


@dataclass
class BurckhardtTire(Tire):
    """The Burckhardt law as a tyre: C_α = C_x = (c1·c2 − c3)·F_z, peak μ*·F_z, locked-wheel
    friction μ(1). ``mu`` and ``sliding_mu`` are set from the law."""

    c1: float = 0.0
    c2: float = 0.0
    c3: float = 0.0

    model = "burckhardt"

    def __post_init__(self):
        self.mu = peak_friction(self.c1, self.c2, self.c3)
        self.sliding_mu = float(friction_coefficient(1.0, self.c1, self.c2, self.c3))

    @property
    def coefficients(self) -> tuple[float, float, float]:
        return self.c1, self.c2, self.c3

    def stiffness(self, fz):
        return initial_slope(*self.coefficients) * np.maximum(np.asarray(fz, dtype=float), 0.0)

    def own_longitudinal_stiffness(self, fz):
        return self.stiffness(fz)

    def lateral_at(self, alpha, prepared):
        alpha = np.asarray(alpha, dtype=float)
        return np.sign(alpha) * friction_coefficient(np.sin(np.abs(alpha)), *self.coefficients) * prepared[0]

    def top(self, prepared):
        fz = np.asarray(prepared[0], dtype=float)
        return self.mu * fz, np.full(fz.shape, peak_slip(*self.coefficients) < 1.0)

    def _sigma(self, s):
        s = np.minimum(s, np.sin(NEAR_HALF_PI))
        return s / np.sqrt(1.0 - s * s)  # tan(asin s)

    def _target(self, prepared, force):
        fz = np.asarray(prepared[0], dtype=float)[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(fz > 0, np.asarray(force, dtype=float) / fz, 0.0)

    def master_slip(self, prepared, force):
        target = np.minimum(self._target(prepared, force), self.mu)
        return self._sigma(branch_slip(target, True, *self.coefficients))

    def falling_slip(self, prepared, force):
        target = np.maximum(self._target(prepared, force), self.sliding_mu)
        s = branch_slip(target, False, *self.coefficients)
        return self._sigma(np.where(target <= self.sliding_mu, 1.0, s))

    def forces(self, alpha, kappa, fz):
        """(F_x, F_y) (N) by the resultant-slip law of the module docstring."""
        alpha, kappa, fz = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, kappa, fz)))
        sx, sy = longitudinal_slip(kappa), np.sin(alpha)
        s = np.hypot(sx, sy)
        f = friction_coefficient(s, *self.coefficients) * np.maximum(fz, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(s > 0, f * sx / s, 0.0), np.where(s > 0, f * sy / s, 0.0)
