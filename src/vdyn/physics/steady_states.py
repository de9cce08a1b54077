"""Newton's method on chosen equations and unknowns of the four-wheel quasi-steady model
(:mod:`vdyn.physics.envelope`, LR 314 eqs 42–44 and the wheels' longitudinal equations), each
state at its own constant speed: the solver of the yaw moment diagram (δ and β given, eq. 44
left out) and of the g-g-V boundary (m and n given).

A state is X = (δ, β, B, s_0 … s_3, n) (8, N) as in :func:`vdyn.physics.envelope.solve` (β
the paper's sign, B the brake level, s the braking slips, n the cornering level in g) at a
path deceleration m (in g); the residuals and their Jacobian are the envelope's own
(:func:`vdyn.physics.envelope.residuals_and_jacobian`, exact partials by the chain rule). Every wheel
rolls (none is locked): a state whose wheel cannot carry its longitudinal force is not
solved."""

from __future__ import annotations

import numpy as np

from vdyn.physics.envelope import Car, Path, _solve_linear, residuals, residuals_and_jacobian

#: Tolerance on the residuals (per unit of the weight; eq. 44 per unit of W·L).
TOLERANCE = 1e-11


def newton(car: Car, speeds, m, X, free, rows, iterations: int = 40, halvings: int = 6, patience: int | None = None):
    """Solve the equations ``rows`` (indices of the 7 residuals: 0–2 eqs 42–44, 3–6 the
    wheels) for the unknowns ``free`` (indices of X) at each state's speed ``speeds`` (m/s,
    (N,)) and deceleration ``m`` (g, (N,)), from X (8, N; the others held). A full step is
    taken where the largest residual falls; else it is halved (up to ``halvings`` times, the
    residuals alone evaluated); a state that cannot descend is given up, and with ``patience``
    one whose steps have that many times in a row needed halving or reduced the residual
    less than fourfold (Newton's method near a solution converges faster: a search that
    starts each solve close to a solution gives up early where there is none).

    Returns X, solved (N,) bool, the residuals (7, N) and each wheel's braking slope
    ∂b/∂s (4, N) at the state (positive: on the rising branch of its b(s) curve)."""
    X = np.array(X, dtype=float)
    size = X.shape[1]
    speeds = np.broadcast_to(np.asarray(speeds, dtype=float), (size,))
    m = np.broadcast_to(np.asarray(m, dtype=float), (size,))
    ends = np.array([w.slip_end for w in car.wheels])[:, None]
    floor = np.array([-0.05 if w.tir else 0.0 for w in car.wheels])[:, None]
    locked = np.zeros((4, size), dtype=bool)
    r, jac, ex = residuals_and_jacobian(car, Path(speed=speeds), m, X, locked)
    slope = ex["b_s"]
    norm = np.max(np.abs(r[rows]), axis=0)
    live = np.isfinite(norm) & (norm > TOLERANCE)
    slow = np.zeros(size, dtype=int)

    def put(at, pick, trial, r2, jac2, ex2):
        X[:, at], r[:, at], jac[at] = trial[:, pick], r2[:, pick], jac2[pick]
        norm[at] = np.max(np.abs(r2[rows][:, pick]), axis=0)
        slope[:, at] = ex2["b_s"][:, pick]

    for _ in range(iterations):
        idx = np.nonzero(live)[0]
        if idx.size == 0:
            break
        sub = jac[idx][:, rows][:, :, free]
        step = -_solve_linear(sub, r[rows][:, idx].T).T
        ok = np.isfinite(step).all(axis=0)
        step = np.where(ok, step, 0.0)
        trial = X[:, idx].copy()
        trial[free] += step
        trial[3:7] = np.clip(trial[3:7], floor, ends)
        r2, jac2, ex2 = residuals_and_jacobian(car, Path(speed=speeds[idx]), m[idx], trial, locked[:, idx])
        before = norm[idx].copy()
        n2 = np.max(np.abs(r2[rows]), axis=0)
        good = ok & np.isfinite(n2) & (n2 < before)
        put(idx[good], good, trial, r2, jac2, ex2)
        full = good.copy()
        back = np.nonzero(ok & ~good)[0]
        lam = 1.0
        for _halving in range(halvings):
            if back.size == 0:
                break
            lam *= 0.5
            at = idx[back]
            t2 = X[:, at].copy()
            t2[free] += lam * step[:, back]
            t2[3:7] = np.clip(t2[3:7], floor, ends)
            r3 = residuals(car, Path(speed=speeds[at]), m[at], t2, locked[:, at])
            n3 = np.max(np.abs(r3[rows]), axis=0)
            down = np.isfinite(n3) & (n3 < before[back])
            if down.any():
                pick = at[down]
                r4, jac4, ex4 = residuals_and_jacobian(
                    car, Path(speed=speeds[pick]), m[pick], t2[:, down], locked[:, pick]
                )
                put(pick, np.ones(pick.size, dtype=bool), t2[:, down], r4, jac4, ex4)
                good[back[down]] = True
            back = back[~down]
        live[idx] = good & (norm[idx] > TOLERANCE)
        if patience is not None:
            slow[idx] = np.where(full & (norm[idx] < 0.25 * before), 0, slow[idx] + 1)
            live[idx] &= slow[idx] < patience
    return X, norm <= TOLERANCE, r, slope
