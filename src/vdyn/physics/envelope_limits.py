"""Limits of the quasi-steady model (LR 314 §4, Fig. 13; :mod:`vdyn.physics.envelope`): the
largest cornering level held at each steady deceleration, how control is lost there, the
largest deceleration with control, and the envelope's summary — every one the root of its
event, found in its bracket.

**A limit is the first failure.** At deceleration m the car has control if the state at a
vanishing cornering level, (m, 0), is feasible; its limit is the largest n such that every
state from n = 0 up to it is feasible (the envelope of Fig. 13), solved by
:func:`first_failure`: the states are followed upward from n = 0, each solved from the last
along its tangent (a second-order predictor); the events that end control (:data:`EVENTS`:
eq. 33's margin, each axle's slope along the solution, each axle's turn — the fold of its
force, beyond which no state exists — and each wheel's distance from locking) are continuous
along that branch and about linear near their roots, and each step goes to the earliest root
the last two states predict for any of them (regula falsi with the Illinois weighting once a
failing state on the branch is known, kept at least 0.2 % of the bracket from its ends,
bisection where a prediction leaves it), at most :data:`MAX_STEP` of the search's range,
until the bracket of the first failure is narrower than :data:`TOLERANCE` (1e-9 g).

Where a trial finds no state on the branch (a fold ahead), the search follows the branch
through the fold in the coordinate of the fold event falling toward its root (an axle's
effective slip angle, a wheel's slip; :data:`FOLD_PIN`), finding where dp/dζ = 0 by regula
falsi on dp/dζ (a prediction kept 0.1 % of the bracket from its ends); a regular event
crossed before the fold is then found in that coordinate; a coordinate that itself turns
back (dp/dζ growing) is given up for the level bracket. A wheel that locks on the way is
crossed only at its lock: a trial whose state has another lock pattern than the low end's
(a wheel locked between them) bounds the bracket as a trial off the branch does, even where
that state has control, so that the low end's branch is followed up to the lock (the lock
event's root, as a fold in the wheel's slip, or the level bracket closed on the change) and
its events are checked on the way (eq. 33's margin can fail just before a lock and hold
again beyond it); there the lock either ends control (no state with control just beyond
it) or the search goes on from the state just beyond it, the wheel locked. A trial that
would need both wheels of an axle locked is no state on the branch (it is not solved).
The limit is the last feasible state (within 1e-9 g of the root); ``plough`` when the front
fails first (its slope, its turn, both its wheels locked, a front wheel's lock without a
state beyond), ``spin`` when the rear does or eq. 33 fails, ``none`` if control is never
lost below the range's top.

The summary's crossings are roots too: the largest deceleration the first failure in m at
n = 0 (from the deceleration at which the drags alone decelerate the car, where no tyre
carries a longitudinal force); the deceleration at a 10 % loss the first failure in m of
the states at n = 0.9·n0 (the envelope crosses 0.9·n0 where the state at that level reaches
its event), bracketed by a fixed 0.01 g grid of limits (searched together with the largest
deceleration). The change from spin to plough, between the grid points where the label
changes, is a saddle of the solution set where the plough limit is a fold of the branch (the
front's turn or a front wheel's lock): on the plough side the branch followed from n = 0
folds (n at its largest over the fold's coordinate ζ), on the spin side it passes on to the
spin limit; at the change the two meet in a crossing of the curve, where the fold's curvature
d²n/dζ² grows without bound (as 1/√(m − m*) at a generic saddle). Its event is
1/curvature², positive on the plough side and zero at the change, about linear in m; its
root is found from the plough side (:func:`switch_root`: each fold solved by Newton's method
in ζ, the root predicted by a power law through the last three folds, to 1e-9 g). Where the
plough limit is no fold, or the spin side has a fold too (the margin failing before a fold
that exists on both sides), the change is bisected on the limit's label as before
(:func:`switch_by_labels`, to 2.4e-6 g; the labels of that search flicker within about 1e-4 g
of a saddle).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdyn.physics.envelope import (
    PIN_FRONT,
    PIN_LEVEL,
    PIN_REAR,
    PIN_SLIP,
    Car,
    Path,
    States,
    axle_reserve,
    coordinate,
    coordinate_of,
    lock_events,
    solve,
)
from vdyn.physics.solve import fold_step, level_step

#: The bracket of a limit when it is accepted (g), and the smallest of a fold's coordinate (rad, or slip).
TOLERANCE = 1e-9
FOLD_TOLERANCE = 1e-13
#: The largest step of a search, as a share of its range (the states are followed, not
#: sampled: a step this size keeps each solve near the last state).
MAX_STEP = 1.0 / 4
#: Rounds of a search before it gives up (never reached on the bundled cars: each lock on the
#: way takes up to about 30 rounds to find, and a search may cross several).
ROUNDS = 200
#: Events, each about linear near its root: eq. 33's margin and the front and rear slopes
#: along the solution (per the axles' static cornering stiffness) are regular along the
#: branch (states exist on both sides of their roots); the front and rear turns (the branch
#: turning back in the level where an axle's side force tops out with its loads following:
#: (dp/dα_eff)², at most 1, zero at the fold of the branch) and the four wheels' lock events
#: (:func:`vdyn.physics.envelope.lock_events`: the rolling branch turns at a wheel's peak) end
#: the branch, followed through their folds in a coordinate (:data:`FOLD_PIN`).
EVENTS = ("margin", "front", "rear", "front_turn", "rear_turn", "lock_0", "lock_1", "lock_2", "lock_3")
FRONT_EVENTS = (1, 3, 5, 6)  # the front axle or a front wheel: plough
FOLDS = (3, 4, 5, 6, 7, 8)
#: The events whose predicted roots a run of passing steps may go 50 % past (the folds':
#: convex in the parameter away from their roots; :data:`vdyn.physics.solve.OVERSHOOT`).
CONVEX = np.isin(np.arange(len(EVENTS)), FOLDS)
#: The coordinate each fold event is followed in through its fold.
FOLD_PIN = {3: PIN_FRONT, 4: PIN_REAR, 5: PIN_SLIP, 6: PIN_SLIP + 1, 7: PIN_SLIP + 2, 8: PIN_SLIP + 3}
#: A lock's limit is confirmed by a state this far beyond it (g): where one exists with
#: control (the wheel locked, its axle taking the loss), the search goes on from it.
BEYOND = 1e-7


def _event_values(car: Car, path: Path, st: States, use_margin, refs):
    """(9, N): the events' values at the states (positive: control is kept), −inf where the
    state does not exist, +inf where an event does not apply (the margin where only
    existence counts; a wheel without a longitudinal force)."""
    out = np.empty((len(EVENTS), st.size))
    with np.errstate(invalid="ignore", divide="ignore"):
        # eq. 33 counts where both slopes are positive (else a slope's event has failed first)
        out[0] = np.where(use_margin & (st.slopes[0] > 0) & (st.slopes[1] > 0), st.margin, np.inf)
        # a slope k per its reference, or the reference per k where |k| is larger (continuous
        # where k passes through zero and where it passes through infinity)
        for row, k, ref in ((1, st.slopes[0], refs[0]), (2, st.slopes[1], refs[1])):
            q = k / ref
            out[row] = np.where(np.abs(q) <= 1.0, q, 1.0 / q)
        turns = ((3, PIN_FRONT, car.front_static, refs[0]), (4, PIN_REAR, car.rear_static, refs[1]))
        for row, kind, static, ref in turns:
            _, rate = coordinate(car, path, st, np.full(st.size, kind))
            # (dp/dα_eff)² per its static scale, at most 1: zero at the fold (p turning back), about
            # linear in p before it; where α_eff itself turns back (rate → 0) the branch goes on
            out[row] = np.minimum((static / (ref * rate)) ** 2, 1.0)
    out[5:] = lock_events(car, st)
    return np.where(st.exists, out, -np.inf)


@dataclass
class Search:
    """Entries of :func:`first_failure` (arrays over entries): each varies m (``along_m``, at
    the level ``n``) or n (at the deceleration ``m``) from its start up to at most ``top``;
    ``feasible``: control counts (else only that a state exists with both axles' slopes
    along the solution positive: the axles' saturation)."""

    m: np.ndarray
    n: np.ndarray
    along_m: np.ndarray
    top: np.ndarray
    feasible: np.ndarray
    span: np.ndarray | None = None  # the range the steps are shares of (default: start to top)


@dataclass
class Failure:
    """The result of :func:`first_failure` per entry: the ``limit`` (the last passing value of
    the parameter, NaN where the start fails), ``why`` (spin, plough, or none where the top was
    reached), ``event`` (which of :data:`EVENTS` ended it, −1 none), the ``state`` there,
    whether the start passed (``started``), and ``trail``: per entry the passing states on the
    way, (parameter, X), ascending (to start nearby solves)."""

    limit: np.ndarray
    why: np.ndarray
    event: np.ndarray
    state: States
    started: np.ndarray
    trail: list


def _passes(st: States, feasible) -> np.ndarray:
    """Control (``feasible``), or, for the axles' saturation, a state whose axles both still
    gain side force along the solution (eq. 33 not counted)."""
    with np.errstate(invalid="ignore"):
        saturated = st.exists & (st.slopes[0] > 0) & (st.slopes[1] > 0)
    return np.where(feasible, st.feasible, saturated)


def first_failure(car: Car, path: Path, search: Search, start: States) -> Failure:
    """The first failure of every entry along its parameter (module docstring), from the
    states ``start`` (one per entry, at each entry's start). Vectorised: every round solves one
    state per entry still searching, all in one :func:`solve`."""
    size = search.m.size
    refs = car.stiffness_refs
    use_margin = np.asarray(search.feasible, dtype=bool)
    along = np.asarray(search.along_m, dtype=bool)
    passing = _passes(start, use_margin)
    lo = start
    lo_p = start.parameter.copy()
    ev_lo = _event_values(car, path, lo, use_margin, refs)
    prev_p = np.full(size, np.nan)
    tan_prev = np.full((8, size), np.nan)  # the tangent at prev_p
    ev_prev = np.full(ev_lo.shape, np.nan)
    hi_p = np.array(search.top, dtype=float)
    hi_known = np.zeros(size, dtype=bool)
    ev_hi = np.full(ev_lo.shape, np.nan)  # at a failing state on the low end's branch
    hi_why = np.full(size, "", dtype=object)
    hi_lock = np.zeros(size, dtype=bool)  # the high end passes on another lock pattern (a change ahead)
    kept = np.zeros(size, dtype=int)  # Illinois: rounds the low end moved in a row
    span = hi_p - lo_p if search.span is None else np.asarray(search.span, dtype=float)
    # the fold mode: the pinned coordinate, its bracket and dp/dζ at both ends
    fold = np.full(size, -1)  # the event followed through its fold, −1: the level mode
    z_lo, g_lo = np.full(size, np.nan), np.full(size, np.nan)
    z_hi, g_hi = np.full(size, np.nan), np.full(size, np.nan)
    z_prev, g_prev = np.full(size, np.nan), np.full(size, np.nan)
    fold_gap = np.full(size, np.nan)  # how far above the low end the fold is expected
    given_up = np.zeros((len(EVENTS), size), dtype=bool)  # fold coordinates that turned back
    g_entry = np.full(size, np.nan)  # dp/dζ where the fold mode was entered
    fold_z, fold_tan = np.full(size, np.nan), np.full((8, size), np.nan)  # the last low end's ζ, dX/dζ
    z_side = np.zeros(size, dtype=int)  # Illinois in the fold mode: +k the low end moved k times in a row, −k the high
    # a regular event (margin, slopes) crossed before the fold: its root found in ζ
    target = np.full(size, -1)
    e_zlo, e_zhi, p_zhi = np.full(size, np.nan), np.full(size, np.nan), np.full(size, np.nan)
    event = np.full(size, -1)
    trail: list[list] = [[(float(lo_p[i]), lo.X[:, i].copy())] for i in range(size)]
    active = passing & (lo_p < hi_p)
    finished = np.zeros(size, dtype=bool)

    def enter_fold(idx, k, gap):
        """Follow the event ``k`` (per entry of ``idx``) through its fold, from the low end, the
        fold expected within ``gap`` above it (in the parameter)."""
        fold[idx] = k
        fold_gap[idx] = gap
        fold_z[idx] = np.nan
        kind = np.array([FOLD_PIN[int(j)] for j in k])
        value, rate = coordinate(car, path, lo.take(idx), kind)
        z_lo[idx] = value
        with np.errstate(divide="ignore"):
            g_lo[idx] = 1.0 / rate
        g_entry[idx] = g_lo[idx]
        z_hi[idx] = g_hi[idx] = z_prev[idx] = g_prev[idx] = np.nan
        z_side[idx] = 0
        target[idx] = -1
        e_zlo[idx] = e_zhi[idx] = p_zhi[idx] = np.nan

    for _ in range(ROUNDS):
        idx = np.nonzero(active)[0]
        if idx.size == 0:
            break
        levels = idx[fold[idx] < 0]
        folds = idx[fold[idx] >= 0]
        # ---- the level mode's trials
        a = lo_p[levels]
        trial = level_step(
            a,
            hi_p[levels],
            hi_known[levels],
            ev_lo[:, levels],
            prev_p[levels],
            ev_prev[:, levels],
            ev_hi[:, levels],
            kept[levels],
            span[levels] * MAX_STEP,
            # (no step stretched past its prediction where a wheel is near its lock, nor past
            # a regular event's: eq. 33's margin can fail over a short range only)
            ~(ev_lo[5:, levels] < LOCK_NEAR).any(axis=0),
            CONVEX,
        )
        sub_x, sub_t = lo.X[:, levels], lo.tangent[:, levels]
        # the tangent, and its change since the last state on the branch (a second-order predictor)
        h = trial - a
        with np.errstate(divide="ignore", invalid="ignore"):
            bend = (sub_t - tan_prev[:, levels]) / (a - prev_p[levels])
        bend = np.where(np.isfinite(bend), bend, 0.0)
        guess = _damped(sub_x, sub_x + sub_t * h + 0.5 * bend * h**2)
        guess[7] = trial
        # ---- the fold mode's trials: ζ toward dp/dζ = 0
        kinds = np.array([FOLD_PIN[int(j)] for j in fold[folds]], dtype=int)
        zt = fold_step(
            z_lo[folds],
            g_lo[folds] * np.where(z_side[folds] <= -2, 0.5, 1.0),
            z_hi[folds],
            g_hi[folds] * np.where(z_side[folds] >= 2, 0.5, 1.0),
            z_prev[folds],
            g_prev[folds],
            np.minimum(fold_gap[folds], hi_p[folds] - lo_p[folds]),
        )
        # a regular event's root in ζ: regula falsi (Illinois), bisection where it leaves the bracket
        crossing = target[folds] >= 0
        if crossing.any():
            f_at = folds[crossing]
            w_lo = np.where(z_side[f_at] <= -2, 0.5 ** (-z_side[f_at] - 1), 1.0)
            w_hi = np.where(z_side[f_at] >= 2, 0.5 ** (z_side[f_at] - 1), 1.0)
            a_z, b_z = z_lo[f_at], z_hi[f_at]
            with np.errstate(divide="ignore", invalid="ignore"):
                z_e = a_z + e_zlo[f_at] * w_lo * (b_z - a_z) / (e_zlo[f_at] * w_lo - e_zhi[f_at] * w_hi)
            # (ζ may fall through the bracket: its position as a share u of it)
            with np.errstate(divide="ignore", invalid="ignore"):
                u = (z_e - a_z) / (b_z - a_z)
            u = np.where(np.isfinite(u) & (u > 0) & (u < 1), np.clip(u, 2e-3, 1 - 2e-3), 0.5)
            zt[crossing] = a_z + u * (b_z - a_z)
        subf_x = lo.X[:, folds]
        value_f, rate_f = coordinate_of(car, path, subf_x, lo.along_m[folds], lo.tangent[:, folds], kinds)
        with np.errstate(divide="ignore", invalid="ignore"):
            dxdz = lo.tangent[:, folds] / rate_f
            dxdz = np.where(np.isfinite(dxdz), dxdz, 0.0)
            bend_f = (dxdz - fold_tan[:, folds]) / (value_f - fold_z[folds])
        bend_f = np.where(np.isfinite(bend_f), bend_f, 0.0)
        hz = zt - value_f
        guess_f = _damped(subf_x, subf_x + dxdz * hz + 0.5 * bend_f * hz**2)
        order = np.concatenate([levels, folds])
        # one solve for both modes; through a fold on the low end's branch its wheels stay locked as they are
        free = np.concatenate([np.full(levels.size, -1), np.where(kinds >= PIN_SLIP, kinds - PIN_SLIP, -1)])
        held = np.concatenate([np.zeros((4, levels.size), dtype=bool), lo.locked[:, folds]], axis=1)
        st = solve(
            car,
            path,
            np.where(along[order], lo.m[order], search.m[order]),
            np.where(along[order], search.n[order], 0.0),
            start=np.concatenate([guess, guess_f], axis=1),
            kind=np.concatenate([np.full(levels.size, PIN_LEVEL), kinds]),
            value=np.concatenate([trial, zt]),
            along_m=along[order],
            patterns=np.concatenate(
                [
                    _lock_possible(ev_lo[5:, levels], ev_prev[5:, levels], a, prev_p[levels], trial),
                    np.zeros(folds.size, dtype=bool),
                ]
            ),
            free=free,
            locked=held,
            axle_locks=False,
        )
        ok = _passes(st, use_margin[order])
        ev = _event_values(car, path, st, use_margin[order], refs)
        same = (lo.locked[:, order] == st.locked).all(axis=0) & st.exists  # the low end's branch
        labels = st.failure
        # ---- level mode: move the bracket
        nl = levels.size
        for j, i in enumerate(levels):
            if ok[j] and same[j]:
                prev_p[i], ev_prev[:, i] = lo_p[i], ev_lo[:, i]
                tan_prev[:, i] = lo.tangent[:, i]
                lo_p[i], ev_lo[:, i] = trial[j], ev[:, j]
                kept[i] += 1
                trail[i].append((float(trial[j]), st.X[:, j].copy()))
            else:
                # a failure, or a state on another lock pattern (a wheel locked on the way): the
                # low end's branch is followed up to the change before it is crossed
                hi_p[i], hi_known[i] = trial[j], True
                ev_hi[:, i] = np.where(same[j], ev[:, j], np.nan)
                hi_why[i] = labels[j] if same[j] else "none"
                hi_lock[i] = bool(ok[j])
                kept[i] = 0
        good = np.nonzero(ok[:nl] & same[:nl])[0]
        if good.size:
            lo.put(levels[good], st.take(good))
        # a failure with no state on the low end's branch: a fold ahead, followed in its coordinate
        # (a state with a wheel locked on the way: the low end's branch folds at the lock before it)
        locking = (st.locked[:, :nl] >= lo.locked[:, levels]).all(axis=0)
        ahead = [j for j in range(nl) if not same[j] and (not ok[j] or locking[j]) and np.isfinite(prev_p[levels[j]])]
        if ahead:
            rows = levels[ahead]
            # the fold event predicted first (the regular events have states beyond their
            # roots), where its secant puts the fold inside the bracket; else the level bisects on
            # the fold event nearest its root among those falling toward it (an axle's coordinate
            # that itself turns back is no fold), not given up on this search
            e_lo, e_prev = ev_lo[list(FOLDS)][:, rows], ev_prev[list(FOLDS)][:, rows]
            with np.errstate(invalid="ignore"):
                falling = (e_lo < e_prev) & np.isfinite(e_lo) & ~given_up[list(FOLDS)][:, rows]
            k = np.argmin(np.where(falling, e_lo, np.inf), axis=0)
            cols = np.arange(rows.size)
            with np.errstate(divide="ignore", invalid="ignore"):
                root = lo_p[rows] + e_lo[k, cols] * (lo_p[rows] - prev_p[rows]) / (e_prev[k, cols] - e_lo[k, cols])
            # (the fold is inside: a prediction a little beyond the failing value is trusted)
            inside = falling[k, cols] & (root > lo_p[rows]) & (root < lo_p[rows] + 2 * (hi_p[rows] - lo_p[rows]))
            if inside.any():
                enter_fold(rows[inside], np.array(FOLDS)[k[inside]], hi_p[rows[inside]] - lo_p[rows[inside]])
        # ---- fold mode
        moved: list[tuple[int, int]] = []  # (entry, state): the low ends that move
        for j, i in enumerate(folds):
            jj = nl + j
            if target[i] >= 0:  # a regular event's root, bracketed in ζ
                g = st.tangent[7, jj]
                if not (st.solved[jj] and same[jj] and st.exists[jj]):
                    z_hi[i], e_zhi[i], p_zhi[i] = zt[j], np.nan, np.nan  # no state: bisect
                    z_side[i] = min(z_side[i], 0) - 1
                elif not g > 0 or st.parameter[jj] < lo_p[i]:  # a fold first: the fold is sought again
                    target[i] = -1
                    z_hi[i], g_hi[i] = zt[j], (g if g <= 0 else np.nan)
                    z_prev[i] = g_prev[i] = np.nan
                    z_side[i] = -1
                elif ok[jj] and ev[target[i], jj] > 0:
                    fold_z[i], fold_tan[:, i] = value_f[j], dxdz[:, j]
                    z_lo[i], e_zlo[i], g_lo[i] = zt[j], ev[target[i], jj], g
                    z_side[i] = max(z_side[i], 0) + 1
                    lo_p[i] = st.parameter[jj]
                    moved.append((i, jj))
                    ev_lo[:, i] = ev[:, jj]
                    trail[i].append((float(lo_p[i]), st.X[:, jj].copy()))
                else:
                    z_hi[i], e_zhi[i], p_zhi[i] = zt[j], ev[target[i], jj], st.parameter[jj]
                    z_side[i] = min(z_side[i], 0) - 1
                continue
            if not st.solved[jj]:
                z_hi[i], g_hi[i] = zt[j], np.nan  # no state: beyond (or a poor start): bisect
                continue
            g = st.tangent[7, jj]
            if st.parameter[jj] < lo_p[i]:  # below the low end: past the fold and down again
                z_hi[i], g_hi[i] = zt[j], (g if g <= 0 else np.nan)
                z_side[i] = min(z_side[i], 0) - 1
            elif g > 0 and not st.exists[jj]:  # (a wheel past its peak on the way): beyond, bisect
                z_hi[i], g_hi[i] = zt[j], np.nan
                z_side[i] = min(z_side[i], 0) - 1
            elif g > 0:
                if ok[jj] and g > 2 * g_entry[i]:
                    # dp/dζ grows: ζ turns back ahead, not the branch: the level bracket again
                    # from this state, this coordinate given up
                    given_up[fold[i], i] = True
                    fold[i] = -1
                    lo_p[i] = st.parameter[jj]
                    moved.append((i, jj))
                    ev_lo[:, i] = ev[:, jj]
                    prev_p[i], ev_prev[:, i] = np.nan, np.nan
                    trail[i].append((float(lo_p[i]), st.X[:, jj].copy()))
                elif ok[jj]:
                    z_prev[i], g_prev[i] = z_lo[i], g_lo[i]
                    fold_z[i], fold_tan[:, i] = value_f[j], dxdz[:, j]
                    z_lo[i], g_lo[i] = zt[j], g
                    z_side[i] = max(z_side[i], 0) + 1
                    lo_p[i] = st.parameter[jj]
                    moved.append((i, jj))
                    ev_lo[:, i] = ev[:, jj]
                    trail[i].append((float(lo_p[i]), st.X[:, jj].copy()))
                else:  # control is lost before the fold: the regular event that failed, its root in ζ
                    with np.errstate(divide="ignore", invalid="ignore"):
                        frac = ev_lo[:3, i] / (ev_lo[:3, i] - ev[:3, jj])
                    frac = np.where((ev[:3, jj] <= 0) & (ev_lo[:3, i] > 0) & np.isfinite(frac), frac, np.inf)
                    k = int(np.argmin(frac))
                    target[i] = k
                    z_hi[i], e_zhi[i], p_zhi[i] = zt[j], ev[k, jj], st.parameter[jj]
                    e_zlo[i] = ev_lo[k, i]
                    hi_why[i] = labels[jj]
                    z_side[i] = -1
            else:
                z_hi[i], g_hi[i] = zt[j], g
                z_side[i] = min(z_side[i], 0) - 1
        if moved:
            lo.put(np.array([i for i, _ in moved]), st.take(np.array([jj for _, jj in moved])))
        # ---- converged?
        for i in idx:
            if fold[i] >= 0 and target[i] >= 0:
                width = z_hi[i] - z_lo[i]
                if (np.isfinite(p_zhi[i]) and p_zhi[i] - lo_p[i] <= TOLERANCE * max(1.0, abs(p_zhi[i]))) or abs(
                    width
                ) <= FOLD_TOLERANCE * max(1.0, abs(z_lo[i])):
                    finished[i] = True
                    event[i] = target[i]
            elif fold[i] >= 0:
                width = z_hi[i] - z_lo[i]
                # the apex: n* − n(ζ_lo) ≈ (dp/dζ)²/(2|p''|), p'' from the bracket
                curve = (g_lo[i] - g_hi[i]) / width if np.isfinite(g_hi[i]) and width > 0 else np.nan
                gap = g_lo[i] ** 2 / (2 * curve) if np.isfinite(curve) and curve > 0 else np.inf
                # (the parameter resolved across the bracket, the apex near, or ζ itself)
                resolved = abs(g_lo[i] * width) <= TOLERANCE * max(1.0, abs(lo_p[i]))
                if (np.isfinite(width) and (resolved or abs(width) <= FOLD_TOLERANCE)) or gap <= 0.1 * TOLERANCE:
                    finished[i] = True
                    # the event is the fold event at its root there, whichever coordinate
                    # followed the branch to it (the branch folds where one wheel or axle tops
                    # out; another wheel's slip turns there too)
                    event[i] = FOLDS[int(np.argmin(ev_lo[list(FOLDS), i]))]
            elif hi_known[i] and hi_p[i] - lo_p[i] <= TOLERANCE * max(1.0, abs(hi_p[i])):
                finished[i] = True
                event[i] = -2  # a level bracket: labelled below
            elif not hi_known[i] and lo_p[i] >= hi_p[i]:
                finished[i] = True  # the top: no limit
        done = idx[finished[idx]]
        # a lock ends the limit unless a state with control exists just beyond it (the wheel
        # locked, its axle taking the loss) — a fold followed in a wheel's slip or labelled a
        # wheel's lock; an axle's turn has no state beyond. (A level bracket closed on a change
        # of lock pattern, its high end passing: the same.)
        beyond = [
            i
            for i in done
            if (fold[i] >= 0 and target[i] < 0 and max(fold[i], event[i]) >= 5)
            or (fold[i] < 0 and event[i] == -2 and hi_lock[i])
        ]
        if beyond:
            rows = np.array(beyond)
            probe = solve(
                car,
                path,
                np.where(along[rows], lo.m[rows], search.m[rows]),
                np.where(along[rows], search.n[rows], 0.0),
                start=lo.X[:, rows] + np.array([0, 0, 0, 0, 0, 0, 0, 1.0])[:, None] * BEYOND,
                kind=np.full(rows.size, PIN_LEVEL),
                value=lo_p[rows] + BEYOND,
                along_m=along[rows],
            )
            carry = _passes(probe, use_margin[rows])
            for j, i in enumerate(rows):
                if carry[j]:  # on from the state beyond (a new branch), the old failure forgotten
                    fold[i] = -1
                    finished[i] = False
                    lo_p[i] = probe.parameter[j]
                    lo.put(np.array([i]), probe.take(np.array([j])))
                    ev_lo[:, i] = _event_values(car, path, probe.take(np.array([j])), use_margin[[i]], refs)[:, 0]
                    prev_p[i], ev_prev[:, i] = np.nan, np.nan
                    hi_p[i], hi_known[i], hi_lock[i] = search.top[i], False, False
                    event[i] = -1
                    trail[i].append((float(lo_p[i]), probe.X[:, j].copy()))
                else:
                    hi_p[i], hi_known[i] = lo_p[i] + BEYOND, True
                    if hi_lock[i]:
                        hi_why[i], hi_lock[i] = probe.failure[j], False
        active[idx[finished[idx]]] = False
    why = np.full(size, "none", dtype=object)
    for i in range(size):
        if not passing[i]:
            why[i] = start.failure[i]
        elif event[i] >= 0:
            why[i] = "plough" if event[i] in FRONT_EVENTS else "spin"
        elif event[i] == -2:
            if hi_why[i] not in ("", "none"):
                why[i] = hi_why[i]
            else:  # no state beyond: the fold event nearest its root at the last state
                k = int(np.array(FOLDS)[np.argmin(ev_lo[list(FOLDS), i])])
                event[i] = k
                why[i] = "plough" if k in FRONT_EVENTS else "spin"
    limit = np.where(passing, lo_p, np.nan)
    return Failure(limit=limit, why=why, event=event, state=lo, started=passing, trail=trail)


#: A wheel this near its lock (its lock event) may lock within any step.
LOCK_NEAR = 0.05


def _lock_possible(e_lo, e_prev, p_lo, p_prev, trial):
    """(N,): whether a wheel may lock between the low end p_lo and ``trial`` (so that a state
    there may need another lock pattern): a lock event (rows: wheels) within :data:`LOCK_NEAR`
    of its root, or one whose secant through the last two states puts its root at or before
    the trial, or no secant to tell."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        falling = e_prev > e_lo
        root = np.where(falling, p_lo + e_lo * (p_lo - p_prev) / (e_prev - e_lo), np.inf)
    finite = np.isfinite(e_lo)
    unknown = finite & ~np.isfinite(e_prev)
    return (finite & ((e_lo < LOCK_NEAR) | (root <= trial) | unknown)).any(axis=0)


def _damped(x0, guess, cap: float = 0.05):
    """The predictor ``guess`` with its change in δ, β (rad) and slips held to ``cap``: near a
    fold the tangent grows without bound."""
    change = np.abs(guess[[0, 1, 3, 4, 5, 6]] - x0[[0, 1, 3, 4, 5, 6]]).max(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(change > cap, cap / change, 1.0)
    scale = np.where(np.isfinite(scale), scale, 0.0)
    out = x0 + np.nan_to_num(guess - x0) * scale
    out[7] = guess[7]
    return out


# ---- the envelope -------------------------------------------------------------------------


def friction_top(car: Car) -> float:
    """The largest peak friction of the car's tyres at their static loads."""
    f = np.asarray(car.front.mu_at(np.array([car.front_static / 2])), dtype=float)
    r = np.asarray(car.rear.mu_at(np.array([car.rear_static / 2])), dtype=float)
    return float(max(np.max(f), np.max(r), 0.1))


def downforce_factor(car: Car, path: Path) -> float:
    """(W + downforce)/W at the speed of a constant-speed ``path`` (1 on a radius: the searches'
    ceilings scale with it)."""
    if path.speed is None:
        return 1.0
    return max(1.0, 1.0 - (car.lift[0] + car.lift[1]) * path.speed**2 / car.weight)


def max_cornering(car: Car, decels_g, path: Path, feasible: bool = True) -> Failure:
    """The limit n (in g) at each deceleration of ``decels_g`` (in g) on ``path``: the first
    failure from n = 0 (module docstring). ``feasible`` False: the axles' saturation, where no
    state exists any more or an axle's slope along the solution falls to zero (eq. 33 not
    counted)."""
    search, start = _cornering_search(car, decels_g, path, feasible)
    return first_failure(car, path, search, start)


def max_deceleration(car: Car, path: Path) -> tuple[float, str]:
    """The largest deceleration (in g) with control (the state (m, 0) feasible), and how it is
    lost: the first failure in m at n = 0 from the deceleration the rolling drag gives by
    itself (no tyre carries a longitudinal force there)."""
    search, start = _deceleration_search(car, path)
    out = first_failure(car, path, search, start)
    return float(out.limit[0]), str(out.why[0])


def _deceleration_search(car: Car, path: Path) -> tuple[Search, States]:
    """:func:`max_deceleration`'s search and its start."""
    m0 = car.rolling if car.drive else 0.0
    top = 1.5 * friction_top(car) * downforce_factor(car, path) + m0 + 0.05
    start = solve(car, path, np.array([m0]), np.zeros(1), along_m=np.ones(1, dtype=bool))
    search = Search(
        m=np.array([m0]), n=np.zeros(1), along_m=np.ones(1, dtype=bool), top=np.array([top]), feasible=np.ones(1, bool)
    )
    return search, start


def _cornering_search(car: Car, decels_g, path: Path, feasible: bool = True) -> tuple[Search, States]:
    """:func:`max_cornering`'s search and its start."""
    m = np.asarray(decels_g, dtype=float).ravel()
    top = 1.3 * friction_top(car) * downforce_factor(car, path)
    # (a start that needs both wheels of an axle locked has no control: left unsolved, not solved)
    start = solve(car, path, m, np.zeros(m.size), axle_locks=False)
    search = Search(
        m=m,
        n=np.zeros(m.size),
        along_m=np.zeros(m.size, dtype=bool),
        top=np.full(m.size, top),
        feasible=np.full(m.size, feasible),
    )
    return search, start


def deceleration_and_cornering(car: Car, path: Path, decels_g) -> tuple[float, Failure]:
    """:func:`max_deceleration` (the largest deceleration, g) and :func:`max_cornering` at
    ``decels_g`` (g) in one vectorised search: every entry's search is its own (the same
    states, steps and result as alone), their rounds shared."""
    one, start_one = _deceleration_search(car, path)
    grid, start_grid = _cornering_search(car, decels_g, path)
    span = np.concatenate([one.top - start_one.parameter, grid.top - start_grid.parameter])
    both = Search(
        m=np.concatenate([one.m, grid.m]),
        n=np.concatenate([one.n, grid.n]),
        along_m=np.concatenate([one.along_m, grid.along_m]),
        top=np.concatenate([one.top, grid.top]),
        feasible=np.concatenate([one.feasible, grid.feasible]),
        span=span,
    )
    out = first_failure(car, path, both, States.join([start_one, start_grid]))
    return float(out.limit[0]), _take_failure(out, np.arange(1, out.limit.size))


def _take_failure(f: Failure, pick) -> Failure:
    """The entries ``pick`` (an index array) of ``f``."""
    return Failure(
        limit=f.limit[pick],
        why=f.why[pick],
        event=f.event[pick],
        state=f.state.take(pick),
        started=f.started[pick],
        trail=[f.trail[i] for i in pick],
    )


def state_at(car: Car, path: Path, failure: Failure, entry: int, level: float, along_m: bool = False, m=None):
    """A start for a solve at ``level`` near an entry's search: its trail's X interpolated
    linearly in the parameter (clamped to the trail)."""
    points = failure.trail[entry]
    ps = np.array([p for p, _ in points])
    xs = np.stack([x for _, x in points], axis=1)
    order = np.argsort(ps)
    ps, xs = ps[order], xs[:, order]
    return np.array([np.interp(level, ps, row) for row in xs])


#: The summary's fixed deceleration grid (g), whatever the rows: each crossing is bracketed on it.
SUMMARY_STEP = 0.01
#: Label bisection of the spin-to-plough change: decelerations per pass and passes
#: (0.01 g / 64**2 ≈ 2.4e-6 g).
SWITCH_POINTS, SWITCH_PASSES = 63, 2


def summary_grid(m_max: float):
    """The summary's deceleration grid (in g): 0, 0.01, … up to ``m_max``."""
    return np.round(np.arange(0.0, m_max + 1e-12, SUMMARY_STEP), 10)


def limits_near(car: Car, path: Path, ms, below: Failure, rows_below, levels_below):
    """The limits at decelerations ``ms`` (in g) between grid points whose searches are known:
    each started at 0.97 × the lower neighbour's limit (its trail's state there moved in m),
    feasible there as the envelope between two grid points is; where that start fails, a
    search from n = 0."""
    ms = np.asarray(ms, dtype=float)
    top = 1.3 * friction_top(car)
    n_start = 0.97 * np.asarray(levels_below, dtype=float)
    X = np.stack(
        [state_at(car, path, below, int(r), float(n)) for r, n in zip(rows_below, n_start, strict=True)], axis=1
    )
    start = solve(car, path, ms, n_start, start=X)
    ok = start.feasible
    if not ok.all():  # from n = 0 where the start near the limit is not controllable
        redo = np.nonzero(~ok)[0]
        fresh = solve(car, path, ms[redo], np.zeros(redo.size))
        start.put(redo, fresh)
    search = Search(
        m=ms,
        n=start.n.copy(),
        along_m=np.zeros(ms.size, dtype=bool),
        top=np.full(ms.size, top),
        feasible=np.ones(ms.size, dtype=bool),
    )
    return first_failure(car, path, search, start)


@dataclass(frozen=True)
class EnvelopeSummary:
    """The envelope's summary values (g, or a share; None where there is none)."""

    constant_speed_limit: float | None  #: n0, the limit at zero deceleration (g)
    max_deceleration: float  #: the largest deceleration with control (g)
    ten_percent_loss_deceleration: float | None  #: where the limit first falls 10 % below n0 (g)
    ten_percent_loss_share: float | None  #: that deceleration's share of the largest
    spin_to_plough_deceleration: float | None  #: where the limit changes from spin to plough (g)


#: The searches of :func:`envelope_summary`, each ending in a ``progress()`` call: the largest
#: deceleration, the limits on the summary grid, the 10 % loss, the spin-to-plough switch
SUMMARY_PHASES = 4


def envelope_summary(car: Car, radius: float, rows=None, progress=None) -> EnvelopeSummary:
    """The envelope's summary metrics (in g, or a share), each solved as the root of its event
    (module docstring), never read off the rows: the constant-speed limit n0, the largest
    deceleration with control, the first deceleration at which the limit falls 10 % below n0
    and its share of the largest, and where the limit changes from spin to plough. ``rows``:
    the :func:`max_cornering` of the first grid points (reused where they are the grid's).
    ``progress``: called with no argument as each of the :data:`SUMMARY_PHASES` searches ends."""
    step = progress or (lambda: None)
    path = Path(radius=radius)
    if rows is None:  # the largest deceleration and the grid's limits searched together
        search, _ = _deceleration_search(car, path)
        m_max, wide = deceleration_and_cornering(car, path, summary_grid(float(search.top[0])))
        rows = (summary_grid(float(search.top[0])), wide)
    else:
        m_max, _ = max_deceleration(car, path)
    step()
    grid = summary_grid(m_max)
    have, known = 0, None
    if rows is not None:  # the rows that are the grid's first points
        decels = np.asarray(rows[0], dtype=float)
        same = min(decels.size, grid.size)
        match = np.isclose(decels[:same], grid[:same], rtol=0.0, atol=1e-12)
        have = same if match.all() else int(np.argmin(match))
        known = rows[1] if have else None
    if have < grid.size or known is None:
        more = max_cornering(car, grid[have:], path)
        limits = more if known is None else _join_failures(known, have, more)
    else:
        limits = known
    step()
    n_grid = np.where(limits.started[: grid.size], limits.limit[: grid.size], np.nan)
    why = np.asarray(limits.why[: grid.size])
    n0 = float(n_grid[0]) if grid.size and np.isfinite(n_grid[0]) else float("nan")
    m10 = switch = None
    if np.isfinite(n0) and n0 > 0:
        values = np.append(np.nan_to_num(n_grid, nan=0.0), 0.0)
        i = int(np.argmax(values < 0.9 * n0))
        if i > 0:
            m10 = _ten_percent(car, path, limits, grid, i, m_max, 0.9 * n0)
    step()
    plough = np.nonzero(why == "plough")[0]
    if plough.size and plough[0] > 0 and np.all(why[: plough[0]] == "spin"):
        switch = _switch(car, path, limits, grid, int(plough[0]))
    step()
    return EnvelopeSummary(
        constant_speed_limit=n0 if np.isfinite(n0) else None,
        max_deceleration=m_max,
        ten_percent_loss_deceleration=m10,
        ten_percent_loss_share=None if m10 is None or m_max <= 0 else m10 / m_max,
        spin_to_plough_deceleration=switch,
    )


def _join_failures(a: Failure, count: int, b: Failure) -> Failure:
    return Failure(
        limit=np.concatenate([a.limit[:count], b.limit]),
        why=np.concatenate([a.why[:count], b.why]),
        event=np.concatenate([a.event[:count], b.event]),
        state=States.join([a.state.take(np.arange(count)), b.state]),
        started=np.concatenate([a.started[:count], b.started]),
        trail=a.trail[:count] + b.trail,
    )


def _ten_percent(car: Car, path: Path, limits: Failure, grid, i: int, m_max: float, level: float) -> float:
    """The first deceleration in (grid[i − 1], grid[i]] (or m_max) at which the limit falls below
    ``level``: the first failure in m of the states at that level, from grid[i − 1]."""
    lo_m = float(grid[i - 1])
    hi_m = float(grid[i]) if i < grid.size else m_max
    X = state_at(car, path, limits, i - 1, level)[:, None]
    start = solve(car, path, np.array([lo_m]), np.array([level]), start=X)
    start = solve(car, path, np.array([lo_m]), np.array([level]), start=start.X.copy(), along_m=np.ones(1, dtype=bool))
    if not start.feasible[0]:
        return lo_m
    search = Search(
        m=np.array([lo_m]),
        n=np.array([level]),
        along_m=np.ones(1, bool),
        top=np.array([hi_m]),
        feasible=np.ones(1, bool),
    )
    out = first_failure(car, path, search, start)
    return float(min(out.limit[0], hi_m))


def _switch(car: Car, path: Path, limits: Failure, grid, j: int) -> float:
    """Where the limit's label changes from spin (grid[j − 1]) to plough (grid[j]): the root of
    its event (:func:`switch_root`) where the plough limit is a fold of the branch, else
    bisection of the label (:func:`switch_by_labels`)."""
    root = switch_root(car, path, limits, grid, j)
    return root if root is not None else switch_by_labels(car, path, limits, grid, j)


#: Plough limits that are a fold of the branch: the front's turn, a front wheel's lock.
SWITCH_FOLDS = (3, 5, 6)
#: The spin-to-plough root's tolerance in m (g), its rounds, and the difference step of the
#: fold's curvature (rad, or slip).
SWITCH_ROOT_TOLERANCE = 1e-9
SWITCH_ROUNDS = 40
FOLD_STEP = 1e-6
#: Newton steps of a fold, its tolerance in the coordinate, and its largest step (rad, or slip).
FOLD_NEWTON, FOLD_CLOSE, FOLD_CAP = 12, 1e-11, 0.01


@dataclass
class Fold:
    """The fold of the branch at one deceleration (:func:`fold_of`): its coordinate ``z``, the
    curvature d²n/dζ² there (g per unit of ζ squared, negative: n at its largest), the state."""

    m: float
    z: float
    curvature: float
    X: np.ndarray

    @property
    def event(self) -> float:
        """The spin-to-plough event, 1/curvature² (module docstring): positive while the fold
        exists, zero where the fold meets the coordinate's own turn."""
        return 1.0 / self.curvature**2


def fold_of(car: Car, path: Path, m: float, near: Fold, kind: int, locked) -> Fold | None:
    """The fold of the branch through ``near``'s state at deceleration ``m`` (g): the state,
    pinned at the coordinate ``kind`` (:data:`vdyn.physics.envelope.PIN_FRONT` or a front
    wheel's slip), where dn/dζ = 0, by Newton's method on dn/dζ with its slope d²n/dζ² by
    central differences (:data:`FOLD_STEP`), the wheels ``locked`` (4, 1) held; None where no
    such fold is found (the state existing at every step, n at its largest) with eq. 33 and the
    rear's slope holding at it."""
    z, X = near.z, near.X
    h = FOLD_STEP
    free = np.full(3, kind - PIN_SLIP if kind >= PIN_SLIP else -1)
    for _ in range(FOLD_NEWTON):
        st = solve(
            car,
            path,
            np.full(3, m),
            np.zeros(3),
            start=np.repeat(X, 3, axis=1),
            kind=np.full(3, kind),
            value=np.array([z - h, z, z + h]),
            patterns=False,
            free=free,
            locked=np.repeat(locked, 3, axis=1),
            axle_locks=False,
        )
        if not st.exists.all():
            return None
        slope = st.tangent[7]
        curvature = float(slope[2] - slope[0]) / (2 * h)
        if not curvature < 0:
            return None
        step = float(np.clip(-slope[1] / curvature, -FOLD_CAP, FOLD_CAP))
        X = st.X[:, 1:2].copy()
        if abs(step) <= FOLD_CLOSE:
            with np.errstate(invalid="ignore"):
                control = bool(st.margin[1] > 0 and st.slopes[1, 1] > 0)
            return Fold(m=m, z=z, curvature=curvature, X=X) if control else None
        z += step
    return None


def switch_root(car: Car, path: Path, limits: Failure, grid, j: int) -> float | None:
    """The spin-to-plough change in (grid[j − 1], grid[j]) as the root of its event, or None
    where the plough limit at grid[j] is not a fold of the branch (:data:`SWITCH_FOLDS`).

    The event: on the plough side the branch followed from n = 0 ends at a fold, n at its
    largest over the fold's coordinate ζ; on the spin side ζ itself turns back first and the
    branch goes on in n to the spin limit. Between the two the curve crosses itself (a saddle of
    the solution set in (ζ, n)): approaching it the fold sharpens, its curvature d²n/dζ² growing
    as 1/√(m − m*), so that 1/curvature² (:attr:`Fold.event`) falls to zero at the change
    about linearly. Its root is found from the plough side: predictions through the last folds
    (:func:`_predicted_root`), each next fold solved :data:`SWITCH_APPROACH` of the way from
    the prediction back to the nearest fold (continued from it, :func:`fold_of`); a
    deceleration without a fold is on the spin side and bounds the root from below (a
    midpoint where no prediction falls inside); until two predictions agree to
    :data:`SWITCH_ROOT_TOLERANCE`. None, too, where the spin side has a fold of its own or the
    bracket closes without one seen (the change is then not this event's)."""
    a, b = float(grid[j - 1]), float(grid[j])
    k = int(limits.event[j])
    if k not in SWITCH_FOLDS:
        return None
    kind = FOLD_PIN[k]
    state = limits.state.take(np.array([j]))
    locked = state.locked.copy()
    z0 = float(coordinate(car, path, state, np.array([kind]))[0][0])
    first = fold_of(car, path, b, Fold(m=b, z=z0, curvature=-1.0, X=state.X.copy()), kind, locked)
    if first is None or fold_of(car, path, a, first, kind, locked) is not None:
        return None  # (a fold on the spin side too: the change is not this event's)
    folds, lo, last = [first], a, None
    for _ in range(SWITCH_ROUNDS):
        near = folds[-1]
        # (folds that have not sharpened on the way are no saddle's: the fold goes on below,
        # only not found there from the folds above)
        saddle = near.event <= SADDLE_SHARPENING * first.event
        if near.m - lo <= SWITCH_ROOT_TOLERANCE:
            return 0.5 * (lo + near.m) if lo > a and saddle else None
        guess = _predicted_root(folds, lo)
        if guess is None:
            trial = 0.5 * (lo + near.m)
        else:
            if last is not None and abs(guess - last) <= SWITCH_ROOT_TOLERANCE:
                return guess if saddle else None
            last = guess
            trial = guess + SWITCH_APPROACH * (near.m - guess)
        found = fold_of(car, path, trial, near, kind, locked)
        if found is None:
            lo = trial
        else:
            folds.append(found)
    return None


#: Each next fold is solved this share of the way from the predicted root back to the nearest fold.
SWITCH_APPROACH = 0.1
#: A root closed on folds is a saddle's only if their event fell below this share of its value
#: at the plough grid point (at a saddle it falls about linearly in m to zero: some 1e-7 of it
#: 1e-9 g from the root; the brush car on the 300 m path, whose fold goes on below the change
#: there, kept it at about the same value).
SADDLE_SHARPENING = 1e-2


def _predicted_root(folds: list[Fold], lo: float) -> float | None:
    """The deceleration (g) where the folds' event would reach zero, between ``lo`` and the
    nearest fold: a power law E = c·(m − m*)^p through the last three folds (E ∝ m − m* at a
    generic saddle; p found with m*), else the secant through the last two; None where neither
    falls inside."""
    near = folds[-1].m
    if len(folds) >= 3:
        (m1, e1), (m2, e2), (m3, e3) = ((f.m, f.event) for f in folds[-3:])

        def mismatch(r):
            return np.log(e3 / e2) / np.log((m3 - r) / (m2 - r)) - np.log(e2 / e1) / np.log((m2 - r) / (m1 - r))

        left, right = lo, near - 1e-15
        with np.errstate(all="ignore"):
            f_left, f_right = mismatch(left), mismatch(right)
            if np.isfinite(f_left) and np.isfinite(f_right) and f_left * f_right < 0:
                for _ in range(100):
                    mid = 0.5 * (left + right)
                    f_mid = mismatch(mid)
                    if not np.isfinite(f_mid):
                        break
                    if f_mid * f_left > 0:
                        left, f_left = mid, f_mid
                    else:
                        right = mid
                    if right - left <= 1e-15:
                        break
                root = 0.5 * (left + right)
                if lo < root < near:
                    return root
    if len(folds) >= 2:
        f1, f2 = folds[-2], folds[-1]
        if f1.event != f2.event:
            root = f2.m - f2.event * (f2.m - f1.m) / (f2.event - f1.event)
            if lo < root < near:
                return root
    return None


def switch_by_labels(car: Car, path: Path, limits: Failure, grid, j: int) -> float:
    """Where the limit's label changes from spin (grid[j − 1]) to plough (grid[j]): bisection of
    the label, :data:`SWITCH_POINTS` decelerations a pass, :data:`SWITCH_PASSES` passes."""
    a, b = float(grid[j - 1]), float(grid[j])
    row, level = j - 1, float(limits.limit[j - 1])
    source = limits
    for _ in range(SWITCH_PASSES):
        ms = np.linspace(a, b, SWITCH_POINTS + 2)[1:-1]
        near = limits_near(car, path, ms, source, np.full(ms.size, row), np.full(ms.size, level))
        plough = near.why == "plough"
        k = int(np.argmax(plough)) if plough.any() else ms.size
        if k > 0:
            a = float(ms[k - 1])
            source, row, level = near, k - 1, float(near.limit[k - 1])
        if k < ms.size:
            b = float(ms[k])
    return 0.5 * (a + b)


#: Axles that saturate within this many g of each other give out together: limit axle "both".
BOTH_AXLES_TOLERANCE = 1e-3
#: The highest level (in g) the handling diagram's searches go to: the largest road friction.
LIMIT_CEILING = 3.0
BEHAVIOUR = {"front": "plough", "rear": "spin", "both": "neutral"}


@dataclass
class HandlingLimits:
    """The handling diagram's limits (LR 314 §3 on the four-wheel model at m = 0): the
    ``limit`` (the first loss of control), the ``saturation`` (the level beyond which no
    steady state exists: an axle's side force at its peak), the ``axle`` that limits and the
    ``behaviour``; the ``straight`` state (running straight at n → 0 at the path's speed: the
    linear range), the ``states`` at both limits, and the
    saturation search (its states, to start nearby solves)."""

    limit: float
    saturation: float
    axle: str
    behaviour: str
    straight: States
    states: States
    saturation_search: Failure


def handling_limits(car: Car, path: Path) -> HandlingLimits:
    """The limit and the saturation of the car at zero deceleration, one search each, run
    together (:func:`first_failure`), up to :data:`LIMIT_CEILING`. The axle is the one whose
    event ends the saturation search (a front fold or wheel lock: front), ``both`` where the
    other axle's reserve of side force there (:func:`vdyn.physics.envelope.axle_reserve`) is
    within :data:`BOTH_AXLES_TOLERANCE` g of its static load; where stability is lost before saturation
    the limit is that loss (eq. 33: spin at the rear; a front slope falling to zero: plough).

    Raises :class:`vdyn.physics.psi_alpha.CeilingReached` where a state still exists at the
    ceiling: tyres that grip beyond any road's friction have no answer here."""
    from vdyn.physics.psi_alpha import CeilingReached

    m = np.zeros(2)
    start = solve(car, path, m[:1], m[:1]).take(np.array([0, 0]))  # the two searches start from rest
    span = 1.3 * friction_top(car)
    search = Search(
        m=m,
        n=np.zeros(2),
        along_m=np.zeros(2, dtype=bool),
        top=np.full(2, LIMIT_CEILING),
        feasible=np.array([True, False]),
        span=np.full(2, span),
    )
    # the linear range: straight running (no curvature) at the path's speed as n → 0
    straight = solve(car, Path(speed=path.speed) if path.speed is not None else Path(radius=1e15), m[:1], m[:1])
    out = first_failure(car, path, search, start)
    limit, saturation = float(out.limit[0]), float(out.limit[1])
    if not out.started[1] or saturation >= LIMIT_CEILING:
        f = np.max(car.front.mu_at(np.array([car.front_static / 2])))
        r = np.max(car.rear.mu_at(np.array([car.rear_static / 2])))
        raise CeilingReached("front" if f >= r else "rear", LIMIT_CEILING)
    sat_axle = "front" if out.why[1] == "plough" else "rear"
    # the other axle's reserve of side force at the saturation state, in g of its static load
    other = 1 if sat_axle == "front" else 0
    if float(axle_reserve(car, out.state.take(np.array([1])), other)[0]) <= BOTH_AXLES_TOLERANCE:
        sat_axle = "both"
    near = saturation * (1 - 1e-6)
    if not out.started[0]:  # no stable level at all (beyond the critical speed): the limit is 0
        limit, axle, behaviour = 0.0, "rear", "spin"
    elif limit < near and not (out.event[0] == out.event[1] and out.event[0] in FOLDS):
        # (the same fold ending both searches is the saturation: the limit's level bracket can
        # close short of it, about 1e-6 g, where Newton's method at a fixed level fails next to
        # a fold the saturation search followed through in its coordinate)
        axle = "front" if out.why[0] == "plough" else "rear"
        behaviour = BEHAVIOUR[axle]
    else:
        limit, axle, behaviour = saturation, sat_axle, BEHAVIOUR[sat_axle]
    return HandlingLimits(
        limit=limit,
        saturation=saturation,
        axle=axle,
        behaviour=behaviour,
        straight=straight,
        states=out.state,
        saturation_search=Failure(
            limit=out.limit[1:],
            why=out.why[1:],
            event=out.event[1:],
            state=out.state.take(np.array([1])),
            started=out.started[1:],
            trail=[sorted(out.trail[1] + out.trail[0], key=lambda pair: pair[0])],
        ),
    )
