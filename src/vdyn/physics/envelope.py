"""Four-wheel quasi-steady cornering and braking (Harris & Riley, RRL LR 314 §4, appendix 6.4).

A car on a path of curvature 1/ρ holds cornering acceleration n·g (n = V²/(g·ρ)) while
decelerating steadily at m·g. This module states that model and solves its states; the
limits are in :mod:`vdyn.physics.envelope_limits`. The docs page
``docs/combined-braking-envelope.md`` is the long form of this docstring.

**Unknowns** of a state (m, n): steer δ, body slip β (the paper's sign: positive with the
nose toward the centre of the turn; results carry ISO 8855's −β), the brake level B (N) and
the braking slip s = −κ of every rolling wheel. B is the braking force the brakes would
give with no wheel locked: each front wheel's brake demands φ·B/2, each rear one
(1 − φ)·B/2 (eq. 41 as a rule for the brake torques: φ = K/(1 + K) the front share, and the
equal split "irrespective of vertical load"). A negative B is a drive force, on the driven
axle (``drive_front_share``), half per driven wheel; at m = 0 (constant speed) the
longitudinal force is the driveline's whatever its sign (drive or engine braking, §3.4.5).

**Equations.** With a_x = g·(m cos β − n sin β) and a_y = g·(n cos β + m sin β) the body-axis
accelerations, the wheel loads are eqs 27–30 / 61–64 with the spec's lateral transfer
(the paper's (h_cm + h·P)/2f is the roll-stiffness model with roll centres; a lifting inner
wheel hands its load to the outer one) and the longitudinal transfer W·h·a_x/(g·L), half
per wheel. The axle slip angles are the kinematic ones (§4.1, eqs 56–57 exactly)::

    α_F = δ + β − a/ρ − Δ_F,      α_R = β + b/ρ − Δ_R

Δ the steer of the wheels toward the outside by roll steer and compliance (§3.4.6,
``handling-diagram``'s inputs; compliance per unit axle side force taken at the axle's share
W_axle·a_y/g of the lateral force; zero on the LR 314 cars). Each wheel gives (b_i, F_y,i):
a rolling wheel its tyre's combined-slip forces at (s_i, α, F_z,i) with b_i equal to its
demand (:mod:`vdyn.physics.tires.wheel`, exact), a locked wheel its sliding forces. With
B_F, B_R the axles' braking forces, S_F, S_R their side forces (camber thrust −C_γ·γ per
tyre, γ = camber per roll × roll), D_F, D_R the rolling drags f_r·(axle load) and
D_A = ½ρC_DA·V² the aerodynamic drag, eqs 24–26 with the paper's assumptions 31–33 (no
left/right moment of the force differences) are eqs 42–44 with the wheels' own forces::

    (B_F + D_F) cos δ + S_F sin δ + B_R + D_R + D_A cos β = W (m cos β − n sin β)      (42)
    S_F cos δ + S_R − (B_F + D_F) sin δ = W (n cos β + m sin β) − D_A sin β             (43)
    b S_R − a S_F cos δ + a (B_F + D_F) sin δ = I m g / ρ                                (44)

(the yaw rate V/ρ falls as the car slows: I·dr/dt = −I·m·g/ρ), and one longitudinal equation
per rolling wheel, b_i(s_i) = |demand_i|: 3 + (rolling wheels) equations in as many unknowns,
solved together by Newton's method (the paper does one correction of its δ = β = 0 first
approximation, eqs 45–55 then 58–68; here the equations are solved to 1e-12 of the weight).
Deviations from the paper, and why: eq. 41 holds for the brake demands, not for a locked
wheel's force (which is its tyre's); the steer effects Δ and camber thrust are included
where the spec has them (the paper leaves them out as small for its car); everything else
is eqs 42–44 and 27–30 as written, sin and cos kept.

**Locked wheels.** A wheel locks where it cannot roll: its demand exceeds the largest braking
force its tyre gives at its slip angle and load on the way from free rolling toward locking
(the end of the rising branch, :func:`vdyn.physics.tires.wheel.peak_braking`; LR 314 §4.2:
"if α_m is exceeded, the inside wheel will lock"). A locked wheel slides: its force is
``sliding_mu``·F_z against its sliding velocity (the wheel's velocity), b = μ_s·F_z·cos α and
F_y = μ_s·F_z·sin α (a ``.tir`` tyre: its forces at κ = KPUMIN) — "the sideways force
contribution from that wheel reduces to its locked wheel value at that slip angle". A locked
wheel's lower braking force raises the brake level B the others carry, so more than one lock
pattern can satisfy the equations (the hysteresis of a real brake: a wheel locked at a demand
between its sliding and its peak force stays locked, one rolling there keeps rolling). The
paper follows a rising slip angle ("with further increase in slip angle the inside wheel
remains locked"); a state here is a function of (m, n) alone, and is the state with the
fewest locked wheels: the solver starts with every wheel rolling, and locks the wheels that
cannot roll at the state it reached, solving again, until every rolling wheel rolls (the
least fixed point: the state the brakes reach when applied gradually from free rolling at
that cornering level). A driven wheel that cannot carry its drive force spins: the car
cannot hold its speed there (no state).

**The axle slip angle.** Where an axle's required side force is met at more than one slip
angle (its curve rises, peaks and falls; a lock drops it and it may rise again), the state is
the first from α = 0 (the paper's graphical reading of Fig. 11): every rolling wheel on its
rising branch (checked at every solved state), and the states are followed from n = 0
upward (:mod:`vdyn.physics.envelope_limits`).

**Feasible** (the car holds the path under control) where the state exists (the equations
are solved: "the required sideways force can be obtained") and

- no axle has both wheels locked (front: no steering — plough; rear: spin), and no driven
  wheel spins;
- both axles' slopes along the solution are positive, k = dS/dα with S and α following the
  state as n grows at fixed m (the slope of the ψ–α curve as the paper draws it, each point at
  its own loads and braking forces); a front slope ≤ 0 is plough, a rear one ≤ 0 spin;
- eq. 33 holds: (W b/L)·dα_F/dS_F − (W a/L)·dα_R/dS_R + g·L/V² > 0 for those positive slopes
  (spin where it fails), evaluated in the axles' compliances c = 1/k, which stay continuous
  where a slope passes through infinity (:attr:`States.margin`).

A slope that passes through zero or through infinity (the ψ–α curve turning back in α, as
near a wheel's lock) leaves the positive range either way. The slopes are analytic in the
state: the Jacobian of the equations is assembled by the chain rule from the kinematics, loads
and demands (differentiated by hand) and each wheel's partial derivatives (central
differences of its exact tyre functions, :func:`vdyn.physics.tires.wheel.partials`), and k
follows from the same pieces (:func:`_axle_slopes`); no sampled curve enters.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from vdyn import G0
from vdyn.physics.tires import Tire
from vdyn.physics.tires.base import INNER_SIDE, OUTER_SIDE
from vdyn.physics.tires.wheel import Wheel, float_arrays, partials, peak_braking, wheel_of, wheel_sets

#: Wheels in the order of every per-wheel array: front outer, front inner, rear outer, rear inner.
WHEELS = ("front_outer", "front_inner", "rear_outer", "rear_inner")
#: Newton iterations of a state, and its tolerance on the residuals (per unit of the weight).
ITERATIONS = 20
TOLERANCE = 1e-12
#: Fractions of a rolling wheel's slip at which its braking force must still rise: the state
#: is on the wheel's rising branch, not past a first peak and on a second rise.
RISING_CHECK = (0.25, 0.5, 0.75)
#: The small-angle model's reach (LR 314 §3.1: "the angles should not be too large"): a state
#: whose steer, body slip or slip angle exceeds this is not one of the model's (rad, 30°).
MAX_ANGLE = np.radians(30.0)
#: An axle's slope along the solution below this share of its static cornering stiffness is zero.
FLAT = 1e-9
#: Golden-section steps of :func:`axle_reserve` on its 0.5° bracket: 6e-4° wide at the end, so
#: that the largest side force is off by about ½·|S''|·(3e-4°)², some 1e-9 of the axle's load
#: (the reserve is compared with 1e-3 of it).
RESERVE_STEPS = 14


@dataclass
class Car:
    """SI inputs of the quasi-steady model (per axle unless said; tyres per tyre)."""

    weight: float
    a: float
    b: float
    cg_height: float | None
    yaw_inertia: float | None
    front: Tire
    rear: Tire
    front_share: float | None  # of the brake force (None: no brakes, constant speed only)
    drive_front_share: float  # of the drive force (0 rear drive, 1 front drive)
    aero: float  # ½·ρ·C_D·A, N per (m/s)²
    rolling: float  # rolling-resistance coefficient
    transfer: Callable  # body lateral acceleration (m/s²) -> per-wheel transfer (front, rear), linear
    drive: bool = True  # longitudinal forces modelled (False: the classic side-force-only model)
    roll_gradient: float = 0.0  # rad per m/s²
    camber_per_roll: tuple[float, float] = (0.0, 0.0)  # front, rear (rad/rad, + toward the outside)
    roll_steer: tuple[float, float] = (0.0, 0.0)  # front, rear (rad/rad, + toward the outside)
    compliance: tuple[float, float] = (0.0, 0.0)  # front, rear steer per axle side force (rad/N)
    lift: tuple[float, float] = (0.0, 0.0)  # front, rear axle aerodynamic lift per V² (N·s²/m², + up)
    _wheels: tuple | None = field(default=None, repr=False, compare=False)

    @property
    def wheelbase(self) -> float:
        return self.a + self.b

    @property
    def front_static(self) -> float:
        return self.weight * self.b / self.wheelbase

    @property
    def rear_static(self) -> float:
        return self.weight * self.a / self.wheelbase

    @cached_property
    def transfer_rates(self) -> tuple[float, float]:
        """Per-wheel lateral transfer per unit lateral acceleration (N per m/s²), front and
        rear: the spec's transfer models are linear in a_y."""
        front, rear = self.transfer(np.array(1.0))
        return float(front), float(rear)

    @cached_property
    def stiffness_refs(self) -> tuple[float, float]:
        """The axles' cornering stiffness (N/rad, both tyres) at their static loads: the scale
        of the slopes along the solution."""
        f = 2 * float(np.ravel(self.front.stiffness(np.array([self.front_static / 2])))[0])
        r = 2 * float(np.ravel(self.rear.stiffness(np.array([self.rear_static / 2])))[0])
        return f, r

    @cached_property
    def wheel_sets(self):
        """The wheels grouped for one evaluation each (:func:`vdyn.physics.tires.wheel.wheel_sets`)."""
        return wheel_sets(self.wheels)

    @property
    def wheels(self) -> tuple[Wheel, Wheel, Wheel, Wheel]:
        """The four wheels (:data:`WHEELS`), each tyre on its own side of the car (the turn is a
        left turn in ISO, its outer wheels on the right: :data:`OUTER_SIDE`)."""
        if self._wheels is None:
            self._wheels = tuple(
                wheel_of(tire.on_side(side)) for tire in (self.front, self.rear) for side in (OUTER_SIDE, INNER_SIDE)
            )
        return self._wheels


def wheel_tires(car: Car) -> tuple[Tire, Tire, Tire, Tire]:
    """The tyres of the four wheels (:data:`WHEELS`), each on its own side of the car."""
    return tuple(w.tire for w in car.wheels)  # type: ignore[return-value]


@dataclass(frozen=True)
class Path:
    """The turn: a constant radius (m), or a constant speed (m/s) with the radius following
    the level (ρ = V²/(n·g))."""

    radius: float | None = None
    speed: float | None = None

    def speed_squared(self, n):
        """V² (m²/s²) at cornering level n (in g)."""
        n = np.asarray(n, dtype=float)
        return n * G0 * self.radius if self.speed is None else np.full(n.shape, self.speed**2)

    def curvature(self, n):
        """1/ρ (1/m) at cornering level n (in g)."""
        n = np.asarray(n, dtype=float)
        return np.full(n.shape, 1.0 / self.radius) if self.speed is None else n * G0 / self.speed**2


def path_speed(level_g, radius, g=G0):
    """Speed (m/s) on a path of ``radius`` (m) at the cornering level ``level_g`` (in g):
    V = sqrt(n·g·R) (LR 314 §4: n = V²/(g R))."""
    return np.sqrt(level_g * g * radius)


def wheel_loads(car: Car, ax_decel, ay, speed_squared=0.0):
    """Per-wheel loads (:data:`WHEELS`) for the body-axis deceleration ``ax_decel`` and lateral
    acceleration ``ay`` (m/s²): eqs 27–30 with the spec's lateral transfer; a lifting wheel
    hands its load to the other. The axles' aerodynamic lift at ``speed_squared`` (m²/s²,
    :attr:`Car.lift`; negative lift is downforce) is taken off each axle's wheels equally."""
    ax_decel, ay = float_arrays(ax_decel, ay)
    return tuple(_wheel_loads(car, ax_decel, ay, speed_squared))


def _wheel_loads(car: Car, ax_decel, ay, speed_squared):
    """:func:`wheel_loads` (4, …) of float arrays of one shape."""
    h = car.cg_height or 0.0
    long = car.weight * h / car.wheelbase * ax_decel / G0 / 2
    rate_f, rate_r = car.transfer_rates
    if car.lift[0] or car.lift[1]:
        front = car.front_static / 2 + long - car.lift[0] * speed_squared / 2
        rear = car.rear_static / 2 - long - car.lift[1] * speed_squared / 2
    else:  # (x − 0·V²/2 is x)
        front = car.front_static / 2 + long
        rear = car.rear_static / 2 - long
    dff = np.minimum(rate_f * ay, np.maximum(front, 0.0))
    dfr = np.minimum(rate_r * ay, np.maximum(rear, 0.0))
    out = np.empty((4,) + np.shape(front))
    np.add(front, dff, out=out[0, ...])
    np.subtract(front, dff, out=out[1, ...])
    np.add(rear, dfr, out=out[2, ...])
    np.subtract(rear, dfr, out=out[3, ...])
    return out


# ---- the equations ---------------------------------------------------------------------


def _chain(car: Car, path: Path, m, n, delta, beta, brake):
    """Everything of a state but the wheels' forces, at δ, β (rad), the brake level B (N) and
    the level n (arrays that broadcast): per-wheel slip angles, loads and demands (4, …), the
    drags, and the right-hand sides of eqs 42–44."""
    W, a, b = car.weight, car.a, car.b
    m, n, delta, beta, brake = float_arrays(m, n, delta, beta, brake)
    c = path.curvature(n)
    v2 = path.speed_squared(n)
    cb, sb, cd, sd = np.cos(beta), np.sin(beta), np.cos(delta), np.sin(delta)
    ax, ay = G0 * (m * cb - n * sb), G0 * (n * cb + m * sb)
    loads = _wheel_loads(car, ax, ay, v2)
    roll = car.roll_gradient * ay
    shift_f = car.roll_steer[0] * roll + car.compliance[0] * car.front_static * ay / G0
    shift_r = car.roll_steer[1] * roll + car.compliance[1] * car.rear_static * ay / G0
    eff_f, eff_r = delta + beta - a * c, beta + b * c
    alpha = np.empty((4,) + n.shape)
    np.subtract(eff_f, shift_f, out=alpha[0, ...])
    alpha[1] = alpha[0]
    np.subtract(eff_r, shift_r, out=alpha[2, ...])
    alpha[3] = alpha[2]
    thrust_f = 2 * car.front.camber_stiffness * car.camber_per_roll[0] * roll
    thrust_r = 2 * car.rear.camber_stiffness * car.camber_per_roll[1] * roll
    if car.drive:
        d_front, d_rear = car.rolling * (loads[0] + loads[1]), car.rolling * (loads[2] + loads[3])
        d_air = car.aero * v2
        brakes = (brake > 0) & (m > 0) & (car.front_share is not None)
        share = np.where(brakes, car.front_share if car.front_share is not None else 0.0, car.drive_front_share)
        demand = np.empty((4,) + n.shape)
        np.divide(share * brake, 2, out=demand[0, ...])
        demand[1] = demand[0]
        np.divide((1 - share) * brake, 2, out=demand[2, ...])
        demand[3] = demand[2]
    else:
        d_front = d_rear = d_air = np.zeros(n.shape)
        demand = np.zeros((4,) + n.shape)
    return {
        "alpha": alpha,
        "fz": loads,
        "demand": demand,
        "d_front": d_front,
        "d_rear": d_rear,
        "d_air": d_air,
        "x_force": W * (m * cb - n * sb),
        "y_force": W * (n * cb + m * sb),
        "yaw": (car.yaw_inertia or 0.0) * m * G0 * c,
        "thrust_f": thrust_f,
        "thrust_r": thrust_r,
        "eff_f": eff_f,
        "eff_r": eff_r,
        "cd": cd,
        "sd": sd,
        "cb": cb,
        "sb": sb,
        "speed_squared": v2,
        "m": m,
    }


def _longitudinal(ch, b, locked):
    """The wheels' braking forces (4, …; negative: drive): a rolling wheel's is its demand (its
    slip is solved so that its tyre gives it: b(s) = |demand|), a locked wheel's its tyre's."""
    return np.where(locked, b, ch["demand"])


def _axles(ch, b, y):
    """(B_F, B_R, S_F, S_R): the axles' braking and side forces from the wheels' (4, …) braking
    forces ``b`` (:func:`_longitudinal`) and side forces ``y``."""
    return b[0] + b[1], b[2] + b[3], y[0] + y[1] - ch["thrust_f"], y[2] + y[3] - ch["thrust_r"]


def _wheel_forces(car: Car, s, alpha, fz, locked, derivatives: bool):
    """The wheels' (b, F_y) (4, …) at slips ``s``, slip angles and loads, locked wheels sliding;
    with ``derivatives``, also their partials [∂/∂s, ∂/∂α, ∂/∂F_z], each a pair [of b, of F_y]."""
    groups = _groups(car)
    if len(groups) == 1 and groups[0][0] == [0, 1, 2, 3]:  # one tyre on every wheel: no gathering
        wheel = groups[0][1]
        lk = locked
        if derivatives:
            out = partials(wheel, s, alpha, fz)
            if lk.any():
                slid = _sliding_partials(wheel, alpha, fz)
                out = (np.where(lk, slid[0], out[0]), np.where(lk, slid[1], out[1])) + tuple(
                    (np.where(lk, p[0], q[0]), np.where(lk, p[1], q[1])) for p, q in zip(slid[2:], out[2:], strict=True)
                )
            parts = [list(pair) for pair in out[2:]]
            return np.ascontiguousarray(out[0]), np.ascontiguousarray(out[1]), parts
        bw, yw = wheel.forces(s, alpha, fz)
        if lk.any():
            bs, ys = wheel.sliding(alpha, fz)
            bw, yw = np.where(lk, bs, bw), np.where(lk, ys, yw)
        return np.ascontiguousarray(bw), np.ascontiguousarray(yw)
    b, y = np.empty(s.shape), np.empty(s.shape)
    parts = [[np.empty(s.shape), np.empty(s.shape)] for _ in range(3)]
    for wheels, wheel in groups:
        # adjacent wheels (an axle) as a slice: views, not copies
        rows = slice(wheels[0], wheels[-1] + 1) if wheels == list(range(wheels[0], wheels[-1] + 1)) else wheels
        sl, al, fl, lk = s[rows], alpha[rows], fz[rows], locked[rows]
        if derivatives:
            out = partials(wheel, sl, al, fl)
            if lk.any():
                slid = _sliding_partials(wheel, al, fl)
                out = (np.where(lk, slid[0], out[0]), np.where(lk, slid[1], out[1])) + tuple(
                    (np.where(lk, p[0], q[0]), np.where(lk, p[1], q[1])) for p, q in zip(slid[2:], out[2:], strict=True)
                )
            b[rows], y[rows] = out[0], out[1]
            for k in range(3):
                parts[k][0][rows], parts[k][1][rows] = out[2 + k]
        else:
            bw, yw = wheel.forces(sl, al, fl)
            if lk.any():
                bs, ys = wheel.sliding(al, fl)
                bw, yw = np.where(lk, bs, bw), np.where(lk, ys, yw)
            b[rows], y[rows] = bw, yw
    return (b, y, parts) if derivatives else (b, y)


def _groups(car: Car):
    """[(wheel indices, WheelSet)]: the wheels that share a tyre (or a .tir file), evaluated
    together (:func:`vdyn.physics.tires.wheel.wheel_sets`)."""
    return car.wheel_sets


def _sliding_partials(wheel, alpha, fz):
    """:func:`partials` of locked wheels' sliding forces (no slip dependence)."""
    h = 1e-6
    hf = 1e-6 * np.maximum(fz, 1.0)
    b, y = wheel.sliding(
        np.stack([alpha, alpha + h, alpha - h, alpha, alpha], axis=-1),
        np.stack([fz, fz, fz, fz + hf, fz - hf], axis=-1),
    )
    first = (alpha.ndim, *range(alpha.ndim))
    b, y = b.transpose(first), y.transpose(first)
    zero = np.zeros(alpha.shape)
    return (
        b[0],
        y[0],
        (zero, zero),
        ((b[1] - b[2]) / (2 * h), (y[1] - y[2]) / (2 * h)),
        ((b[3] - b[4]) / (2 * hf), (y[3] - y[4]) / (2 * hf)),
    )


#: The rows (and columns) of the wheels' equations (and slips) in a state's Jacobian.
WHEEL_ROWS = np.arange(3, 7)

#: Pins of a solve (:func:`solve`): which coordinate of the branch is held. PIN_LEVEL holds n
#: (the states of given levels); the others hold a coordinate that grows through a fold of
#: the branch (n then an unknown): an axle's effective slip angle, or a wheel's slip.
PIN_LEVEL, PIN_FRONT, PIN_REAR = 0, 1, 2
PIN_SLIP = 3  # + the wheel (0 … 3)


def residuals_and_jacobian(car: Car, path: Path, m, X, locked):
    """The residuals of eqs 42–44 and of the wheels' longitudinal equations at the states X, and
    their Jacobian, by the chain rule: the kinematics, loads and demands differentiated by hand
    (:func:`_chain`'s formulas), the wheels' forces by their partials
    (:func:`vdyn.physics.tires.wheel.partials`: central differences of the exact tyre functions).

    Parameters
    ----------
    car : Car
        The car (SI).
    path : Path
        The turn: its radius (m) or speed (m/s).
    m : ndarray, shape (N,)
        Decelerations (in g).
    X : ndarray, shape (8, N)
        The states (δ, β in rad, B in N, the braking slips s_0 … s_3, the level n in g).
    locked : ndarray of bool, shape (4, N)
        The locked wheels (:data:`WHEELS`).

    Returns
    -------
    R : ndarray, shape (7, N)
        Eqs 42, 43 per unit of the weight W, eq. 44 per unit of W·L, then each wheel's
        (b(s, α, F_z) − |demand|)/(W/4), or its slip where it is locked or has no demand
        (the equations of :func:`solve`, module docstring).
    J : ndarray, shape (N, 7, 8)
        ∂R/∂X.
    extras : dict
        ``r_m`` ∂R/∂m (7, N), the state's chain (:func:`_chain`), wheel forces ``b``, ``y``
        (N), braking slopes ``b_s`` (N) and the ``pieces`` of the slopes along the solution
        (:func:`_axle_slopes`)."""
    W, a, bb, L = car.weight, car.a, car.b, car.wheelbase
    delta, beta, brake, n = X[0], X[1], X[2], X[7]
    s = X[3:7]
    size = n.size
    ch = _chain(car, path, m, n, delta, beta, brake)
    cd, sd, cb, sb = ch["cd"], ch["sd"], ch["cb"], ch["sb"]
    b0, y0, (ds, da, df) = _wheel_forces(car, s, ch["alpha"], ch["fz"], locked, derivatives=True)
    # d/d(β, n, m) of the body accelerations, loads, slip angles (the chain: δ enters only α_F, cos δ, sin δ)
    ax, ay = ch["x_force"] * (G0 / W), ch["y_force"] * (G0 / W)
    d_ax = np.array([-ay, -G0 * sb, G0 * cb])  # ∂a_x/∂(β, n, m)
    d_ay = np.array([ax, G0 * cb, G0 * sb])
    h = car.cg_height or 0.0
    k_long = W * h / L / G0 / 2
    rate_f, rate_r = car.transfer_rates
    fz = ch["fz"]
    front, rear = 0.5 * (fz[0] + fz[1]), 0.5 * (fz[2] + fz[3])
    lift_f = rate_f * ay >= np.maximum(front, 0.0)  # the inner front wheel lifted: its transfer is the load
    lift_r = rate_r * ay >= np.maximum(rear, 0.0)
    d_front = k_long * d_ax
    d_rear = -k_long * d_ax
    if path.speed is None and any(car.lift):  # V² = n·g·R: the lift grows with the level
        v2_per_n = G0 * (path.radius or 0.0)
        d_front[1] -= car.lift[0] * v2_per_n / 2
        d_rear[1] -= car.lift[1] * v2_per_n / 2
    d_tf = np.where(lift_f, d_front, rate_f * d_ay)
    d_tr = np.where(lift_r, d_rear, rate_r * d_ay)
    d_fz = np.array([d_front + d_tf, d_front - d_tf, d_rear + d_tr, d_rear - d_tr])  # (4, 3, N)
    c_n = np.zeros(size) if path.speed is None else np.full(size, G0 / path.speed**2)
    gain_f = car.roll_steer[0] * car.roll_gradient + car.compliance[0] * car.front_static / G0
    gain_r = car.roll_steer[1] * car.roll_gradient + car.compliance[1] * car.rear_static / G0
    d_eff_f = np.array([np.ones(size), -a * c_n, np.zeros(size)])  # ∂α_F,eff/∂(β, n, m)
    d_eff_r = np.array([np.ones(size), bb * c_n, np.zeros(size)])
    d_af = d_eff_f - gain_f * d_ay  # ∂α_F/∂(β, n, m); ∂α_F/∂δ = 1
    d_ar = d_eff_r - gain_r * d_ay
    d_alpha = np.array([d_af, d_af, d_ar, d_ar])  # (4, 3, N)
    d_thrust_f = 2 * car.front.camber_stiffness * car.camber_per_roll[0] * car.roll_gradient * d_ay
    d_thrust_r = 2 * car.rear.camber_stiffness * car.camber_per_roll[1] * car.roll_gradient * d_ay
    # the demands: ∂/∂B of each wheel's signed demand (the brakes' or the driveline's split)
    with np.errstate(divide="ignore", invalid="ignore"):
        dd_b = np.where(brake != 0, ch["demand"] / brake, 0.0)
    if car.drive:
        brakes = (brake > 0) & (m > 0) & (car.front_share is not None)
        share = np.where(brakes, car.front_share if car.front_share is not None else 0.0, car.drive_front_share)
        dd_b = np.where(brake != 0, dd_b, np.array([share, share, 1 - share, 1 - share]) / 2)
        d_drag_f = 2 * car.rolling * d_front
        d_drag_r = 2 * car.rolling * d_rear
        v2_n = np.zeros(size) if path.radius is None else np.full(size, G0 * path.radius)
        d_air = np.array([np.zeros(size), car.aero * v2_n, np.zeros(size)])
    else:
        dd_b = np.zeros((4, size))
        d_drag_f = d_drag_r = d_air = np.zeros((3, size))
    # the wheels' forces: y along (δ, β, n, m) through α and F_z, along s; braking likewise
    y_z = da[1][:, None] * d_alpha + df[1][:, None] * d_fz  # (4, 3, N): ∂y/∂(β, n, m)
    y_d = da[1] * np.array([1.0, 1.0, 0.0, 0.0])[:, None]  # ∂y/∂δ (front wheels only)
    b_z = da[0][:, None] * d_alpha + df[0][:, None] * d_fz
    b_d = da[0] * np.array([1.0, 1.0, 0.0, 0.0])[:, None]
    if locked.any():
        brk = np.where(locked, b0, ch["demand"])  # the braking force in eqs 42–44
        brk_z = np.where(locked[:, None], b_z, 0.0)
        brk_d = np.where(locked, b_d, 0.0)
        brk_b = np.where(locked, 0.0, dd_b)
    else:  # every wheel rolling (the same values)
        brk, brk_z, brk_d, brk_b = ch["demand"], np.zeros(b_z.shape), np.zeros(b_d.shape), dd_b
    bf, br = brk[0] + brk[1], brk[2] + brk[3]
    sf, sr = y0[0] + y0[1] - ch["thrust_f"], y0[2] + y0[3] - ch["thrust_r"]
    front_l = bf + ch["d_front"]
    # the gradient of every residual: columns (δ, β, B, s_0 … s_3, n) and, last, m
    cols = 9
    grad = np.zeros((7, cols, size))

    sf_d, sf_z = y_d[0] + y_d[1], y_z[0] + y_z[1] - d_thrust_f
    sr_z = y_z[2] + y_z[3] - d_thrust_r
    fl_d, fl_z, fl_b = brk_d[0] + brk_d[1], brk_z[0] + brk_z[1] + d_drag_f, brk_b[0] + brk_b[1]
    rl_z, rl_b = brk_z[2] + brk_z[3] + d_drag_r, brk_b[2] + brk_b[3]
    x_z = np.array([-ch["y_force"], -W * sb, W * cb])
    y_zf = np.array([ch["x_force"], W * cb, W * sb])
    c = path.curvature(n)
    inertia = car.yaw_inertia or 0.0
    yaw_z = np.array([np.zeros(size), inertia * m * G0 * c_n, inertia * G0 * c])
    d_air_v = ch["d_air"]
    zcols = [1, 7, 8]  # β, n, m
    # eq. 42: F·cos δ + S_F·sin δ + G + D_A·cos β − X,  F = B_F + D_F, G = B_R + D_R
    r42 = front_l * cd + sf * sd + br + ch["d_rear"] + d_air_v * cb - ch["x_force"]
    grad[0, 0] = fl_d * cd - front_l * sd + sf_d * sd + sf * cd
    grad[0, zcols] = fl_z * cd + sf_z * sd + rl_z + d_air * cb - x_z
    grad[0, 1] -= d_air_v * sb
    grad[0, 2] = fl_b * cd + rl_b
    grad[0, 3], grad[0, 4] = ds[1][0] * sd, ds[1][1] * sd
    # eq. 43: S_F·cos δ + S_R − F·sin δ − Y + D_A·sin β
    r43 = sf * cd + sr - front_l * sd - ch["y_force"] + d_air_v * sb
    grad[1, 0] = sf_d * cd - sf * sd - fl_d * sd - front_l * cd
    grad[1, zcols] = sf_z * cd + sr_z - fl_z * sd - y_zf + d_air * sb
    grad[1, 1] += d_air_v * cb
    grad[1, 2] = -fl_b * sd
    grad[1, 3], grad[1, 4] = ds[1][0] * cd, ds[1][1] * cd
    grad[1, 5], grad[1, 6] = ds[1][2], ds[1][3]
    # eq. 44: b·S_R − a·S_F·cos δ + a·F·sin δ − I·m·g/ρ
    r44 = bb * sr - a * sf * cd + a * front_l * sd - ch["yaw"]
    grad[2, 0] = -a * (sf_d * cd - sf * sd) + a * (fl_d * sd + front_l * cd)
    grad[2, zcols] = bb * sr_z - a * sf_z * cd + a * fl_z * sd - yaw_z
    grad[2, 2] = a * fl_b * sd
    grad[2, 3], grad[2, 4] = -a * ds[1][0] * cd, -a * ds[1][1] * cd
    grad[2, 5], grad[2, 6] = bb * ds[1][2], bb * ds[1][3]
    if not car.drive:
        r42 = brake
        grad[0] = 0.0
        grad[0, 2] = 1.0
    # the wheels' equations: (b(s, α, F_z) − |d|)/(W/4) rolling, s held (locked, or no demand)
    quarter = W / 4
    sign = np.where(ch["demand"] < 0, -1.0, 1.0)
    need = np.abs(ch["demand"])
    # a wheel without a longitudinal demand rolls free at κ = 0 (its pure curve: a .tir file's
    # F_x at κ = 0 is no force on the car), as a locked wheel's slip its equation holds s = 0
    held = locked | (ch["demand"] == 0)
    rw = np.where(held, s, (b0 - need) / quarter)
    roll = ~held
    grad[3:, 0] = np.where(roll, b_d, 0.0) / quarter
    grad[3:, zcols] = np.where(roll[:, None], b_z, 0.0) / quarter
    grad[3:, 2] = np.where(roll, -sign * dd_b, 0.0) / quarter
    grad[WHEEL_ROWS, WHEEL_ROWS] = np.where(roll, ds[0] / quarter, 1.0)
    scale = np.array([W, W, W * L, 1.0, 1.0, 1.0, 1.0])[:, None]
    r = np.concatenate([np.array([r42, r43, r44]), rw]) / scale
    grad[:3] /= scale[:3, :, None]
    pieces = {
        "da": da,
        "df": df,
        "ds": ds,
        "d_fz": d_fz,
        "dd_b": dd_b,
        "sign": sign,
        "brk_z": brk_z,
        "d_drag_f": d_drag_f,
        "d_drag_r": d_drag_r,
        "d_air": d_air,
        "d_thrust": (d_thrust_f, d_thrust_r),
        "c_n": c_n,
        "gains": (gain_f, gain_r),
    }
    extras = {"chain": ch, "b": b0, "y": y0, "b_s": ds[0], "r_m": grad[:, 8], "pieces": pieces}
    return r, grad[:, :8].transpose(2, 0, 1), extras


def _put_pieces(into, where, source, pick) -> None:
    """In place: the slope pieces (:func:`residuals_and_jacobian`) of the states ``where`` from ``source``'s
    ``pick`` (nested tuples of arrays, states last)."""

    def put(a, b):
        if isinstance(a, tuple):
            for x, y in zip(a, b, strict=True):
                put(x, y)
        elif isinstance(a, list):
            for x, y in zip(a, b, strict=True):
                put(x, y)
        elif isinstance(a, np.ndarray) and a.ndim:
            a[..., where] = b[..., pick]

    for key in into:
        put(into[key], source[key])


def _axle_slopes(car: Car, ch, locked, p):
    """(2, N): each axle's slope along the solution, k = dS/dα_eff as n grows (the slope of its
    ψ–α curve as LR 314 draws it, each point at its own loads and braking forces), with the
    body's δ and β held: the required side force grows at r = dS_req/dn (eqs 42–44 solved for S_F, S_R and B at the
    state's δ, β), the tyres' at ∂S/∂n at a fixed slip angle (their loads and demands moving
    with n, each rolling wheel's slip following its demand), so the slip angle grows at
    dα/dn = (r − ∂S/∂n)/(∂S/∂α) and, with the steer effects Δ, dα_eff/dn = dα/dn + dΔ/dn:
    k = r/(dα_eff/dn). Per wheel from the partials of :func:`vdyn.physics.tires.wheel.partials`
    (a rolling wheel's slip s keeps b(s) = |demand|: ds = (d|d| − b_α dα − b_F dF_z)/b_s)."""
    W, a, bb = car.weight, car.a, car.b
    cd, sd, cb, sb = ch["cd"], ch["sd"], ch["cb"], ch["sb"]
    da, df, ds = p["da"], p["df"], p["ds"]
    roll = ~locked
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(roll & (ch["demand"] != 0), 1.0 / ds[0], 0.0)  # a free wheel's slip stays at 0
        y_alpha = da[1] - ds[1] * da[0] * inv  # at fixed load and demand
        y_load = df[1] - ds[1] * df[0] * inv
        y_need = ds[1] * inv
    # the required forces: M·(S_F, S_R, B)' = rhs, differentiated in n at fixed δ, β
    dd_b = np.where(roll, p["dd_b"], 0.0)
    beta_f, beta_r = dd_b[0] + dd_b[1], dd_b[2] + dd_b[3]
    lock_n = np.where(locked, p["brk_z"][:, 1], 0.0)
    front_n = lock_n[0] + lock_n[1] + p["d_drag_f"][1]
    rear_n = lock_n[2] + lock_n[3] + p["d_drag_r"][1]
    air_n = p["d_air"][1]
    x_n, y_n = -W * sb, W * cb
    yaw_n = (car.yaw_inertia or 0.0) * ch["m"] * G0 * p["c_n"]
    rhs = -np.array(
        [
            front_n * cd + rear_n + air_n * cb - x_n,
            -front_n * sd - y_n + air_n * sb,
            a * front_n * sd - yaw_n,
        ]
    )
    size = cd.size
    mat = np.empty((size, 3, 3))
    mat[:, 0, 0], mat[:, 0, 1], mat[:, 0, 2] = sd, 0.0, cd * beta_f + beta_r
    mat[:, 1, 0], mat[:, 1, 1], mat[:, 1, 2] = cd, 1.0, -sd * beta_f
    mat[:, 2, 0], mat[:, 2, 1], mat[:, 2, 2] = -a * cd, bb, a * sd * beta_f
    if not car.drive:  # B = 0: S_F, S_R from eqs 43 and 44
        mat[:, 0] = 0.0
        mat[:, 0, 2] = 1.0
        rhs = rhs.copy()
        rhs[0] = 0.0
    rate = _solve_linear(mat, rhs.T).T
    need_n = p["sign"] * np.where(roll, p["dd_b"], 0.0) * rate[2]
    out = np.empty((2, size))
    for k, wheels in enumerate(((0, 1), (2, 3))):
        partial_alpha = y_alpha[wheels[0]] + y_alpha[wheels[1]]
        partial_n = sum(y_load[w] * p["d_fz"][w, 1] + y_need[w] * need_n[w] for w in wheels) - p["d_thrust"][k][1]
        required = rate[k]
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha_rate = (required - partial_n) / partial_alpha + p["gains"][k] * G0 * cb
            out[k] = required / alpha_rate
    return out


def residuals(car: Car, path: Path, m, X, locked):
    """The residuals of :func:`residuals_and_jacobian` alone, without partials (a line search's).

    Parameters
    ----------
    car : Car
        The car (SI).
    path : Path
        The turn: its radius (m) or speed (m/s).
    m : ndarray, shape (N,)
        Decelerations (in g).
    X : ndarray, shape (8, N)
        The states (δ, β in rad, B in N, the braking slips s_0 … s_3, the level n in g).
    locked : ndarray of bool, shape (4, N)
        The locked wheels (:data:`WHEELS`).

    Returns
    -------
    ndarray, shape (7, N)
        Eqs 42–44 and the wheels' equations as :func:`residuals_and_jacobian`'s R (eqs 42, 43
        per unit of the weight, eq. 44 per unit of W·L, the wheels' per unit of W/4)."""
    W, a, bb, L = car.weight, car.a, car.b, car.wheelbase
    s = X[3:7]
    ch = _chain(car, path, m, X[7], X[0], X[1], X[2])
    b0, y0 = _wheel_forces(car, s, ch["alpha"], ch["fz"], locked, derivatives=False)
    brk = np.where(locked, b0, ch["demand"]) if locked.any() else ch["demand"]
    bf, br = brk[0] + brk[1], brk[2] + brk[3]
    sf, sr = y0[0] + y0[1] - ch["thrust_f"], y0[2] + y0[3] - ch["thrust_r"]
    cd, sd, cb, sb = ch["cd"], ch["sd"], ch["cb"], ch["sb"]
    front_l = bf + ch["d_front"]
    if car.drive:
        r42 = (front_l * cd + sf * sd + br + ch["d_rear"] + ch["d_air"] * cb - ch["x_force"]) / W
    else:
        r42 = X[2] / W
    r43 = (sf * cd + sr - front_l * sd - ch["y_force"] + ch["d_air"] * sb) / W
    r44 = (bb * sr - a * sf * cd + a * front_l * sd - ch["yaw"]) / (W * L)
    held = locked | (ch["demand"] == 0)
    rw = np.where(held, s, (b0 - np.abs(ch["demand"])) / (W / 4))
    return np.concatenate([np.array([r42, r43, r44]), rw])


def _pin_gradient(car: Car, path: Path, kind, along_m):
    """(N, 8): the gradient of each state's pinned coordinate (:data:`PIN_LEVEL` …) in X, whose
    X[7] is the search parameter (m where ``along_m``, else n): constant in X."""
    size = kind.size
    grad = np.zeros((size, 8))
    dc = np.zeros(size) if path.speed is None else np.where(along_m, 0.0, G0 / path.speed**2)
    grad[kind == PIN_LEVEL, 7] = 1.0
    f = kind == PIN_FRONT
    grad[f, 0], grad[f, 1], grad[f, 7] = 1.0, 1.0, -car.a * dc[f]
    r = kind == PIN_REAR
    grad[r, 1], grad[r, 7] = 1.0, car.b * dc[r]
    for w in range(4):
        grad[kind == PIN_SLIP + w, 3 + w] = 1.0
    return grad


def _pin_value(car: Car, path: Path, X, kind, along_m):
    """(N,): each state's pinned coordinate: its parameter, an axle's effective slip angle
    (δ + β − a/ρ, β + b/ρ) or a wheel's slip."""
    if (kind == PIN_LEVEL).all():  # (the states of given parameters: most solves)
        return X[7].copy()
    n = np.where(along_m, 0.0, X[7])
    c = path.curvature(n)
    out = X[7].copy()
    f, r = kind == PIN_FRONT, kind == PIN_REAR
    out[f] = (X[0] + X[1] - car.a * c)[f]
    out[r] = (X[1] + car.b * c)[r]
    slip = kind >= PIN_SLIP
    if slip.any():
        out[slip] = X[kind[slip] - PIN_SLIP + 3, np.nonzero(slip)[0]]
    return out


def _pin_row(car: Car, path: Path, X, kind, value, along_m):
    """The pin's residual (N,) and gradient (N, 8) (:data:`PIN_LEVEL` …); X[7] is the
    search parameter (m where ``along_m``, else n)."""
    return _pin_value(car, path, X, kind, along_m) - value, _pin_gradient(car, path, kind, along_m)


def coordinate(car: Car, path: Path, states, kind):
    """The value of each state's coordinate ``kind`` (:data:`PIN_FRONT` …) and its rate along the
    state's tangent, dζ/dp (p the state's search parameter)."""
    return coordinate_of(car, path, states.X, states.along_m, states.tangent, kind)


def coordinate_of(car: Car, path: Path, X, along_m, tangent, kind):
    """:func:`coordinate` of the states X (8, N) with their ``along_m`` and ``tangent`` (8, N)."""
    value, grad = _pin_row(car, path, X, kind, np.zeros(X.shape[1]), along_m)
    return value, np.einsum("nk,kn->n", grad, tangent)


def _solve_linear(jac, rhs):
    """J⁻¹·rhs for every state (N, k, k), (N, k); NaN where J is singular (those solved one by
    one, the others together)."""
    try:
        return np.linalg.solve(jac, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan)
        for i in range(rhs.shape[0]):
            try:
                out[i] = np.linalg.solve(jac[i], rhs[i])
            except np.linalg.LinAlgError:
                pass
        return out


# ---- a batch of states ---------------------------------------------------------------------


def first_guess(car: Car, path: Path, m, n):
    """X (8, N): the paper's first approximation (eqs 45–55: δ = β = 0, the tyres linear at
    their static loads), δ and β then from the slip angles (eqs 56–57), each wheel's slip from
    its slip stiffness."""
    m, n = np.broadcast_arrays(np.asarray(m, dtype=float), np.asarray(n, dtype=float))
    W, L = car.weight, car.wheelbase
    c = path.curvature(n)
    side_f = car.b * n * W / L + (car.yaw_inertia or 0.0) * m * G0 * c / L
    side_r = n * W - side_f
    stiff_f = 2 * float(np.ravel(car.front.stiffness(np.array([car.front_static / 2])))[0])
    stiff_r = 2 * float(np.ravel(car.rear.stiffness(np.array([car.rear_static / 2])))[0])
    beta = side_r / stiff_r - car.b * c
    delta = side_f / stiff_f + car.a * c - beta
    brake = m * W - car.rolling * W - car.aero * path.speed_squared(n) if car.drive else np.zeros(n.shape)
    ch = _chain(car, path, m, n, delta, beta, brake)
    s = [np.minimum(np.abs(ch["demand"][w]) / wheel.stiffness(ch["fz"][w]), 0.3) for w, wheel in enumerate(car.wheels)]
    return np.stack([delta, beta, brake, *s, n])


@dataclass
class States:
    """Solved states (every array's last axis: the states): decelerations ``m``, the unknowns
    X = (δ, β, B, s_0 … s_3, p) with p the search parameter (m where ``along_m``, else the
    level n), which wheels are ``locked`` or ``spinning`` (a driven wheel that cannot carry
    its drive), whether the equations are ``solved`` and every rolling wheel is on its
    ``rising`` branch, and what the limits need (module docstring): the chain and wheel
    forces, each wheel's braking slope ∂b/∂s, the branch ``tangent`` dX/dζ (ζ the pinned
    coordinate: p for states of given parameters), the slopes along the solution
    k = dS/dα (2, N) and eq. 33's margin, normalised to [−1, 1]."""

    m: np.ndarray
    X: np.ndarray
    along_m: np.ndarray
    locked: np.ndarray
    spinning: np.ndarray
    solved: np.ndarray
    rising: np.ndarray
    chain: dict
    b: np.ndarray
    y: np.ndarray
    brake_slope: np.ndarray
    tangent: np.ndarray
    slopes: np.ndarray
    margin: np.ndarray  # eq. 33 in the axles' compliances, per its own scale (in [−1, 1]): > 0 stable

    def take(self, pick) -> States:
        """The states ``pick`` (an index array or mask over the states)."""
        out: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            v = getattr(self, name)
            out[name] = {k: u[..., pick] for k, u in v.items()} if isinstance(v, dict) else v[..., pick]
        return States(**out)

    def put(self, pick, other: States) -> None:
        """In place: the states ``pick`` become ``other``'s."""
        for name in self.__dataclass_fields__:
            v, u = getattr(self, name), getattr(other, name)
            if isinstance(v, dict):
                for k in v:
                    v[k][..., pick] = u[k]
            else:
                v[..., pick] = u

    @staticmethod
    def join(parts: list[States]) -> States:
        """The states of ``parts`` in order."""
        out: dict[str, Any] = {}
        for name in States.__dataclass_fields__:
            v = [getattr(p, name) for p in parts]
            if isinstance(v[0], dict):
                out[name] = {k: np.concatenate([u[k] for u in v], axis=-1) for k in v[0]}
            else:
                out[name] = np.concatenate(v, axis=-1)
        return States(**out)

    @property
    def n(self):
        """The cornering levels (in g)."""
        return self.chain["n"]

    @property
    def parameter(self):
        """Each state's search parameter (m or n, in g)."""
        return self.X[7]

    @property
    def size(self) -> int:
        return int(self.m.size)

    @property
    def exists(self) -> np.ndarray:
        """The equations are solved with every rolling wheel on its rising branch and no
        driven wheel spinning: "the required sideways force can be obtained"."""
        angles = np.maximum(np.abs(self.X[:2]).max(axis=0), np.abs(self.chain["alpha"]).max(axis=0))
        return self.solved & self.rising & ~self.spinning.any(axis=0) & (angles <= MAX_ANGLE)

    @property
    def feasible(self) -> np.ndarray:
        """The car holds the path under control (module docstring)."""
        both = (self.locked[0] & self.locked[1]) | (self.locked[2] & self.locked[3])
        with np.errstate(invalid="ignore"):
            return self.exists & ~both & (self.slopes[0] > 0) & (self.slopes[1] > 0) & (self.margin > 0)

    @property
    def failure(self) -> np.ndarray:
        """Why each state is not controllable: "plough" (front slope ≤ 0, both front wheels
        locked, a front driven wheel spinning), "spin" (the same at the rear, or eq. 33 fails),
        "none" (no state), "" where it is controllable."""
        out = np.full(self.m.shape, "", dtype=object)
        with np.errstate(invalid="ignore"):
            out = np.where(~(self.margin > 0), "spin", out)
            out = np.where(~(self.slopes[1] > 0), "spin", out)
            out = np.where(~(self.slopes[0] > 0), "plough", out)
            out = np.where((self.locked[2] & self.locked[3]) | self.spinning[2:].any(axis=0), "spin", out)
            out = np.where((self.locked[0] & self.locked[1]) | self.spinning[:2].any(axis=0), "plough", out)
        return np.where(self.exists | (self.solved & self.rising & self.spinning.any(axis=0)), out, "none")

    # ---- what the rows report
    @property
    def delta(self):
        return self.X[0]

    @property
    def beta_iso(self):
        """Body slip in ISO 8855 (positive at low speed: b/ρ − α_R): the paper's β negated."""
        return -self.X[1]

    @property
    def alpha_front(self):
        return self.chain["alpha"][0]

    @property
    def alpha_rear(self):
        return self.chain["alpha"][2]

    @property
    def alpha_effective(self):
        """(2, N): the axles' effective slip angles α + Δ (δ + β − a/ρ, β + b/ρ)."""
        return np.stack([self.chain["eff_f"], self.chain["eff_r"]])

    @property
    def loads(self):
        return self.chain["fz"]

    @property
    def braking(self):
        """The wheels' braking forces (4, N; negative: drive)."""
        return _longitudinal(self.chain, self.b, self.locked)

    @property
    def bfc(self):
        """Braking-force coefficients b_i/F_z,i (negative: drive), per wheel (4, N)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.loads > 0, self.braking / self.loads, 0.0)

    @property
    def side_forces(self):
        """(S_F, S_R) (N)."""
        _, _, sf, sr = _axles(self.chain, self.braking, self.y)
        return sf, sr

    @property
    def speed_squared(self):
        return self.chain["speed_squared"]


def _split(along_m, m, X):
    """(m, n) of states whose search parameter X[7] is m where ``along_m``, else n; the other
    is ``m`` (deceleration) or the fixed level kept in ``fixed_n`` by the caller."""
    return np.where(along_m, X[7], m), np.where(along_m, m, X[7])


def _newton(car: Car, path: Path, other, X, locked, kind, value, along_m):
    """Newton's method on the states (flat, N), each with its lock pattern and pin; X[7] is
    each state's search parameter (m where ``along_m``, else n) and ``other`` the fixed one.
    A full step is taken where the largest residual falls; else it is halved (at most three
    times, the residuals alone evaluated; the states each halving accepts linearised together
    after the last), slips kept in range. A state that cannot descend,
    or that needs two slow steps in a row (halved, or gaining less than half), has no
    solution near (the search beyond a fold, a wheel past its peak). Returns (X, solved,
    J (N, 8, 8), extras)."""
    size = X.shape[1]
    pin_grad = _pin_gradient(car, path, kind, along_m)
    ends = np.array([w.slip_end for w in car.wheels])[:, None]
    floor = np.array([-0.05 if w.tir else 0.0 for w in car.wheels])[:, None]

    def split(idx, Xi):
        mm, nn = _split(along_m[idx], other[idx], Xi)
        Xn = Xi.copy()
        Xn[7] = nn
        return mm, nn, Xn

    def evaluate(idx, Xi):
        mm, nn, Xn = split(idx, Xi)
        r, jac7, ex = residuals_and_jacobian(car, path, mm, Xn, locked[:, idx])
        am = along_m[idx]
        if am.any():
            jac7[am, :, 7] = ex["r_m"][:, am].T
        p = _pin_value(car, path, Xi, kind[idx], am) - value[idx]
        grad = pin_grad[idx]
        jac = np.concatenate([jac7, grad[:, None, :]], axis=1)
        res = np.concatenate([r, p[None]], axis=0)
        ex["chain"]["n"] = nn
        return res, jac, np.maximum(np.max(np.abs(r), axis=0), np.abs(p)), ex

    def residual_norm(idx, Xi):
        mm, _, Xn = split(idx, Xi)
        r = residuals(car, path, mm, Xn, locked[:, idx])
        p = _pin_value(car, path, Xi, kind[idx], along_m[idx]) - value[idx]
        return np.maximum(np.max(np.abs(r), axis=0), np.abs(p))

    def accept(g_idx, good, trial, r2, jac2, n2, ex2):
        nonlocal ex
        if g_idx.size == 0:
            return
        if g_idx.size == size:  # every state moves: the new evaluation as it is
            X[:], res[:], jac[:], norm[:] = trial, r2, jac2, n2
            ex = ex2
            return
        if good.all():  # every state evaluated moves: no selection (the same values)
            good = slice(None)
        X[:, g_idx], res[:, g_idx], jac[g_idx], norm[g_idx] = trial[:, good], r2[:, good], jac2[good], n2[good]
        for k, v in ex2["chain"].items():
            ex["chain"][k][..., g_idx] = v[..., good]
        for k in ("b", "y", "b_s", "r_m"):
            ex[k][..., g_idx] = ex2[k][..., good]
        _put_pieces(ex["pieces"], g_idx, ex2["pieces"], good)

    res, jac, norm, ex = evaluate(np.arange(size), X)
    solved = norm <= TOLERANCE
    live = ~solved & np.isfinite(norm)
    slow = np.zeros(size, dtype=int)
    for _ in range(ITERATIONS):
        idx = np.nonzero(live)[0]
        if idx.size == 0:
            break
        step = -_solve_linear(jac[idx], res[:, idx].T).T
        finite = np.isfinite(step).all(axis=0)
        trial = X[:, idx] + np.where(finite, step, 0.0)
        trial[3:7] = np.clip(trial[3:7], floor, ends)
        r2, jac2, n2, ex2 = evaluate(idx, trial)
        before = norm[idx].copy()
        good = finite & np.isfinite(n2) & (n2 < before)
        accept(idx[good], good, trial, r2, jac2, n2, ex2)
        # backtracking where the full step did not descend: halved steps, residuals alone
        back = np.nonzero(finite & ~good)[0]
        lam = 1.0
        found = np.zeros(idx.size, dtype=bool)
        takes, points = [], []  # the halved steps accepted, linearised together after the attempts
        for _attempt in range(3):
            if back.size == 0:
                break
            lam *= 0.5
            at = idx[back]
            t2 = X[:, at] + lam * step[:, back]
            t2[3:7] = np.clip(t2[3:7], floor, ends)
            n3 = residual_norm(at, t2)
            ok = np.isfinite(n3) & (n3 < before[back] * (1 - 1e-4 * lam))
            if ok.any():
                takes.append(back[ok])
                points.append(t2[:, ok])
                found[back[ok]] = True
            back = back[~ok]
        if takes:
            take, t4 = (takes[0], points[0]) if len(takes) == 1 else (np.concatenate(takes), np.hstack(points))
            r4, jac4, n4, ex4 = evaluate(idx[take], t4)
            accept(idx[take], np.ones(take.size, dtype=bool), t4, r4, jac4, n4, ex4)
        moved = good | found
        # slow: a damped step, or one that gained less than half (a solution converges fast)
        slow[idx] = np.where(moved & (found | (norm[idx] > 0.5 * before)), slow[idx] + 1, 0)
        solved[idx] = norm[idx] <= TOLERANCE
        live[idx] = moved & ~solved[idx] & (slow[idx] < 2)
    return X, solved, jac, ex


def solve(
    car: Car,
    path: Path,
    m,
    n=None,
    start=None,
    kind=None,
    value=None,
    along_m=None,
    patterns=True,
    free=None,
    locked=None,
    axle_locks=True,
):
    """The states at decelerations ``m`` and cornering levels ``n`` (in g; flat arrays of one
    size) — or, with ``kind``/``value``, where the pinned coordinate has the value (the search
    parameter then an unknown: :data:`PIN_FRONT`, :data:`PIN_REAR`, :data:`PIN_SLIP` + wheel)
    — each from ``start`` (X (8, N), e.g. a nearby state moved along its tangent by the
    caller) or from the paper's first approximation (:func:`first_guess`). ``along_m``: the
    states whose search parameter X[7] is m (at the level ``n``), else n (at ``m``).

    Every state starts with every wheel rolling; where the equations have no solution with
    the wheels that cannot roll there rolling, those are locked and the state solved again
    (module docstring: the fewest locked wheels); ``patterns`` False (per state, or for all)
    keeps the wheels as they start. ``free``: a wheel per state (or −1) exempt from the rising-branch check (a
    search through its lock); ``locked`` (4, N): the wheels locked from the start.
    ``axle_locks`` False: a state that would need both wheels of an axle locked is left
    unsolved (such a state has no control, and the limit searches count it as no state on
    their branch, :func:`vdyn.physics.envelope_limits.first_failure`)."""
    m = np.asarray(m, dtype=float).ravel()
    n = np.asarray(n, dtype=float).ravel() if n is not None else None
    size = m.size if start is None else np.shape(start)[1]
    m = np.broadcast_to(m, (size,)).copy()
    along_m = np.zeros(size, dtype=bool) if along_m is None else np.broadcast_to(along_m, (size,)).copy()
    n_fixed = np.broadcast_to(n, (size,)).copy() if n is not None else None
    if start is None:
        X = first_guess(car, path, m, n_fixed)
    else:
        X = np.array(start, dtype=float)
    other = np.where(along_m, n_fixed if n_fixed is not None else 0.0, m)
    if kind is None:
        kind = np.full(size, PIN_LEVEL)
        value = np.where(along_m, m, n_fixed)
    kind = np.asarray(kind)
    value = np.asarray(value, dtype=float)
    if (kind == PIN_LEVEL).any():
        X[7] = np.where(kind == PIN_LEVEL, value, X[7])
    free = np.full(size, -1) if free is None else np.asarray(free)
    spinning = np.zeros((4, size), dtype=bool)
    patterns = np.broadcast_to(np.asarray(patterns, dtype=bool), (size,))
    guessed = start is None and locked is None and car.drive
    locked = np.zeros((4, size), dtype=bool) if locked is None else np.array(locked, dtype=bool)
    if guessed:  # from the first approximation: the wheels that cannot roll there locked at once
        first = X.copy()
        predicted = _cannot_roll(car, path, m, n_fixed, X, np.ones(size, dtype=bool))
        if not axle_locks:  # (a prediction of both wheels of an axle locked: grown from rolling, then refused)
            predicted &= ~((predicted[0] & predicted[1]) | (predicted[2] & predicted[3]))
        locked |= predicted & patterns
        spinning |= locked & (_chain(car, path, m, X[7], X[0], X[1], X[2])["demand"] < 0)
    X, solved, jac, ex = _newton(car, path, other, X, locked, kind, value, along_m)
    rising = _rising(car, ex["chain"], X[3:7], locked, free)
    for _ in range(3 if patterns.any() else 0):
        bad = np.nonzero(~(solved & rising) & patterns)[0]
        if bad.size == 0:
            break
        ch = ex["chain"]
        need = np.abs(ch["demand"][:, bad])
        cannot = np.zeros((4, bad.size), dtype=bool)
        # a wheel that cannot roll ends its Newton short of its demand near or past its peak
        stiff = np.stack([wheel.stiffness(ch["fz"][w][bad]) for w, wheel in enumerate(car.wheels)])
        short = (ex["b"][:, bad] < need * (1 - 1e-9)) & (ex["b_s"][:, bad] < 0.2 * stiff)
        rolling = ~locked[:, bad] & (need > 0) & (short | ~rising[bad])
        tops = _peaks(
            car,
            [ch["alpha"][w][bad[rolling[w]]] for w in range(4)],
            [ch["fz"][w][bad[rolling[w]]] for w in range(4)],
            [np.minimum(X[3 + w, bad[rolling[w]]], 0.5) for w in range(4)],
            [need[w][rolling[w]] for w in range(4)],
        )
        for w in range(4):
            cannot[w, rolling[w]] = need[w][rolling[w]] > tops[w]
        grow = cannot.any(axis=0)
        if not axle_locks:
            after = locked[:, bad] | cannot
            grow &= ~((after[0] & after[1]) | (after[2] & after[3]))
        if not grow.any():
            break
        pick = bad[grow]
        locked[:, pick] |= cannot[:, grow]
        spinning[:, pick] |= cannot[:, grow] & (ch["demand"][:, pick] < 0)
        sub = _newton(car, path, other[pick], X[:, pick], locked[:, pick], kind[pick], value[pick], along_m[pick])
        X[:, pick], solved[pick], jac[pick] = sub[0], sub[1], sub[2]
        for k, v in sub[3]["chain"].items():
            ex["chain"][k][..., pick] = v
        for k in ("b", "y", "b_s", "r_m"):
            ex[k][..., pick] = sub[3][k]
        _put_pieces(ex["pieces"], pick, sub[3]["pieces"], slice(None))
        rising[pick] = _rising(car, sub[3]["chain"], sub[0][3:7], locked[:, pick], free[pick])
    m_out = np.where(along_m, X[7], m)
    out = _finish(car, path, m_out, X, along_m, locked, spinning, solved, rising, jac, ex)
    if guessed and locked.any():
        # a wheel locked from the first approximation that could roll at the state reached: that
        # state solved again with every wheel rolling first (the fewest locked wheels)
        mm, nn = _split(along_m, other, X)
        # (and a state not solved with them locked: solved again the same way)
        could = locked & solved & ~_cannot_roll(car, path, mm, nn, X, solved)
        redo = np.nonzero(could.any(axis=0) | (locked.any(axis=0) & ~solved))[0]
        if redo.size:
            again = solve(
                car,
                path,
                m[redo],
                None if n_fixed is None else n_fixed[redo],
                start=first[:, redo],
                kind=kind[redo],
                value=value[redo],
                along_m=along_m[redo],
                free=free[redo],
                axle_locks=axle_locks,
            )
            out.put(redo, again)
    return out


def _cannot_roll(car: Car, path: Path, m, n, X, where):
    """(4, N): the wheels with a longitudinal demand above the largest braking force their tyres
    give at the slip angles and loads of the states X (at ``where``; False elsewhere)."""
    ch = _chain(car, path, m, X[7] if n is None else n, X[0], X[1], X[2])
    need = np.abs(ch["demand"])
    out = np.zeros(need.shape, dtype=bool)
    at = [np.nonzero(where & (need[w] > 0))[0] for w in range(4)]
    tops = _peaks(
        car,
        [ch["alpha"][w][at[w]] for w in range(4)],
        [ch["fz"][w][at[w]] for w in range(4)],
        None,
        [need[w][at[w]] for w in range(4)],
    )
    for w in range(4):
        out[w, at[w]] = need[w][at[w]] > tops[w]
    return out


def _peaks(car: Car, alpha, fz, start, need):
    """Per wheel (lists of four flat arrays), :func:`vdyn.physics.tires.wheel.peak_braking`'s
    largest braking force (N): the wheels of a similarity tyre's set in one search (their
    entries independent: the same values as one search per wheel), a ``.tir`` file's wheels one
    by one (each its own side). ``start`` None: the march from free rolling."""
    out = [np.empty(0)] * 4
    for rows, group in _groups(car):
        parts = [rows] if not group.tir else [[w] for w in rows]
        for ws in parts:
            sizes = [alpha[w].size for w in ws]
            if sum(sizes) == 0:
                continue
            wheel = car.wheels[ws[0]]
            top, _ = peak_braking(
                wheel,
                np.concatenate([alpha[w] for w in ws]),
                np.concatenate([fz[w] for w in ws]),
                None if start is None else np.concatenate([start[w] for w in ws]),
                need=None if need is None else np.concatenate([need[w] for w in ws]),
            )
            for w, piece in zip(ws, np.split(top, np.cumsum(sizes)[:-1]), strict=True):
                out[w] = piece
    return out


def _finish(car, path, m, X, along_m, locked, spinning, solved, rising, jac, ex) -> States:
    """The branch tangent and eq. 33's margin of solved states (their slopes: :func:`_axle_slopes`)."""
    size = X.shape[1]
    unit = np.zeros((size, 8))
    unit[:, 7] = 1.0
    tangent = _solve_linear(jac, unit).T  # dX/dζ: J·v = e_pin
    k_f, k_r = _axle_slopes(car, ex["chain"], locked, ex["pieces"])
    ref_f, ref_r = car.stiffness_refs
    # a slope within rounding of zero (a tyre flat beyond its peak: k is 0 up to the noise of
    # the differences) is zero
    k_f = np.where(np.abs(k_f) < FLAT * ref_f, 0.0, k_f)
    k_r = np.where(np.abs(k_r) < FLAT * ref_r, 0.0, k_r)
    # eq. 33 in the axles' compliances c = 1/k (continuous where a slope passes through
    # infinity), per its own scale: W_f c_F − W_r c_R + g L/V² over W_f |c_F| + W_r |c_R| + g L/V²,
    # times V²/(g L) so that it is finite at V = 0; about linear near its root
    share = ex["chain"]["speed_squared"] / (G0 * car.wheelbase)
    with np.errstate(divide="ignore", invalid="ignore"):
        c_f, c_r = 1.0 / k_f, 1.0 / k_r
        lean = share * (car.front_static * c_f - car.rear_static * c_r) + 1.0
        scale = share * (car.front_static * np.abs(c_f) + car.rear_static * np.abs(c_r)) + 1.0
        margin = lean / scale
    return States(
        m=m,
        X=X,
        along_m=along_m,
        locked=locked,
        spinning=spinning,
        solved=solved,
        rising=rising,
        chain=ex["chain"],
        b=ex["b"],
        y=ex["y"],
        brake_slope=ex["b_s"],
        tangent=tangent,
        slopes=np.stack([k_f, k_r]),
        margin=margin,
    )


def _rising(car: Car, ch, s, locked, free):
    """Every rolling wheel on its rising branch: its braking force still rises at the slip and
    at the fractions :data:`RISING_CHECK` of it (a state past a first peak of b, on a second
    rise, fails this); the wheel ``free`` of each state (−1: none) is not checked."""
    ok = np.ones(s.shape[1], dtype=bool)
    fractions = np.array((1.0, *RISING_CHECK))
    h = 1e-7
    live = ~locked & (s > 1e-9) & (free[None, :] != np.arange(4)[:, None])
    if not live.any():
        return ok
    states = np.nonzero(live.any(axis=0))[0]
    for rows, group in _groups(car):  # the wheels of a tyre together, the points last
        end = np.reshape(group.slip_end, (-1, 1, 1)) if np.ndim(group.slip_end) else group.slip_end
        pts = np.minimum(s[rows][:, states, None] * fractions, end - h)
        alpha = ch["alpha"][rows][:, states, None]
        fz = ch["fz"][rows][:, states, None]
        b = group.forces(np.concatenate([pts, pts + h], axis=-1), alpha, fz)[0]
        k = fractions.size
        rises = (b[..., k:] > b[..., :k]).all(axis=-1) | ~live[rows][:, states]
        ok[states] &= rises.all(axis=0)
    return ok


def lock_events(car: Car, states: States):
    """(4, N): each rolling braked or driven wheel's distance from locking as an event (positive:
    it rolls): its braking slope ∂b/∂s over the slip stiffness, squared with its sign (about
    linear in the level near a lock at the peak of b), or, where b rises to the end of the slip
    range, the slip left to the end (linear near a lock there); +inf for a wheel that carries
    no longitudinal force or is locked."""
    out = np.full(states.locked.shape, np.inf)
    need = np.abs(states.chain["demand"])
    for w, wheel in enumerate(car.wheels):
        live = ~states.locked[w] & (need[w] > 0)
        if live.any():
            c = wheel.stiffness(states.loads[w])
            q = states.brake_slope[w] / c
            left = (wheel.slip_end - states.X[3 + w]) / wheel.slip_end
            out[w] = np.where(live, np.minimum(q * np.abs(q), left), np.inf)
    return out


def record(car: Car, states: States) -> None:
    """Record the ``.tir`` ranges the states meet (their notes)."""
    for w, wheel in enumerate(car.wheels):
        wheel.record(states.X[3 + w], states.chain["alpha"][w], states.loads[w])


def lock_margins(car: Car, states: States):
    """(4, N): each rolling braked or driven wheel's distance from locking in force, (largest
    braking force on its rising branch − its demand)/F_z (positive: it rolls); +inf where a
    wheel carries no longitudinal force or is locked."""
    out = np.full(states.locked.shape, np.inf)
    need = np.abs(states.chain["demand"])
    live = ~states.locked & (need > 0) & states.solved
    tops = _peaks(
        car,
        [states.chain["alpha"][w][live[w]] for w in range(4)],
        [states.loads[w][live[w]] for w in range(4)],
        [states.X[3 + w][live[w]] for w in range(4)],
        None,
    )
    for w in range(4):
        with np.errstate(divide="ignore", invalid="ignore"):
            out[w, live[w]] = (tops[w] - need[w][live[w]]) / np.maximum(states.loads[w][live[w]], 1e-9)
    return out


def axle_reserve(car: Car, states: States, axle: int):
    """(N,): how much more side force the axle could give at the states' wheel loads and
    longitudinal forces, per its static load (in g of ψ): its largest side force over the slip
    angle (a 0.25° scan to 30°, refined by :data:`RESERVE_STEPS` golden-section steps), each
    rolling wheel's slip following its demand (:func:`vdyn.physics.tires.wheel.rolling_slip`),
    a locked wheel sliding, less the side force it gives."""
    from vdyn.physics.tires.wheel import rolling_slip

    wheels = (0, 1) if axle == 0 else (2, 3)
    static = car.front_static if axle == 0 else car.rear_static
    thrust = states.chain["thrust_f" if axle == 0 else "thrust_r"]
    need = states.chain["demand"]

    def side(alpha):  # alpha (N, K) -> the axle's side force (N, K)
        total = np.zeros(alpha.shape)
        for w in wheels:
            wheel = car.wheels[w]
            fz = np.broadcast_to(states.loads[w][:, None], alpha.shape).ravel()
            d = np.broadcast_to(need[w][:, None], alpha.shape).ravel()
            a = alpha.ravel()
            s, rolls = rolling_slip(wheel, a, fz, d)
            y = wheel.forces(np.where(d == 0, 0.0, s), a, fz)[1]
            slid = wheel.sliding(a, fz)[1]
            locked = np.broadcast_to(states.locked[w][:, None], alpha.shape).ravel()
            total += np.where(locked | ~rolls, slid, y).reshape(alpha.shape)
        return total - thrust[:, None]

    grid = np.radians(np.arange(0.0, 30.0 + 1e-9, 0.25))[None, :] * np.ones((states.size, 1))
    values = side(grid)
    k = np.argmax(values, axis=1)
    rows = np.arange(states.size)
    lo = grid[rows, np.maximum(k - 1, 0)]
    hi = grid[rows, np.minimum(k + 1, grid.shape[1] - 1)]
    ratio = 0.5 * (np.sqrt(5.0) - 1.0)
    for _ in range(RESERVE_STEPS):
        c, d = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
        fc, fd = side(np.stack([c, d], axis=1)).T
        left = fc > fd
        lo, hi = np.where(left, lo, c), np.where(left, d, hi)
    best = np.maximum(values.max(axis=1), side(0.5 * (lo + hi)[:, None])[:, 0])
    current = states.side_forces[axle]
    return (best - current) / static
