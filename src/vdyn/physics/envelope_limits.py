"""Limits of the four-wheel quasi-steady model (LR 314 §4, Fig. 13): the largest cornering
level held at each steady deceleration on a constant radius, the failure just above it, and
the envelope's summary metrics, all solved here (vectorised over decelerations)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from functools import cache, partial

import numpy as np

from vdyn import G0
from vdyn.physics.envelope import Car, failure, feasible, quasi_steady_state
from vdyn.physics.solve import first_failure

SCAN = 12  # coarse cornering levels per deceleration
ROUNDS, REFINE = 3, 10  # bracket refinement: about 2e-5 g
SUMMARY_ROUNDS = 2  # for the summary's sub-grid crossings: about 2e-4 g in n, ~1e-4 g in deceleration


def max_cornering(car: Car, decels_g, radius: float, rounds: int = ROUNDS):
    """Largest feasible n for each deceleration (in g), the failure just above it, and the state there.

    A coarse scan of cornering levels, then rounds that rescan each bracket. Every state
    starts from δ = β = 0 (warm starts from the state below were tried: near the limit they
    stall the iteration on the wrong side of the fold, and were slower). A state's answer
    does not depend on the batch it is solved in, so the states at the ends of the last
    brackets are taken from the rounds that solved them. ``rounds`` of refinement: each
    narrows the bracket ``REFINE + 1``-fold.
    """
    return _solve_together(car, radius, [_cornering_search(np.asarray(decels_g, dtype=float), rounds)])[0]


def _cornering_search(m, rounds: int = ROUNDS):
    """:func:`max_cornering` as a search that yields the (m, n) batches it needs solved and
    is sent their states (see :func:`_solve_together`); returns (n, why, state, controllable)."""
    car: Car = yield None  # the car, sent first
    top = 1.3 * max(car.front.mu, car.rear.mu, 0.1)
    grid = np.linspace(0.0, top, SCAN + 1)
    store = _Store()
    scan = store.add((yield (m[:, None], grid[None, :])))
    ok = feasible(scan)
    controllable = ok[:, 0]
    first_bad = np.where(ok.all(axis=1), SCAN + 1, np.argmin(ok, axis=1))
    k = np.clip(first_bad - 1, 0, SCAN)
    lo = grid[k]
    hi = np.where(first_bad <= SCAN, grid[np.clip(first_bad, 0, SCAN)], top)
    t = np.linspace(0.0, 1.0, REFINE + 2)[1:-1]
    for _ in range(rounds):
        # a bracket that has closed (lo = hi: no level controllable, or every level) stays:
        # its levels would all be its one end, solved already
        live = np.nonzero(lo < hi)[0]
        if live.size == 0:
            break
        lo_l, hi_l = lo[live], hi[live]
        inner = lo_l[:, None] + (hi_l - lo_l)[:, None] * t[None, :]
        good = feasible(store.add((yield (m[live, None], inner))))
        j = np.where(good.all(axis=1), REFINE, np.argmin(good, axis=1))
        moved = j > 0
        jj = np.maximum(j - 1, 0)
        at = np.arange(live.size)
        lo[live] = np.where(moved, inner[at, jj], lo_l)
        hi[live] = np.where(j < REFINE, inner[at, np.minimum(j, REFINE - 1)], hi_l)
    ends_m, ends_n = np.concatenate([m, m]), np.concatenate([lo, hi])
    missing = store.missing(ends_m, ends_n)
    if missing.size:
        store.add((yield (ends_m[missing], ends_n[missing])))
    both = store.take(ends_m, ends_n)
    at = _take(both, slice(0, m.size))
    above = _take(both, slice(m.size, 2 * m.size))
    why = np.where(first_bad > SCAN, "none", failure(above))
    why = np.where(why == "", "spin", why)  # every test passed above the limit but the iteration diverged
    return np.where(controllable, lo, np.nan), why, at, controllable


def _failure_search(lo: float, hi: float, bracket: list, steps: int = 60, rounds: int = 3, refine: int = 10):
    """:func:`vdyn.physics.solve.first_failure` of control at a vanishing cornering level
    (n = 0), as a search like :func:`_cornering_search`: the largest controllable
    deceleration in [lo, hi], or None. ``bracket`` gets the upper end of the first bracket
    (a bound on the answer) as soon as the coarse scan has found it."""
    yield None  # the car, sent first (not needed here)
    grid = np.linspace(lo, hi, steps + 1)
    bad = np.nonzero(~feasible((yield (grid, np.zeros(grid.size)))))[0]
    if bad.size == 0:
        bracket.append(hi)
        return None
    k = int(bad[0])
    bracket.append(float(grid[k]))
    if k == 0:
        return float(grid[0])
    a, b = grid[k - 1], grid[k]
    for _ in range(rounds):
        inner = np.linspace(a, b, refine + 2)[1:-1]
        fails = np.nonzero(~feasible((yield (inner, np.zeros(inner.size)))))[0]
        if fails.size == 0:
            a = inner[-1]
        else:
            j = int(fails[0])
            a, b = (inner[j - 1] if j > 0 else a), inner[j]
    return float(a)  # the last level that still passes


def _solve_together(car: Car, radius: float, searches, start=None):
    """Run searches (generators of :func:`_cornering_search`'s kind) in step: each round, the
    batches all of them ask for are solved in one :func:`quasi_steady_state` call (a state's
    answer does not depend on the batch, so this changes no result, only the number of
    solver passes). ``start(results)``, called after every round with the results so far,
    may return new searches to add. Returns the searches' results, in order."""
    searches = list(searches)
    results: list = [None] * len(searches)
    requests: dict[int, tuple] = {}

    def begin(i):
        next(searches[i])
        advance(i, car)

    def advance(i, value):
        try:
            requests[i] = searches[i].send(value)
        except StopIteration as done:
            requests.pop(i, None)
            results[i] = done.value

    for i in range(len(searches)):
        begin(i)
    while requests or start is not None:
        if start is not None:
            for search in start(results) or []:
                searches.append(search)
                results.append(None)
                begin(len(searches) - 1)
            if not requests:
                break
        parts = [
            (i, np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float)))
            for i, (a, b) in requests.items()
        ]
        ms = np.concatenate([a.ravel() for _, (a, _) in parts])
        ns = np.concatenate([b.ravel() for _, (_, b) in parts])
        state = quasi_steady_state(car, ms, ns, radius)
        offset = 0
        for i, (a, _) in parts:
            part = slice(offset, offset + a.size)
            offset += a.size
            advance(
                i,
                {
                    k: (
                        tuple(x[part].reshape(a.shape) for x in v) if isinstance(v, tuple) else v[part].reshape(a.shape)
                    )
                    for k, v in state.items()
                },
            )
    return results


class _Store:
    """The states a limit search has solved, by (deceleration, cornering level): asked again,
    a state is taken from the batch that solved it (the answer is the same in any batch)."""

    def __init__(self):
        self.batches: list[dict] = []
        self.index: dict[tuple[float, float], tuple[int, int]] = {}

    def add(self, state):
        """Keep a solved batch of states for :meth:`take`; returns it."""
        b = len(self.batches)
        flat = {k: (tuple(np.ravel(x) for x in v) if isinstance(v, tuple) else np.ravel(v)) for k, v in state.items()}
        self.batches.append(flat)
        for i, key in enumerate(zip(np.ravel(state["m"]).tolist(), np.ravel(state["n"]).tolist(), strict=True)):
            self.index.setdefault(key, (b, i))
        return state

    def missing(self, m, n):
        """Indices of the states (m, n) (1-D) not solved yet."""
        keys = zip(np.asarray(m, dtype=float).tolist(), np.asarray(n, dtype=float).tolist(), strict=True)
        return np.array([i for i, key in enumerate(keys) if key not in self.index], dtype=int)

    def take(self, m, n):
        """The states (m, n) (1-D), all solved before."""
        keys = zip(np.asarray(m, dtype=float).tolist(), np.asarray(n, dtype=float).tolist(), strict=True)
        where = [self.index[key] for key in keys]
        out: dict = {}
        for name, first in self.batches[0].items():
            if isinstance(first, tuple):
                out[name] = tuple(
                    np.array([self.batches[b][name][w][i] for b, i in where], dtype=first[w].dtype)
                    for w in range(len(first))
                )
            else:
                out[name] = np.array([self.batches[b][name][i] for b, i in where], dtype=first.dtype)
        return out


def _take(state, part):
    """The states ``part`` of a solved batch (tuples of per-wheel arrays kept as tuples)."""
    return {k: (tuple(x[part] for x in v) if isinstance(v, tuple) else v[part]) for k, v in state.items()}


SUMMARY_STEP = 0.01  # g: the fixed deceleration grid the summary is solved on, whatever the rows
REFINE_POINTS = 14  # sub-grid refinement of each summary crossing: 0.01 g / 13 ≈ 8e-4 g,
# then linear interpolation for the continuous envelope


def envelope_limits(car: Car, decels_g, radius: float):
    """:func:`max_cornering` of the decelerations ``decels_g`` (in g) and the
    :func:`envelope_summary` of the car, solved together: the searches that do not need each
    other's results (the rows, the largest controllable deceleration, the summary's 0.01 g
    grid beyond the rows) run in step, their states solved in shared batches. The same
    answers as the two functions called one after the other. Returns (n, why, state,
    controllable, summary)."""
    m = np.asarray(decels_g, dtype=float)
    top = 1.5 * max(car.front.mu, car.rear.mu)
    bracket: list[float] = []
    started: list[bool] = []

    def start(results):  # the grid beyond the rows, up to the first bracket's bound on m_max
        if started or not bracket:
            return None
        started.append(True)
        rest = _grid_beyond(_summary_grid(bracket[0]), m)
        return [_cornering_search(rest)] if rest.size else None

    out = _solve_together(car, radius, [_cornering_search(m), _failure_search(0.0, top, bracket)], start)
    n_max, why, state, ok = out[0]
    m_max = top if out[1] is None else out[1]
    rest = out[2][:2] if len(out) > 2 else None
    return n_max, why, state, ok, _summary(car, radius, m_max, m, n_max, why, rest)


def envelope_summary(car: Car, radius: float, decels, n_max, why) -> dict[str, float | None]:
    """The envelope's summary metrics (SI: m/s², or a share), each solved on its own (never
    read off the rows, so the same car gives the same summary whatever ``--decels`` asks
    for): the constant-speed limit n0, the largest controllable deceleration, the first
    deceleration at which the cornering limit has fallen 10 % below n0, the share of the
    largest deceleration that is, and where the limit changes from spin to plough. Each
    crossing is bracketed on a fixed 0.01 g grid (the rows are reused where they are its
    first points) and refined on sub-grids, all crossings in one solve."""
    m_max = max_controllable_deceleration(car, radius)
    return _summary(car, radius, m_max, np.asarray(decels, dtype=float), n_max, why, None)


def summary_metrics(
    car: Car, radius: float, wanted: Iterable[str] | None = None
) -> dict[str, Callable[[], float | None]]:
    """:func:`envelope_summary` without rows as a function per metric, each solving only what
    it needs when first called (and keeping it): the constant-speed limit solves the summary
    grid's first point (m = 0) alone, the largest controllable deceleration its own search
    (:func:`max_controllable_deceleration`), and the other metrics the rest of the summary
    from those two. The same values as :func:`envelope_summary` (a deceleration's limit does
    not depend on the others solved with it).

    ``wanted``: the metrics the caller will read, where it knows them (``check``): several
    are then solved in shared batches, as :func:`envelope_limits` solves the rows and the
    summary — any of the grid's metrics (:data:`GRID_KEYS`): the whole summary at once
    (:func:`envelope_limits` with the one row m = 0); the constant-speed limit and the
    largest deceleration: the two searches together. The same values either way."""
    wanted = set(wanted or ())
    if wanted & set(GRID_KEYS):
        whole = cache(lambda: envelope_limits(car, np.zeros(1), radius)[4])
        return {name: partial(_value, whole, name) for name in SUMMARY_KEYS}
    if {"max_lateral_acceleration", "max_deceleration"} <= wanted:
        pair = cache(lambda: _zero_and_max_deceleration(car, radius))
        zero = cache(lambda: pair()[0])
        m_max = cache(lambda: pair()[1])
    else:
        zero = cache(lambda: max_cornering(car, np.zeros(1), radius)[:2])  # the limit at m = 0
        m_max = cache(lambda: max_controllable_deceleration(car, radius))

    @cache
    def rest() -> dict[str, float | None]:
        n, why = zero()
        return _summary(car, radius, m_max(), np.zeros(1), n, why, None)

    out: dict[str, Callable[[], float | None]] = {name: partial(_value, rest, name) for name in SUMMARY_KEYS}
    out["max_lateral_acceleration"] = lambda: _acceleration(float(zero()[0][0]))
    out["max_deceleration"] = lambda: m_max() * G0
    return out


def _value(solve: Callable[[], dict[str, float | None]], name: str) -> float | None:
    return solve()[name]


def _zero_and_max_deceleration(car: Car, radius: float):
    """((n, why) at m = 0, the largest controllable deceleration in g): :func:`max_cornering`
    at m = 0 and :func:`max_controllable_deceleration`, the two searches run in step."""
    top = 1.5 * max(car.front.mu, car.rear.mu)
    limit, deceleration = _solve_together(car, radius, [_cornering_search(np.zeros(1)), _failure_search(0.0, top, [])])
    return limit[:2], (top if deceleration is None else deceleration)


#: The keys of :func:`envelope_summary`, in order.
SUMMARY_KEYS = (
    "max_lateral_acceleration",
    "max_deceleration",
    "deceleration_at_10pct_lateral_loss",
    "max_deceleration_share_at_10pct_lateral_loss",
    "spin_to_plough_deceleration",
)


#: The metrics read off the summary's deceleration grid.
GRID_KEYS = SUMMARY_KEYS[2:]


def max_controllable_deceleration(car: Car, radius: float) -> float:
    """The summary's largest controllable deceleration (in g), solved alone: the last level
    of a 61-point scan of m at a vanishing cornering level (n = 0), then three rounds of 10,
    before control fails (:func:`vdyn.physics.solve.first_failure`); the scan's top,
    1.5·μ, where it never does. The same as the shared solve of :func:`envelope_limits`."""
    top = 1.5 * max(car.front.mu, car.rear.mu)
    m_max = first_failure(
        lambda ms: feasible(quasi_steady_state(car, np.asarray(ms), np.zeros(np.shape(ms)), radius)),
        0.0,
        top,
        steps=60,
        rounds=3,
        refine=10,
    )
    return top if m_max is None else m_max


def _acceleration(n: float) -> float | None:
    """A level in g as m/s², None where there is none (NaN)."""
    return n * G0 if np.isfinite(n) else None


def _summary_grid(m_max: float):
    """The summary's deceleration grid (in g): 0, 0.01, … up to ``m_max``."""
    return np.arange(0.0, m_max + 1e-12, SUMMARY_STEP)


def _rows_on_grid(grid, decels) -> int:
    """How many of the grid's first points the rows ``decels`` are."""
    same = min(grid.size, decels.size)
    match = np.isclose(decels[:same], grid[:same], rtol=0.0, atol=1e-12)
    return same if match.all() else int(np.argmin(match))


def _grid_beyond(grid, decels):
    """The points of the summary grid that the rows are not."""
    return grid[_rows_on_grid(grid, decels) :]


def _summary(car: Car, radius: float, m_max: float, decels, n_max, why, rest):
    """:func:`envelope_summary` from the largest controllable deceleration ``m_max`` (in g)
    and the rows; ``rest``: (n, why) already solved on a grid beyond the rows that starts
    where they end (speculatively longer than needed), or None."""
    grid = _summary_grid(m_max)
    k = _rows_on_grid(grid, decels)
    n_grid, why_grid = np.asarray(n_max[:k], dtype=float), np.asarray(why[:k])
    if k < grid.size:
        if rest is None:
            rest = max_cornering(car, grid[k:], radius)[:2]
        need = grid.size - k
        n_grid = np.concatenate([n_grid, np.asarray(rest[0][:need], dtype=float)])
        why_grid = np.concatenate([why_grid, np.asarray(rest[1][:need])])
    n0 = float(n_grid[0]) if grid.size else float("nan")

    m10 = switch = None
    brackets = []  # (name, index of the grid's lower end, upper end) per crossing
    if np.isfinite(n0) and n0 > 0:
        values = np.append(np.nan_to_num(n_grid, nan=0.0), 0.0)  # no cornering at m_max
        i = int(np.argmax(values < 0.9 * n0))
        if i > 0:
            brackets.append(("m10", i - 1, float(grid[i]) if i < grid.size else m_max))
    plough = np.nonzero(why_grid == "plough")[0]
    if plough.size and plough[0] > 0 and np.all(why_grid[: plough[0]] == "spin"):
        brackets.append(("switch", int(plough[0]) - 1, float(grid[plough[0]])))
    if brackets:  # every crossing refined on its own sub-grid, all in one solve
        points = [np.linspace(float(grid[i]), hi, REFINE_POINTS) for _, i, hi in brackets]
        # the ends that are grid points are solved already
        inside = [pts[1:] if i + 1 >= grid.size else pts[1:-1] for (_, i, _), pts in zip(brackets, points, strict=True)]
        n_sub, why_sub = max_cornering(car, np.concatenate(inside), radius, SUMMARY_ROUNDS)[:2]
        k = 0
        for (name, i, _), pts, mid in zip(brackets, points, inside, strict=True):
            ends = min(i + 2, grid.size)
            n_pts = np.concatenate([n_grid[i : i + 1], n_sub[k : k + mid.size], n_grid[i + 1 : ends]])
            why_pts = np.concatenate([why_grid[i : i + 1], why_sub[k : k + mid.size], why_grid[i + 1 : ends]])
            n_pts = np.nan_to_num(n_pts, nan=0.0)
            k += mid.size
            bad = n_pts < 0.9 * n0 if name == "m10" else why_pts == "plough"
            j = max(int(np.argmax(bad)) if bad.any() else pts.size - 1, 1)
            if name == "m10":  # n is continuous: interpolate the crossing in the last bracket
                m10 = float(np.interp(0.9 * n0, [n_pts[j], n_pts[j - 1]], [pts[j], pts[j - 1]]))
            else:
                switch = 0.5 * (pts[j - 1] + pts[j])
    share = None if m10 is None or m_max <= 0 else m10 / m_max
    return {
        "max_lateral_acceleration": _acceleration(n0),  # m/s², at zero deceleration
        "max_deceleration": m_max * G0,
        "deceleration_at_10pct_lateral_loss": None if m10 is None else m10 * G0,
        "max_deceleration_share_at_10pct_lateral_loss": share,
        "spin_to_plough_deceleration": None if switch is None else switch * G0,
    }


def steer_states(car: Car, m, n_max, radius: float, step: float = 0.02):
    """(deceleration, cornering level, state) for levels 0, step, … up to each limit: steer
    and body slip against cornering (LR 314 Fig. 14); decelerations without a limit skipped.
    Every deceleration's levels are solved in one batch (a state's answer does not depend
    on the batch)."""
    parts = [
        (mi, np.append(np.arange(0.0, top, step), top)) for mi, top in zip(m, n_max, strict=True) if np.isfinite(top)
    ]
    if not parts:
        return []
    ms = np.concatenate([np.full_like(levels, mi) for mi, levels in parts])
    state = quasi_steady_state(car, ms, np.concatenate([levels for _, levels in parts]), radius)
    out, start = [], 0
    for mi, levels in parts:
        out.append((mi, levels, _take(state, slice(start, start + levels.size))))
        start += levels.size
    return out
