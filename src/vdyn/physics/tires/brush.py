"""The brush (elastic-foundation) tyre: bristles of lateral stiffness ``c`` per unit length
along a contact patch of length ``l = 2a``, each carried along in adhesion until the force it
needs exceeds the friction the local pressure allows, then sliding (Pacejka, *Tire and
Vehicle Dynamics*, 3rd ed. 2012, §3.2; Chalmers TME102 exam 2015, problem 2).

In the adhesion region the deflection grows linearly from the leading edge, v = σ·d
(d: distance behind the leading edge, σ the theoretical slip: tan α for pure side slip,
κ/(1 + κ) for pure longitudinal slip (Pacejka §3.2.1)), so the tread force per unit length
is c·σ·d; a bristle slides where that exceeds μ₀·q(d), and the sliding bristles carry
μ_s·q(d). Two pressure distributions q:

* ``parabolic`` (Pacejka §3.2.2): q = (3F_z/4a)(1 − x²/a²). With C_α = 2c·a² = c·l²/2 and
  λ = C_α·σ/(3μ₀F_z) the adhesion region is the front fraction 1 − λ of the patch, and
  integrating the two regions gives (derivation below, :func:`parabolic_force`)
  F = C_α·σ·(1 − λ)² + μ_s·F_z·(3λ² − 2λ³) for λ < 1, μ_s·F_z beyond. With μ_s = μ₀ this is
  Pacejka's single-friction brush result (§3.2.2), F = μF_z(3λ − 3λ² + λ³).
* ``uniform`` (TME102 problem 2): q = F_z/l. The deflection may reach D_m = μ₀F_z/(c·l)
  (problem 2a), so the patch adheres entirely up to tan α = μ₀F_z/(c·l²) (problem 2b:
  2.29° for F_z = 4 kN, l = 200 mm, c = 2.5 MPa, μ = 1); beyond it, with
  λ = 2C_α·σ/(μ₀F_z) > 1, F = μ₀F_z/(2λ) + μ_s·F_z·(1 − 1/λ), which for μ_s = μ₀ is the
  exam's problem 2c, F_y = μF_z − μ²F_z²/(2c·l²·tan α).

Combined slip: with isotropic bristles the deflection follows the slip vector, so the
resultant is the pure curve of the combined slip σ = sqrt((C_x σ_x/C_α)² + σ_y²) in lateral
units and the force points along the slip vector (Pacejka §3.2.3) — exactly the similarity
method of :mod:`vdyn.physics.tires.combined`, which therefore is this model's combined slip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdyn.physics.tires.base import NEAR_HALF_PI, Tire

PRESSURES = ("parabolic", "uniform")
_BISECTIONS = 48


# ---- the exam's closed forms (uniform pressure) -------------------------------------------


def max_deflection(fz, mu, tread_stiffness, contact_length):
    """D_m = μF_z/(c·l) (m): the bristle deflection at which the uniform pressure F_z/l can no
    longer hold a bristle (TME102 2015, problem 2a, eq 13).

    Parameters
    ----------
    fz : vertical load (N); mu : friction coefficient (-);
    tread_stiffness : c, lateral tread stiffness per unit length of patch (N/m²);
    contact_length : l (m).
    """
    return mu * np.asarray(fz, dtype=float) / (tread_stiffness * contact_length)


def max_adhesion_slip_angle(fz, mu, tread_stiffness, contact_length):
    """The largest slip angle (rad) with no sliding anywhere in the patch, uniform pressure:
    tan α = D_m/l = μF_z/(c·l²) (TME102 2015, problem 2b: 2.29°)."""
    return np.arctan(max_deflection(fz, mu, tread_stiffness, contact_length) / contact_length)


def sliding_lateral_force(alpha, fz, mu, tread_stiffness, contact_length):
    """F_y = μF_z − μ²F_z²/(2c·l²·tan α) (N): the lateral force once sliding has begun,
    uniform pressure and one friction coefficient (TME102 2015, problem 2c)."""
    t = np.tan(np.asarray(alpha, dtype=float))
    fz = np.asarray(fz, dtype=float)
    return mu * fz - (mu * fz) ** 2 / (2.0 * tread_stiffness * contact_length**2 * t)


def slip_stiffness(tread_stiffness, contact_length):
    """C = c·l²/2 = 2c·a² (N/rad, or N per unit slip): the brush's initial slope, the same for
    both pressure distributions (Pacejka §3.2.2; TME102 problem 2: F = c·tan α·l²/2 before
    sliding)."""
    return 0.5 * tread_stiffness * contact_length**2


# ---- the force of the slip magnitude -------------------------------------------------------


def parabolic_ratio(lam, mu, sliding_mu):
    """F/F_z against λ = C·σ/(3μ₀F_z) ≥ 0, parabolic pressure (λ ≥ 1: full sliding).

    Derivation: with ξ ∈ [0, 1] the distance behind the leading edge over 2a, the adhesion
    region is ξ < 1 − λ (bristle force 2C·σ·ξ dξ, since c·σ·(2aξ)·2a dξ) and the sliding
    region ξ > 1 − λ carries μ_s·6F_zξ(1 − ξ) dξ. So F = C·σ(1 − λ)² + μ_sF_z(3λ² − 2λ³), and
    C·σ = 3μ₀F_zλ: F/F_z = 3μ₀λ(1 − λ)² + μ_s(3λ² − 2λ³).
    """
    lam = np.minimum(np.asarray(lam, dtype=float), 1.0)
    return 3.0 * mu * lam * (1.0 - lam) ** 2 + sliding_mu * lam * lam * (3.0 - 2.0 * lam)


def parabolic_peak(mu, sliding_mu):
    """λ* = μ₀/(3μ₀ − 2μ_s): where d(F/F_z)/dλ = 0 (the quadratic (3μ₀ − 2μ_s)λ² −
    (4μ₀ − 2μ_s)λ + μ₀ = 0 has the roots 1 and λ*); 1 when μ_s = μ₀."""
    return mu / (3.0 * mu - 2.0 * sliding_mu)


def parabolic_lambda(target, mu, sliding_mu, rising: bool = True, polish: int = 2):
    """λ where :func:`parabolic_ratio` = ``target`` (F/F_z) on the rising (0 ≤ λ ≤ λ*) or
    the falling (λ* ≤ λ ≤ 1) branch: the roots of the cubic in closed form.

    F/F_z = Aλ³ + Bλ² + Cλ with A = 3μ₀ − 2μ_s (> 0, as μ_s ≤ μ₀), B = 3μ_s − 6μ₀,
    C = 3μ₀. With λ = x − B/(3A) the cubic is x³ + p·x + q = 0, p = (3AC − B²)/(3A²),
    q = (2B³ − 9ABC)/(27A³) − target/A. Between the values at λ = 1 (μ_s, the local
    minimum) and at λ* (the peak) it has three real roots, x_k = 2·sqrt(−p/3)·cos(φ − 2πk/3),
    φ = acos((3q/(2p))·sqrt(−3/p))/3: the smallest (k = 2) is the rising branch, the middle
    one (k = 1) the falling branch. Below μ_s only the rising root is real: Cardano's
    x = cbrt(−q/2 + sqrt(D)) + cbrt(−q/2 − sqrt(D)), D = q²/4 + p³/27. ``polish`` Newton
    steps then take the residual to rounding (bisection decides where that fails).

    Parameters
    ----------
    target : array_like
        F/F_z to reach (-); clipped to the branch's range.
    mu, sliding_mu : float
        μ₀ (adhesion) and μ_s (sliding) (-), μ_s ≤ μ₀.
    rising : bool
        Which branch.
    """
    a, b, c = 3.0 * mu - 2.0 * sliding_mu, 3.0 * sliding_mu - 6.0 * mu, 3.0 * mu
    peak = mu / a
    top = float(parabolic_ratio(np.array(peak), mu, sliding_mu))
    lo, hi = (0.0, peak) if rising else (peak, 1.0)
    t = np.clip(np.asarray(target, dtype=float), 0.0 if rising else sliding_mu, top)
    p = (3.0 * a * c - b * b) / (3.0 * a * a)
    q = (2.0 * b**3 - 9.0 * a * b * c) / (27.0 * a**3) - t / a
    with np.errstate(invalid="ignore"):
        root_d = np.sqrt(np.maximum(q * q / 4.0 + p**3 / 27.0, 0.0))
        cardano = np.cbrt(-q / 2.0 + root_d) + np.cbrt(-q / 2.0 - root_d)
        if p < 0:
            r = 2.0 * np.sqrt(-p / 3.0)
            phi = np.arccos(np.clip(3.0 * q / (p * r), -1.0, 1.0)) / 3.0
            trig = r * np.cos(phi - 2.0 * np.pi * (2 if rising else 1) / 3.0)
            x = np.where(t >= sliding_mu, trig, cardano)
        else:
            x = cardano
    lam = np.clip(x - b / (3.0 * a), lo, hi)
    for _ in range(polish):
        f = ((a * lam + b) * lam + c) * lam - t
        slope = (3.0 * a * lam + 2.0 * b) * lam + c
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = np.clip(lam - np.where(np.abs(slope) > 1e-8, f / slope, 0.0), lo, hi)
    bad = ~(np.abs(parabolic_ratio(lam, mu, sliding_mu) - t) <= 1e-12)
    if np.any(bad):
        lam = np.where(bad, _bisect(lambda x: parabolic_ratio(x, mu, sliding_mu), t, lo, hi), lam)
    return lam


def uniform_ratio(lam, mu, sliding_mu):
    """F/F_z against λ = 2C·σ/(μ₀F_z) ≥ 0, uniform pressure: μ₀λ/2 while the whole patch
    adheres (λ ≤ 1), then μ₀/(2λ) + μ_s(1 − 1/λ): the adhesion length is l/λ (c·σ·d reaches
    μ₀F_z/l at d = l/λ), carrying c·σ·(l/λ)²/2 = μ₀F_z/(2λ), the rest μ_sF_z(1 − 1/λ)."""
    lam = np.asarray(lam, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        beyond = mu / (2.0 * np.maximum(lam, 1.0)) + sliding_mu * (1.0 - 1.0 / np.maximum(lam, 1.0))
    return np.where(lam <= 1.0, 0.5 * mu * lam, beyond)


def adhesion_fraction(lam, pressure: str = "parabolic"):
    """The fraction of the contact length that adheres: 1 − λ (parabolic), min(1, 1/λ)
    (uniform), with λ as in :func:`parabolic_ratio` / :func:`uniform_ratio`."""
    lam = np.asarray(lam, dtype=float)
    if pressure == "parabolic":
        return np.clip(1.0 - lam, 0.0, 1.0)
    with np.errstate(divide="ignore"):
        return np.minimum(1.0, 1.0 / np.maximum(lam, 1e-300))


def aligning_ratio(lam, mu, sliding_mu, pressure: str = "parabolic"):
    """M_z/(a·F_z), the aligning moment over half the contact length and the load, positive
    when it turns the wheel toward the slip velocity (restoring: the sign of F_y).

    Moment of the bristle forces about the patch centre x = a(1 − 2ξ). Parabolic:
    adhesion −∫₀^{1−λ} a(1 − 2ξ)·2Cσξ dξ = aμ₀F_zλ(1 − λ)²(1 − 4λ), sliding
    −∫_{1−λ}^1 a(1 − 2ξ)·6μ_sF_zξ(1 − ξ) dξ = 3aμ_sF_zλ²(1 − λ)²; for μ_s = μ₀ the sum is
    Pacejka's single-friction result (§3.2.2), μF_z·a·λ(1 − λ)³ (pneumatic trail a/3 at small slip). Uniform, with
    the adhering fraction ξ_s = min(1, 1/λ) and C·σ = μ₀F_zλ/2: adhesion
    −∫₀^{ξ_s} a(1 − 2ξ)·2Cσξ dξ = −2aCσ(ξ_s²/2 − 2ξ_s³/3), sliding
    −∫_{ξ_s}^1 a(1 − 2ξ)·μ_sF_z dξ = aμ_sF_zξ_s(1 − ξ_s) (trail l/6 = a/3 before sliding).
    """
    lam = np.asarray(lam, dtype=float)
    if pressure == "parabolic":
        lam = np.minimum(lam, 1.0)
        return mu * lam * (1.0 - lam) ** 2 * (1.0 - 4.0 * lam) + 3.0 * sliding_mu * lam**2 * (1.0 - lam) ** 2
    xs = adhesion_fraction(lam, "uniform")
    c_sigma = 0.5 * mu * lam  # C·σ/F_z
    return -2.0 * c_sigma * (xs**2 / 2.0 - 2.0 * xs**3 / 3.0) + sliding_mu * xs * (1.0 - xs)


def _bisect(fun, target, lo, hi):
    """x in [lo, hi] with fun(x) = target, fun monotone there (either way), elementwise."""
    lo, hi = np.broadcast_arrays(np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))
    lo, hi = lo.copy(), hi.copy()
    rising = fun(hi) >= fun(lo)
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        below = (fun(mid) < target) == rising
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


@dataclass
class BrushTire(Tire):
    """The brush model, per tyre: ``stiffness`` (C_α, from ``cornering_stiffness`` or
    c·l²/2), ``mu`` (μ₀, adhesion), ``sliding_mu`` (μ_s, default μ₀), ``longitudinal_stiffness``
    (default C_α: isotropic bristles), ``contact_pressure`` (parabolic | uniform) and, for the
    aligning moment, ``contact_length`` (default 6 × ``pneumatic_trail``: t₀ = a/3)."""

    contact_pressure: str = "parabolic"
    contact_length: float | None = None  # m
    pneumatic_trail: float | None = None  # m

    model = "brush"

    @property
    def sliding(self) -> float:
        return self.sliding_mu if self.sliding_mu is not None else self.mu

    def own_longitudinal_stiffness(self, fz):
        if self.longitudinal_stiffness is not None:
            return np.full(np.shape(fz), float(self.longitudinal_stiffness))
        return self.stiffness(fz)

    # λ per unit slip and F/F_z of λ, by pressure distribution
    def _scale(self):
        return 3.0 if self.contact_pressure == "parabolic" else 0.5  # λ = C·σ/(scale·μ₀F_z)

    def _ratio(self, lam):
        mu, ms = self.mu, self.sliding
        return parabolic_ratio(lam, mu, ms) if self.contact_pressure == "parabolic" else uniform_ratio(lam, mu, ms)

    def _lam_peak(self) -> float:
        """λ of the curve's top: the peak, or where the rise ends (full sliding / λ = 1)."""
        if self.contact_pressure == "parabolic":
            return float(parabolic_peak(self.mu, self.sliding))
        return 1.0 if self.sliding < 0.5 * self.mu else np.inf

    def lam(self, sigma, prepared):
        fz, c, _ = prepared
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(fz > 0, np.abs(sigma) * c / (self._scale() * self.mu * fz), 0.0)

    def lateral_at(self, alpha, prepared):
        alpha = np.asarray(alpha, dtype=float)
        sigma = np.tan(np.clip(alpha, -NEAR_HALF_PI, NEAR_HALF_PI))
        return np.sign(alpha) * self._ratio(self.lam(sigma, prepared)) * prepared[0]

    def top(self, prepared):
        fz = np.asarray(prepared[0], dtype=float)
        peak = self._lam_peak()
        if np.isinf(peak):  # uniform pressure, rising to μ_s·F_z for ever
            return self.sliding * fz, np.zeros(fz.shape, dtype=bool)
        value = float(self._ratio(np.array(peak)))
        return value * fz, np.full(fz.shape, value > self.sliding * (1 + 1e-12))

    def _sigma(self, lam, prepared):
        fz, c, _ = prepared
        fz = np.asarray(fz, dtype=float)[..., None]
        c = np.asarray(c, dtype=float)[..., None]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            sigma = np.where(c > 0, lam * self._scale() * self.mu * fz / c, np.inf)
        return np.minimum(sigma, np.tan(NEAR_HALF_PI))

    def _target(self, prepared, force):
        fz = np.asarray(prepared[0], dtype=float)[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(fz > 0, np.asarray(force, dtype=float) / fz, 0.0)

    def master_slip(self, prepared, force):
        target = self._target(prepared, force)
        peak = self._lam_peak()
        if self.contact_pressure == "uniform":  # closed form
            mu, ms = self.mu, self.sliding
            with np.errstate(divide="ignore", invalid="ignore"):
                beyond = np.where(target < ms, (0.5 * mu - ms) / (target - ms), np.inf)
            lam = np.where(target <= 0.5 * mu, 2.0 * target / mu, beyond)
            lam = np.minimum(lam, peak)
        else:
            lam = parabolic_lambda(target, self.mu, self.sliding, rising=True)
        return self._sigma(lam, prepared)

    def falling_slip(self, prepared, force):
        target = self._target(prepared, force)
        ms = self.sliding
        if self.contact_pressure == "uniform":
            with np.errstate(divide="ignore", invalid="ignore"):
                lam = np.where(target > ms, (0.5 * self.mu - ms) / (target - ms), np.inf)
            return self._sigma(np.maximum(lam, 1.0), prepared)
        lam = parabolic_lambda(target, self.mu, ms, rising=False)
        return self._sigma(np.where(target <= ms, np.inf, lam), prepared)

    def half_length(self) -> float | None:
        """a (m): half the contact length, or 3 × the pneumatic trail (t₀ = a/3 for both
        pressure distributions), or None."""
        if self.contact_length is not None:
            return 0.5 * self.contact_length
        if self.pneumatic_trail:
            return 3.0 * self.pneumatic_trail
        return None

    def aligning_at(self, sigma, fz, fy):
        """M_z (N·m) of the bristle forces at combined slip magnitude ``sigma`` (lateral units)
        sharing out along the slip vector: the pure moment of :func:`aligning_ratio` scaled by
        F_y/F (the lateral share); 0 without a contact length or trail."""
        a = self.half_length()
        fz = np.asarray(fz, dtype=float)
        if a is None:
            return np.zeros(np.broadcast(sigma, fz).shape)
        prepared = self.prepare(fz)
        lam = self.lam(sigma, prepared)
        total = self._ratio(lam) * prepared[0]
        mz = aligning_ratio(lam, self.mu, self.sliding, self.contact_pressure) * a * prepared[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(total > 0, mz * np.asarray(fy, dtype=float) / total, 0.0)
