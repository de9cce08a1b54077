"""Limits of the four-wheel quasi-steady model (LR 314 §4, Fig. 13): the largest cornering
level held at each steady deceleration on a constant radius, the failure just above it, and
the envelope's summary metrics, all solved here (vectorised over decelerations)."""

from __future__ import annotations

import numpy as np

from vdyn import G0
from vdyn.physics.envelope import Car, failure, feasible, quasi_steady_state
from vdyn.physics.solve import first_failure

SCAN = 12  # coarse cornering levels per deceleration
ROUNDS, REFINE = 3, 10  # bracket refinement: about 2e-5 g


def max_cornering(car: Car, decels_g, radius: float):
    """Largest feasible n for each deceleration (in g), the failure just above it, and the state there.

    A coarse scan of cornering levels, then rounds that rescan each bracket. Every state
    starts from δ = β = 0 (warm starts from the state below were tried: near the limit they
    stall the iteration on the wrong side of the fold, and were slower). A state's answer
    does not depend on the batch it is solved in, so the states at the ends of the last
    brackets are taken from the rounds that solved them.
    """
    m = np.asarray(decels_g, dtype=float)
    rows = np.arange(m.size)
    top = 1.3 * max(car.front.mu, car.rear.mu, 0.1)
    grid = np.linspace(0.0, top, SCAN + 1)
    store = _Store()
    scan = store.solve(car, m[:, None], grid[None, :], radius)
    ok = feasible(scan)
    controllable = ok[:, 0]
    first_bad = np.where(ok.all(axis=1), SCAN + 1, np.argmin(ok, axis=1))
    k = np.clip(first_bad - 1, 0, SCAN)
    lo = grid[k]
    hi = np.where(first_bad <= SCAN, grid[np.clip(first_bad, 0, SCAN)], top)
    t = np.linspace(0.0, 1.0, REFINE + 2)[1:-1]
    for _ in range(ROUNDS):
        inner = lo[:, None] + (hi - lo)[:, None] * t[None, :]
        state = store.solve(car, m[:, None], inner, radius)
        good = feasible(state)
        j = np.where(good.all(axis=1), REFINE, np.argmin(good, axis=1))
        moved = j > 0
        jj = np.maximum(j - 1, 0)
        new_lo = np.where(moved, inner[rows, jj], lo)
        new_hi = np.where(j < REFINE, inner[rows, np.minimum(j, REFINE - 1)], hi)
        lo, hi = new_lo, new_hi
    both = store.take(car, np.concatenate([m, m]), np.concatenate([lo, hi]), radius)
    at = _take(both, slice(0, m.size))
    above = _take(both, slice(m.size, 2 * m.size))
    why = np.where(first_bad > SCAN, "none", failure(above))
    why = np.where(why == "", "spin", why)  # every test passed above the limit but the iteration diverged
    return np.where(controllable, lo, np.nan), why, at, controllable


class _Store:
    """The states a limit search has solved, by (deceleration, cornering level): asked again,
    a state is taken from the batch that solved it (the answer is the same in any batch)."""

    def __init__(self):
        self.batches: list[dict] = []
        self.index: dict[tuple[float, float], tuple[int, int]] = {}

    def solve(self, car: Car, m, n, radius: float):
        """:func:`quasi_steady_state` of every (m, n), kept for :meth:`take`."""
        state = quasi_steady_state(car, m, n, radius)
        b = len(self.batches)
        flat = {k: (tuple(np.ravel(x) for x in v) if isinstance(v, tuple) else np.ravel(v)) for k, v in state.items()}
        self.batches.append(flat)
        for i, key in enumerate(zip(np.ravel(state["m"]).tolist(), np.ravel(state["n"]).tolist(), strict=True)):
            self.index.setdefault(key, (b, i))
        return state

    def take(self, car: Car, m, n, radius: float):
        """The states (m, n) (1-D), solving only those not solved before."""
        keys = list(zip(np.asarray(m, dtype=float).tolist(), np.asarray(n, dtype=float).tolist(), strict=True))
        missing = [i for i, key in enumerate(keys) if key not in self.index]
        if missing:
            self.solve(car, np.asarray(m)[missing], np.asarray(n)[missing], radius)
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


def envelope_summary(car: Car, radius: float, decels, n_max, why) -> dict[str, float | None]:
    """The envelope's summary metrics (SI: m/s², or a share), each solved on its own (never
    read off the rows, so the same car gives the same summary whatever ``--decels`` asks
    for): the constant-speed limit n0, the largest controllable deceleration, the first
    deceleration at which the cornering limit has fallen 10 % below n0, the share of the
    largest deceleration that is, and where the limit changes from spin to plough. Each
    crossing is bracketed on a fixed 0.01 g grid (the rows are reused where they are its
    first points) and refined on sub-grids, all crossings in one solve."""

    def controllable(ms):  # control at some cornering level: it holds as the cornering level goes to 0
        return feasible(quasi_steady_state(car, np.asarray(ms), np.zeros(np.shape(ms)), radius))

    top = 1.5 * max(car.front.mu, car.rear.mu)
    m_max = first_failure(controllable, 0.0, top, steps=60, rounds=3, refine=10)
    if m_max is None:
        m_max = top
    grid = np.arange(0.0, m_max + 1e-12, SUMMARY_STEP)
    n_grid, why_grid = _on_grid(car, radius, grid, np.asarray(decels, dtype=float), n_max, why)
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
        n_sub, why_sub = max_cornering(car, np.concatenate(inside), radius)[:2]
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
        "max_lateral_acceleration": n0 * G0 if np.isfinite(n0) else None,  # m/s², at zero deceleration
        "max_deceleration": m_max * G0,
        "deceleration_at_10pct_lateral_loss": None if m10 is None else m10 * G0,
        "max_deceleration_share_at_10pct_lateral_loss": share,
        "spin_to_plough_deceleration": None if switch is None else switch * G0,
    }


def _on_grid(car: Car, radius: float, grid, decels, n_max, why):
    """(n, failure) of :func:`max_cornering` on the summary's deceleration ``grid``: the rows
    already solved (``decels`` with their ``n_max``, ``why``) where they are the grid's first
    points, the rest of the grid solved here."""
    same = min(grid.size, decels.size)
    match = np.isclose(decels[:same], grid[:same], rtol=0.0, atol=1e-12)
    k = same if match.all() else int(np.argmin(match))
    n_grid, why_grid = np.asarray(n_max[:k], dtype=float), np.asarray(why[:k])
    if k < grid.size:
        n_rest, why_rest = max_cornering(car, grid[k:], radius)[:2]
        n_grid, why_grid = np.concatenate([n_grid, n_rest]), np.concatenate([why_grid, why_rest])
    return n_grid, why_grid


def steer_states(car: Car, m, n_max, radius: float, step: float = 0.02):
    """(deceleration, cornering level, state) for levels 0, step, … up to each limit: steer
    and body slip against cornering (LR 314 Fig. 14); decelerations without a limit skipped."""
    out = []
    for mi, top in zip(m, n_max, strict=True):
        if not np.isfinite(top):
            continue
        levels = np.append(np.arange(0.0, top, step), top)
        out.append((mi, levels, quasi_steady_state(car, np.full_like(levels, mi), levels, radius)))
    return out
