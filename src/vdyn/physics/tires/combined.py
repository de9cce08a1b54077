"""Combined slip: the side force of a tyre that carries a demanded braking (or drive) force.

The similarity method with theoretical slip (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed.
2012, §4.3.2, after Pacejka & Sharp 1991; the brush model of §3.2.3 is its physical basis).
With longitudinal slip κ (negative braking) the theoretical slips are::

    σ_x = κ/(1 + κ),        σ_y = tan α/(1 + κ)

Longitudinal slip is expressed in lateral-equivalent units by the slip-stiffness ratio,
u = (C_x/C_α)·|σ_x|, v = |σ_y|, and the tyre's pure lateral characteristic F_y0 is the
master curve of the combined slip magnitude σ = sqrt(u² + v²): the resultant is
F = F_y0(atan σ), shared out along the slip vector::

    F_x = F·u/σ,      F_y = F·v/σ          (so F_x² + F_y² = F_y0(atan σ)²)

At κ = 0 this is the pure lateral curve; at α = 0 it is a longitudinal curve of slip
stiffness C_x and the same peak. The linear range keeps most of its stiffness under a
moderate braking force while the peak falls to about sqrt((μF_z)² − F_x²) — "at small
angles of slip the sideways force is less affected than at near the maximum" (LR 314
§3.4.5) — and the slip angle at which a wheel locks depends on C_x.

For a demanded |F_x| = F_b the state is best parameterised by the resultant F (from F_b
to the curve's top): cos θ = F_b/F, σ = F_y0⁻¹(F), u = σ cos θ, v = σ sin θ, and with
1/(1 + κ) = 1 + |σ_x| = 1 + u·C_α/C_x the slip angle is explicit,
tan α = v/(1 + u·C_α/C_x), and so is the side force, F_y = sqrt(F² − F_b²). Each wheel's
curve is sampled this way once and interpolated in α.

Lock: a braked wheel is stable while its combined slip stays on the rising side of the
master curve. For a peaked curve (magic formula, C > 1) the wheel locks at the slip angle
where the demand takes the resultant to the peak (LR 314 Fig. 12b: a wheel locking past a
slip angle at a braking coefficient below μ); for a curve that only saturates (linear,
Dugoff, measured curves) it locks beyond the slip angle at which even infinite slip cannot
carry the demand, tan α = tan θ_top·C_x/C_α with cos θ_top = F_b/F_top. A locked wheel
slides with resultant ``sliding_mu``·F_z against the sliding velocity:
F_y = μ_s·F_z·sin α — the sudden loss of side force.

A drive force uses the same curves (its magnitude): at the small drive slips of steady
cornering the difference between 1/(1 + κ) and (1 + κ) is second order.
"""

from __future__ import annotations

import numpy as np

from vdyn.physics.tires.base import NEAR_HALF_PI, Tire

#: Longitudinal slip stiffness when the spec gives none: 15 N per N of load per unit slip
#: (a typical passenger-car value; C_x/F_z of 10–20 is usual).
DEFAULT_LONGITUDINAL_STIFFNESS_PER_LOAD = 15.0

#: Samples of each wheel's combined curve, in the resultant force from F_b to the top;
#: smoothstep spacing puts more of them near both ends.
_S = np.linspace(0.0, 1.0, 25)
CURVE_FRACTIONS = _S * _S * (3.0 - 2.0 * _S)
FALL_FRACTIONS = np.linspace(0.0, 1.0, 13)[1:] ** 2


def longitudinal_stiffness(tire: Tire, fz):
    """C_x (N per unit slip) of one tyre at load ``fz`` (N): the model's own (brush,
    Burckhardt), else the spec's, else the default per load."""
    own = tire.own_longitudinal_stiffness(fz)
    if own is not None:
        return own
    if tire.longitudinal_stiffness is not None:
        return np.full(np.shape(fz), float(tire.longitudinal_stiffness))
    return DEFAULT_LONGITUDINAL_STIFFNESS_PER_LOAD * np.asarray(fz, dtype=float)


# ---- per-row interpolation --------------------------------------------------------------


def interp_rows(x, xp, fp, slopes=None):
    """Interpolation of each row: ``xp``/``fp`` (…, K) ascending in ``xp``, queries ``x``
    (…, Q); held at the ends. Linear, or with node ``slopes`` (…, K) cubic Hermite, whose
    derivative is continuous (the stability conditions use it). One ``searchsorted`` over
    all rows at once: each row is shifted by a multiple of its span so that the
    concatenation stays ascending."""
    xp = np.asarray(xp, dtype=float)
    fp = np.asarray(fp, dtype=float)
    lead, k = xp.shape[:-1], xp.shape[-1]
    x = np.asarray(x, dtype=float)
    x = np.broadcast_to(x, lead + x.shape[-1:])
    rows = int(np.prod(lead, dtype=int))
    xp2, fp2 = xp.reshape(rows, k), fp.reshape(rows, k)
    x2 = np.clip(x.reshape(rows, -1), xp2[:, :1], xp2[:, -1:])
    span = float(np.max(xp2[:, -1] - xp2[:, 0], initial=0.0)) + 1.0
    shift = (np.arange(rows, dtype=float) * span)[:, None]
    base = (np.arange(rows) * k)[:, None]
    idx = np.searchsorted((xp2 - xp2[:, :1] + shift).ravel(), (x2 - xp2[:, :1] + shift).ravel(), side="right")
    idx = np.clip(idx.reshape(x2.shape), base + 1, base + k - 1)
    xf, ff = xp2.ravel(), fp2.ravel()
    x0, x1, f0, f1 = xf[idx - 1], xf[idx], ff[idx - 1], ff[idx]
    h = x1 - x0
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.clip(np.where(h > 0, (x2 - x0) / h, 1.0), 0.0, 1.0)
    if slopes is None:
        out = f0 + t * (f1 - f0)
    else:
        sf = np.asarray(slopes, dtype=float).reshape(rows, k).ravel()
        m0, m1 = sf[idx - 1] * h, sf[idx] * h
        t2, t3 = t * t, t * t * t
        out = (2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * f1 + (t3 - t2) * m1
    return out.reshape(x.shape)


def monotone_slopes(xp, fp):
    """Node slopes of a shape-preserving cubic (Fritsch–Carlson, as PCHIP): the weighted
    harmonic mean of the neighbouring secants, 0 at a local extremum."""
    dx = np.diff(xp, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        sec = np.where(dx > 0, np.diff(fp, axis=-1) / dx, 0.0)
        w1 = 2 * dx[..., 1:] + dx[..., :-1]
        w2 = dx[..., 1:] + 2 * dx[..., :-1]
        inner = np.where(sec[..., :-1] * sec[..., 1:] > 0, (w1 + w2) / (w1 / sec[..., :-1] + w2 / sec[..., 1:]), 0.0)
    inner = np.nan_to_num(inner)
    return np.concatenate([sec[..., :1], inner, sec[..., -1:]], axis=-1)


# ---- a wheel's combined curve ------------------------------------------------------------


class CombinedCurve:
    """Side force against slip angle of wheels carrying a fixed longitudinal force.

    Sampled once per wheel state (loads ``fz`` and demands ``demand``, both in N, arrays of
    one shape) by the explicit parameterisation of the module docstring — the rising branch
    of the master curve, then for a peaked curve its falling branch up to the fold, where
    the slip angle stops growing (beyond it no stable state carries the demand: the wheel
    locks) — and evaluated at any slip angles by :meth:`at`. Where no wheel carries a
    longitudinal force the pure curve is evaluated instead, unless ``sampled`` asks for the
    sampled curve whatever the demands (then a wheel state gives the same force in any
    batch: its answer never depends on the states solved beside it).
    """

    def __new__(cls, tire: Tire, *args, **kwargs):
        """A tyre with its own combined-slip model (``combined_curve``, the .tir Magic Formula)
        builds its own curve, with the same ``at``/``over`` interface."""
        own = getattr(tire, "combined_curve", None)
        if cls is CombinedCurve and own is not None:
            return own(*args, **kwargs)
        return super().__new__(cls)

    def __init__(self, tire: Tire, fz, demand, prepared=None, sampled: bool = False):
        prepared = tire.prepare(fz) if prepared is None else prepared
        fz = prepared[0]
        fb = np.abs(np.broadcast_to(np.asarray(demand, dtype=float), np.shape(fz)))
        self.pure = not sampled and bool(np.all(fb == 0))
        self.tire, self.prepared = tire, prepared
        self.fz = fz
        self.sliding = tire.sliding * fz
        self._table = None
        if self.pure:
            return
        top, peaked = tire.top(prepared)
        top = np.broadcast_to(top, fz.shape)
        stiffness = np.asarray(prepared[1], dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            c_ratio = np.where(stiffness > 0, stiffness / longitudinal_stiffness(tire, fz), 0.0)  # C_α/C_x
        carried = fb < top  # otherwise the wheel locks at any slip angle
        fbk = fb[..., None]
        rise = CURVE_FRACTIONS.size
        falls = bool(np.any(peaked))
        k = rise + (FALL_FRACTIONS.size if falls else 0)
        # the samples: the rising branch (resultant from F_b to the top), then the falling one
        force = np.empty(fz.shape + (k,))
        sigma = np.empty(fz.shape + (k,))
        force[..., :rise] = np.where(carried[..., None], fbk + (top - fb)[..., None] * CURVE_FRACTIONS, fbk)
        sigma[..., :rise] = tire.master_slip(prepared, np.minimum(force[..., :rise], top[..., None]))
        if falls:  # falling branch of the magic formula, down to F_b or its 90° value
            far = tire.lateral_at(np.full(fz.shape, NEAR_HALF_PI), prepared)
            end = np.maximum(fb, far)
            fall = top[..., None] - (top - end)[..., None] * FALL_FRACTIONS
            force[..., rise:] = np.where((peaked & carried)[..., None], fall, top[..., None])
            sigma[..., rise:] = tire.falling_slip(prepared, force[..., rise:])
        else:
            far = top
        alpha = np.empty(fz.shape + (k + 1,))
        fy = np.empty(fz.shape + (k + 1,))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            cos_t = np.where(force > 0, fbk / force, 1.0)
            sin_t = np.sqrt(np.maximum(1.0 - cos_t * cos_t, 0.0))
            u, v = sigma * cos_t, sigma * sin_t
            ratio = v / (1.0 + u * c_ratio[..., None])
            if not np.isfinite(ratio).all():
                ratio = np.nan_to_num(ratio, nan=0.0, posinf=1e12, copy=False)
            np.arctan(ratio, out=alpha[..., :k])
            np.sqrt(np.maximum(force * force - fbk**2, 0.0), out=fy[..., :k])
            # where the curve's infinite-slip value still exceeds F_b: that asymptote last
            reach = np.sqrt(np.maximum(far * far - fb * fb, 0.0))
            tan_far = np.where(fb > 0, reach / fb, np.inf)
            asymptote = np.arctan(np.where(c_ratio > 0, tan_far / c_ratio, np.inf))
        has_asymptote = (far > fb) & carried
        alpha[..., k] = np.where(has_asymptote, asymptote, alpha[..., k - 1])
        fy[..., k] = np.where(has_asymptote, reach, fy[..., k - 1])
        if not carried.all():
            alpha[~carried] = 0.0
            fy[~carried] = 0.0
        # the fold: past the largest slip angle the states are unstable; hold the curve there
        fold = np.argmax(alpha, axis=-1)
        after = np.arange(k + 1) > fold[..., None]
        alpha_fold = np.take_along_axis(alpha, fold[..., None], axis=-1)
        fy_fold = np.take_along_axis(fy, fold[..., None], axis=-1)
        if after.any():
            alpha = np.where(after, alpha_fold, alpha)
            fy = np.where(after, fy_fold, fy)
        self.alpha = np.maximum.accumulate(alpha, axis=-1)
        self.fy = fy
        self.alpha_lock = np.where(carried, alpha_fold[..., 0], -1.0)  # beyond it the wheel locks (always: −1)

    def at(self, alpha):
        """(F_y, locked) at one slip angle per wheel state (``alpha`` shaped like the states)."""
        alpha = np.asarray(alpha, dtype=float)
        if self.pure:
            fy, locked = self.over(alpha[..., None])
            return fy[..., 0], locked[..., 0]
        return self._evaluate(np.broadcast_to(alpha, np.shape(self.fz))[..., None], 1)

    def over(self, alphas):
        """(F_y, locked) at several slip angles per wheel state: ``alphas`` broadcasts to the
        states' shape plus one trailing axis of angles (rad)."""
        alphas = np.asarray(alphas, dtype=float)
        lead = np.shape(self.fz)
        q = np.broadcast_to(alphas, lead + alphas.shape[-1:])
        if self.pure:
            prepared = tuple(None if p is None else np.asarray(p)[..., None] for p in self.prepared)
            fy = self.tire.lateral_at(q, prepared)
            return fy, np.zeros(fy.shape, dtype=bool)
        fy, locked = self._evaluate(q, None)
        return fy, locked

    @property
    def rising_end(self):
        """Per wheel state, the slip angle (rad) up to which the side force does not decrease:
        the end of the first run of non-decreasing samples (the interpolating cubic is
        monotone where they are), at most the lock angle; −1 for the pure curve (unknown)."""
        if self.pure:
            return np.full(np.shape(self.fz), -1.0)
        falls = np.diff(self.fy, axis=-1) < 0
        last = np.where(falls.any(axis=-1), np.argmax(falls, axis=-1), self.fy.shape[-1] - 1)
        end = np.take_along_axis(self.alpha, last[..., None], axis=-1)[..., 0]
        return np.minimum(end, self.alpha_lock)

    def over_rows(self, alphas, rows):
        """(F_y, locked) of some wheel states only: ``rows`` indexes the flattened states,
        ``alphas`` (len(rows), K) gives each its K slip angles (rad). The same values as
        :meth:`over` gives those states."""
        alphas = np.asarray(alphas, dtype=float)
        if self.pure:
            shape = np.shape(self.fz)
            prepared = tuple(
                None if p is None else np.broadcast_to(p, shape).reshape(-1)[rows][:, None] for p in self.prepared
            )
            fy = self.tire.lateral_at(alphas, prepared)
            return fy, np.zeros(fy.shape, dtype=bool)
        return self._evaluate_rows(alphas, rows)

    @property
    def slopes(self):
        """Node slopes of the shape-preserving cubic through the samples (:func:`monotone_slopes`)."""
        return self._tables()[-1]

    def _tables(self):
        """Per-interval Horner coefficients of the monotone cubic Hermite of :func:`interp_rows`
        with the node slopes of :func:`monotone_slopes` (the same curve, evaluated with one
        ``searchsorted`` and one gather), built once."""
        if self._table is not None:
            return self._table
        xp, fp = self.alpha, self.fy
        k = xp.shape[-1]
        rows = int(np.prod(xp.shape[:-1], dtype=int))
        xp2, fp2 = xp.reshape(rows, k), fp.reshape(rows, k)
        lo, hi = xp2[:, :1], xp2[:, -1:]
        span = float(np.max(hi - lo, initial=0.0)) + 1.0
        offset = np.arange(rows, dtype=float)[:, None] * span - lo  # row r's keys start at r·span
        keys = (xp2 + offset).ravel()
        h = xp2[:, 1:] - xp2[:, :-1]
        df = fp2[:, 1:] - fp2[:, :-1]
        ok = h > 0
        empty = not ok.all()
        with np.errstate(divide="ignore", invalid="ignore"):
            # node slopes exactly as monotone_slopes computes them
            sec = np.where(ok, df / h, 0.0) if empty else df / h
            w1 = 2 * h[:, 1:] + h[:, :-1]
            w2 = h[:, 1:] + 2 * h[:, :-1]
            inner = np.where(sec[:, :-1] * sec[:, 1:] > 0, (w1 + w2) / (w1 / sec[:, :-1] + w2 / sec[:, 1:]), 0.0)
            invh = 1.0 / h
        if not np.isfinite(inner).all():
            inner = np.nan_to_num(inner)
        slopes = np.empty((rows, k))
        slopes[:, 0], slopes[:, 1:-1], slopes[:, -1] = sec[:, 0], inner, sec[:, -1]
        table = np.empty((6, rows, k))
        m0, m1 = slopes[:, :-1] * h, slopes[:, 1:] * h
        table[0, :, :-1] = xp2[:, :-1]
        # an empty interval (h = 0) is never looked up: the search takes the last of equal
        # keys, whose interval is not empty; its coefficients are only kept finite (t = 0)
        if empty:
            invh[~ok] = 0.0
        table[1, :, :-1] = invh
        table[2, :, :-1] = fp2[:, :-1]
        table[3, :, :-1] = m0
        table[4, :, :-1] = 3.0 * df - 2.0 * m0 - m1
        table[5, :, :-1] = m0 + m1 - 2.0 * df
        table[0, :, -1] = xp2[:, -1]  # a query at the last node: held there
        table[1:, :, -1] = 0.0
        table[2, :, -1] = fp2[:, -1]
        # what each row's lookups need, gathered at once: lo, hi, offset, lock angle, sliding force
        per_row = np.empty((rows, 5))
        per_row[:, 0], per_row[:, 1], per_row[:, 2] = lo[:, 0], hi[:, 0], offset[:, 0]
        per_row[:, 3], per_row[:, 4] = self.alpha_lock.reshape(-1), self.sliding.reshape(-1)
        self._table = (keys, table.reshape(6, rows * k), per_row, rows, slopes.reshape(xp.shape))
        return self._table

    def _evaluate(self, q, width):
        """(F_y, locked) at angles ``q`` (the states' shape plus a trailing axis)."""
        rows = self._tables()[3]
        fy, locked = self._evaluate_rows(q.reshape(rows, -1), None)
        fy, locked = fy.reshape(q.shape), locked.reshape(q.shape)
        if width == 1:
            return fy[..., 0], locked[..., 0]
        return fy, locked

    def _evaluate_rows(self, q, rows):
        """(F_y, locked) at angles ``q`` (R, K) of the flattened wheel states ``rows`` (all of
        them, in order, when None)."""
        keys, table, per_row, _, _ = self._tables()
        if rows is not None:
            per_row = np.take(per_row, rows, axis=0)
        lo, hi, offset = per_row[:, 0:1], per_row[:, 1:2], per_row[:, 2:3]
        lock, sliding = per_row[:, 3], per_row[:, 4]
        negative = q < 0
        signed = negative.any()
        mag = np.abs(q) if signed else q
        x = np.minimum(np.maximum(mag, lo), hi)
        idx = np.searchsorted(keys, (x + offset).ravel(), side="right")
        idx -= 1
        c = np.take(table, idx, axis=1)
        t = (x.ravel() - c[0]) * c[1]
        t = np.minimum(np.maximum(t, 0.0), 1.0)
        fy = c[2] + t * (c[3] + t * (c[4] + t * c[5]))
        fy = fy.reshape(q.shape)
        if signed:
            fy = np.where(negative, -fy, fy)
        locked = mag > lock[:, None]
        if locked.any():
            fy = np.where(locked, sliding[:, None] * np.sin(q), fy)
        return fy, locked


def _same_tire(a: Tire, b: Tire) -> bool:
    if a is b:
        return True
    try:
        return type(a) is type(b) and bool(a == b)
    except (ValueError, TypeError):  # fields that do not compare to one truth value
        return False


def wheel_curves(tires, fz, demand, sampled: bool = False):
    """The combined-slip curves of wheels that may carry different tyres: ``tires`` gives one
    tyre per index of the leading axis of ``fz`` and ``demand`` (N, one shape), e.g. the
    tyres of the outer and inner wheel, each on its side (:meth:`Tire.on_side`). One
    :class:`CombinedCurve` when every wheel has the same tyre, else a :class:`WheelCurveSet`
    with one curve per distinct tyre; both answer ``at``, ``over``, ``over_rows`` and
    ``rising_end`` for the stacked wheel states."""
    fz = np.asarray(fz, dtype=float)
    demand = np.broadcast_to(np.asarray(demand, dtype=float), fz.shape)
    groups: list[tuple[Tire, list[int]]] = []
    for w, tire in enumerate(tires):
        for kept, wheels in groups:
            if _same_tire(kept, tire):
                wheels.append(w)
                break
        else:
            groups.append((tire, [w]))
    if len(groups) == 1:
        return CombinedCurve(groups[0][0], fz, demand, sampled=sampled)
    return WheelCurveSet(
        [(wheels, CombinedCurve(tire, fz[wheels], demand[wheels], sampled=sampled)) for tire, wheels in groups], fz
    )


class WheelCurveSet:
    """The curves of :func:`wheel_curves` where the wheels (the leading axis) carry different
    tyres: ``parts`` is a list of (wheel indices, the curve of those wheels' states, stacked
    in that order). The same interface and values as one :class:`CombinedCurve` would give
    with each wheel on its own tyre."""

    def __init__(self, parts, fz):
        self.parts = parts
        self.fz = fz
        self.wheels = fz.shape[0]
        self.size = int(np.prod(fz.shape[1:], dtype=int))  # states per wheel
        self._where = np.empty((2, self.wheels), dtype=int)  # wheel -> (part, position in it)
        for i, (wheels, _) in enumerate(parts):
            for j, w in enumerate(wheels):
                self._where[:, w] = (i, j)

    def _fill(self, ask):
        fy: np.ndarray | None = None
        locked: np.ndarray | None = None
        for wheels, curve in self.parts:
            f, lk = ask(wheels, curve)
            if fy is None or locked is None:
                fy = np.empty((self.wheels,) + f.shape[1:])
                locked = np.empty((self.wheels,) + f.shape[1:], dtype=bool)
            fy[wheels], locked[wheels] = f, lk
        assert fy is not None and locked is not None
        return fy, locked

    def at(self, alpha):
        """(F_y, locked) at one slip angle per wheel state (``alpha`` shaped like the states)."""
        alpha = np.broadcast_to(np.asarray(alpha, dtype=float), self.fz.shape)
        return self._fill(lambda wheels, curve: curve.at(alpha[wheels]))

    def over(self, alphas):
        """(F_y, locked) at several slip angles per wheel state (a trailing axis of angles)."""
        alphas = np.asarray(alphas, dtype=float)
        q = np.broadcast_to(alphas, self.fz.shape + alphas.shape[-1:])
        return self._fill(lambda wheels, curve: curve.over(q[wheels]))

    @property
    def rising_end(self):
        """Per wheel state, the slip angle up to which its side force does not decrease."""
        out = np.empty(self.fz.shape)
        for wheels, curve in self.parts:
            out[wheels] = curve.rising_end
        return out

    def over_rows(self, alphas, rows):
        """(F_y, locked) of some flattened wheel states (``rows``: wheel·states + state) at
        angles ``alphas`` (len(rows), K): the values :meth:`over` gives those states."""
        alphas = np.asarray(alphas, dtype=float)
        rows = np.asarray(rows)
        wheel, state = np.divmod(rows, self.size)
        part, position = self._where[0][wheel], self._where[1][wheel]
        fy = np.empty(alphas.shape)
        locked = np.empty(alphas.shape, dtype=bool)
        for i, (_, curve) in enumerate(self.parts):
            mine = part == i
            if mine.any():
                f, lk = curve.over_rows(alphas[mine], position[mine] * self.size + state[mine])
                fy[mine], locked[mine] = f, lk
        return fy, locked


def combined_lateral(tire: Tire, alpha, fz, bfc, prepared=None):
    """(F_y, locked): side force (N) at ``alpha`` (rad) with a braking demand of ``bfc``·F_z.

    Element by element over the broadcast of the three arrays; a negative ``bfc`` (drive
    force) uses friction the same way.
    """
    alpha, fz, bfc = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha, fz, bfc)))
    curve = CombinedCurve(tire, fz, bfc * np.maximum(fz, 0.0))
    return curve.at(alpha)


def available_braking(tire: Tire, alpha, fz, iterations: int = 40):
    """Largest braking force (N) the tyre can carry at slip angle ``alpha`` without locking
    (bisection on the demand; the lock angle falls as the demand rises)."""
    alpha, fz = np.broadcast_arrays(np.abs(np.asarray(alpha, dtype=float)), np.asarray(fz, dtype=float))
    prepared = tire.prepare(fz)
    lo = np.zeros(alpha.shape)
    hi = np.broadcast_to(tire.top(prepared)[0], alpha.shape).astype(float)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        locked = CombinedCurve(tire, fz, mid, prepared).alpha_lock < alpha
        hi, lo = np.where(locked, mid, hi), np.where(locked, lo, mid)
    return lo
