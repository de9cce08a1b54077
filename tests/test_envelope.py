"""Combined slip and the braking-in-a-turn envelope (Harris & Riley, RRL LR 314 §4, app. 6.4)."""

from __future__ import annotations

import math
from functools import partial

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import G0, VEHICLES
from vdyn.calculators.envelope import build_car
from vdyn.calculators.handling import handling_model
from vdyn.commands import calculate
from vdyn.errors import InputError
from vdyn.physics import envelope as phys
from vdyn.spec.loader import load_spec
from vdyn.vehicle import Vehicle

combined_braking_envelope = partial(calculate, "combined-braking-envelope")
handling_diagram = partial(calculate, "handling-diagram")
understeer = partial(calculate, "understeer")

SALOON = str(VEHICLES / "rrl-lr314-saloon.toml")
DEG = math.pi / 180
DECELS = [x * G0 for x in np.arange(0.0, 0.30, 0.05)]


@pytest.fixture(scope="module")
def saloon():
    return combined_braking_envelope(load_spec(SALOON), decels=DECELS)


def table(result):
    keys = [c.key() for c in result.columns]
    return [dict(zip(keys, r, strict=True)) for r in result.rows]


def test_friction_circle_holds_at_every_limit(saloon):
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    top = max(car.front.mu, car.rear.mu)
    for row in table(saloon):
        if row["max_lateral_acceleration_g"] is None:
            continue
        n, m = row["max_lateral_acceleration_g"], row["deceleration_g"]  # in g (kind acceleration_g)
        v2 = (row["max_speed_kph"]) ** 2
        d = (car.aero * v2 + car.rolling * car.weight) / car.weight  # drag deceleration alone
        assert math.hypot(n, m - d) <= top + 1e-9


def test_envelope_does_not_rise_with_deceleration_beyond_the_drive_region(saloon):
    # Below a few hundredths of g the rear must still drive (the drags and the n·sin β component of
    # the cornering force need it), which costs rear side force: the envelope rises there.
    # Beyond, more braking never buys much cornering: where the limit changes from spin to
    # plough (about 0.17 g) the plough limit is briefly higher than the falling spin limit.
    rows = [r for r in table(saloon) if r["max_lateral_acceleration_g"] is not None]
    n = [r["max_lateral_acceleration_g"] for r in rows]
    assert all(b <= a + 0.01 for a, b in zip(n[1:], n[2:], strict=False))
    light = table(combined_braking_envelope(load_spec(SALOON), decels=[0.0, 0.02 * G0]))
    assert light[1]["max_lateral_acceleration_g"] > light[0]["max_lateral_acceleration_g"]  # braking replaces the drive
    assert n[-1] < 0.8 * n[0]
    assert table(saloon)[0]["bfc_rear_inner"] < 0  # at m = 0 the rear drives


def test_without_drive_the_handling_diagram_overstates_the_limit():
    spec = load_spec(SALOON)
    with_drive = handling_diagram(spec, radius=45.8).summary_si()["max_lateral_acceleration_g"]
    classic = handling_diagram(spec, radius=45.8, drive=False).summary_si()["max_lateral_acceleration_g"]
    assert classic > with_drive + 0.005


def test_both_commands_use_one_stability_slope():
    # dS/dα along the steady-state solution, the same for the same car and state (near the
    # limit, where the frozen-load slope the envelope used was 7 % off at the rear)
    spec = load_spec(SALOON)
    car, _ = build_car(Vehicle.from_spec(spec), None)
    model = handling_model(Vehicle.from_spec(spec), None, radius=45.8)[0]
    levels = np.array([0.2, 0.25])
    state = phys.quasi_steady_state(car, np.zeros(2), levels, 45.8)
    front, rear = model.derivatives(levels)
    assert state["slope_front"] == pytest.approx(car.front_static / front, rel=0.025)
    assert state["slope_rear"] == pytest.approx(car.rear_static / rear, rel=0.025)


def test_body_slip_follows_iso_8855_like_understeer():
    # β = atan(v_y/v_x), turns positive: b/R at low speed, falling as the rear slips; the
    # same sign and value as understeer's linear sideslip at a small cornering level
    spec = load_spec(SALOON)
    rows = combined_braking_envelope(spec, decels=[0.0], table="steer").rows
    first = rows[0]
    assert first[3] == pytest.approx(1.22 / 45.8, rel=1e-3)  # n = 0: b/ρ, positive
    low = next(r for r in rows if r[1] > 0.019)  # levels in g
    speed = math.sqrt(low[1] * G0 * 45.8)
    linear = understeer(spec, radius=45.8, speeds=[speed]).rows[0]
    assert low[3] == pytest.approx(linear[6], abs=0.1 * DEG)
    assert rows[-1][3] < 0  # near the limit the rear slips out: β < 0


def test_saloon_shows_the_papers_four_findings(saloon, shared_compute):
    # LR 314 §4.2 and the conclusions, on the bundled car with its rebuilt Fig. 11 tyre:
    s = combined_braking_envelope(load_spec(SALOON)).summary_si()
    # control impossible just beyond m = 0.25
    assert 0.25 < s["max_deceleration_g"] < 0.29
    # spin at low deceleration, plough at high, switching between 0.15 and 0.2 g
    assert 0.15 < s["spin_to_plough_deceleration_g"] < 0.20
    limits = {round(r["deceleration_g"], 2): r["limit"] for r in table(saloon)}
    assert limits[0.1] == "spin" and limits[0.2] == "plough"
    # little loss of cornering up to m = 0.15: under 10 %
    assert s["deceleration_at_10pct_lateral_loss_g"] > 0.15
    # about 70 % of the maximum deceleration with only a 10 % loss of cornering
    assert s["max_deceleration_share_at_10pct_lateral_loss"] == pytest.approx(0.7, abs=0.06)


def test_summary_does_not_depend_on_the_rows_asked_for():
    spec = load_spec(SALOON)
    keys = ("max_deceleration_g", "deceleration_at_10pct_lateral_loss_g", "spin_to_plough_deceleration_g")
    a = combined_braking_envelope(spec, decels=[0.2 * G0]).summary_si()
    b = combined_braking_envelope(spec, decels=[x * G0 for x in (0.0, 0.05, 0.13)]).summary_si()
    for key in keys:
        assert a[key] == pytest.approx(b[key], abs=1e-9), key


def test_brake_bias_decides_plough_or_spin_at_high_deceleration():
    front = combined_braking_envelope(load_spec(SALOON, ["brakes.proportioning.front_share=0.9"]), decels=[0.15 * G0])
    rear = combined_braking_envelope(load_spec(SALOON, ["brakes.proportioning.front_share=0.2"]), decels=[0.15 * G0])
    assert table(front)[0]["limit"] == "plough"
    assert table(rear)[0]["limit"] == "spin"


def test_delta_beta_iteration_converges_and_satisfies_the_geometry(saloon):
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    for row in table(saloon)[:5]:
        m, n = row["deceleration_g"], row["max_lateral_acceleration_g"]
        s = phys.quasi_steady_state(car, np.array([m]), np.array([n * 0.98]), 45.8)
        assert s["converged"][0]
        # the converged δ, β reproduce themselves through the slip angles (eqs 5, 6)
        assert s["delta"][0] == pytest.approx(car.wheelbase / 45.8 + s["alpha_front"][0] - s["alpha_rear"][0], abs=1e-7)
        assert s["beta"][0] == pytest.approx(car.b / 45.8 - s["alpha_rear"][0], abs=1e-7)  # ISO 8855 sign
        # and the forces balance eqs 42–44 at them, in the paper's β (nose toward the centre)
        d, b = s["delta"][0], -s["beta"][0]
        sf, sr, brake = s["side_front"][0], s["side_rear"][0], s["brake"][0]
        share = car.front_share if brake >= 0 else car.drive_front_share
        loads = [x[0] for x in s["loads"]]
        dfr, drr = car.rolling * (loads[0] + loads[1]), car.rolling * (loads[2] + loads[3])
        drag = s["drag"][0]
        W = car.weight
        assert (share * brake + dfr) * math.cos(d) + sf * math.sin(d) + (1 - share) * brake + drr + drag * math.cos(
            b
        ) == pytest.approx(W * (m * math.cos(b) - n * 0.98 * math.sin(b)), abs=1e-6)
        assert sf * math.cos(d) + sr - (share * brake + dfr) * math.sin(d) == pytest.approx(
            W * (n * 0.98 * math.cos(b) + m * math.sin(b)) - drag * math.sin(b), abs=1e-6
        )


def test_summary_and_steer_table(saloon):
    s = saloon.summary_si()
    assert s["max_lateral_acceleration_g"] == pytest.approx(table(saloon)[0]["max_lateral_acceleration_g"])
    assert 0.2 < s["max_deceleration_g"] <= 0.35
    assert 0 < s["deceleration_at_10pct_lateral_loss_g"] < s["max_deceleration_g"]
    steer = combined_braking_envelope(load_spec(SALOON), decels=[0.0, 0.1 * G0, 0.2 * G0], table="steer")
    assert [c.key() for c in steer.columns][:4] == [
        "deceleration_g",
        "lateral_acceleration_g",
        "steer_angle_deg",
        "body_slip_angle_deg",
    ]
    first = [r for r in steer.rows if r[0] == 0.0]
    assert first[0][2] == pytest.approx(2.44 / 45.8, rel=1e-2)  # Ackermann at n -> 0


def test_default_decelerations_stop_where_control_is_impossible(shared_compute):
    # control ends well inside the default 0 … 0.5 g
    result = combined_braking_envelope(load_spec(SALOON))
    assert all(r[1] is not None for r in result.rows)
    last = result.rows[-1][0]
    assert last <= result.summary_si()["max_deceleration_g"] < last + 0.0101
    assert len(result.rows) < 51 and any("control is impossible" in n for n in result.notes)


def test_missing_inputs_are_named():

    with pytest.raises(InputError) as exc:
        combined_braking_envelope(load_spec(str(VEHICLES / "saab-9-3.toml")))
    text = "\n".join(exc.value.lines)
    assert "mass.cg_height: missing" in text and "brakes.proportioning: missing" in text


@pytest.fixture(scope="module")
def saloon_car():
    """The saloon's envelope model, built once for the examples below (which only read it)."""
    return build_car(Vehicle.from_spec(load_spec(SALOON)), None)[0]


@settings(max_examples=100, deadline=None)
@given(m=st.floats(0.0, 0.6), ay=st.floats(0.0, 0.6))
def test_wheel_loads_sum_to_the_weight(saloon_car, m, ay):
    car = saloon_car
    loads = phys.wheel_loads(car, np.array(m * G0), np.array(ay * G0))
    assert sum(float(x) for x in loads) == pytest.approx(car.weight, rel=1e-12)
    assert all(float(x) >= 0 for x in loads)
    # braking moves load forward, cornering moves it outward
    assert float(loads[0] + loads[1]) >= car.front_static - 1e-9
    assert float(loads[0]) >= float(loads[1]) and float(loads[2]) >= float(loads[3])


def test_a_state_does_not_depend_on_the_batch_it_is_solved_in():
    # m = 0 alone used to take the pure curve for the unbraked front wheels (0.275631 g)
    # and the sampled one among braked states (0.275353 g)
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    m = np.array([0.0, 0.0, 0.1, 0.2, 0.25])
    n = np.array([0.1, 0.27, 0.2, 0.15, 0.05])
    together = phys.quasi_steady_state(car, m, n, 45.8)
    for i in range(m.size):
        alone = phys.quasi_steady_state(car, m[i : i + 1], n[i : i + 1], 45.8)
        for key in ("delta", "beta", "alpha_front", "alpha_rear", "slope_front", "slope_rear", "stable", "converged"):
            assert alone[key][0] == together[key][i], (key, i)
    alone = combined_braking_envelope(load_spec(SALOON), decels=[0.0]).rows[0]
    within = combined_braking_envelope(load_spec(SALOON), decels=[0.0, 0.1 * G0, 0.2 * G0]).rows[0]
    assert alone == within


def test_a_bracket_hint_gives_the_slip_angles_of_the_full_scan():
    # the hint (the last pass's slip angles) spares the grid scan only where the force is
    # monotone up to the hinted cell: the answers are those of the scan, to the last bit
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    rng = np.random.default_rng(7)
    m, n = rng.uniform(0.0, 0.3, 200), rng.uniform(0.0, 0.32, 200)
    delta, beta = rng.uniform(0.0, 0.09, 200), rng.uniform(-0.07, 0.03, 200)
    scanned = phys._solve_at(car, m, n, delta, beta, 45.8)
    exact = np.stack([scanned["alpha_front"], scanned["alpha_rear"]])
    for hint in (exact, exact + rng.normal(0.0, 0.02, exact.shape), np.full(exact.shape, np.nan)):
        hinted = phys._solve_at(car, m, n, delta, beta, 45.8, hint=hint)
        got = np.stack([hinted["alpha_front"], hinted["alpha_rear"]])
        assert np.array_equal(got, exact, equal_nan=True)
    assert np.isnan(exact).any() and np.isfinite(exact).any()  # both kinds of state are tried


def test_a_summary_the_caller_may_not_read_is_solved_only_when_read(monkeypatch):
    """``compute(..., summary=False)`` (the CLI's CSV, which writes the rows only): the same
    rows and notes, and a summary solved when first read, once, to the values the rows and
    summary solved together give; a CSV run solves no summary, JSON solves it with the rows."""
    import csv
    import io
    import pickle

    from conftest import cli
    from vdyn import commands
    from vdyn.calculators import envelope as calculator
    from vdyn.result import DeferredSummary

    calls: list[str] = []
    for name in ("envelope_summary", "envelope_limits"):
        real = getattr(calculator, name)
        monkeypatch.setattr(calculator, name, lambda *a, _r=real, _n=name: calls.append(_n) or _r(*a))
    spec = load_spec(SALOON)
    kwargs = commands.parse_options("combined-braking-envelope", {"decels": "0,0.1,0.2"})
    eager = commands.compute("combined-braking-envelope", spec, kwargs)
    assert calls == ["envelope_limits"] and type(eager) is not DeferredSummary
    lazy = commands.compute("combined-braking-envelope", spec, kwargs, summary=False)
    assert isinstance(lazy, DeferredSummary) and calls == ["envelope_limits"]
    assert lazy.rows == eager.rows and lazy.notes == eager.notes
    assert lazy.rows[0][1] == pytest.approx(0.275353, abs=5e-7)
    assert lazy.summary_si() == eager.summary_si() and calls == ["envelope_limits", "envelope_summary"]
    assert lazy.summary == eager.summary and len(calls) == 2  # solved once
    assert pickle.loads(pickle.dumps(lazy)).summary_si() == eager.summary_si()
    calls.clear()
    code, out, err, _ = cli("combined-braking-envelope", SALOON, "--decels", "0,0.1,0.2", "-f", "csv")
    assert code == 0 and calls == []
    assert [float(r["max_lateral_acceleration_g"]) for r in csv.DictReader(io.StringIO(out))] == [
        pytest.approx(row[1], abs=5e-7) for row in eager.rows
    ]
    code, out, err, _ = cli("combined-braking-envelope", SALOON, "--decels", "0,0.1,0.2", "-f", "json")
    assert code == 0 and calls == ["envelope_limits"]


def test_check_solves_only_the_summary_metrics_it_reads(monkeypatch):
    """``check`` asks for no rows, and the envelope solves a metric only when it is read: the
    constant-speed limit is the limit at m = 0 alone, the largest deceleration its own
    search, and the other metrics then solve the rest of the summary from those two (the
    m = 0 limit and the deceleration search are not solved again). Every value is the one
    the summary solved with the rows gives."""
    from vdyn.checks import Evaluator
    from vdyn.physics import envelope_limits as limits

    spec = load_spec(SALOON)
    reference = combined_braking_envelope(spec, decels=[0.2 * G0]).summary_si()
    calls: list[tuple] = []
    for name in ("max_cornering", "max_controllable_deceleration", "_summary"):
        real = getattr(limits, name)

        def record(car, *args, _real=real, _name=name):
            first = np.asarray(args[0]) if _name == "max_cornering" else None
            calls.append((_name, None if first is None else first.tolist()))
            return _real(car, *args)

        monkeypatch.setattr(limits, name, record)
    metrics = Evaluator().summary(spec, "combined-braking-envelope", {})
    assert list(metrics) == list(reference) and "max_deceleration_g" in metrics and "x" not in metrics
    assert calls == []  # the keys are known, nothing is solved
    assert metrics["max_lateral_acceleration_g"] == reference["max_lateral_acceleration_g"]
    assert calls == [("max_cornering", [0.0])]
    assert metrics["max_deceleration_g"] == reference["max_deceleration_g"]
    assert calls[1:] == [("max_controllable_deceleration", None)]
    assert metrics["spin_to_plough_deceleration_g"] == reference["spin_to_plough_deceleration_g"]
    assert [c[0] for c in calls[2:4]] == ["_summary", "max_cornering"]
    assert calls[3][1][0] == pytest.approx(0.01)  # the grid after m = 0, whose limit is reused
    assert all(c[0] != "max_controllable_deceleration" for c in calls[2:])
    for key in reference:
        assert metrics[key] == reference[key], key
    assert 0.25 < metrics["max_deceleration_g"] < 0.29 and metrics["radius_m"] == 45.8


def test_a_summary_only_handling_diagram_solves_no_rows():
    """``compute(..., rows=False)`` (``check``, ``snapshot``): the handling diagram's summary,
    the same values, and no rows."""
    from vdyn import commands

    spec = load_spec(SALOON)
    kwargs = commands.parse_options("handling-diagram", {"radius": "45.8 m"})  # as the spec's checks
    full = commands.compute("handling-diagram", spec, kwargs)
    alone = commands.compute("handling-diagram", spec, kwargs, rows=False)
    assert alone.rows == [] and full.rows
    assert alone.summary_si() == full.summary_si()
    s = alone.summary_si()  # the spec pins 0.2722 ± 0.002 g and spin
    assert s["max_lateral_acceleration_g"] == pytest.approx(0.2722, abs=0.002) and s["limit_behaviour"] == "spin"


def test_a_closed_bracket_is_not_refined(monkeypatch):
    """A deceleration at which no cornering level is controllable (its bracket is [0, 0]) is
    not solved again in the refinement rounds: its one state, (m, 0), is solved once, in the
    coarse scan. The limits are those of each deceleration searched alone."""
    from vdyn.physics import envelope_limits as limits

    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    asked: list[tuple[float, float]] = []
    real = limits.quasi_steady_state

    def record(car, m, n, radius, **kwargs):
        asked.extend(zip(np.ravel(m).tolist(), np.ravel(n).tolist(), strict=True))
        return real(car, m, n, radius, **kwargs)

    monkeypatch.setattr(limits, "quasi_steady_state", record)
    n, why, _, ok = limits.max_cornering(car, np.array([0.1, 0.6]), 45.8)
    assert ok.tolist() == [True, False] and math.isnan(n[1]) and why[1] in ("plough", "spin")
    assert asked.count((0.6, 0.0)) == 1
    assert sum(m == 0.6 for m, _ in asked) == 13  # the coarse scan only
    monkeypatch.setattr(limits, "quasi_steady_state", real)
    alone = limits.max_cornering(car, np.array([0.1]), 45.8)
    assert n[0] == alone[0][0] and why[0] == alone[1][0]
    state = phys.quasi_steady_state(car, 0.6, 0.0, 45.8)
    assert why[1] == phys.failure(state)


def test_no_stability_slope_where_an_axle_has_no_slip_angle():
    """The stability slopes (eq. 33) are solved only where both axles have a slip angle; where
    one has none they are NaN (the state is not controllable either way), elsewhere the same
    as solved in a batch of such states alone."""
    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    m, n = np.array([0.1, 0.6, 0.1]), np.array([0.2, 0.5, 0.26])
    state = phys.quasi_steady_state(car, m, n, 45.8)
    none = ~(np.isfinite(state["alpha_front"]) & np.isfinite(state["alpha_rear"]))
    assert none.tolist() == [False, True, False]
    assert np.isnan(state["slope_front"][1]) and np.isnan(state["slope_rear"][1])
    assert not state["stable"][1] and not phys.feasible(state)[1] and phys.failure(state)[1] != ""
    alone = phys.quasi_steady_state(car, m[[0, 2]], n[[0, 2]], 45.8)
    for key in ("slope_front", "slope_rear", "stable"):
        assert state[key][[0, 2]].tolist() == alone[key].tolist()
    assert np.all(state["slope_front"][[0, 2]] > 0)


@pytest.mark.parametrize(
    ("wanted", "solves"),
    [
        (["spin_to_plough_deceleration"], ["envelope_limits"]),
        (["max_lateral_acceleration", "max_deceleration"], ["_solve_together"]),
        (["max_deceleration"], ["max_controllable_deceleration"]),
    ],
)
def test_the_summary_metrics_a_caller_will_read_are_solved_together(monkeypatch, wanted, solves):
    """Told what it will be asked (``check`` knows its checks), the envelope solves those
    metrics in shared batches: any grid metric, the whole summary in one solve with the one row
    m = 0 (:func:`envelope_limits`); the constant-speed limit and the largest deceleration, the
    two searches in step; one metric, its own search. Every value is the one each metric gives
    solved on its own."""
    from vdyn.physics import envelope_limits as limits

    car, _ = build_car(Vehicle.from_spec(load_spec(SALOON)), None)
    alone = {name: f() for name, f in limits.summary_metrics(car, 45.8).items()}
    calls: list[str] = []  # the outermost solves only
    depth = [0]
    for name in ("envelope_limits", "_solve_together", "max_cornering", "max_controllable_deceleration"):
        real = getattr(limits, name)

        def record(*args, _real=real, _name=name, **kwargs):
            if depth[0] == 0:
                calls.append(_name)
            depth[0] += 1
            try:
                return _real(*args, **kwargs)
            finally:
                depth[0] -= 1

        monkeypatch.setattr(limits, name, record)
    metrics = limits.summary_metrics(car, 45.8, wanted)
    assert calls == []
    for name in wanted:
        assert metrics[name]() == alone[name], name
    assert calls == solves
    if solves == ["envelope_limits"]:  # every other metric from that one solve
        assert {name: f() for name, f in metrics.items()} == alone and calls == solves


def test_check_tells_the_calculator_the_metrics_its_checks_read(monkeypatch):
    """``check`` passes each calculator the metrics the spec's checks read with it (per option
    set), so that it can solve them together."""
    from vdyn import checks as checking

    seen: dict[str, frozenset] = {}
    real = checking.compute

    def record(command, vehicle, kwargs, *, rows=True, metrics=None, **rest):
        seen[command] = frozenset(metrics or ())
        return real(command, vehicle, kwargs, rows=rows, metrics=metrics, **rest)

    monkeypatch.setattr(checking, "compute", record)
    spec = load_spec(SALOON)
    outcomes = checking.evaluate(spec, list(enumerate(spec.checks)), checking.Evaluator(), spec.source)
    envelope = {c.metric.split(".", 1)[1] for c in spec.checks if c.metric.startswith("combined-braking-envelope.")}
    assert seen["combined-braking-envelope"] == envelope and "spin_to_plough_deceleration_g" in envelope
    assert all(o.passed for o in outcomes)
