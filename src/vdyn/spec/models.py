"""The vehicle specification: pydantic models of the TOML format (contract section 3).

Every dimensional field is converted to an SI float during validation, so the physics only
ever sees SI. Field descriptions feed ``vdyn schema`` and the README's spec reference.
"""

import math
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    WithJsonSchema,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from vdyn.quantities import QuantityError, to_si
from vdyn.spec.quantity_types import TEMPERATURE_RANGE, TEMPERATURE_WHY, Grade, Temperature
from vdyn.spec.rules import ROLLING_RESISTANCE_MAX, ROLLING_RESISTANCE_WHY, at, first_where, is_array, point_text
from vdyn.units import QUANTITIES


class Dim(str):
    """Annotation marker: the physical dimension of a quantity field (for docs and schema)."""


def _bounds_text(gt, ge, lt, le) -> str:
    parts = []
    if gt is not None:
        parts.append(f"> {gt:g}")
    if ge is not None:
        parts.append(f">= {ge:g}")
    if lt is not None:
        parts.append(f"< {lt:g}")
    if le is not None:
        parts.append(f"<= {le:g}")
    return " and ".join(parts)


#: Physically possible magnitudes per dimension (SI): a value beyond ``high`` in size, or a
#: positive-only value below ``low``, is rejected. The range is far wider than any road
#: vehicle, so it only refuses values whose arithmetic would overflow or lose all precision.
LIMITS: dict[str, tuple[float, float]] = {
    "length": (1e-6, 1e4),
    "force": (1e-6, 1e9),
    "mass": (1e-6, 1e7),
    "axle_load": (1e-6, 1e9),
    "angle": (1e-12, 10.0),
    "pressure": (1e-6, 1e10),
    "speed": (1e-9, 1e4),
    "acceleration": (1e-9, 1e4),
    "area": (1e-9, 1e4),
    "density": (1e-6, 1e3),
    "inertia": (1e-9, 1e10),
    "roll_stiffness": (1e-9, 1e10),
    "cornering_stiffness": (1e-9, 1e10),
    "compliance": (1e-18, 1.0),
    "brake_gain": (1e-15, 1.0),
    "dimensionless": (1e-12, 1e6),
    "per_angle": (1e-12, 1e6),
    "rotational_speed": (1e-6, 1e5),
    "torque": (1e-6, 1e8),
    "power": (1e-6, 1e9),
    "time": (1e-9, 1e4),
    "spring_rate": (1e-6, 1e10),
    "damping": (1e-6, 1e9),
}


def _limit_problem(x: float, dimension: str, positive: bool) -> str | None:
    """The expected text when ``x`` is beyond what is physically possible, else None."""
    low, high = LIMITS[dimension]
    unit = QUANTITIES[dimension].si_unit
    unit = f" {unit}" if unit else ""
    noun = QUANTITIES[dimension].noun
    if positive and x < low:
        return f"{noun} from {low:g} to {high:g}{unit} in SI units"
    if abs(x) > high:
        return (
            f"{noun} from {low:g} to {high:g}{unit} in SI units"
            if positive
            else f"{noun} from {-high:g} to {high:g}{unit} in SI units"
        )
    return None


def custom_error(problem: str, expected: str, key: str = "", shown: str = ""):
    """A validation error in the loader's terms; ``key`` (dotted, relative to the model that
    raises it) names the offending value inside that model, ``shown`` is what was given."""
    ctx = {"problem": problem, "expected": expected}
    if key:
        ctx["key"] = key
    if shown:
        ctx["given"] = shown
    return PydanticCustomError("quantity", "{problem}", ctx)


def Q(
    dimension: str,
    description: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    why: str | None = None,
):
    """An annotated float field holding an SI value parsed from a unit string or bare number.

    Bounds apply to the SI value (``gt=0`` is "positive"). ``why``: the physical reason for
    bounds tighter than :data:`LIMITS`, shown with them in the description (so in the spec
    reference) and in the out-of-range message.
    """
    bounds = _bounds_text(gt, ge, lt, le)
    if why is not None:
        si_unit = QUANTITIES[dimension].si_unit
        description = f"{description}. Accepted {bounds}{f' {si_unit}' if si_unit else ''}: {why}"

    def convert(value: Any) -> Any:
        if is_array(value):
            return convert_points(value)
        try:
            x = to_si(value, dimension)
        except QuantityError as exc:
            raise PydanticCustomError(
                "quantity", "{problem}", {"problem": exc.problem, "expected": exc.expected}
            ) from None
        if (
            (gt is not None and not x > gt)
            or (ge is not None and not x >= ge)
            or (lt is not None and not x < lt)
            or (le is not None and not x <= le)
        ):
            noun = QUANTITIES[dimension].noun
            problem = "must be positive" if bounds == "> 0" else "out of range"
            nonzero = any(b not in (None, 0) for b in (gt, ge, lt, le))
            si = " in SI units" if nonzero and dimension != "dimensionless" else ""
            reason = ""
            if why is not None:
                si, reason = (f" {QUANTITIES[dimension].si_unit}" if si else ""), f": {why}"
            raise PydanticCustomError(
                "quantity", "{problem}", {"problem": problem, "expected": f"{noun} {bounds}{si}{reason}"}
            )
        beyond = _limit_problem(x, dimension, positive=(gt is not None and gt >= 0))
        if beyond:
            raise PydanticCustomError("quantity", "{problem}", {"problem": "out of range", "expected": beyond})
        return x

    def convert_points(value: Any) -> Any:
        """An array of SI values, one per point (internal: a sweep's or ``with_values``' values;
        TOML never gives one), as shape (points, 1): every element checked at once, the first
        bad one refused with the message a scalar of that value gets, its point named."""
        import numpy as np

        if (
            value.dtype.kind != "f"
            or value.size == 0
            or value.ndim not in (1, 2)
            or value.ndim == 2
            and value.shape[1] != 1
        ):
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {
                    "problem": "not an array of SI values",
                    "expected": f"a 1-D float array of {QUANTITIES[dimension].noun} values (given shape {value.shape})",
                },
            )
        x = value.reshape(-1, 1)
        low, high = LIMITS[dimension]
        with np.errstate(invalid="ignore"):  # NaN: refused by ~isfinite on the same line
            bad = ~np.isfinite(x) | (np.abs(x) > high)
            for bound, ok in ((gt, np.greater), (ge, np.greater_equal), (lt, np.less), (le, np.less_equal)):
                if bound is not None:
                    bad |= ~ok(x, bound)
            if gt is not None and gt >= 0:
                bad |= x < low
        if bad.any():
            i = int(np.argmax(bad.ravel()))
            shown = float(x[i, 0])
            try:
                convert(shown)
            except PydanticCustomError as exc:
                ctx = dict(exc.context or {})
                ctx["given"] = f"{shown!r} at point {i}"
                raise PydanticCustomError("quantity", "{problem}", ctx) from None
            raise AssertionError(f"the array check refused {shown!r}, the scalar check did not")  # pragma: no cover
        return x

    unit = QUANTITIES[dimension].si_unit or "1"
    schema: dict[str, Any] = {
        "description": f"{description} [{QUANTITIES[dimension].noun}; bare number = {unit}]",
    }
    if dimension == "dimensionless":
        schema["type"] = "number"
        for name, v in (("exclusiveMinimum", gt), ("minimum", ge), ("exclusiveMaximum", lt), ("maximum", le)):
            if v is not None:
                schema[name] = v
    else:
        schema["anyOf"] = [{"type": "number"}, {"type": "string"}]
    # PlainValidator: the value is what ``convert`` returns (an SI float, or an array of them)
    return Annotated[
        float, PlainValidator(convert), WithJsonSchema(schema), Field(description=description), Dim(dimension)
    ]


def _finite(value: Any) -> Any:
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 2**63:
        value = math.inf  # beyond TOML's 64-bit integers
    if isinstance(value, float) and not math.isfinite(value):
        raise PydanticCustomError(
            "quantity", "{problem}", {"problem": "not a finite number", "expected": "a finite number"}
        )
    return value


class Section(BaseModel):
    # pydantic's deferred building: a section's own validator is built only if the section is
    # validated on its own; a spec is validated by Spec's, which holds every section's schema
    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)


class UnladenMass(Section):
    """The second state of load of UN R13-H Annex 5's adhesion-utilisation check (unladen: in
    running order with the driver); [mass] is then the laden state. All three keys together."""

    front_axle_load: Q("axle_load", "Unladen static front axle load (axle, both wheels)", gt=0) | None = None
    rear_axle_load: Q("axle_load", "Unladen static rear axle load (axle, both wheels)", gt=0) | None = None
    cg_height: Q("length", "Unladen height of the centre of gravity", gt=0) | None = None

    @model_validator(mode="after")
    def _all_three(self):
        missing = [k for k in ("front_axle_load", "rear_axle_load", "cg_height") if getattr(self, k) is None]
        if missing:
            raise custom_error(
                f"an unladen state without {' and '.join(missing)}",
                "all three of front_axle_load, rear_axle_load and cg_height",
                missing[0],
            )
        return self


class Mass(Section):
    front_axle_load: Q("axle_load", "Static front axle load on level ground (axle, both wheels)", gt=0) | None = None
    rear_axle_load: Q("axle_load", "Static rear axle load on level ground (axle, both wheels)", gt=0) | None = None
    cg_height: Q("length", "Height of the centre of gravity above the ground", gt=0) | None = None
    yaw_inertia: Q("inertia", "Yaw moment of inertia of the whole vehicle about the CG", gt=0) | None = None
    yaw_radius_of_gyration: (
        Q("length", "Yaw radius of gyration k, I_z = m k^2 (alternative to yaw_inertia)", gt=0) | None
    ) = None
    weight: (
        Q(
            "axle_load",
            "Total static load W, for road-load and stopping when the axle loads are not known "
            "(not together with them)",
            gt=0,
        )
        | None
    ) = None

    unladen: UnladenMass | None = Field(
        None, description="brake-efficiency's R13-H check: the unladen state of load ([mass] is then the laden one)"
    )

    @model_validator(mode="after")
    def _weight_or_axle_loads(self):
        if self.weight is not None and (self.front_axle_load is not None or self.rear_axle_load is not None):
            raise custom_error(
                "ambiguous: both weight and axle loads given",
                "either the two axle loads (their sum is the weight) or weight alone",
                "weight",
            )
        return self


class Geometry(Section):
    wheelbase: Q("length", "Wheelbase L", gt=0) | None = None
    front_track: Q("length", "Front track (wheel centre to wheel centre)", gt=0) | None = None
    rear_track: Q("length", "Rear track (wheel centre to wheel centre)", gt=0) | None = None


class Road(Section):
    mu: Q("dimensionless", "Peak tyre-road friction coefficient", ge=0.01, le=3) | None = None
    grade: Grade(
        'Road grade along the travel direction, uphill positive: "3 %" (rise/run) or an angle (bare number: rad; '
        "default 0)"
    ) = 0.0
    cross_slope: (
        Q(
            "angle",
            "Cross slope of the road, + banks it into the turn (rollover; absent: level)",
            ge=-math.pi / 4,
            le=math.pi / 4,
        )
        | None
    ) = None


class Driveline(Section):
    driven: Literal["front", "rear", "all"] | None = Field(None, description="Driven axle(s)")
    axle: Literal["solid", "independent"] | None = Field(None, description="Drive-axle type")
    differential: Literal["open", "locked"] | None = Field(None, description="Differential on the drive axle")
    final_drive_ratio: Q("dimensionless", "Final drive ratio N_f", gt=0) | None = None
    final_drive_efficiency: Q("dimensionless", "Final drive efficiency (default 1)", gt=0, le=1) | None = None
    final_drive_inertia: (
        Q("inertia", "Final drive and driveshaft inertia, seen from the driveshaft (default 0)", ge=0) | None
    ) = None
    drive_wheel_inertia: (
        Q("inertia", "Driven wheels and axle shafts together, both wheels (default 0)", ge=0) | None
    ) = None
    nondrive_wheel_inertia: Q("inertia", "Non-driven wheels together, both wheels (default 0)", ge=0) | None = None


#: The steepest side-view arm line accepted, |e|/d: 100 % anti-dive with half the braking at
#: the front of a car with h/L = 0.5 needs e/d = 1 (Gillespie ch. 7), twice that is no car's.
MAX_PIVOT_SLOPE = 2.0
_PIVOT_LENGTH_WHY = (
    "a side-view swing arm shorter than 0.1 m puts the instant centre inside the tyre, which no linkage does "
    "(and e/d, so the anti percentages and the pitch, grows without bound as d shrinks)"
)
_PIVOT_HEIGHT_TEXT = (
    f"; |e|/d at most {MAX_PIVOT_SLOPE:g} (the arm's line at most 63° from the ground: 100 % anti-dive with half "
    "the braking in front at h/L = 0.5 needs e/d = 1)"
)


class SuspensionGeometry(Section):
    """Side view: each suspension's equivalent trailing arm, pivoting at the instant centre."""

    rear_pivot_height: (
        Q("length", "Rear equivalent-arm pivot e_r: height above the ground (negative: below it)" + _PIVOT_HEIGHT_TEXT)
        | None
    ) = None
    rear_pivot_length: (
        Q(
            "length",
            "Rear equivalent-arm pivot d_r: distance ahead of the rear contact patch",
            ge=0.1,
            why=_PIVOT_LENGTH_WHY,
        )
        | None
    ) = None
    front_pivot_height: (
        Q(
            "length",
            "Front equivalent-arm pivot e_f: height above the ground (negative: below it)" + _PIVOT_HEIGHT_TEXT,
        )
        | None
    ) = None
    front_pivot_length: (
        Q(
            "length",
            "Front equivalent-arm pivot d_f: distance behind the front contact patch",
            ge=0.1,
            why=_PIVOT_LENGTH_WHY,
        )
        | None
    ) = None

    @model_validator(mode="after")
    def _arm_slope(self):
        for end in ("front", "rear"):
            e, d = getattr(self, f"{end}_pivot_height"), getattr(self, f"{end}_pivot_length")
            i = None if e is None or d is None else first_where(abs(e) > MAX_PIVOT_SLOPE * d)
            if i is not None:
                ei, di = at(e, i), at(d, i)
                raise custom_error(
                    "out of range: the arm's line is too steep",
                    f"|{end}_pivot_height| at most {MAX_PIVOT_SLOPE:g} x {end}_pivot_length = "
                    f"{MAX_PIVOT_SLOPE * di:g} m (63° from the ground; 100 % anti-dive with half the braking in "
                    "front at h/L = 0.5 needs e/d = 1)",
                    f"{end}_pivot_height",
                    f"e/d = {ei:g} m / {di:g} m = {ei / di:.4g}{point_text(i, e, d)}",
                )
        return self


class Suspension(Section):
    front_roll_stiffness: Q("roll_stiffness", "Front suspension roll stiffness K_phi_f", gt=0) | None = None
    rear_roll_stiffness: Q("roll_stiffness", "Rear suspension roll stiffness K_phi_r", gt=0) | None = None
    front_roll_center_height: Q("length", "Front roll-centre height above ground (default 0)") = 0.0
    rear_roll_center_height: Q("length", "Rear roll-centre height above ground (default 0)") = 0.0
    front_roll_steer: Q(
        "dimensionless", "Front roll steer, deg steer per deg roll (+ = toward the outside of the turn)", ge=-1, le=1
    ) = 0.0
    rear_roll_steer: Q(
        "dimensionless", "Rear roll steer, deg steer per deg roll (+ = toward the outside of the turn)", ge=-1, le=1
    ) = 0.0
    front_camber_per_roll: Q(
        "dimensionless", "Front camber w.r.t. ground per deg roll (+ = leaning toward the outside)", ge=-2, le=2
    ) = 0.0
    rear_camber_per_roll: Q(
        "dimensionless", "Rear camber w.r.t. ground per deg roll (+ = leaning toward the outside)", ge=-2, le=2
    ) = 0.0
    front_compliance_steer: Q(
        "compliance", "Front lateral-force compliance steer per unit axle lateral force (+ = toward the outside)"
    ) = 0.0
    rear_compliance_steer: Q(
        "compliance", "Rear lateral-force compliance steer per unit axle lateral force (+ = toward the outside)"
    ) = 0.0
    lateral_transfer_front_share: (
        Q(
            "dimensionless",
            "Front share of the total lateral load transfer, used only without roll stiffnesses",
            ge=0,
            le=1,
        )
        | None
    ) = None
    geometry: SuspensionGeometry = Field(default={}, validate_default=True, description="Side-view suspension geometry")


class Steering(Section):
    ratio: Q("dimensionless", "Overall steering ratio (handwheel / road wheel)", gt=0) | None = None
    stiffness: Q("roll_stiffness", "Steering-system torsional stiffness at the kingpins", gt=0) | None = None
    kingpin_inclination: (
        Q(
            "angle",
            "Front wheels: lateral inclination of the steer axis, + leaning inboard at the top",
            ge=-math.pi / 6,
            le=math.pi / 6,
        )
        | None
    ) = None
    kingpin_offset: (
        Q(
            "length",
            "Front wheels: lateral offset of the steer axis at the ground from the contact centre, + with the contact "
            "outboard",
            ge=-0.5,
            le=0.5,
        )
        | None
    ) = None
    caster: (
        Q(
            "angle",
            "Front wheels: caster angle of the steer axis, + leaning rearward at the top",
            ge=-math.pi / 6,
            le=math.pi / 6,
        )
        | None
    ) = None
    mechanical_trail: (
        Q(
            "length",
            "Front wheels: distance the steer axis meets the ground ahead of the contact centre (default 0)",
            ge=-0.5,
            le=0.5,
        )
        | None
    ) = None


def _pair(value: Any) -> Any:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise PydanticCustomError(
            "quantity",
            "{problem}",
            {"problem": "not a [load, stiffness] pair", "expected": 'e.g. ["2200 N", "546 N/deg"]'},
        )
    return value


StiffnessPoint = Annotated[
    tuple[Q("force", "Per-tyre vertical load", gt=0), Q("cornering_stiffness", "Per-tyre cornering stiffness", gt=0)],
    BeforeValidator(_pair),
]


class Curve(Section):
    load: Q("force", "Per-tyre vertical load of this measured curve", gt=0)
    slip_angle: list[Q("angle", "Slip angle", ge=0)] = Field(
        min_length=2,
        description="Slip angles of the curve, ascending, >= 0 (the model mirrors them for negative angles)",
    )
    lateral_force: list[Q("force", "Lateral force", ge=0)] = Field(
        min_length=2, description="Lateral force at each slip angle, >= 0, rising from zero"
    )

    @model_validator(mode="after")
    def _same_length(self):
        if len(self.slip_angle) != len(self.lateral_force):
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {
                    "problem": "slip_angle and lateral_force differ in length",
                    "expected": f"{len(self.slip_angle)} lateral forces",
                },
            )
        if any(b <= a for a, b in zip(self.slip_angle, self.slip_angle[1:], strict=False)):
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {"problem": "slip angles not ascending", "expected": "strictly ascending slip angles"},
            )
        first = next((f for a, f in zip(self.slip_angle, self.lateral_force, strict=True) if a > 0), None)
        if first is None or first <= 0:
            raise custom_error(
                "no cornering stiffness: the force at the first positive slip angle is 0",
                "a lateral force > 0 at the first slip angle above 0",
                "lateral_force",
            )
        return self


class TireParameters(Section):
    """Tyre data; every value is per tyre."""

    rolling_radius: Q("length", "Tyre rolling radius", gt=0) | None = None
    model: Literal["linear", "magic-formula", "dugoff", "table", "brush", "burckhardt"] | None = Field(
        None, description="Tyre force model (default: table when the axle has curves, else linear)"
    )
    cornering_stiffness: Q("cornering_stiffness", "Cornering stiffness per tyre at its static load", gt=0) | None = None
    cornering_stiffness_table: list[StiffnessPoint] | None = Field(
        None, description="Per-tyre cornering stiffness vs per-tyre load: [[load, stiffness], ...], piecewise linear"
    )
    camber_stiffness: Q("cornering_stiffness", "Camber stiffness per tyre (default 0)", ge=0) | None = None
    pneumatic_trail: Q("length", "Pneumatic trail (default 0)", ge=0) | None = None
    mu: Q("dimensionless", "Peak friction of this tyre (default road.mu)", ge=0.01, le=3) | None = None
    nominal_load: (
        Q(
            "force",
            "magic-formula: load at which mu applies, the same for every tyre (default W/4, the car's mean static "
            "load per tyre)",
            gt=0,
        )
        | None
    ) = None
    load_sensitivity: (
        Q("dimensionless", "magic-formula: d(mu)/mu per d(Fz)/Fz_nominal (default -0.1)", ge=-1, le=1) | None
    ) = None
    shape: Q("dimensionless", "magic-formula: shape factor C (default 1.3)", gt=0, lt=2) | None = None
    curvature: Q("dimensionless", "magic-formula: curvature factor E (default 0)", ge=-10, le=1) | None = None
    longitudinal_stiffness: (
        Q(
            "force",
            "Longitudinal slip stiffness per tyre, force per unit slip (default 15 x load): combined slip and wheel "
            "lock",
            gt=0,
        )
        | None
    ) = None
    longitudinal_shape: (
        Q(
            "dimensionless",
            "magic-formula: longitudinal shape factor (accepted; combined slip uses the lateral curve as its master "
            "curve, so it is not used)",
            gt=0,
            lt=2,
        )
        | None
    ) = None
    sliding_mu: (
        Q("dimensionless", "Friction of a locked, sliding tyre (default 0.8 x mu; brush: mu)", gt=0, le=3) | None
    ) = None
    curves: list[Curve] | None = Field(None, description="table: measured lateral-force curves at several loads")
    tir: str | None = Field(
        None,
        min_length=1,
        max_length=4096,
        description="Magic Formula property file (.tir), its path relative to the spec (stdin: to the current "
        "directory); sets the model",
    )
    contact_pressure: Literal["parabolic", "uniform"] | None = Field(
        None,
        description="brush: pressure distribution along the contact patch (default parabolic, Pacejka; "
        "uniform: the TME102 exam's elastic foundation)",
    )
    tread_stiffness: (
        Q(
            "pressure",
            "brush: tread stiffness per unit length of contact patch, c (with contact_length "
            "gives cornering_stiffness = c l^2/2)",
            gt=0,
        )
        | None
    ) = None
    contact_length: (
        Q("length", "brush: contact patch length l = 2a (for tread_stiffness, and the aligning moment)", gt=0) | None
    ) = None
    surface: Literal["dry-asphalt", "wet-asphalt", "cobblestone", "snow", "ice"] | None = Field(
        None, description="burckhardt: road surface of Burckhardt's published c1, c2, c3 (or give c1, c2, c3)"
    )
    c1: Q("dimensionless", "burckhardt: c1 of mu(s) = c1 (1 - exp(-c2 s)) - c3 s", gt=0, le=3) | None = None
    c2: Q("dimensionless", "burckhardt: c2 of mu(s) = c1 (1 - exp(-c2 s)) - c3 s", gt=0, le=1e4) | None = None
    c3: Q("dimensionless", "burckhardt: c3 of mu(s) = c1 (1 - exp(-c2 s)) - c3 s", ge=0, le=10) | None = None
    revs_per_km: (
        Q("dimensionless", "Tyre revolutions per km, alternative to rolling_radius (r = 1000 m / (2 pi revs))", gt=0)
        | None
    ) = None

    @field_validator("cornering_stiffness_table")
    @classmethod
    def _table_ascending(cls, t):
        if t is not None:
            if len(t) < 2:
                raise PydanticCustomError(
                    "quantity",
                    "{problem}",
                    {"problem": "too few points", "expected": "at least two [load, stiffness] pairs"},
                )
            if any(b[0] <= a[0] for a, b in zip(t, t[1:], strict=False)):
                raise PydanticCustomError(
                    "quantity", "{problem}", {"problem": "loads not ascending", "expected": "strictly ascending loads"}
                )
        return t

    @field_validator("curves")
    @classmethod
    def _distinct_loads(cls, curves):
        if curves:
            loads = [c.load for c in curves]
            for i, load in enumerate(loads):
                if load in loads[:i]:
                    raise custom_error(f"two curves at the same load ({load:g} N)", "one curve per load", f"[{i}].load")
        return curves


class AxleSpec(TireParameters):
    """One axle of ``[[axles]]`` (front to rear) or of a unit's ``[[units.axles]]``: where it is,
    what it carries, whether it steers; its tyre keys (per tyre) as ``[tires.front]``'s, over
    the shared ``[tires]``."""

    position: (
        Q(
            "length",
            "Distance behind the first axle ([[units]]: behind the unit's first axle; a semitrailer's: behind its "
            "kingpin); the first axle's is 0 and may be omitted",
            ge=0,
        )
        | None
    ) = None
    load: Q("axle_load", "Static axle load on level ground (all its tyres; a combination's: coupled)", gt=0)
    steered: bool = Field(False, description="The axle steers with the steer angle delta (default false)")
    tire_count: int = Field(
        2, ge=1, le=16, description="Tyres on the axle (default 2; 4 for twin tyres): per-tyre load = load / count"
    )
    track: Q("length", "Track of the axle (wheel centre to wheel centre)", gt=0) | None = None
    roll_stiffness: Q("roll_stiffness", "Roll stiffness of the axle's suspension", gt=0) | None = None


class UnitSpec(Section):
    """One unit of an articulated combination (``[[units]]``, the tractor first)."""

    name: str | None = Field(None, min_length=1, description="Label of the unit (e.g. tractor, semitrailer)")
    fifth_wheel_position: (
        Q(
            "length",
            "Where the next unit's kingpin couples, behind this unit's first axle (the last unit has none)",
            gt=0,
        )
        | None
    ) = None
    axles: list[AxleSpec] = Field(min_length=1, description="The unit's axles, front to rear")


class Tires(TireParameters):
    front: TireParameters | None = Field(None, description="Front tyres: overrides the shared [tires] values")
    rear: TireParameters | None = Field(None, description="Rear tyres: overrides the shared [tires] values")

    @model_validator(mode="after")
    def _table_needs_curves(self):
        """model = "table" on an axle (its own or the shared one) needs curves for that axle."""
        for axle in ("front", "rear"):
            own = getattr(self, axle)
            model = own.model if own is not None and own.model is not None else self.model
            curves = own.curves if own is not None and own.curves is not None else self.curves
            if model == "table" and not curves:
                key = f"{axle}.curves" if own is not None and own.model == "table" else "curves"
                which = "" if key == "curves" else f" for the {axle} tyres"
                raise custom_error(
                    f'model "table" needs measured curves{which}',
                    f"[[tires.curves]] or [[tires.{axle}.curves]] with load, slip_angle and lateral_force",
                    key,
                )
        return self


class Proportioning(Section):
    kind: Literal["valve", "fixed"] = Field(
        description="valve: equal pressure up to the knee, then slope; fixed: constant front share"
    )
    knee_pressure: (
        Q("pressure", "valve: front pressure above which the rear pressure rises at `slope`", gt=0) | None
    ) = None
    slope: Q("dimensionless", "valve: rear pressure rise per unit front pressure above the knee", ge=0, le=1) | None = (
        None
    )
    front_share: Q("dimensionless", "fixed: front brake force / total brake force", gt=0, lt=1) | None = None

    @model_validator(mode="after")
    def _needs(self):
        keys = {"valve": ("knee_pressure", "slope"), "fixed": ("front_share",)}
        required = keys[self.kind]
        missing = [k for k in required if getattr(self, k) is None]
        if missing:
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {
                    "problem": f"proportioning kind '{self.kind}' needs {', '.join(missing)}",
                    "expected": ", ".join(f"{k} = ..." for k in required),
                },
            )
        other = "fixed" if self.kind == "valve" else "valve"
        unused = [k for k in keys[other] if getattr(self, k) is not None]
        if unused:  # a key of the other kind would be silently ignored
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {
                    "problem": f"{', '.join(unused)} belongs to kind '{other}', not '{self.kind}'",
                    "expected": ", ".join(f"{k} = ..." for k in required) + " only",
                },
            )
        return self


class Brakes(Section):
    front_gain: Q("brake_gain", "Brake torque per unit line pressure, per front brake", gt=0) | None = None
    rear_gain: Q("brake_gain", "Brake torque per unit line pressure, per rear brake", gt=0) | None = None
    proportioning: Proportioning | None = Field(None, description="Front/rear brake proportioning")
    pedal_ratio: (
        Q(
            "dimensionless",
            "Brake pedal lever ratio (push-rod force / pedal force), for stopping --pedal-force",
            gt=0,
            le=100,
        )
        | None
    ) = None
    master_cylinder_diameter: (
        Q(
            "length",
            "Master-cylinder bore, for stopping --pedal-force: line pressure = pedal force x pedal_ratio x "
            "booster_gain / bore area",
            gt=0,
        )
        | None
    ) = None
    booster_gain: Q("dimensionless", "Brake booster force ratio (default 1: no booster)", ge=1, le=100) = 1.0


_YAW_SLOPE_WHY = (
    "thin-aerofoil theory's 2 pi per rad is the steepest slope a lifting surface reaches, and a car body's side "
    "force slope is about 2 per rad"
)


class Aero(Section):
    drag_coefficient: Q("dimensionless", "Aerodynamic drag coefficient C_D", ge=0, le=3) | None = None
    frontal_area: (
        Q(
            "area",
            "Frontal area A",
            gt=0,
            le=30,
            why="road vehicles are at most about 2.6 m wide and 4.6 m high (12 m²); 30 m² leaves room for "
            "oversize loads",
        )
        | None
    ) = None
    air_density: Q(
        "density",
        "Air density (default 1.225 kg/m^3)",
        ge=0.3,
        le=3,
        why="the densities of air within the pressure and temperature bounds (ideal gas: 0.31 kg/m^3 at 30 kPa "
        "and 340 K, 2.9 kg/m^3 at 150 kPa and 180 K)",
    ) = 1.225
    rolling_resistance_coefficient: (
        Q(
            "dimensionless",
            "Rolling resistance coefficient f_r",
            ge=0,
            le=ROLLING_RESISTANCE_MAX,
            why=ROLLING_RESISTANCE_WHY,
        )
        | None
    ) = None
    rolling_resistance_linear_coefficient: (
        Q(
            "dimensionless",
            "f_1 of f_r = f_o + f_1 (V/100 mph) + 3.24 f_s (V/100 mph)^2.5, f_o = rolling_resistance_coefficient "
            "(Gillespie: 0.01(1 + V/100) is f_o = f_1 = 0.01; default 0)",
            ge=0,
            le=ROLLING_RESISTANCE_MAX,
            why=f"the term at most {ROLLING_RESISTANCE_MAX:g} at 100 mph, as f_o; and f_r itself is refused above "
            f"{ROLLING_RESISTANCE_MAX:g} at the speeds of a run",
        )
        | None
    ) = None
    rolling_resistance_speed_coefficient: (
        Q(
            "dimensionless",
            "f_s, the speed effect coefficient of that formula (Gillespie's SAE form; default 0)",
            ge=0,
            le=0.15,
            why=f"the term 3.24 f_s at most {ROLLING_RESISTANCE_MAX:g} at 100 mph, as f_o; and f_r itself is refused "
            f"above {ROLLING_RESISTANCE_MAX:g} at the speeds of a run",
        )
        | None
    ) = None
    lift_coefficient: (
        Q("dimensionless", "Lift coefficient C_L (+ up), whole car, at the mid-wheelbase", ge=-10, le=10) | None
    ) = None
    lift_coefficient_front: (
        Q(
            "dimensionless",
            "Front-axle lift coefficient C_Lf (with _rear, instead of lift_coefficient and "
            "pitching_moment_coefficient)",
            ge=-10,
            le=10,
        )
        | None
    ) = None
    lift_coefficient_rear: Q("dimensionless", "Rear-axle lift coefficient C_Lr", ge=-10, le=10) | None = None
    side_force_coefficient: (
        Q(
            "per_angle",
            'Side-force coefficient per unit aerodynamic yaw angle, dC_S/dbeta (bare number per rad; "0.035/deg" '
            "accepted)",
            ge=-10,
            le=10,
            why=_YAW_SLOPE_WHY,
        )
        | None
    ) = None
    pitching_moment_coefficient: (
        Q(
            "dimensionless",
            "Pitching moment coefficient C_PM (+ nose up), about the mid-wheelbase at the ground",
            ge=-10,
            le=10,
        )
        | None
    ) = None
    yawing_moment_coefficient: (
        Q(
            "per_angle",
            'Yawing moment coefficient per unit aerodynamic yaw angle (+ turns the nose downwind; per rad, or "/deg")',
            ge=-10,
            le=10,
            why=_YAW_SLOPE_WHY,
        )
        | None
    ) = None
    rolling_moment_coefficient: (
        Q(
            "per_angle",
            'Rolling moment coefficient per unit aerodynamic yaw angle (+ leans the car downwind; per rad, or "/deg")',
            ge=-10,
            le=10,
            why=_YAW_SLOPE_WHY,
        )
        | None
    ) = None
    reference_length: (
        Q("length", "Characteristic length L of the moment coefficients (default geometry.wheelbase)", gt=0) | None
    ) = None
    air_temperature: (
        Temperature(
            'Air temperature, "15 degC", "59 degF" or K (bare number); with air_pressure gives the air density '
            "(Gillespie ch. 4), not together with air_density. Accepted "
            f"{TEMPERATURE_RANGE[0]:g} to {TEMPERATURE_RANGE[1]:g} K: {TEMPERATURE_WHY}"
        )
        | None
    ) = None
    air_pressure: (
        Q(
            "pressure",
            "Barometric pressure; with air_temperature gives the air density",
            ge=30e3,
            le=150e3,
            why="from the air 9 km up (above Everest; the highest roads, at 5.8 km, have about 50 kPa) to that of "
            "the deepest mines (about 140 kPa at 3.9 km down)",
        )
        | None
    ) = None

    @model_validator(mode="after")
    def _road_load_keys(self):
        given = self.model_fields_set
        if "air_density" in given and (self.air_temperature is not None or self.air_pressure is not None):
            key = "air_temperature" if self.air_temperature is not None else "air_pressure"
            raise custom_error(
                "ambiguous: air_density given together with the air state it follows from",
                "either air_density, or air_temperature and air_pressure",
                key,
            )
        if (self.air_temperature is None) != (self.air_pressure is None):
            other = "air_pressure" if self.air_pressure is None else "air_temperature"
            raise custom_error(
                f"the air density needs {other} too", "both air_temperature and air_pressure (or air_density)", other
            )
        if (self.lift_coefficient_front is None) != (self.lift_coefficient_rear is None):
            other = "lift_coefficient_rear" if self.lift_coefficient_rear is None else "lift_coefficient_front"
            raise custom_error(
                "axle lift coefficients come in pairs", "both lift_coefficient_front and lift_coefficient_rear", other
            )
        if self.lift_coefficient_front is not None:
            for key in ("lift_coefficient", "pitching_moment_coefficient"):
                if getattr(self, key) is not None:
                    raise custom_error(
                        f"ambiguous: {key} and the axle lift coefficients given",
                        "either lift_coefficient_front/_rear (they give the lift and the pitching moment) "
                        "or lift_coefficient with pitching_moment_coefficient",
                        key,
                    )
        for key in ("rolling_resistance_linear_coefficient", "rolling_resistance_speed_coefficient"):
            if getattr(self, key) is not None and self.rolling_resistance_coefficient is None:
                raise custom_error(
                    "a speed term without the basic coefficient f_o",
                    "rolling_resistance_coefficient = f_o as well (0 if there is none)",
                    key,
                )
        return self

    center_of_pressure_ahead_of_cg: (
        Q(
            "length",
            "Side-force centre of pressure ahead of the CG (negative: behind); transient's side-wind response",
            ge=-100,
            le=100,
        )
        | None
    ) = None


def _curve_pair(value: Any) -> Any:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise PydanticCustomError(
            "quantity",
            "{problem}",
            {"problem": "not an [engine speed, value] pair", "expected": 'e.g. ["4400 rpm", "272.6 N*m"]'},
        )
    return value


TorquePoint = Annotated[
    tuple[Q("rotational_speed", "Engine speed", gt=0), Q("torque", "Full-load engine torque", ge=0)],
    BeforeValidator(_curve_pair),
]
PowerPoint = Annotated[
    tuple[Q("rotational_speed", "Engine speed", gt=0), Q("power", "Full-load engine power", ge=0)],
    BeforeValidator(_curve_pair),
]


def _shift(value: Any) -> Any:
    """``"optimal"`` or an engine speed (SI float)."""
    if value == "optimal":
        return value
    try:
        x = to_si(value, "rotational_speed")
    except QuantityError:
        raise PydanticCustomError(
            "quantity",
            "{problem}",
            {"problem": "not a shift rule", "expected": '"optimal" or an engine speed, e.g. "5000 rpm"'},
        ) from None
    if not 0 < x <= LIMITS["rotational_speed"][1]:
        raise PydanticCustomError(
            "quantity", "{problem}", {"problem": "out of range", "expected": "an engine speed > 0"}
        )
    return x


ShiftRule = Annotated[
    Literal["optimal"] | float,
    BeforeValidator(_shift),
    WithJsonSchema(
        {
            "description": 'Shift rule: "optimal" (tractive-effort crossing) or an engine speed, e.g. "5000 rpm"',
            "anyOf": [{"type": "number"}, {"type": "string"}],
        }
    ),
]


class Engine(Section):
    torque_curve: list[TorquePoint] | None = Field(
        None,
        description="Full-load torque vs engine speed: [[speed, torque], ...] (bare: rad/s, N·m), speeds ascending, "
        "piecewise linear",
    )
    power_curve: list[PowerPoint] | None = Field(
        None,
        description="Full-load power vs engine speed: [[speed, power], ...] (bare: rad/s, W), alternative to "
        "torque_curve; power piecewise linear",
    )
    idle_speed: Q("rotational_speed", "Lowest engine speed in gear (default: the first curve point)", gt=0) | None = (
        None
    )
    redline: Q("rotational_speed", "Highest engine speed (default: the last curve point)", gt=0) | None = None
    inertia: Q("inertia", "Engine rotating parts, flywheel included (default 0)", ge=0) | None = None

    @model_validator(mode="after")
    def _curve(self):
        if self.torque_curve is not None and self.power_curve is not None:
            raise custom_error(
                "ambiguous: both torque_curve and power_curve given",
                "one of torque_curve or power_curve",
                "power_curve",
            )
        name = "torque_curve" if self.torque_curve is not None else "power_curve"
        curve = self.torque_curve if self.torque_curve is not None else self.power_curve
        if curve is None:
            return self
        if len(curve) < 2:
            raise custom_error("too few points", "at least two [engine speed, value] pairs", name)
        speeds = [p[0] for p in curve]
        for i, (a, b) in enumerate(zip(speeds, speeds[1:], strict=False)):
            if b <= a:
                raise custom_error(
                    "engine speeds not ascending", "strictly ascending engine speeds", f"{name}[{i + 1}]"
                )
        low, high = speeds[0], speeds[-1]
        idle, red = self.idle_speed, self.redline
        rpm = 30 / math.pi
        i = None if idle is None else first_where((idle < low) | (idle >= high))
        if i is not None:
            raise custom_error(
                f"outside the {name}",
                f"an idle speed from {low * rpm:g} rpm (the first point) to below {high * rpm:g} rpm",
                "idle_speed",
                f"{at(idle, i) * rpm:g} rpm{point_text(i, idle)}",
            )
        top = red if red is not None else high
        i = None if red is None else first_where(red > high)
        if i is not None:
            raise custom_error(
                f"beyond the {name}",
                f"a redline at most {high * rpm:g} rpm (the last point)",
                "redline",
                f"{at(red, i) * rpm:g} rpm{point_text(i, red)}",
            )
        i = first_where(top <= (idle if idle is not None else low))
        if i is not None:
            raise custom_error(
                "not above the idle speed",
                "a redline above idle_speed",
                "redline",
                f"{at(top, i) * rpm:g} rpm{point_text(i, top, idle)}",
            )
        return self


class Transmission(Section):
    ratios: list[Q("dimensionless", "Gear ratio", gt=0)] | None = Field(
        None, min_length=1, description="Gear ratios N_t, first gear first, strictly descending"
    )
    efficiencies: list[Q("dimensionless", "Gear efficiency", gt=0, le=1)] | None = Field(
        None, description="Efficiency per gear, one per ratio (default 1)"
    )
    inertias: list[Q("inertia", "Gear inertia", ge=0)] | None = Field(
        None,
        description="Transmission inertia per gear, seen from the engine side, one per ratio (bare: kg·m²; default 0)",
    )
    shift: ShiftRule = Field(
        "optimal", description='Shift rule: "optimal" (tractive-effort crossing) or an engine speed, e.g. "5000 rpm"'
    )
    shift_time: Q("time", "Time per up-shift with no drive (default 0)", ge=0) = 0.0

    @model_validator(mode="after")
    def _gears(self):
        if self.ratios is None:
            for name in ("efficiencies", "inertias"):
                if getattr(self, name) is not None:
                    raise custom_error(f"{name} without ratios", "transmission.ratios = [...] as well", name)
            return self
        for i, (a, b) in enumerate(zip(self.ratios, self.ratios[1:], strict=False)):
            if b >= a:
                raise custom_error(
                    "ratios not descending",
                    "strictly descending ratios, first gear first",
                    f"ratios[{i + 1}]",
                    f"{b:g} after {a:g}",
                )
        for name in ("efficiencies", "inertias"):
            values = getattr(self, name)
            if values is not None and len(values) != len(self.ratios):
                raise custom_error(
                    f"{len(values)} {name} for {len(self.ratios)} gears",
                    f"one value per gear ({len(self.ratios)})",
                    name,
                )
        return self


_SPRING_WHY = (
    "softer than 1 N/mm, a 250 kg corner would sag 2.5 m on its spring, more than any suspension travel; "
    "stiffer than 10 000 N/mm (ten times a heavy truck's) is a rigid mount"
)
_TIRE_RATE_WHY = (
    "a car tyre is 150-300 N/mm and a truck tyre about 1000; below 10 N/mm a 250 kg corner would sit 0.25 m "
    "down on its tyre, above 10 000 N/mm it is no pneumatic tyre"
)
_UNSPRUNG_WHY = "no wheel with its tyre, hub and brake weighs less than 1 kg"
_DAMPING_WHY = "1 MN at 1 m/s is a hundred times a heavy truck's damper: beyond it the damper is a rigid link"


class Ride(Section):
    """Ride data, per wheel (contract section 6): issue 14's ``ride`` and ``anti-squat``."""

    front_spring_rate: (
        Q("spring_rate", "Front suspension rate at the wheel, per wheel", ge=1e3, le=1e7, why=_SPRING_WHY) | None
    ) = None
    rear_spring_rate: (
        Q("spring_rate", "Rear suspension rate at the wheel, per wheel", ge=1e3, le=1e7, why=_SPRING_WHY) | None
    ) = None
    front_axle_spring_rate: (
        Q(
            "spring_rate",
            "Front suspension rate at the wheels, both wheels of the axle together (twice the per-wheel rate; "
            "instead of front_spring_rate)",
            ge=2e3,
            le=2e7,
            why="twice the per-wheel bounds",
        )
        | None
    ) = None
    rear_axle_spring_rate: (
        Q(
            "spring_rate",
            "Rear suspension rate at the wheels, both wheels of the axle together (twice the per-wheel rate; "
            "instead of rear_spring_rate)",
            ge=2e3,
            le=2e7,
            why="twice the per-wheel bounds",
        )
        | None
    ) = None
    front_tire_rate: (
        Q(
            "spring_rate",
            "Front tyre vertical rate, per tyre, in series with the spring (ride rate); none = rigid tyre",
            ge=1e4,
            le=1e7,
            why=_TIRE_RATE_WHY,
        )
        | None
    ) = None
    rear_tire_rate: (
        Q(
            "spring_rate",
            "Rear tyre vertical rate, per tyre, in series with the spring (ride rate); none = rigid tyre",
            ge=1e4,
            le=1e7,
            why=_TIRE_RATE_WHY,
        )
        | None
    ) = None
    front_unsprung_mass: (
        Q(
            "mass",
            "Front unsprung mass, per wheel (wheel hop; subtracted from the sprung mass); none = 0",
            ge=1,
            why=_UNSPRUNG_WHY,
        )
        | None
    ) = None
    rear_unsprung_mass: (
        Q(
            "mass",
            "Rear unsprung mass, per wheel (wheel hop; subtracted from the sprung mass); none = 0",
            ge=1,
            why=_UNSPRUNG_WHY,
        )
        | None
    ) = None
    front_damping: (
        Q(
            "damping",
            "Front damper coefficient at the wheel, per wheel (damping ratio, quarter-car modes)",
            gt=0,
            le=1e6,
            why=_DAMPING_WHY,
        )
        | None
    ) = None
    rear_damping: (
        Q(
            "damping",
            "Rear damper coefficient at the wheel, per wheel (damping ratio, quarter-car modes)",
            gt=0,
            le=1e6,
            why=_DAMPING_WHY,
        )
        | None
    ) = None
    dynamic_index: (
        Q(
            "dimensionless",
            "Dynamic index DI = k_y^2/(a b) of the sprung mass (alternative to pitch_inertia)",
            gt=0,
            le=10,
        )
        | None
    ) = None
    pitch_inertia: (
        Q("inertia", "Pitch moment of inertia of the sprung mass about its CG (alternative to dynamic_index)", gt=0)
        | None
    ) = None

    @model_validator(mode="after")
    def _one_spring_rate_per_end(self):
        for end in ("front", "rear"):
            wheel, axle = getattr(self, f"{end}_spring_rate"), getattr(self, f"{end}_axle_spring_rate")
            if wheel is not None and axle is not None:
                raise custom_error(
                    f"ambiguous: both {end}_spring_rate and {end}_axle_spring_rate given",
                    f"one of them: {end}_spring_rate per wheel, or {end}_axle_spring_rate for both wheels together",
                    f"{end}_axle_spring_rate",
                    f"{end}_spring_rate = {at(wheel, 0):g} N/m, {end}_axle_spring_rate = {at(axle, 0):g} N/m"
                    + point_text(0, wheel, axle),
                )
        return self

    @model_validator(mode="after")
    def _one_pitch_inertia(self):
        if self.dynamic_index is not None and self.pitch_inertia is not None:
            raise custom_error(
                "ambiguous: both dynamic_index and pitch_inertia given",
                "one of them",
                "pitch_inertia",
                f"dynamic_index = {at(self.dynamic_index, 0):g}, pitch_inertia = {at(self.pitch_inertia, 0):g} kg*m^2"
                + point_text(0, self.dynamic_index, self.pitch_inertia),
            )
        return self


Scalar = Annotated[float | int | str | bool, BeforeValidator(_finite)]


class Check(Section):
    metric: str = Field(description="<command>.<summary key>, SI names, e.g. traction.max_acceleration_g")
    min: Annotated[float, BeforeValidator(_finite)] | None = Field(
        None, description="Pass if the metric is >= min (SI display units)"
    )
    max: Annotated[float, BeforeValidator(_finite)] | None = Field(None, description="Pass if the metric is <= max")
    value: Annotated[float, BeforeValidator(_finite)] | None = Field(
        None, description="Expected value; with tolerance or rel_tolerance (default exact to 1e-9 relative)"
    )
    tolerance: Annotated[float, BeforeValidator(_finite)] | None = Field(
        None, ge=0, description="Absolute tolerance on value (not with rel_tolerance)"
    )
    rel_tolerance: Annotated[float, BeforeValidator(_finite)] | None = Field(
        None, ge=0, description="Relative tolerance on value (not with tolerance)"
    )
    equals: str | None = Field(None, description="Expected string (e.g. steer_class, limit_behaviour)")
    options: dict[str, Scalar | list[Scalar]] = Field(
        default_factory=lambda: {}, description="Options passed to the calculator"
    )
    spec: str | None = Field(None, description="Baseline files only: the spec path this check belongs to")
    vehicle: str | None = Field(None, description="Baseline files only: the vehicle name this check belongs to")

    @model_validator(mode="after")
    def _one_form(self):
        bounded = self.min is not None or self.max is not None
        valued = self.value is not None
        if sum((bounded, valued, self.equals is not None)) != 1:
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {"problem": "a check needs exactly one of min/max, value, equals", "expected": "e.g. min = 0.3"},
            )
        if (self.tolerance is not None or self.rel_tolerance is not None) and not valued:
            raise PydanticCustomError(
                "quantity",
                "{problem}",
                {"problem": "tolerance without value", "expected": "value = ... with tolerance"},
            )
        if self.tolerance is not None and self.rel_tolerance is not None:  # "either" and "both" would differ
            raise custom_error(
                "tolerance and rel_tolerance together",
                "one of them: tolerance absolute, rel_tolerance relative to value",
                "rel_tolerance",
                f"tolerance = {self.tolerance!r}, rel_tolerance = {self.rel_tolerance!r}",
            )
        if self.min is not None and self.max is not None and self.min > self.max:
            raise custom_error(
                "min is above max, so the check can never pass",
                "min <= max",
                "min",
                f"min = {self.min!r}, max = {self.max!r}",
            )
        return self


class Spec(Section):
    """A whole vehicle specification file."""

    vdyn: Literal[1] = Field(description="Format version, must be 1")
    name: str = Field(min_length=1, description="Vehicle name, shown in outputs")
    notes: str | None = Field(None, description="Free text: sources, assumptions")
    # an absent section is {} validated by Spec's validator (a default_factory would build the
    # section's own validator as well: deferred building, see Section)
    mass: Mass = Field({}, validate_default=True)
    geometry: Geometry = Field({}, validate_default=True)
    road: Road = Field({}, validate_default=True)
    driveline: Driveline = Field({}, validate_default=True)
    suspension: Suspension = Field({}, validate_default=True)
    steering: Steering = Field({}, validate_default=True)
    tires: Tires = Field({}, validate_default=True)
    brakes: Brakes = Field({}, validate_default=True)
    aero: Aero = Field({}, validate_default=True)
    engine: Engine = Field({}, validate_default=True)
    transmission: Transmission = Field({}, validate_default=True)
    ride: Ride = Field({}, validate_default=True)
    axles: list[AxleSpec] | None = Field(
        None, description="n axles, front to rear, instead of the two-axle keys (contract section 7)"
    )
    units: list[UnitSpec] | None = Field(
        None, description="An articulated combination: the tractor, then the semitrailer"
    )
    # A lambda, not `list`: pydantic reads each factory's signature, and a builtin's costs ~2 ms
    # at import (inspect parses its text signature with the tokenizer).
    checks: list[Check] = Field(default_factory=lambda: [], description="Regression checks, see `vdyn check`")

    @model_validator(mode="after")
    def _cg_below_wheelbase(self):
        h, wheelbase = self.mass.cg_height, self.geometry.wheelbase
        i = None if h is None or wheelbase is None else first_where(h >= wheelbase)
        if i is not None:
            raise custom_error(
                "not below the wheelbase",
                f"a CG height below geometry.wheelbase = {at(wheelbase, i):g} m: "
                "higher, the car pitches over before it brakes or accelerates at 1 g",
                "mass.cg_height",
                f"{at(h, i):g} m{point_text(i, h, wheelbase)}",
            )
        return self

    @model_validator(mode="after")
    def _powertrain_rules(self):
        """A shift speed inside the engine's range; rolling_radius and revs_per_km agreeing."""
        e, shift = self.engine, self.transmission.shift
        curve = e.torque_curve if e.torque_curve is not None else e.power_curve
        if curve is not None and shift != "optimal":
            rpm = 30 / math.pi
            low = e.idle_speed if e.idle_speed is not None else curve[0][0]
            high = e.redline if e.redline is not None else curve[-1][0]
            i = first_where((shift <= low) | (shift > high))
            if i is not None:
                raise custom_error(
                    "outside the engine's speed range",
                    f"a shift speed above the idle speed "
                    f"({at(low, i) * rpm:g} rpm) and at most the redline ({at(high, i) * rpm:g} rpm)",
                    "transmission.shift",
                    f"{shift * rpm:g} rpm{point_text(i, low, high)}",
                )
        for where, t in (("tires", self.tires), ("tires.front", self.tires.front), ("tires.rear", self.tires.rear)):
            if t is not None and t.revs_per_km is not None and t.rolling_radius is not None:
                r = 1000.0 / (2 * math.pi * t.revs_per_km)
                i = first_where(abs(r - t.rolling_radius) > 0.005 * t.rolling_radius)
                if i is not None:
                    raise custom_error(
                        f"contradicts {where}.rolling_radius",
                        f"one of them, or both agreeing to 0.5 % (revs_per_km gives r = {at(r, i):.5g} m)",
                        f"{where}.revs_per_km",
                        f"{at(t.revs_per_km, i):g} against {at(t.rolling_radius, i):.5g} m"
                        + point_text(i, t.revs_per_km, t.rolling_radius),
                    )
        return self


def submodel(annotation: Any) -> type[BaseModel] | None:
    """The first pydantic model inside an annotation (``Mass | None``, ``list[Curve]`` …)."""
    import typing

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = submodel(arg)
        if found is not None:
            return found
    return None


def field_meta(field) -> tuple[str | None, str]:
    """(dimension, description) of a model field, looking inside ``Q(...) | None`` unions."""
    import typing

    from pydantic.fields import FieldInfo

    dim, desc = None, field.description or ""
    metas = list(field.metadata)
    for arg in typing.get_args(field.annotation):
        metas += list(getattr(arg, "__metadata__", ()))
    for meta in metas:
        if isinstance(meta, Dim):
            dim = str(meta)
        elif isinstance(meta, FieldInfo) and meta.description and not desc:
            desc = meta.description
    return dim, desc
