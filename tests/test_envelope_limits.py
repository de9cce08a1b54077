"""The envelope's limits (physics/envelope_limits.py, LR 314 §4 and Fig. 13): the handling
diagram is the envelope's zero-deceleration row (the same states and code: issue 27 item 2,
issue 25 item 7), the summary agrees with the rows (issue 26 item 4), and the limits are
those of the independent reference (tests/reference_envelope.py) on a few rows here (the
whole acceptance run: tests/test_accuracy.py, ``make accuracy``)."""

from __future__ import annotations

from functools import partial

import numpy as np
import pytest

from conftest import G0, VEHICLES, cli
from reference_envelope import Reference
from vdyn.calculators.envelope import build_car
from vdyn.errors import InputError
from vdyn.physics import envelope as phys
from vdyn.physics.envelope_limits import FOLD_PIN, envelope_summary, max_cornering, max_deceleration, switch_root
from vdyn.runner import calculate, compute, parse_options
from vdyn.spec.loader import load_spec
from vdyn.vehicle import Vehicle

handling_diagram = partial(calculate, "handling-diagram")
envelope = partial(calculate, "combined-braking-envelope")
SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")
TIR = str(VEHICLES / "rrl-lr314-saloon-tir.toml")


def test_zero_deceleration_is_the_handling_diagram_on_every_bundled_car():
    compared = 0
    for path in sorted(VEHICLES.glob("*.toml")):
        spec = load_spec(str(path))
        try:
            car, _ = build_car(Vehicle.from_spec(spec), None)
        except InputError:
            continue  # the car lacks the envelope's data
        options = parse_options("combined-braking-envelope", {"decels": "0"})
        row = compute("combined-braking-envelope", spec, options, want={"rows"}).rows[0]
        hd = handling_diagram(spec, radius=45.8, levels=[0.0]).summary_si()
        assert hd["max_lateral_acceleration_g"] == row[1], path.name
        assert hd["limit_behaviour"] == row[3], path.name
        compared += 1
    assert compared == 5


@pytest.mark.parametrize("spec_path", [TIR, SALOON], ids=["tir", "magic-formula-rear-drive"])
def test_the_envelope_and_the_handling_diagram_agree_at_every_radius(spec_path):
    """Issue 25 item 7: at zero deceleration the two commands disagreed by up to 0.017 g at
    180–1000 m on the .tir saloon (0.011 g with magic-formula tyres and rear drive), both
    rippling with radius; now they are one state."""
    spec = load_spec(spec_path)
    for radius in (45.8, 100.0, 180.0, 300.0, 500.0, 750.0, 1000.0):
        hd = handling_diagram(spec, radius=radius, levels=[0.0]).summary_si()["max_lateral_acceleration_g"]
        options = parse_options("combined-braking-envelope", {"radius": radius, "decels": "0"})
        row = compute("combined-braking-envelope", spec, options, want={"rows"}).rows[0][1]
        assert hd == pytest.approx(row, abs=1e-3), radius
        assert hd == row, radius


def test_the_summary_agrees_with_its_rows_when_the_drags_exceed_the_friction(tmp_path):
    """Issue 26 item 4: at --mu 0.01 the rwd-sports template's rows had control at 0.01–0.015 g
    while the summary gave max_deceleration_g = 0 (its scan started at m = 0, where the rear
    must drive against more rolling drag than its tyres can carry)."""
    status, text, err, _ = cli("new", "--template", "rwd-sports")
    assert status == 0
    path = tmp_path / "sports.toml"
    path.write_text(text)
    result = envelope(load_spec(str(path)), mu=0.01, decels=[x * G0 for x in np.arange(0.0, 0.0301, 0.0025)])
    s = result.summary_si()
    held = [r[0] for r in result.rows if r[1] is not None]
    assert held and s["max_deceleration_g"] > 0
    assert s["max_deceleration_g"] >= max(held) - 1e-12
    # and no row beyond it has control
    beyond = [r[0] for r in result.rows if r[0] > s["max_deceleration_g"] + 1e-9]
    assert all(r[1] is None for r in result.rows if r[0] in beyond)


def test_the_summary_reuses_the_rows_of_its_grid():
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    path = phys.Path(radius=45.8)
    decels = np.round(np.arange(0.0, 0.285, 0.01), 10)
    rows = max_cornering(car, decels, path)
    assert envelope_summary(car, 45.8, rows=(decels, rows)) == envelope_summary(car, 45.8)


@pytest.mark.parametrize(
    ("name", "m"),
    [("rrl-lr314-saloon", 0.1), ("rrl-lr314-brush", 0.27)],
)
def test_a_limit_is_the_independent_reference_solutions(name, m):
    """A spin and a plough limit against the reference (scipy root on the equations written
    out again, the states followed in 0.005 g steps and bisected to 1e-9 g)."""
    car, _ = build_car(Vehicle.from_spec(load_spec(str(VEHICLES / f"{name}.toml"))), None)
    got = max_cornering(car, np.array([m]), phys.Path(radius=45.8))
    n, why = Reference(car, radius=45.8).limit(m)
    assert float(got.limit[0]) == pytest.approx(n, abs=2e-5)
    assert got.why[0] == why


def test_the_largest_deceleration_near_a_wheel_lock_is_the_references():
    # The Burckhardt car at 45.8 m loses control at n = 0 with its wheels near their locks; the
    # reference (tests/reference_envelope.py, Reference(car, radius=45.8).max_deceleration(),
    # about a minute: the states followed in small steps and bisected to 1e-9 g) prints
    # 0.7911888385 g. A search step stretched past its prediction there landed on another
    # solution beyond the first failure (0.7911904 g).
    car, _ = build_car(Vehicle.from_spec(load_spec(str(VEHICLES / "rrl-lr314-burckhardt.toml"))), None)
    m, _ = max_deceleration(car, phys.Path(radius=45.8))
    assert m == pytest.approx(0.7911888385, abs=5e-7)


def _branch_ploughs(car, path, m, z, X, kind, locked, step=2e-4, smallest=1e-11):
    """A deliberately simple label of the deceleration ``m`` for the spin-to-plough test: the
    branch followed upward in the fold's coordinate ζ from (m, ζ) (pinned solves, steps of at
    most ``step``, halved until each step continues the last state's branch: the trapezoid rule
    holds for n over the step, and the states at a quarter, half and three quarters of it exist
    and lie near the chord) ploughs (True) if dn/dζ reaches zero while eq. 33's margin holds,
    and spins (False) if the margin fails first or the branch cannot be continued (ζ turns)."""

    def pinned(at, value, start):
        return phys.solve(
            car,
            path,
            np.array([m]),
            np.zeros(1),
            start=start,
            kind=np.array([kind]),
            value=np.array([value]),
            patterns=False,
            locked=locked,
            axle_locks=False,
        )

    st = pinned(m, z, X)
    assert st.exists[0] and st.tangent[7, 0] > 0 and st.margin[0] > 0
    X, n, g, h = st.X.copy(), st.n[0], st.tangent[7, 0], step
    while h > smallest:
        new = pinned(m, z + h, X + st.tangent * h)
        ok = bool(new.exists[0])
        if ok:
            dn, g_new = new.n[0] - n, new.tangent[7, 0]
            ok = abs(dn - 0.5 * (g + g_new) * h) <= 0.025 * (abs(g) + abs(g_new)) * h + 1e-14
        if ok:
            bound = 0.25 * abs(g - g_new) * h + 0.05 * abs(dn) + 1e-13
            for u in (0.25, 0.5, 0.75):
                q = pinned(m, z + u * h, X + st.tangent * u * h)
                ok = ok and bool(q.exists[0]) and abs(q.n[0] - (n + u * dn)) <= bound
        if not ok:
            h *= 0.5
            continue
        st, z, X, n, g = new, z + h, new.X.copy(), new.n[0], new.tangent[7, 0]
        if not st.margin[0] > 0:
            return False
        if g <= 0:
            return True
        h = min(1.5 * h, step)
    return False


def test_spin_to_plough_is_where_the_branch_starts_to_fold():
    """Issue 27 item 4: the change from spin to plough was a bisection of the searches' labels
    (126 limit searches a summary), whose labels flicker within about 1e-4 g of the change
    (saloon at 45.8 m: 0.1737146 g). It is now the root of its own event, where the branch's
    fold at the front appears (switch_root). Against a deliberately simple label — the branch
    followed in small steps, plough if it folds before eq. 33 fails — 2e-7 g below the root
    the car spins, 2e-7 g above it ploughs (the label bisected to 1e-9 g that way: 0.1737852646,
    the root 0.1737852601; with steps of 5e-5: 0.1737852603)."""
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    path = phys.Path(radius=45.8)
    grid = np.array([0.17, 0.18])
    limits = max_cornering(car, grid, path)
    assert list(limits.why) == ["spin", "plough"]
    root = switch_root(car, path, limits, grid, 1)
    assert root is not None
    summary = envelope_summary(car, 45.8)
    assert summary.spin_to_plough_deceleration == root
    kind = FOLD_PIN[int(limits.event[1])]
    fold = limits.state.take(np.array([1]))
    z = float(phys.coordinate(car, path, fold, np.array([kind]))[0][0]) - 0.003
    label = partial(_branch_ploughs, car, path, z=z, X=fold.X.copy(), kind=kind, locked=fold.locked.copy())
    assert not label(root - 2e-7)
    assert label(root + 2e-7)


def test_a_wheel_locked_on_the_way_is_crossed_only_at_its_lock():
    """Issue 27: a step of the search that landed on a state with a wheel newly locked and
    control was taken as the new low end, the branch between unchecked. On the .tir saloon at
    45.8 m the first step from n = 0 (0.2925 g) found the rear inner wheel locked, and eq.
    33's margin, failing on the rolling branch before that lock, was never seen: at m = 0.70
    the limit was 0.380285 g plough, at 0.75 0.329860 g plough, and the summary's spin to
    plough 0.690001 g. The reference's limits (tests/reference_envelope.py,
    ``Reference(car, radius=45.8).limit(m)``, about a minute each): 0.70: 0.2870349652 spin,
    0.75: 0.2374549125 spin; spin, too, at 0.63, 0.65, 0.71, 0.72, 0.78, 0.84, 0.90 and 0.94,
    where the search gave plough at 0.70–0.78 and 0.84–0.94."""
    car, _ = build_car(Vehicle.from_spec(load_spec(TIR)), None)
    got = max_cornering(car, np.array([0.70, 0.75]), phys.Path(radius=45.8))
    assert got.limit == pytest.approx([0.2870349652, 0.2374549125], abs=2e-8)
    assert list(got.why) == ["spin", "spin"]
    assert envelope_summary(car, 45.8).spin_to_plough_deceleration is None


def test_the_margin_failing_just_before_a_lock_ends_the_limit_with_downforce():
    """The same on the F1 car at 45.8 m and m = 0.90 (its downforce is not in the reference):
    the states followed from n = 0 in steps of 0.002 g (each solved from the last, the fewest
    locked wheels) keep every wheel rolling and control to 1.202 g, lose eq. 33's margin at
    1.204 g (spin, margin -0.003), regain it at 1.214 g and lock the rear inner wheel at
    1.216 g; the search jumped over the window to 1.535 g plough."""
    car, _ = build_car(Vehicle.from_spec(load_spec(str(VEHICLES / "tumftm-f1-2017.toml"))), None)
    got = max_cornering(car, np.array([0.90]), phys.Path(radius=45.8))
    assert 1.202 < float(got.limit[0]) < 1.204
    assert got.why[0] == "spin"
