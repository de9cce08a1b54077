"""A deliberately simple and slow reference solution of the four-wheel quasi-steady model
(LR 314 §4, appendix 6.4, as docs/combined-braking-envelope.md states it), used only by the
tests: nothing of ``vdyn.physics.envelope`` or ``envelope_limits`` is used, only the car's
inputs (:class:`vdyn.physics.envelope.Car`'s fields) and the tyres' own force functions
(:func:`vdyn.physics.tires.slip.similarity_forces`, the ``.tir`` tyre's ``forces``).

- a state: scipy's hybrid Powell on the equations written out below (eqs 42–44 and each
  rolling wheel's longitudinal equation, unknowns δ, β, B and each rolling wheel's slip κ; a
  wheel without a longitudinal demand rolls at κ = 0)
  to 1e-12; the fewest locked wheels (every wheel rolling first; the wheels that cannot
  carry their demand at the state reached are locked and the state solved again); at each
  limit, each axle's slip angle checked to be the first crossing by a scan of its side force
  from α = 0 (0.1° steps at the state's loads and braking forces);
- a wheel's rising branch: the braking force −F_x(κ) scanned from κ = 0 toward −1 on 500
  points (its first maximum refined on four grids of 201 points, each 100 times narrower);
- the slopes along the solution: central differences (each axle's side force re-solved at
  α ± h with its loads and demands held, and at n ± h with δ, β held);
- a limit: the states followed from n = 0 in steps of 0.005 g (each solved from the last
  in steps of at most 0.001 g, each checked to be on the branch: solved back, it returns to
  the last; the equations can have another solution at the same (m, n)) to the first one
  without control (where a wheel locks between two steps, the 1e-3 g before its lock scanned in
  1e-5 g steps: the slope along the solution turns through infinity just before a lock; where
  the state at the scan's start fails, control was lost before it: bisected from the last
  passing step), then bisection to 1e-9 g; its label from the first state beyond (the failing test),
  or, where none exists, the axle with the smaller reserve of side force (the paper's "the
  required front wheels sideways force exceeds that available", its peak over α found by the
  0.01° scan at the last state's loads and braking forces).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq, root

from vdyn import G0
from vdyn.physics.tires.slip import similarity_forces

SCAN = np.radians(np.arange(0.0, 25.0 + 1e-9, 0.01))  # the 0.01° first-crossing scan
KAPPA_SCAN = -np.concatenate([[0.0], np.geomspace(1e-5, 1.0 - 1e-9, 499)])
STEP = 0.005  # g, the limit scan
SUB_STEP = 0.001  # g, the largest step a state is solved from the last
BISECT = 1e-9  # g


class Wheel:
    """One wheel's tyre, written plainly: (F_x, F_y) at (κ, α, F_z)."""

    def __init__(self, tire):
        self.tire = tire
        self.tir = hasattr(tire, "raw_forces")
        if self.tir:
            p = tire.tir
            self.kappa_end = max(p["KPUMIN"], -1.0)
        else:
            self.kappa_end = -1.0 + 1e-9
            self.sliding = tire.sliding

    def forces(self, kappa, alpha, fz):
        """(F_x, F_y); a .tir file's F_x counted from free rolling (F_x(κ) − F_x(0): its offsets
        at κ = 0 are no force on the car)."""
        kappa, alpha, fz = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (kappa, alpha, fz)))
        if self.tir:
            t = self.tire
            p = t.tir
            scale = np.where(fz < t.fz_floor, np.maximum(fz, 0.0) / t.fz_floor, 1.0)
            a, f = np.clip(alpha, *t.alpha_range), np.clip(fz, t.fz_floor, p["FZMAX"])
            fx, fy = t.raw_forces(np.clip(kappa, p["KPUMIN"], p["KPUMAX"]), a, f)
            fx0, _ = t.raw_forces(np.zeros(kappa.shape), a, f)
            return (fx - fx0) * scale, fy * scale
        return similarity_forces(self.tire, alpha, kappa, np.maximum(fz, 0.0))

    def locked(self, alpha, fz):
        """(braking force, side force) of the wheel locked and sliding."""
        if self.tir:
            fx, fy = self.forces(self.kappa_end, alpha, fz)
            return -fx, fy
        force = self.sliding * max(fz, 0.0)
        return force * math.cos(alpha), force * math.sin(alpha)

    def peak(self, alpha, fz):
        """(largest braking force on the rising branch from κ = 0, κ there)."""
        brake = -self.forces(np.maximum(KAPPA_SCAN, self.kappa_end), alpha, fz)[0]
        falls = np.nonzero(np.diff(brake) < 0)[0]
        if falls.size == 0:
            return float(brake[-1]), float(max(KAPPA_SCAN[-1], self.kappa_end))
        i = int(falls[0])
        lo, hi = KAPPA_SCAN[min(i + 1, KAPPA_SCAN.size - 1)], KAPPA_SCAN[max(i - 1, 0)]
        for _ in range(4):  # the bracket of the first maximum, 100 times narrower each pass
            ks = np.linspace(lo, hi, 201)
            b = -self.forces(ks, alpha, fz)[0]
            j = int(np.argmax(b))
            lo, hi = ks[max(j - 1, 0)], ks[min(j + 1, ks.size - 1)]
        k = ks[j]
        return float(-self.forces(k, alpha, fz)[0]), float(k)

    def kappa(self, alpha, fz, demand, peak=None):
        """κ on the rising branch at which the wheel carries |demand| (None: it cannot);
        ``peak``: :meth:`peak` at (α, F_z) if known."""
        need = abs(demand)
        top, k_top = self.peak(alpha, fz) if peak is None else peak
        if need > top:
            return None
        low = -0.05 if self.tir else 0.0
        f = lambda k: -float(self.forces(k, alpha, fz)[0]) - need  # noqa: E731
        if f(low) >= 0:
            return brentq(f, 0.2, low, xtol=1e-15) if f(0.2) < 0 else low
        return brentq(f, low, k_top, xtol=1e-15, rtol=1e-15)


class Reference:
    """The model on a constant radius (m) or at a constant speed (m/s)."""

    def __init__(self, car, radius=None, speed=None):
        self.car = car
        self.radius, self.speed = radius, speed
        sides = ("right", "left")  # the outer wheels of the (left, ISO) turn are on the right
        self.wheels = [Wheel(t.on_side(s)) for t in (car.front, car.rear) for s in sides]
        self.rates = tuple(float(x) for x in car.transfer(np.array(1.0)))

    # ---- the equations, plainly
    def curvature(self, n):
        return 1.0 / self.radius if self.speed is None else n * G0 / self.speed**2

    def speed_squared(self, n):
        return n * G0 * self.radius if self.speed is None else self.speed**2

    def loads(self, m, n, beta):
        car = self.car
        ax = G0 * (m * math.cos(beta) - n * math.sin(beta))
        ay = G0 * (n * math.cos(beta) + m * math.sin(beta))
        L = car.a + car.b
        long = car.weight * (car.cg_height or 0.0) / L * ax / G0 / 2
        front, rear = car.weight * car.b / L / 2 + long, car.weight * car.a / L / 2 - long
        df = min(self.rates[0] * ay, max(front, 0.0))
        dr = min(self.rates[1] * ay, max(rear, 0.0))
        return [front + df, front - df, rear + dr, rear - dr], ay

    def angles(self, n, delta, beta, ay):
        car = self.car
        c = self.curvature(n)
        roll = car.roll_gradient * ay
        wf, wr = car.weight * car.b / (car.a + car.b), car.weight * car.a / (car.a + car.b)
        shift_f = car.roll_steer[0] * roll + car.compliance[0] * wf * ay / G0
        shift_r = car.roll_steer[1] * roll + car.compliance[1] * wr * ay / G0
        return delta + beta - car.a * c - shift_f, beta + car.b * c - shift_r

    def demands(self, m, brake):
        car = self.car
        if not car.drive:
            return [0.0] * 4
        phi = car.front_share if (brake > 0 and m > 0 and car.front_share is not None) else car.drive_front_share
        return [phi * brake / 2, phi * brake / 2, (1 - phi) * brake / 2, (1 - phi) * brake / 2]

    def body(self, m, n, delta, beta, brake, fz, ay):
        """(rolling drags front, rear, air drag, thrust front, rear)."""
        car = self.car
        if car.drive:
            d_f, d_r = car.rolling * (fz[0] + fz[1]), car.rolling * (fz[2] + fz[3])
            d_a = car.aero * self.speed_squared(n)
        else:
            d_f = d_r = d_a = 0.0
        roll = car.roll_gradient * ay
        t_f = 2 * car.front.camber_stiffness * car.camber_per_roll[0] * roll
        t_r = 2 * car.rear.camber_stiffness * car.camber_per_roll[1] * roll
        return d_f, d_r, d_a, t_f, t_r

    def totals(self, m, n, delta, beta, B_F, B_R, S_F, S_R, fz, ay):
        """Eqs 42, 43, 44 (N, N, N·m) with the axles' braking forces and side forces."""
        car = self.car
        W, a, b = car.weight, car.a, car.b
        d_f, d_r, d_a, _, _ = self.body(m, n, delta, beta, None, fz, ay)
        cd, sd, cb, sb = math.cos(delta), math.sin(delta), math.cos(beta), math.sin(beta)
        e42 = (B_F + d_f) * cd + S_F * sd + B_R + d_r + d_a * cb - W * (m * cb - n * sb)
        e43 = S_F * cd + S_R - (B_F + d_f) * sd - W * (n * cb + m * sb) + d_a * sb
        e44 = b * S_R - a * S_F * cd + a * (B_F + d_f) * sd - (car.yaw_inertia or 0.0) * m * G0 * self.curvature(n)
        return e42, e43, e44

    def balance(self, m, n, delta, beta, braking, side, fz, ay):
        """Eqs 42–44 with the wheels' braking and side forces (camber thrust off the sides)."""
        _, _, _, t_f, t_r = self.body(m, n, delta, beta, None, fz, ay)
        S_F, S_R = side[0] + side[1] - t_f, side[2] + side[3] - t_r
        return (
            *self.totals(m, n, delta, beta, braking[0] + braking[1], braking[2] + braking[3], S_F, S_R, fz, ay),
            S_F,
            S_R,
        )

    def residual(self, x, m, n, locked):
        car = self.car
        delta, beta, brake = x[0], x[1], x[2]
        kappas = iter(x[3:])
        fz, ay = self.loads(m, n, beta)
        af, ar = self.angles(n, delta, beta, ay)
        alpha = [af, af, ar, ar]
        need = self.demands(m, brake)
        braking, side, wheel_eqs = [], [], []
        for w, wheel in enumerate(self.wheels):
            if locked[w]:
                bw, yw = wheel.locked(alpha[w], fz[w])
                braking.append(bw)
                side.append(yw)
                continue
            k = next(kappas)
            fx, fy = wheel.forces(k, alpha[w], fz[w])
            braking.append(need[w])
            side.append(float(fy))
            # a wheel without a demand rolls free at κ = 0 (its pure curve)
            wheel_eqs.append(k if need[w] == 0 else (-float(fx) - abs(need[w])) / car.weight)
        e42, e43, e44, _, _ = self.balance(m, n, delta, beta, braking, side, fz, ay)
        first = brake / car.weight if not car.drive else e42 / car.weight
        return [first, e43 / car.weight, e44 / (car.weight * (car.a + car.b)), *wheel_eqs]

    # ---- a state
    def first_guess(self, m, n):
        car = self.car
        W, L = car.weight, car.a + car.b
        c = self.curvature(n)
        sf = car.b * n * W / L + (car.yaw_inertia or 0.0) * m * G0 * c / L
        cf = 2 * float(np.ravel(car.front.stiffness(np.array([W * car.b / L / 2])))[0])
        cr = 2 * float(np.ravel(car.rear.stiffness(np.array([W * car.a / L / 2])))[0])
        beta = (n * W - sf) / cr - car.b * c
        delta = sf / cf + car.a * c - beta
        brake = (m * W - car.rolling * W - car.aero * self.speed_squared(n)) if car.drive else 0.0
        return [delta, beta, brake, 0.0, 0.0, 0.0, 0.0]

    def state(self, m, n, start=None):
        """The state at (m, n): a dict, or None where none exists."""
        guess = self.first_guess(m, n) if start is None else list(start["full"])
        locked = [False] * 4
        for _ in range(5):
            x0 = guess[:3] + [guess[3 + w] for w in range(4) if not locked[w]]
            sol = root(self.residual, x0, args=(m, n, locked), method="hybr", options={"xtol": 1e-13})
            ok = max(abs(v) for v in self.residual(sol.x, m, n, locked)) < 1e-10  # (hybr may stall at the solution)
            st = self._describe(sol.x, m, n, locked) if ok else None
            grow = self._cannot_roll(sol.x, m, n, locked)
            if ok and st["rising"] and not any(grow):
                return st
            if not any(grow):
                if ok and not st["rising"] and start is None:
                    return st  # on a falling branch: the state exists but is not the first crossing
                return st if ok else None
            locked = [a or b for a, b in zip(locked, grow, strict=True)]
            guess = list(sol.x[:3]) + [0.0] * 4
        return None

    def _cannot_roll(self, x, m, n, locked):
        fz, ay = self.loads(m, n, x[1])
        af, ar = self.angles(n, x[0], x[1], ay)
        need = self.demands(m, x[2])
        out = []
        for w, wheel in enumerate(self.wheels):
            if locked[w] or need[w] == 0:
                out.append(False)
                continue
            top, _ = wheel.peak((af, af, ar, ar)[w], fz[w])
            out.append(abs(need[w]) > top)
        return out

    def _describe(self, x, m, n, locked):
        delta, beta, brake = x[0], x[1], x[2]
        fz, ay = self.loads(m, n, beta)
        af, ar = self.angles(n, delta, beta, ay)
        need = self.demands(m, brake)
        kappas = iter(x[3:])
        full = [delta, beta, brake]
        braking, side, rising = [], [], True
        for w, wheel in enumerate(self.wheels):
            alpha = (af, af, ar, ar)[w]
            if locked[w]:
                bw, yw = wheel.locked(alpha, fz[w])
                braking.append(bw)
                side.append(yw)
                full.append(0.0)
                continue
            k = float(next(kappas))
            full.append(k)
            fx, fy = wheel.forces(k, alpha, fz[w])
            braking.append(need[w])
            side.append(float(fy))
            if need[w] != 0:
                _, k_top = wheel.peak(alpha, fz[w])
                rising &= k >= k_top - 1e-12
        st = {
            "m": m,
            "n": n,
            "delta": delta,
            "beta": beta,
            "brake": brake,
            "fz": fz,
            "alpha": (af, ar),
            "locked": locked,
            "full": full,
            "braking": braking,
            "side": side,
            "ay": ay,
            "rising": rising,
        }
        return st

    def axle_force(self, st, axle, alpha, n=None, brake=None, fz=None):
        """The axle's side force at slip angle ``alpha``, its wheels at the state's loads and
        demands (or those given), each rolling wheel's κ solved again; None where a rolling wheel
        cannot carry its demand there (it would lock: the sliding force)."""
        wheels = (0, 1) if axle == 0 else (2, 3)
        fz = st["fz"] if fz is None else fz
        need = self.demands(st["m"], st["brake"] if brake is None else brake)
        total = 0.0
        for w in wheels:
            wheel = self.wheels[w]
            top = wheel.peak(alpha, fz[w]) if need[w] != 0 and not st["locked"][w] else None
            if st["locked"][w] or (top is not None and abs(need[w]) > top[0]):
                total += wheel.locked(alpha, fz[w])[1]
                continue
            k = 0.0 if need[w] == 0 else wheel.kappa(alpha, fz[w], need[w], top)
            total += float(wheel.forces(k, alpha, fz[w])[1])
        thrust = self.body(st["m"], st["n"], 0, 0, 0, fz, st["ay"])[3 + axle]
        return total - thrust

    def first_crossing(self, st):
        """Each axle's side force first reaches the required one at the state's slip angle (a
        0.1° scan from α = 0 at the state's loads and braking forces)."""
        ok = True
        for axle in (0, 1):
            alpha = st["alpha"][axle]
            need = (
                sum(st["side"][2 * axle : 2 * axle + 2])
                - self.body(st["m"], st["n"], 0, 0, 0, st["fz"], st["ay"])[3 + axle]
            )
            below = SCAN[SCAN < alpha - 1e-9]
            for a in below[::10]:  # every 0.1° below it (the cells next to it are the crossing's)
                if self.axle_force(st, axle, a) >= need + 1e-6 * abs(need) + 1e-9:
                    ok = False
                    break
        return ok

    def slopes(self, st, h=1e-6):
        """(k_F, k_R): each axle's slope along the solution (δ, β held), central differences."""
        m, n = st["m"], st["n"]
        delta, beta = st["delta"], st["beta"]

        def required(level):
            """(S_F, S_R, B) from eqs 42–44 at δ, β fixed (the locked wheels' forces at their
            slip angles there), and the loads and lateral acceleration."""
            fz, ay = self.loads(m, level, beta)
            af, ar = self.angles(level, delta, beta, ay)

            def eqs(u):
                S_F, S_R, brake = u
                need = self.demands(m, brake)
                braking = [
                    self.wheels[w].locked((af, af, ar, ar)[w], fz[w])[0] if st["locked"][w] else need[w]
                    for w in range(4)
                ]
                e42, e43, e44 = self.totals(
                    m, level, delta, beta, braking[0] + braking[1], braking[2] + braking[3], S_F, S_R, fz, ay
                )
                return [brake if not self.car.drive else e42, e43, e44]

            thrust = self.body(m, n, delta, beta, 0, st["fz"], st["ay"])[3:]
            start = [sum(st["side"][:2]) - thrust[0], sum(st["side"][2:]) - thrust[1], st["brake"]]
            sol = root(eqs, start, method="hybr", options={"xtol": 1e-14})
            return sol.x, fz, ay

        (up, fz_up, _), (dn, fz_dn, _) = required(n + h), required(n - h)
        rate = (up - dn) / (2 * h)
        out = []
        car = self.car
        for axle in (0, 1):
            alpha = st["alpha"][axle]
            s_up = self.axle_force(st, axle, alpha, n + h, up[2], fz_up)
            s_dn = self.axle_force(st, axle, alpha, n - h, dn[2], fz_dn)
            partial_n = (s_up - s_dn) / (2 * h)
            ha = 1e-6
            partial_a = (self.axle_force(st, axle, alpha + ha) - self.axle_force(st, axle, alpha - ha)) / (2 * ha)
            gain = (
                car.roll_steer[axle] * car.roll_gradient
                + car.compliance[axle] * car.weight * (car.b, car.a)[axle] / (car.a + car.b) / G0
            )
            alpha_rate = (rate[axle] - partial_n) / partial_a + gain * G0 * math.cos(beta)
            out.append(rate[axle] / alpha_rate)
        return out

    def feasible(self, st):
        """(controllable, why not: plough|spin|'')."""
        if st is None:
            return False, "none"
        lk = st["locked"]
        if lk[0] and lk[1]:
            return False, "plough"
        if lk[2] and lk[3]:
            return False, "spin"
        if not st["rising"]:
            return False, "none"
        k_f, k_r = self.slopes(st)
        car = self.car
        L = car.a + car.b
        wf, wr = car.weight * car.b / L, car.weight * car.a / L
        if not k_f > 0:
            return False, "plough"
        if not k_r > 0:
            return False, "spin"
        v2 = self.speed_squared(st["n"])
        if v2 > 0 and not wf / k_f - wr / k_r + G0 * L / v2 > 0:  # eq. 33
            return False, "spin"
        return True, ""

    # ---- limits
    @staticmethod
    def _follow(x, lo, lo_st, state_at):
        """The state at ``x`` on the branch of ``lo_st`` (the state at ``lo``), or None: followed
        from ``lo_st`` in steps of at most :data:`SUB_STEP`, each checked to be connected to the
        last — solved back there from it, it returns to the last (δ and β within 1e-6 rad)
        unless it lands on no state with the same wheels locked and every rolling wheel on its
        rising branch (then nothing tells). The equations can have another solution at the
        same (m, n) — the front past its peak and the rear before it, or the reverse — which a
        solve finds where the branch followed ends."""
        count = max(1, math.ceil(abs(x - lo) / SUB_STEP - 1e-9))
        at, st = lo, lo_st
        for k in range(1, count + 1):
            to = x if k == count else lo + (x - lo) * k / count
            nxt = state_at(to, st)
            if nxt is None:
                return None
            back = state_at(at, nxt)
            if back is not None and back["rising"] and back["locked"] == st["locked"]:
                if max(abs(back["delta"] - st["delta"]), abs(back["beta"] - st["beta"])) > 1e-6:
                    return None
            at, st = to, nxt
        return st

    def _first_failure(self, lo, lo_st, top, state_at):
        """(last passing value, failing value or None): the states followed from ``lo`` in
        :data:`STEP` steps; where a wheel locks between two passing steps, its lock is bisected
        and the 1e-3 g before it scanned in 1e-5 g steps (the slope along the solution turns
        through infinity just before a lock: LR 314's looping curves) once the state at its
        start passes (else from the last passing step: control lost before it), then bisection
        to :data:`BISECT`."""
        x = lo + STEP
        while x <= top:
            st = self._follow(x, lo, lo_st, state_at)
            if not self.feasible(st)[0]:
                return self._bisect(lo, lo_st, x, state_at)
            if st["locked"] != lo_st["locked"]:
                found = self._before_lock(lo, lo_st, x, st, state_at)
                if found is not None:
                    return found
            lo, lo_st = x, st
            x += STEP
        return lo, lo_st, None

    def _before_lock(self, lo, lo_st, hi, hi_st, state_at):
        a, b, a_st = lo, hi, lo_st
        while b - a > BISECT:  # the lock: the last value with the low end's wheels rolling
            mid = 0.5 * (a + b)
            st = self._follow(mid, a, a_st, state_at)
            if st is not None and st["locked"] == lo_st["locked"]:
                a, a_st = mid, st
            else:
                b = mid
        prev = max(lo, a - 1e-3)
        prev_st = lo_st if prev == lo else self._follow(prev, lo, lo_st, state_at)
        if not self.feasible(prev_st)[0]:  # control lost earlier than 1e-3 g before the lock
            return self._bisect(lo, lo_st, prev, state_at)
        for x in np.linspace(prev, a, 101)[1:]:
            st = self._follow(x, prev, prev_st, state_at)
            if not self.feasible(st)[0]:
                return self._bisect(prev, prev_st, x, state_at)
            prev, prev_st = x, st
        return None

    def _bisect(self, lo, lo_st, hi, state_at):
        while hi - lo > BISECT:
            mid = 0.5 * (lo + hi)
            st = self._follow(mid, lo, lo_st, state_at)
            if self.feasible(st)[0]:
                lo, lo_st = mid, st
            else:
                hi = mid
        return lo, lo_st, hi

    def limit(self, m, top=1.5):
        """(n_max, label): the first failure from n = 0 (:meth:`_first_failure`)."""
        st = self.state(m, 0.0)
        ok, why = self.feasible(st)
        if not ok:
            return float("nan"), why
        lo, lo_st, hi = self._first_failure(0.0, st, top, lambda n, near: self.state(m, n, near))
        if not self.first_crossing(lo_st):
            raise AssertionError(f"the reference's limit state at m = {m} is not the first crossing")
        if hi is None:
            return lo, "none"
        return lo, self.label(m, lo, lo_st, hi)

    def label(self, m, lo, lo_st, hi):
        beyond = self._follow(hi, lo, lo_st, lambda n, near: self.state(m, n, near))
        ok, why = self.feasible(beyond)
        if why in ("plough", "spin"):
            return why
        # no state beyond: the axle with the smaller reserve of side force at the last state
        reserves = []
        car = self.car
        L = car.a + car.b
        for axle, static in ((0, car.weight * car.b / L), (1, car.weight * car.a / L)):
            need = sum(lo_st["side"][2 * axle : 2 * axle + 2])
            best = max(self.axle_force(lo_st, axle, a) for a in SCAN[::10])
            reserves.append((best - need) / static)
        return "plough" if reserves[0] <= reserves[1] else "spin"

    def max_deceleration(self, top=2.0):
        """The largest m with (m, 0) controllable: the first failure in m at n = 0 from the m
        the rolling drag gives alone."""
        car = self.car
        lo = car.rolling if car.drive else 0.0
        lo_st = self.state(lo, 0.0)
        lo, _, _ = self._first_failure(lo, lo_st, top, lambda m, near: self.state(m, 0.0, near))
        return lo

    # ---- the summary (issue 27's acceptance: every metric from the reference's own limits)
    def summary(self, rows, step=0.01, tol=1e-6):
        """The summary metrics (in g, the share as a number) from the reference's limits:
        ``rows`` {m: (n, label)} on the grid 0, ``step``, …; the crossings bisected to ``tol``
        on the limits themselves (the 10 % loss: the first m with limit < 0.9·n0 or none; the
        change from spin to plough: the label)."""
        n0 = rows[0.0][0]
        m_max = self.max_deceleration()
        grid = [round(k * step, 10) for k in range(int(m_max / step + 1e-9) + 1)]

        def row(m):
            if m not in rows:
                rows[m] = self.limit(m)
            return rows[m]

        def below(m):
            n = row(m)[0] if m <= m_max else float("nan")
            return not n >= 0.9 * n0

        m10 = switch = None
        for i, m in enumerate(grid[1:] + [m_max], start=1):
            if below(m) if m < m_max else True:
                lo, hi = grid[i - 1], m
                while hi - lo > tol:
                    mid = 0.5 * (lo + hi)
                    lo, hi = (lo, mid) if below(mid) else (mid, hi)
                m10 = 0.5 * (lo + hi)
                break
        labels = [row(m)[1] for m in grid]
        if "plough" in labels:
            j = labels.index("plough")
            if j > 0 and all(x == "spin" for x in labels[:j]):
                lo, hi = grid[j - 1], grid[j]
                while hi - lo > tol:
                    mid = 0.5 * (lo + hi)
                    lo, hi = (lo, mid) if self.limit(mid)[1] == "plough" else (mid, hi)
                switch = 0.5 * (lo + hi)
        return {
            "max_lateral_acceleration": n0,
            "max_deceleration": m_max,
            "deceleration_at_10pct_lateral_loss": m10,
            "max_deceleration_share_at_10pct_lateral_loss": None if m10 is None else m10 / m_max,
            "spin_to_plough_deceleration": switch,
        }

    def other_candidate_near(self, m, label, within=1e-4, step=1e-5):
        """Whether the reference's other candidate limit (the other axle's) is within ``within``
        of its limit at ``m``: with a failing state beyond the limit, the states followed on in
        ``step`` steps to ``within`` beyond it fail the other axle's conditions too (the ones of
        its label ignored); with none, the axles' reserves of side force at the last state (in
        g of their static loads) differ by no more than ``within``."""
        n, got = self.limit(m)
        assert got == label
        st = self.state(m, n)
        beyond = self._follow(n + BISECT, n, st, lambda x, near: self.state(m, x, near))
        car = self.car
        L = car.a + car.b
        if self.feasible(beyond)[1] not in ("plough", "spin"):  # no state beyond: the reserves
            reserves = []
            for axle, static in ((0, car.weight * car.b / L), (1, car.weight * car.a / L)):
                need = sum(st["side"][2 * axle : 2 * axle + 2])
                best = max(self.axle_force(st, axle, a) for a in SCAN[::10])
                reserves.append((best - need) / static)
            return abs(reserves[0] - reserves[1]) <= within
        x, near = n, st
        while x < n + within + 1e-12:
            s = self._follow(x + step, x, near, lambda y, close: self.state(m, y, close))
            x += step
            if s is None or self.fails_other(s, label):
                return True
            near = s
        return False

    def fails_other(self, st, label):
        """The state fails the conditions of the axle other than ``label``'s (plough: the front's)."""
        lk = st["locked"]
        k_f, k_r = self.slopes(st)
        if label == "spin":
            return (lk[0] and lk[1]) or not k_f > 0
        car = self.car
        L = car.a + car.b
        wf, wr = car.weight * car.b / L, car.weight * car.a / L
        v2 = self.speed_squared(st["n"])
        unstable = k_f > 0 and k_r > 0 and v2 > 0 and not wf / k_f - wr / k_r + G0 * L / v2 > 0
        return (lk[2] and lk[3]) or not k_r > 0 or unstable
