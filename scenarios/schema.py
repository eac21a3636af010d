"""Scenario files: load, validate, resolve to SI.

A scenario is data: which car, tyres and actuator, the road, the driver's demand, ABS on
or off, and how long to simulate.  Its keys, their units (in the names), defaults and
ranges are declared once, in the pydantic models below (:class:`ScenarioFile` and its
sections); ``dehb schema`` prints them as a JSON Schema that editors use to check and
complete scenario files.  Everything is checked before anything runs; the first problem
raises :class:`~dehb_io.InputError` naming the file and the key, in one line
(``emergency_130.yaml: road.segments[1].mu_left: 1.7 is above the maximum 1.5``).

A scenario may start from another: ``base: other.yaml`` (relative to the file, or the
name of a shipped scenario) loads that file first and deep-merges this one over it
(mappings key by key, everything else replaced), so a twin is a few lines.  ``name`` and
``description`` belong to each file and are not inherited; file references in a base are
relative to the base.  A cycle of bases is an error.  A value a file takes from a base that
is out of range (or an unknown key there) is reported against that base, with the file whose
``base`` names it.

:func:`load_scenario` (a file) and :func:`scenario_from_dict` (a dict, e.g. built in
Python) return a :class:`Scenario`: SI units, parameter-set references resolved to names
or absolute paths, not yet loaded.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from dehb_io import (
    InputError,
    not_a_file,
    read_yaml,
    referenced,
    referenced_by,
    require_mapping,
    shown,
)
from vehicle.chassis import DT_MAX
from vehicle.parameters import resolve_tyre

VEHICLE_DT_MAX = DT_MAX   # s, the largest 14-DoF step vehicle/chassis.py vouches for
SCENARIO_DIR = Path(__file__).resolve().parent
CORNERS = ("FL", "FR", "RL", "RR")
#: the tyre set each tyre model takes when ``tyre.file`` is not given
DEFAULT_TYRE_SET = {"mf": "sedan_pac2002", "dugoff": "dugoff_dry_asphalt"}


# ---- the file's form: one pydantic model per section ------------------------------------


class _Section(BaseModel):
    """Unknown keys are refused, types are not coerced (``enabled: 1`` is not a bool),
    NaN and infinities are refused."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, allow_inf_nan=False)


def _fail(key: str, message: str) -> PydanticCustomError:
    """A cross-field error at ``key`` (relative to the section raising it)."""
    return PydanticCustomError("dehb", "{msg}", {"key": key, "msg": message})


NonEmpty = Annotated[str, Field(min_length=1)]


class Tyre(_Section):
    model: Literal["mf", "dugoff"] | None = Field(
        None, description="mf (Magic Formula) or dugoff; follows from tyre.file when not "
        "given, and must agree with it when given")
    file: NonEmpty | None = Field(
        None, description="a tyre set by name (sedan_pac2002, dugoff_dry_asphalt) or a "
        ".tir (Magic Formula) / .yaml (Dugoff) path relative to the scenario file; default "
        "the model's set (sedan_pac2002 for mf)")
    mu_scale: float = Field(1.0, ge=0.05, le=1.5,
                            description="road/tyre friction scale for all wheels")
    relaxation_scale: float = Field(
        1.0, ge=0.05, le=5.0, description="TNO LSGKP and LSGAL: scales the file's "
        "relaxation lengths")
    lmuv: float | None = Field(None, ge=0.0, le=2.0, description="TNO LMUV: friction falls "
                               "with slip speed, mu / (1 + LMUV Vs / V0); default: the tyre "
                               "file's (0 when it has none)")
    lmuv_reference_speed_mps: float | None = Field(
        None, ge=0.1, le=100.0, description="V0 of LMUV; default: the tyre file's LONGVL")


class CornerDesigns(_Section):
    FL: NonEmpty
    FR: NonEmpty
    RL: NonEmpty
    RR: NonEmpty


def _design_kind(v) -> str:
    return "*corners" if isinstance(v, dict) else "*all"


class Actuator(_Section):
    design: Annotated[
        Annotated[NonEmpty, Tag("*all")] | Annotated[CornerDesigns, Tag("*corners")],
        Discriminator(_design_kind),
    ] = Field("optimised", description="a design name (optimised, solution-a) or FILE.yaml "
              "for all four corners, or a mapping {FL: .., FR: .., RL: .., RR: ..}")
    params: NonEmpty = Field("default", description="corner parameters: default "
                             "(actuator/params/corner.yaml) or FILE.yaml")
    gains: NonEmpty = Field("default", description="cascade PID gains: default "
                            "(controllers/params/pid.yaml) or FILE.yaml of the same form, "
                            "holding gains for every design named")


class Segment(_Section):
    x_from_m: float = Field(ge=0.0, le=1e5, description="the segment starts here")
    mu_left: float = Field(ge=0.05, le=1.5, description="friction under the left wheels")
    mu_right: float = Field(ge=0.05, le=1.5, description="friction under the right wheels")


class Road(_Section):
    grade_pct: float = Field(0.0, ge=-30.0, le=30.0, description="uphill positive")
    path_radius_m: float = Field(
        0.0, ge=-1e5, le=1e5, description="the lane's centre line for the driver: 0 "
        "straight along x, else a circle (positive: left) tangent to x at the start")
    path_offset_m: float = Field(0.0, ge=-20.0, le=20.0,
                                 description="lateral offset of the lane (left +)")
    segments: list[Segment] = Field(
        default_factory=lambda: [Segment(x_from_m=0.0, mu_left=1.0, mu_right=1.0)],
        min_length=1, description="road friction from x_from_m on (mu-split, mu-jump)")

    @model_validator(mode="after")
    def _check(self):
        if self.path_radius_m != 0.0 and abs(self.path_radius_m) < 5.0:
            raise _fail("path_radius_m", f"{self.path_radius_m:g} m is tighter than a car can "
                        "turn (|R| >= 5 m, or 0 for a straight)")
        for i in range(1, len(self.segments)):
            if self.segments[i].x_from_m <= self.segments[i - 1].x_from_m:
                raise _fail(f"segments[{i}].x_from_m", "segments must start at increasing x")
        if self.segments[0].x_from_m != 0.0:
            raise _fail("segments[0].x_from_m", "the first segment must start at 0")
        return self


class Driver(_Section):
    t_start_s: float = Field(0.1, ge=0.0, le=10.0, description="start of the brake demand; "
                             "the stopping distance counts from it")
    p_demand_bar: float = Field(150.0, ge=0.0, le=200.0,
                                description="pressure demand per front corner")
    decel_demand_mps2: float | None = Field(
        None, ge=0.1, le=15.0, description="or a deceleration demand, turned into front "
        "pressure by the brake gains (open loop, as a pedal map); not both")
    rear_share: float = Field(1.0, ge=0.0, le=1.0, description="rear demand = rear_share x "
                              "front")
    front_share: float = Field(1.0, ge=0.0, le=1.0, description="front demand = front_share x "
                               "demand (0: the rear axle brakes alone)")
    ramp_s: float = Field(0.05, ge=0.0, le=2.0, description="the demand ramps from 0 in ramp_s")
    steering: Literal["none", "preview"] = Field(
        "none", description="none: the wheel stays straight; preview: MacAdam's lane-keeping "
        "driver (controllers/driver.py)")
    steering_params: dict[str, float] = Field(
        default_factory=dict, description="overrides of controllers/params/driver.yaml")
    hold_speed: bool = Field(False, description="the accelerator holds the initial speed "
                             "through the traction motors until the brake demand (a steady "
                             "state before braking, as ISO 7975 asks), released at t_start_s")

    @model_validator(mode="after")
    def _check(self):
        if {"p_demand_bar", "decel_demand_mps2"} <= self.model_fields_set:
            raise _fail("decel_demand_mps2",
                        "give either p_demand_bar or decel_demand_mps2, not both")
        return self


class Abs(_Section):
    enabled: bool = Field(True, description="the ECU's anti-lock control")
    type: Literal["threshold", "slip"] = Field(
        "threshold", description="acceleration-threshold cycling (controllers/abs.py) or "
        "continuous slip control (controllers/slip_abs.py)")
    params: NonEmpty = Field("default", description="default (controllers/params/abs.yaml, "
                             "or slip_abs.yaml for type slip) or FILE.yaml")


class Regen(_Section):
    enabled: bool = Field(False, description="the traction motors brake first (series "
                          "blending, controllers/blending.py); off: the paper's friction-only "
                          "stops")
    layout: Literal["front", "rear", "both", "in_wheel"] | None = Field(
        None, description="which motors regenerate; default the vehicle file's powertrain "
        "layout")


class Sim(_Section):
    # the ceiling covers the slowest stop the other ranges allow: 300 km/h on an effective
    # friction of 0.05 (ScenarioFile: segment mu x mu_scale >= 0.05) takes
    # 83.3 / (0.05 x 9.81) = 170 s, plus a brake start up to 10 s and a 2 s ramp
    t_end_s: float = Field(10.0, ge=0.01, le=300.0,
                           description="stops earlier once the car is at rest; a car still "
                           "moving at t_end_s is reported as not stopped")
    dt_s: float = Field(1e-4, ge=1e-6, le=1e-3, description="corner/control step")
    vehicle_substeps: int = Field(10, ge=1, le=100, description="corner/control steps per "
                                  "vehicle step (dt_s x substeps <= 1 ms: RK4 stability)")
    output_dt_s: float = Field(1e-3, ge=1e-5, le=1e-3,
                               description="trace sample spacing (>= dt_s)")

    @model_validator(mode="after")
    def _check(self):
        step = self.dt_s * self.vehicle_substeps
        if step > VEHICLE_DT_MAX * (1 + 1e-9):
            raise _fail("vehicle_substeps", f"the vehicle step dt_s * vehicle_substeps = "
                        f"{step:g} s exceeds {VEHICLE_DT_MAX:g} s, the step the 14-DoF car's "
                        "RK4 stability argument holds for (vehicle/chassis.py)")
        if self.output_dt_s < self.dt_s * (1 - 1e-9):
            raise _fail("output_dt_s", "must not be smaller than sim.dt_s")
        return self


class Thermal(_Section):
    enabled: bool = Field(False, description="disc and pad temperatures and the pad friction "
                          "fade fed back into the brake torque (actuator/thermal.py); off "
                          "keeps the paper's stops as they are")
    params: NonEmpty = Field("default", description="default (actuator/params/thermal.yaml) "
                             "or FILE.yaml")


class Outputs(_Section):
    plots: bool = Field(True, description="PNG plots beside the report")
    trace: bool = Field(True, description="trace.csv (summary.json and report.md are always "
                        "written)")


class Fault(_Section):
    """One corner fault (actuator/faults.py), switched on at ``t_s`` for the rest of the
    run."""

    corner: Literal["FL", "FR", "RL", "RR"]
    kind: Literal["motor_open", "motor_short", "actuator_stuck", "hydraulic_leak",
                  "pressure_sensor_stuck", "pressure_sensor_bias", "wheel_speed_lost"]
    t_s: float | None = Field(None, ge=0.0, le=120.0, description="onset; default the start "
                              "of the driver's demand")
    bias_bar: float | None = Field(None, ge=-150.0, le=150.0, description="the sensor's "
                                   "offset (pressure_sensor_bias only; default 30)")
    orifice_diameter_mm: float | None = Field(
        None, ge=1e-4, le=5.0, description="the leak's hole (hydraulic_leak only; default 0.3)")

    @model_validator(mode="after")
    def _check(self):
        if self.bias_bar is not None and self.kind != "pressure_sensor_bias":
            raise _fail("bias_bar", "only for kind pressure_sensor_bias")
        if self.orifice_diameter_mm is not None and self.kind != "hydraulic_leak":
            raise _fail("orifice_diameter_mm", "only for kind hydraulic_leak")
        return self


_SECTIONS = ("tyre", "actuator", "road", "driver", "abs", "regen", "sim", "outputs",
             "thermal")


class ScenarioFile(_Section):
    """A scenario file (or dict).  Units are in the key names; SI unless they say so."""

    model_config = ConfigDict(title="dehb scenario")

    base: NonEmpty | None = Field(
        None, description="start from this scenario (a file relative to this one, or a "
        "shipped name) and override its keys (deep merge)")
    name: NonEmpty | None = Field(None, description="output folder name; default the file's "
                                  "stem (not inherited from a base)")
    description: str = Field("", description="one line for the report (not inherited)")
    vehicle: NonEmpty = Field("bev_midsize", description="a vehicle set (vehicle/params/) "
                              "or FILE.yaml")
    tyre: Tyre = Tyre()
    actuator: Actuator = Actuator()
    road: Road = Road()
    initial_speed_kmh: float = Field(130.0, ge=1.0, le=300.0)
    driver: Driver = Driver()
    abs: Abs = Abs()
    sim: Sim = Sim()
    outputs: Outputs = Outputs()
    regen: Regen = Regen()
    thermal: Thermal = Thermal()
    faults: list[Fault] = Field(default_factory=list, description="corner faults, at most "
                                "one per corner (actuator/faults.py)")

    @model_validator(mode="before")
    @classmethod
    def _empty_sections(cls, data):
        # an empty section (``tyre:`` with nothing under it) is all defaults
        if isinstance(data, dict):
            data = {k: ({} if k in _SECTIONS and v is None else v) for k, v in data.items()}
        return data

    @field_validator("description", mode="before")
    @classmethod
    def _no_none(cls, v):
        return "" if v is None else v

    @model_validator(mode="after")
    def _check(self):
        if self.driver.t_start_s >= self.sim.t_end_s:
            raise _fail("driver.t_start_s", "brake demand starts after the end")
        seen = set()
        for i, f in enumerate(self.faults):
            if f.corner in seen:
                raise _fail(f"faults[{i}].corner", f"a second fault at {f.corner} "
                            "(one per corner)")
            seen.add(f.corner)
            if f.t_s is not None and f.t_s >= self.sim.t_end_s:
                raise _fail(f"faults[{i}].t_s", f"{f.t_s:g} s: the fault starts after the "
                            f"end of the run (sim.t_end_s {self.sim.t_end_s:g} s)")
        # what the tyre meets is the segment's mu times mu_scale: ice ~0.05 to a dry race
        # surface ~1.5; below 0.05 no stop fits in sim.t_end_s's ceiling
        for i, seg in enumerate(self.road.segments):
            for side in ("mu_left", "mu_right"):
                mu = getattr(seg, side) * self.tyre.mu_scale
                if not 0.05 - 1e-12 <= mu <= 1.5 + 1e-12:
                    raise _fail(f"road.segments[{i}].{side}", f"{getattr(seg, side):g} x "
                                f"tyre.mu_scale {self.tyre.mu_scale:g} = {mu:.3g}: the road's "
                                "effective friction must lie within 0.05 (ice) .. 1.5")
        return self


def scenario_schema() -> dict:
    """The JSON Schema of a scenario file (what ``dehb schema`` prints)."""
    schema = ScenarioFile.model_json_schema()
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}


# ---- pydantic's errors as one line naming the key ---------------------------------------


def _show(value) -> str:
    return shown(value)     # bounded in length and in the work it takes (alias bombs)


def _model_of(annotation):
    """The section model inside a field's annotation (through lists, unions, Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        m = _model_of(arg)
        if m is not None:
            return m
    return None


def _allowed_keys(loc) -> list[str]:
    model = ScenarioFile
    for part in loc:
        if isinstance(part, int) or str(part).startswith("*"):
            continue
        field = model.model_fields.get(part)
        sub = _model_of(field.annotation) if field else None
        if sub is None:
            break
        model = sub
    return sorted(model.model_fields)


def _key(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif not str(part).startswith("*"):      # union tags are not keys
            out += f".{part}" if out else str(part)
    return out


def _input_error(src, exc: ValidationError) -> InputError:
    """The first of pydantic's errors as today's one line: file, key, what is wrong."""
    e = exc.errors(include_url=False)[0]
    loc, kind, ctx, value = tuple(e["loc"]), e["type"], e.get("ctx") or {}, e.get("input")
    key = _key(loc)
    if kind == "dehb":
        key = ".".join(k for k in (key, ctx["key"]) if k)
        return InputError(src, key, ctx["msg"])
    messages = {
        "missing": "missing required key",
        "extra_forbidden": f"unknown key (allowed: {', '.join(_allowed_keys(loc[:-1]))})",
        "greater_than_equal": f"{_show(value)} is below the minimum {ctx.get('ge')!r}",
        "less_than_equal": f"{_show(value)} is above the maximum {ctx.get('le')!r}",
        "finite_number": f"expected a finite number, got {_show(value)}",
        "float_type": f"expected a number, got {_show(value)}",
        "int_type": f"expected an integer, got {_show(value)}",
        "bool_type": f"expected true or false, got {_show(value)}",
        "string_type": f"expected a string, got {_show(value)}",
        "string_too_short": "expected a non-empty string",
        "literal_error": f"unknown value {_show(value)} (expected {ctx.get('expected')})",
        "model_type": f"expected a mapping, got {type(value).__name__}",
        "model_attributes_type": f"expected a mapping, got {type(value).__name__}",
        "dict_type": f"expected a mapping, got {type(value).__name__}",
        "list_type": f"expected a list, got {type(value).__name__}",
        "too_short": "expected a non-empty list",
    }
    return InputError(src, key or None, messages.get(kind, e["msg"]))


# ---- the validated scenario, SI ----------------------------------------------------------


@dataclass(frozen=True)
class RoadSegment:
    x_from: float
    mu_left: float
    mu_right: float


@dataclass(frozen=True)
class Scenario:
    """A validated scenario in SI units; references to parameter sets are resolved to
    names or absolute paths but not yet loaded."""

    source: str
    name: str
    description: str
    vehicle: str
    tyre_model: str
    tyre_file: str
    mu_scale: float
    relaxation_scale: float
    lmuv: float | None            # None: the tyre file's LMUV
    lmuv_v0: float | None         # None: the tyre file's LONGVL
    designs: tuple[str, str, str, str]
    corner_params: str
    grade: float
    segments: tuple[RoadSegment, ...]
    v0: float
    t_brake_start: float
    p_demand: float
    decel_demand: float | None
    rear_share: float
    ramp: float
    abs_enabled: bool
    abs_params: str
    t_end: float
    dt: float
    vehicle_substeps: int
    output_dt: float
    plots: bool = True
    write_trace: bool = True
    front_share: float = 1.0
    path_radius: float = 0.0
    path_offset: float = 0.0
    steering: str = "none"
    steering_params: tuple = ()     # ((key, value), ...) overrides of driver.yaml
    hold_speed: bool = False        # the accelerator holds v0 until the brake demand
    abs_type: str = "threshold"     # threshold (controllers/abs.py) | slip (slip_abs.py)
    thermal: bool = False           # disc/pad temperatures and pad fade (actuator/thermal.py)
    thermal_params: str = "default"
    faults: tuple = ()      # ((corner index, kind, t_s, bias_Pa, orifice_diameter_m), ...)
    regen_enabled: bool = False
    regen_layout: str | None = None    # None: the vehicle file's powertrain layout
    pid_gains: str = "default"      # gains file (controllers/params/pid.yaml form)


def _looks_like_path(value: str) -> bool:
    return value.endswith((".yaml", ".yml", ".tir")) or "/" in value


def _ref(value: str, folder: Path, src, key: str) -> str:
    """A parameter-set reference: a bare name stays a name; a path (relative to
    ``folder``, the scenario file's) is resolved and must exist."""
    if not _looks_like_path(value):
        return value
    p = Path(value)
    path = p if p.is_absolute() else (folder / p).resolve()
    if not path.is_file():
        raise InputError(src, key, f"{not_a_file(path)}: {value}")
    return str(path)


def _gains_ref(value: str, folder: Path, src) -> str:
    """``actuator.gains``: ``default`` or a gains file (resolved, must exist)."""
    if value != "default" and not _looks_like_path(value):
        raise InputError(src, "actuator.gains", f"expected default or a FILE.yaml, got {value!r}")
    return _ref(value, folder, src, "actuator.gains")


def _tyre_set(m: Tyre, folder: Path, src) -> tuple[str, str]:
    """``(model, file)``: the tyre file decides the model; a contradicting ``model`` is an
    error, not an override."""
    file = m.file or DEFAULT_TYRE_SET[m.model or "mf"]
    if file == "default":
        file = DEFAULT_TYRE_SET[m.model or "mf"]
    # the resolver dehb tyre uses too (vehicle.parameters.resolve_tyre)
    model, ref = resolve_tyre(file, folder, src, "tyre.file")
    if m.model is not None and m.model != model:
        kind = {"mf": "a Magic Formula (.tir)", "dugoff": "a Dugoff (.yaml)"}[model]
        raise InputError(src, "tyre.model", f"{m.model!r} contradicts tyre.file {file!r}, "
                         f"{kind} set (drop tyre.model or give a {m.model} file)")
    return model, ref


def _to_scenario(f: ScenarioFile, src, folder: Path, default_name: str) -> Scenario:
    tyre_model, tyre_file = _tyre_set(f.tyre, folder, src)
    d = f.actuator.design
    if isinstance(d, CornerDesigns):
        designs = tuple(_ref(getattr(d, c), folder, src, f"actuator.design.{c}")
                        for c in CORNERS)
    else:
        designs = (_ref(d, folder, src, "actuator.design"),) * 4
    drv = f.driver
    from controllers.driver import DRIVER_FILE, default_driver_params, with_overrides
    try:
        with_overrides(default_driver_params(), drv.steering_params, DRIVER_FILE)
    except InputError as exc:
        raise InputError(src, f"driver.steering_params.{exc.key}", exc.message) from None
    return Scenario(
        source=str(src), name=f.name or default_name, description=f.description,
        vehicle=_ref(f.vehicle, folder, src, "vehicle"),
        tyre_model=tyre_model, tyre_file=tyre_file, mu_scale=f.tyre.mu_scale,
        relaxation_scale=f.tyre.relaxation_scale, lmuv=f.tyre.lmuv,
        lmuv_v0=f.tyre.lmuv_reference_speed_mps,
        designs=designs, corner_params=_ref(f.actuator.params, folder, src, "actuator.params"),
        pid_gains=_gains_ref(f.actuator.gains, folder, src),
        grade=f.road.grade_pct / 100.0,
        segments=tuple(RoadSegment(s.x_from_m, s.mu_left, s.mu_right) for s in f.road.segments),
        v0=f.initial_speed_kmh / 3.6, t_brake_start=drv.t_start_s,
        p_demand=drv.p_demand_bar * 1e5, decel_demand=drv.decel_demand_mps2,
        rear_share=drv.rear_share, ramp=drv.ramp_s, abs_enabled=f.abs.enabled,
        abs_params=_ref(f.abs.params, folder, src, "abs.params"), abs_type=f.abs.type,
        t_end=f.sim.t_end_s, dt=f.sim.dt_s, vehicle_substeps=f.sim.vehicle_substeps,
        output_dt=f.sim.output_dt_s, plots=f.outputs.plots, write_trace=f.outputs.trace,
        front_share=drv.front_share, path_radius=f.road.path_radius_m,
        path_offset=f.road.path_offset_m, steering=drv.steering,
        steering_params=tuple(sorted(drv.steering_params.items())), hold_speed=drv.hold_speed,
        thermal=f.thermal.enabled,
        thermal_params=_ref(f.thermal.params, folder, src, "thermal.params"),
        faults=_faults(f), regen_enabled=f.regen.enabled, regen_layout=f.regen.layout)


def _faults(f: ScenarioFile) -> tuple:
    from actuator.faults import DEFAULT_BIAS_BAR, DEFAULT_ORIFICE_MM

    return tuple(
        (CORNERS.index(x.corner), x.kind,
         x.t_s if x.t_s is not None else f.driver.t_start_s,
         (x.bias_bar if x.bias_bar is not None else DEFAULT_BIAS_BAR) * 1e5,
         (x.orifice_diameter_mm if x.orifice_diameter_mm is not None
          else DEFAULT_ORIFICE_MM) * 1e-3)
        for x in f.faults)


# ---- bases and deep merge ----------------------------------------------------------------

_OWN_KEYS = ("name", "description", "base")     # never inherited


def deep_merge(base: dict, over: dict) -> dict:
    """``over`` on top of ``base``: mappings merge key by key, anything else replaces."""
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = v
    return out


def _absolute_refs(data: dict, folder: Path) -> dict:
    """A base's relative file references made absolute, so that they keep pointing where
    the base meant once merged into a file in another folder."""
    def fix(v):
        if isinstance(v, str) and _looks_like_path(v) and not Path(v).is_absolute():
            return str((folder / v).resolve())
        return v

    data = dict(data)
    if "vehicle" in data:
        data["vehicle"] = fix(data["vehicle"])
    for sec, keys in (("tyre", ("file",)), ("actuator", ("design", "params", "gains")),
                      ("abs", ("params",)), ("thermal", ("params",))):
        if isinstance(data.get(sec), dict):
            s = dict(data[sec])
            for k in keys:
                if isinstance(s.get(k), dict):
                    s[k] = {c: fix(v) for c, v in s[k].items()}
                elif k in s:
                    s[k] = fix(s[k])
            data[sec] = s
    return data


def _base_path(value, folder: Path, src) -> Path:
    if not isinstance(value, str) or not value:
        raise InputError(src, "base", f"expected a scenario file or name, got {_show(value)}")
    p = Path(value)
    p = p if p.is_absolute() else folder / p
    if p.is_file():
        return p.resolve()
    shipped = shipped_scenario(value)
    if shipped is not None:
        return shipped.resolve()
    raise InputError(src, "base", f"no such scenario: {value}")


def _text_keys(node, src, path: str = "") -> None:
    """Every mapping key in a scenario file is text: YAML gives ``1:`` an integer key and
    ``~:`` a null one, which pydantic reported as ``[1]: Keys should be strings`` (and a
    key of an overriding file as the base's error)."""
    if isinstance(node, dict):
        for k, v in node.items():
            if not isinstance(k, str):
                raise InputError(src, path or None, f"a key must be text, got {shown(k)} "
                                 f"({type(k).__name__ if k is not None else 'null'})")
            _text_keys(v, src, f"{path}.{k}" if path else k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _text_keys(v, src, f"{path}[{i}]")


def _with_bases(data, src, folder: Path, chain: tuple[Path, ...]) -> dict:
    """``data`` merged over its chain of bases (each base's own keys dropped)."""
    data = require_mapping(data, src)
    _text_keys(data, src)
    if data.get("base") is None:
        return dict(data)
    path = _base_path(data["base"], folder, src)
    if path in chain:
        names = " -> ".join(p.name for p in (*chain, path))
        raise InputError(src, "base", f"the bases form a cycle: {names}")
    with referenced(src, "base"):      # a base that is not YAML, or not a mapping
        text = read_yaml(path)
        require_mapping(text, path)
    raw = _with_bases(text, path, path.parent, (*chain, path))
    raw = _absolute_refs({k: v for k, v in raw.items() if k not in _OWN_KEYS}, path.parent)
    own = {k: v for k, v in data.items() if k != "base"}
    return deep_merge(raw, own)


# ---- entry points -------------------------------------------------------------------------


def shipped_scenario(name: str) -> Path | None:
    """The shipped scenario file called ``name`` (``emergency_130``), or None."""
    f = SCENARIO_DIR / f"{name}.yaml"
    return f if name and "/" not in name and f.is_file() else None


def shipped_scenarios() -> dict[str, Path]:
    """Every shipped scenario by name."""
    return {p.stem: p for p in sorted(SCENARIO_DIR.glob("*.yaml"))}


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file (keys: :class:`ScenarioFile`); a bare name
    without suffix that is not a file is a shipped scenario (``emergency_130``), also where
    a folder of that name is in the way (``dehb run emergency_130 --out .`` writes one)."""
    if str(path) == "":
        raise InputError(None, "scenario", "an empty name: give a scenario file or name")
    p = Path(path)
    if not p.suffix and not p.is_file() and shipped_scenario(str(path)):
        p = shipped_scenario(str(path))
    elif not p.suffix and not p.exists():
        raise InputError(path, None, "no such file, nor a shipped scenario (dehb list names "
                         "them; names are case-sensitive)")
    return _validate(read_yaml(p), p, p.parent, p.stem, (p.resolve(),))


def scenario_from_dict(data, source: str | Path = "<dict>") -> Scenario:
    """Validate a scenario given as a dict (the keys of a scenario file).  ``source``
    names it in error messages and in the result; file references and ``base`` are
    resolved relative to ``source``'s folder (the current folder for the default).

    >>> sc = scenario_from_dict({"base": "emergency_130", "abs": {"enabled": False}})
    >>> sc.abs_enabled, sc.v0 * 3.6, sc.name
    (False, 130.0, '<dict>')
    """
    src = Path(source)
    folder = src.parent if str(source) != "<dict>" else Path.cwd()
    return _validate(data, src, folder, src.stem or str(source), ())


def _sets(data, loc) -> bool:
    """Whether the scenario mapping ``data`` itself gives the value at pydantic's ``loc``
    (a list is given whole: a file that gives ``road.segments`` gives every segment)."""
    cur = data
    for part in loc:
        if isinstance(cur, list):
            return True
        if isinstance(part, int) or str(part).startswith("*") or not isinstance(cur, dict):
            return True
        if part not in cur:
            return False
        cur = cur[part]
    return True


def _origin(data, src, folder: Path, loc):
    """The base in the chain of ``src``'s bases that gives the value at ``loc``, with the
    file whose ``base`` names it: ``None`` when ``src`` gives it itself (or has no base)."""
    if not isinstance(data, dict) or _sets(data, loc) or data.get("base") is None:
        return None
    try:
        path = _base_path(data["base"], folder, src)
        deeper = _origin(read_yaml(path), path, path.parent, loc)
    except InputError:           # the bases were read once already; be safe anyway
        return None
    return (path, src) if deeper is None else deeper


def _validate(data, src, folder: Path, default_name: str, chain) -> Scenario:
    merged = _with_bases(data, src, folder, chain)
    try:
        f = ScenarioFile.model_validate(merged)
    except ValidationError as exc:
        err = _input_error(src, exc)
        # a value the file takes from a base (or a base's base) is the base's error: name
        # it, with the file that pointed to it.  Only a value one file gives: a cross-field
        # error (dehb's own checks) or a missing key stays the merged scenario's, the file
        # the user asked for
        e = exc.errors(include_url=False)[0]
        if e["type"] not in ("dehb", "missing"):
            origin = _origin(data, src, folder, tuple(e["loc"]))
            if origin is not None:
                base, by = origin
                err = referenced_by(InputError(base, err.key, err.message), by, "base")
        raise err from None
    return _to_scenario(f, src, folder, default_name)


def default_scenario_path() -> Path:
    return SCENARIO_DIR / "emergency_130.yaml"
