"""A wheel carrying a longitudinal force, exactly: its slip and forces from the tyre's own
functions, as the quasi-steady cornering solvers evaluate it (no sampled curves, no tables).

A wheel is described by its braking slip s = −κ ≥ 0 (κ the SAE slip ratio, negative braking),
its slip angle α and its load F_z. :meth:`Wheel.forces` gives the braking force b = −F_x
and the side force F_y there; a wheel carrying a demanded braking (or, by magnitude, drive)
force F_b rolls at the smallest s from 0 at which b = F_b (:func:`rolling_slip`, the rising
branch), and cannot roll — it locks — where the largest b its tyre gives at that slip angle,
:func:`peak_braking`, is below F_b.

**Similarity tyres** (every model but a ``.tir`` file; Pacejka 2012 §4.3.2, the method of
:mod:`vdyn.physics.tires.combined` and :func:`vdyn.physics.tires.slip.similarity_forces`):
with the theoretical slips σ_x = κ/(1 + κ), σ_y = tan α/(1 + κ), lateral-equivalent
u = (C_x/C_α)·|σ_x|, v = |σ_y| and σ = sqrt(u² + v²), the resultant is the pure lateral
curve at the equivalent slip angle, F = |F_y0(atan σ)|, shared out along the slip vector.
In s (so 1/(1 + κ) = 1/(1 − s)), with r = C_x/C_α and t = tan α::

    h = sqrt((r·s)² + t²),   σ = h/(1 − s),   b = F·r·s/h,   F_y = F·t/h

(at s = 0 the pure side force; at α = 0 a longitudinal curve of slip stiffness C_x and the
same peak). s runs from 0 to 1 (the wheel stopped). A locked wheel slides: its force is
``sliding_mu``·F_z against its sliding velocity, b = μ_s·F_z·cos α, F_y = μ_s·F_z·sin α.

**``.tir`` tyres** (:mod:`vdyn.physics.tires.tir_tire`): the Magic Formula's own combined
forces (Pacejka 4.E50–4.E67) of the wheel's side, b = −F_x(κ = −s) + F_x(0) (counted from
free rolling: the file's longitudinal offsets at κ = 0 are no force on the car), s from 0
to −KPUMIN; a locked wheel has the MF's forces at κ = KPUMIN. The file's ranges are applied
(inputs clamped, loads below FZMIN scaled) without being recorded while a solver iterates;
:meth:`Wheel.record` records those of the states it reports.

A drive force uses the braking side of the curve by its magnitude (at the small drive slips
of steady cornering the difference is second order), as the combined-slip curves of
:mod:`vdyn.physics.tires.combined` do.
"""

from __future__ import annotations

import numpy as np

from vdyn.physics.tires.base import NEAR_HALF_PI, Tire
from vdyn.physics.tires.combined import longitudinal_stiffness

#: The largest braking slip of a similarity tyre: the wheel all but stopped (σ stays finite).
SLIP_END = 1.0 - 1e-9
#: Relative steps of the central differences of :func:`partials` (s, α in rad, F_z per N of
#: load): truncation (h²/6)·f''' about 1e-13 of the force, rounding about 1e-16/h = 1e-10.
STEP_SLIP, STEP_ANGLE, STEP_LOAD = 1e-6, 1e-6, 1e-6
#: Newton steps of :func:`rolling_slip` and :func:`peak_braking` (each bracketed: a step that
#: leaves the bracket is a bisection), and their tolerance on the force, per N of load.
SLIP_STEPS = 40
FORCE_TOLERANCE = 1e-12


def float_arrays(*values):
    """``values`` as float arrays of one shape (:func:`numpy.broadcast_arrays`), the arrays
    themselves where they already are (the solvers call this on every evaluation)."""
    first = values[0]
    if all(type(v) is np.ndarray and v.dtype == np.float64 and v.shape == first.shape for v in values):
        return values
    return np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in values))


class Wheel:
    """One tyre mounted on one side (:meth:`Tire.on_side`), as the solvers evaluate it."""

    def __init__(self, tire: Tire):
        self.tire = tire
        self.tir = getattr(tire, "combined_curve", None) is not None
        if self.tir:
            self.slip_end = float(min(-tire.kappa_lock, 1.0))  # type: ignore[attr-defined]
        else:
            self.slip_end = SLIP_END
            self.sliding_mu = float(tire.sliding)

    def forces(self, s, alpha, fz):
        """(b, F_y) (N): braking force −F_x and side force at braking slip ``s`` (-), slip
        angle ``alpha`` (rad) and load ``fz`` (N), arrays that broadcast (module docstring)."""
        s, alpha, fz = float_arrays(s, alpha, fz)
        if self.tir:
            return self._tir_forces(s, alpha, fz)
        tire = self.tire
        prepared = tire.prepare(fz)
        c_alpha = np.asarray(prepared[1], dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(c_alpha > 0, longitudinal_stiffness(tire, prepared[0]) / c_alpha, 0.0)
        t = np.tan(alpha)
        slip = np.minimum(s, SLIP_END)
        rs = r * slip
        h = np.hypot(rs, t)
        sigma = h / (1.0 - slip)
        resultant = np.abs(tire.lateral_at(np.minimum(np.arctan(sigma), NEAR_HALF_PI), prepared))
        some = h > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            braking = np.where(some, resultant * rs / h, 0.0)
            side = np.where(some, resultant * t / h, 0.0)
        return braking, side

    def _tir_forces(self, s, alpha, fz):
        """The file's forces; the braking force counted from free rolling, −F_x(κ) + F_x(0)
        (the file's offsets at κ = 0, S_Hx and S_Vx, are no force on the car: a wheel without
        a longitudinal demand rolls at κ = 0, and a small demand moves it continuously)."""
        tire = self.tire
        p = tire.tir
        floor = tire.fz_floor
        scale = np.where(fz < floor, np.maximum(fz, 0.0) / floor, 1.0)
        fz_e = np.clip(fz, floor, p["FZMAX"])
        kappa = np.clip(-s, p["KPUMIN"], p["KPUMAX"])
        a = np.clip(alpha, *tire.alpha_range)
        fx, fy = tire.raw_forces(np.stack([kappa, np.zeros(kappa.shape)]), a, fz_e)
        return (fx[1] - fx[0]) * scale, fy[0] * scale

    def sliding(self, alpha, fz):
        """(b, F_y) (N) of the wheel locked and sliding at slip angle ``alpha`` (rad), load
        ``fz`` (N): ``sliding_mu``·F_z against the sliding velocity (a ``.tir`` tyre: its
        forces at κ = KPUMIN)."""
        alpha, fz = np.broadcast_arrays(np.asarray(alpha, dtype=float), np.asarray(fz, dtype=float))
        if self.tir:
            return self._tir_forces(np.full(alpha.shape, self.slip_end), alpha, fz)
        force = self.sliding_mu * np.maximum(fz, 0.0)
        return force * np.cos(alpha), force * np.sin(alpha)

    def stiffness(self, fz):
        """A scale of the braking force's slope in s at s = 0 (N): C_x (similarity), the
        file's K_xκ (``.tir``); for first guesses only."""
        fz = np.asarray(fz, dtype=float)
        if self.tir:
            from vdyn.physics.tires import mf_tir

            p = self.tire.tir
            return np.maximum(mf_tir.longitudinal_slip_stiffness(p, np.clip(fz, 1.0, p["FZMAX"])), 1.0)
        return np.maximum(longitudinal_stiffness(self.tire, np.maximum(fz, 0.0)), 1e-9)

    def record(self, s, alpha, fz) -> None:
        """A ``.tir`` tyre: record the file ranges the states (s, α, F_z) meet, for its notes
        (:meth:`TirTire.range_notes`); nothing for the other models."""
        if self.tir:
            s, alpha, fz = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (s, alpha, fz)))
            self.tire.forces(alpha=alpha, kappa=-s, fz=fz)


_WHEELS: dict[int, tuple[Tire, Wheel]] = {}


def wheel_of(tire: Tire) -> Wheel:
    """The :class:`Wheel` of a mounted tyre (one per tyre object)."""
    kept = _WHEELS.get(id(tire))
    if kept is not None and kept[0] is tire:
        return kept[1]
    if len(_WHEELS) > 64:
        _WHEELS.clear()
    wheel = Wheel(tire)
    _WHEELS[id(tire)] = (tire, wheel)
    return wheel


def partials(wheel: Wheel, s, alpha, fz):
    """(b, F_y, ∂/∂s, ∂/∂α, ∂/∂F_z): the wheel's forces and their partial derivatives, each a
    pair (of b, of F_y), in one evaluation of nine points: central differences in s and F_z
    (steps :data:`STEP_SLIP`, :data:`STEP_LOAD`·F_z; one-sided at the end of the slip range),
    and in α the combination 2·D(h/2) − D(h) of central differences D (h = :data:`STEP_ANGLE`),
    which cancels the O(h) error of the |α|·α terms of the brush and Burckhardt curves at α = 0
    (and keeps smooth curves at O(h²))."""
    s, alpha, fz = float_arrays(s, alpha, fz)
    hs = STEP_SLIP
    end = wheel.slip_end if np.ndim(wheel.slip_end) == 0 else np.reshape(wheel.slip_end, (-1,) + (1,) * (s.ndim - 1))
    s_up = np.minimum(s + hs, end)
    s_dn = s - hs  # through s = 0 too: the forces are smooth in s there (b odd, F_y even)
    hf = STEP_LOAD * np.maximum(fz, 1.0)
    ha = STEP_ANGLE
    f_up, f_dn = fz + hf, np.maximum(fz - hf, 0.0)
    # the nine points along a first axis, viewed with it last: a set's wheels stay first
    last = (*range(1, s.ndim + 1), 0)
    stack_s = np.array([s, s_up, s_dn, s, s, s, s, s, s]).transpose(last)
    stack_a = np.array(
        [alpha, alpha, alpha, alpha + ha, alpha - ha, alpha + ha / 2, alpha - ha / 2, alpha, alpha]
    ).transpose(last)
    stack_f = np.array([fz, fz, fz, fz, fz, fz, fz, f_up, f_dn]).transpose(last)
    b, y = wheel.forces(stack_s, stack_a, stack_f)
    first = (s.ndim, *range(s.ndim))
    b, y = b.transpose(first), y.transpose(first)
    ds = s_up - s_dn
    with np.errstate(divide="ignore", invalid="ignore"):
        d_s = ((b[1] - b[2]) / ds, (y[1] - y[2]) / ds)
        d_a = tuple(2 * (v[5] - v[6]) / ha - (v[3] - v[4]) / (2 * ha) for v in (b, y))
        df = f_up - f_dn
        d_f = ((b[7] - b[8]) / df, (y[7] - y[8]) / df)
    return b[0], y[0], d_s, d_a, d_f


#: The march of :func:`peak_braking`: slips from the start to the end of the range at
#: geometrically growing spacing (ratio about 1.25), where the first fall of b brackets its
#: first maximum.
MARCH = np.concatenate([[0.0], np.geomspace(1e-4, 1.0, 41)])


def peak_braking(wheel: Wheel, alpha, fz, start=None, need=None):
    """(b_max, s_peak): the largest braking force (N) the wheel reaches at slip angle ``alpha``
    (rad) and load ``fz`` (N) going from free rolling toward locking — its first maximum, the
    end of its rising branch — and the slip where it does (flat arrays). A wheel whose braking
    force still rises at the end of the slip range has its end value.

    Without ``start`` the slips of :data:`MARCH` bracket the first fall of b; with ``start``
    (a slip on the rising branch) the search goes up from there. The maximum is then refined
    by Newton steps on ∂b/∂s = 0 (second differences) inside the bracket, a step leaving it
    (or a convex stretch) being a bisection or a step ×1.5 up. ``need`` (N, per entry): only
    whether the wheel can carry it is asked — an entry stops at the first slip on the way
    whose braking force reaches it (its b_max then at least ``need``, not the maximum)."""
    alpha, fz = (np.asarray(x, dtype=float).ravel() for x in (alpha, fz))
    size = alpha.size
    end = wheel.slip_end
    if need is not None:
        need = np.broadcast_to(np.asarray(need, dtype=float).ravel(), (size,))
    if start is None:
        grid = MARCH[None, :] * end
        b = wheel.forces(np.broadcast_to(grid, (size, MARCH.size)), alpha[:, None], fz[:, None])[0]
        falls = np.diff(b, axis=1) < 0
        first = np.where(falls.any(axis=1), np.argmax(falls, axis=1), MARCH.size - 1)
        lo = MARCH[np.maximum(first - 1, 0)] * end
        hi = MARCH[np.minimum(first + 1, MARCH.size - 1)] * end
        s = MARCH[first] * end
        running = np.nonzero(falls.any(axis=1))[0]
        at_end = ~falls.any(axis=1)
    else:
        s = np.clip(np.asarray(start, dtype=float).ravel(), 0.0, end)
        lo, hi = s.copy(), np.full(size, end)
        running = np.arange(size)
        at_end = np.zeros(size, dtype=bool)
    h = 1e-6
    for _ in range(SLIP_STEPS):
        if running.size == 0:
            break
        x = np.minimum(s[running], end - h)
        v = wheel.forces(np.stack([x - h, x, x + h]), alpha[running], fz[running])[0]
        if need is not None:
            enough = v[1] >= need[running]
            s[running[enough]] = x[enough]
            if enough.any():
                running, x, v = running[~enough], x[~enough], v[:, ~enough]
                if running.size == 0:
                    break
        d1 = (v[2] - v[0]) / (2 * h)
        d2 = (v[2] - 2 * v[1] + v[0]) / (h * h)
        rising = d1 > 0
        new_lo = np.where(rising, np.maximum(lo[running], x), lo[running])
        new_hi = np.where(rising, hi[running], np.minimum(hi[running], x))
        lo[running], hi[running] = new_lo, new_hi
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(d2 < 0, x - d1 / d2, np.where(rising, np.minimum(1.5 * x + 1e-3, end), np.nan))
        inside = (step > new_lo) & (step < new_hi)
        nxt = np.where(inside, step, 0.5 * (new_lo + new_hi))
        top = rising & (x >= end - 2 * h)  # still rising at the end of the range
        at_end[running[top]] = True
        s[running] = np.where(top, end, nxt)
        stop = top | (np.abs(nxt - x) <= 1e-10) | (new_hi - new_lo <= 1e-12)
        running = running[~stop]
    return wheel.forces(s, alpha, fz)[0], s


def rolling_slip(wheel: Wheel, alpha, fz, demand):
    """(s, rolls): the braking slip (-) at which the wheel at slip angle ``alpha`` (rad) and
    load ``fz`` (N) carries |``demand``| (N) on its rising branch — the smallest from s = 0 —
    and whether it can (False: its first maximum, :func:`peak_braking`, is below the demand:
    it locks; s is then that maximum's). Flat arrays of one shape; a wheel without a demand
    rolls at s = 0.

    Below the maximum b rises with s: bracketed Newton on b(s) − F_b in [0, s_peak] (from
    below, a concave rise never overshoots), a step leaving the bracket a bisection."""
    alpha, fz, demand = (np.asarray(x, dtype=float).ravel() for x in (alpha, fz, demand))
    need = np.abs(demand)
    # the peak only where there is a demand, and only as far as the demand (a slip there that
    # carries it bounds the root from above; one that cannot is the peak's)
    top, s_peak = np.full(need.size, np.inf), np.zeros(need.size)
    some = np.nonzero(need > 0)[0]
    if some.size:
        top[some], s_peak[some] = peak_braking(wheel, alpha[some], fz[some], need=need[some])
    rolls = need <= top
    tol = FORCE_TOLERANCE * np.maximum(fz, 1.0)
    lo, hi = np.zeros(need.size), s_peak.copy()
    s = np.minimum(need / wheel.stiffness(fz), s_peak)
    running = np.nonzero(rolls & (need > 0))[0]
    s[need <= 0] = 0.0
    h = 1e-7
    for _ in range(SLIP_STEPS):
        if running.size == 0:
            break
        x = s[running]
        back = x + h > wheel.slip_end
        v = wheel.forces(np.stack([x, np.where(back, x - h, x + h)]), alpha[running], fz[running])[0]
        f = v[0] - need[running]
        slope = np.where(back, v[0] - v[1], v[1] - v[0]) / h
        new_lo = np.where(f < 0, np.maximum(lo[running], x), lo[running])
        new_hi = np.where(f < 0, hi[running], np.minimum(hi[running], x))
        lo[running], hi[running] = new_lo, new_hi
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(slope > 0, x - f / slope, np.nan)
        inside = (step >= new_lo) & (step <= new_hi)
        s[running] = np.where(inside, step, 0.5 * (new_lo + new_hi))
        stop = (np.abs(f) <= tol[running]) | (new_hi - new_lo <= 1e-15)
        s[running] = np.where(stop, x, s[running])
        running = running[~stop]
    return s, rolls


class WheelSet:
    """Wheels evaluated together, stacked along a leading axis of wheels: wheels whose tyres are
    equal (one similarity tyre), or mounted from one ``.tir`` file on either side (each wheel
    its side's sign s: α_file = −s·α, F_y = s·F_y,file — :mod:`vdyn.physics.tires.tir_tire`),
    in one evaluation. The interface of :class:`Wheel` (``forces``, ``sliding``), arrays with
    the wheels first; ``slip_end`` per wheel, shaped to broadcast."""

    def __init__(self, wheels: list[Wheel]):
        self.wheels = wheels
        self.tir = wheels[0].tir
        self.slip_end = np.array([w.slip_end for w in wheels])
        if self.tir:
            self.signs = np.array([float(w.tire.signs[0]) for w in wheels])  # type: ignore[attr-defined]
        else:
            self.sliding_mu = wheels[0].sliding_mu

    def _shaped(self, values, like):
        return np.reshape(values, (len(self.wheels),) + (1,) * (np.ndim(like) - 1))

    def forces(self, s, alpha, fz):
        """(b, F_y) of the wheels (leading axis) at s, α (rad), F_z (N): :meth:`Wheel.forces`."""
        if not self.tir:
            return self.wheels[0].forces(s, alpha, fz)
        s, alpha, fz = float_arrays(s, alpha, fz)
        tire = self.wheels[0].tire
        p = tire.tir
        sign = self._shaped(self.signs, s)
        floor = tire.fz_floor
        scale = np.where(fz < floor, np.maximum(fz, 0.0) / floor, 1.0)
        fz_e = np.clip(fz, floor, p["FZMAX"])
        kappa = np.clip(-s, p["KPUMIN"], p["KPUMAX"])
        from vdyn.physics.tires import mf_tir
        from vdyn.physics.tires.tir_tire import MAX_ANGLE

        a_file = np.clip(-sign * alpha, max(p["ALPMIN"], -MAX_ANGLE), min(p["ALPMAX"], MAX_ANGLE))
        fx, fy = mf_tir.combined_forces(p, np.stack([kappa, np.zeros(kappa.shape)]), a_file, fz_e)
        return (fx[1] - fx[0]) * scale, sign * fy[0] * scale

    def sliding(self, alpha, fz):
        """(b, F_y) of the wheels locked and sliding: :meth:`Wheel.sliding`."""
        alpha, fz = np.broadcast_arrays(np.asarray(alpha, dtype=float), np.asarray(fz, dtype=float))
        if self.tir:
            return self.forces(np.broadcast_to(self._shaped(self.slip_end, alpha), alpha.shape), alpha, fz)
        force = self.sliding_mu * np.maximum(fz, 0.0)
        return force * np.cos(alpha), force * np.sin(alpha)


def wheel_sets(wheels) -> list[tuple[list[int], WheelSet]]:
    """The wheels grouped into :class:`WheelSet`: equal similarity tyres together, and the
    wheels of one ``.tir`` file together (whatever their side)."""
    from vdyn.physics.tires.combined import _same_tire

    groups: list[tuple[list[int], list[Wheel]]] = []
    for i, wheel in enumerate(wheels):
        for rows, members in groups:
            first = members[0]
            if wheel.tir and first.tir:
                same = wheel.tire.tir is first.tire.tir or wheel.tire.tir == first.tire.tir  # type: ignore[attr-defined]
            elif not wheel.tir and not first.tir:
                same = wheel is first or _same_tire(wheel.tire, first.tire)
            else:
                same = False
            if same:
                rows.append(i)
                members.append(wheel)
                break
        else:
            groups.append(([i], [wheel]))
    return [(rows, WheelSet(members)) for rows, members in groups]
