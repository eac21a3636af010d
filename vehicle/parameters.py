"""Load and validate vehicle parameter files and locate the default tyre set.

Every key has a physical range (:data:`VEHICLE_RANGES`, the reasoning beside each): the
car this tool models is a passenger car or light van (M1/N1, up to 3.5 t), so a 100 kg
"car", a spring of 1e15 N/m or a wheel of 1e-9 kg m^2 is refused with one line instead of
simulating nonsense.  Beyond the single values, :func:`check_vehicle` checks what only
combinations decide: a positive sprung mass, inertias that fit the mass (radii of gyration),
a CoG the rear axle stays down under.  :func:`check_vehicle_tyre` checks the car on its
tyre: rolling radius against the tyre's radius, and that the fastest modes stay inside the
stability region of the chassis' explicit RK4 at its largest step
(``vehicle.chassis.DT_MAX``, 1 ms; the modes the chassis docstring lists).
"""

from __future__ import annotations

import math
from pathlib import Path

from dehb_io import (
    InputError,
    check_keys,
    not_a_file,
    read_yaml,
    require_mapping,
    require_number,
    shown,
)
from vehicle.chassis import DT_MAX, VEHICLE_KEYS, VEHICLE_OPTIONAL_KEYS, tyre_geometry
from vehicle.tir import TyreParams, load_tyre

PARAMS_DIR = Path(__file__).resolve().parent / "params"
TYRE_DIR = PARAMS_DIR / "tyres"
# The default tyre ships with the package (origin and licence in the file's header).
SEDAN_TIR = TYRE_DIR / "sedan_pac2002.tir"
DUGOFF_DRY = PARAMS_DIR / "dugoff_dry_asphalt.yaml"
#: the shipped tyre sets by name: (model, file); every .tir in ``params/tyres/`` is one
TYRE_SETS = {**{p.stem: ("mf", p) for p in sorted(TYRE_DIR.glob("*.tir"))},
             "dugoff_dry_asphalt": ("dugoff", DUGOFF_DRY)}

#: suffixes that make a tyre reference a file (any case: ``Sedan.TIR``) rather than a name
TYRE_SUFFIXES = {".tir": "mf", ".yaml": "dugoff", ".yml": "dugoff"}


def resolve_tyre(value: str, folder=None, src=None, key: str | None = None) -> tuple[str, str]:
    """``(model, ref)`` of a tyre reference, as scenario files (``tyre.file``) and ``dehb
    tyre`` take it: the one resolver, so that a name accepted in one place is in the other.

    A shipped set's name (:data:`TYRE_SETS`: ``sedan_pac2002``, ``dugoff_dry_asphalt``)
    stays the name.  Anything else that ends in ``.tir`` / ``.yaml`` / ``.yml``, holds a
    ``/`` or exists is a path, relative to ``folder`` (the current folder when None), and must be a
    regular file; ``ref`` is then its absolute path.  The model follows from the set or the
    suffix.  ``src`` and ``key`` name the reference in errors (the scenario file and
    ``tyre.file``); without ``src`` (a command-line argument) the value itself is the
    subject of the line, ``nope.tir: no such file``, as for any file given on the line."""
    if value in TYRE_SETS:
        return TYRE_SETS[value][0], value
    p = Path(value)
    path = (p if p.is_absolute() else (Path(folder) if folder else Path.cwd()) / p).resolve()
    if p.suffix.lower() in TYRE_SUFFIXES or "/" in value or "\\" in value or path.exists():
        if not path.is_file():
            why = not_a_file(path)
            if src is None:
                raise InputError(value, key, why)
            raise InputError(src, key, f"{why}: {value}")
        model = TYRE_SUFFIXES.get(path.suffix.lower())
        if model is None:
            raise InputError(src if src is not None else value, key, "a tyre file must be "
                             ".tir (Magic Formula) or .yaml (Dugoff)")
        return model, str(path)
    known = ", ".join(TYRE_SETS)
    if src is None:
        raise InputError(value, key, f"no such file, nor a shipped tyre set ({known})")
    raise InputError(src, key, f"unknown tyre set {shown(value)} ({known}, or a .tir / "
                     ".yaml path)")


def tyre_file(ref) -> Path:
    """The file of a tyre reference resolved by :func:`resolve_tyre` (a set's name or a
    path)."""
    s = str(ref)
    return TYRE_SETS[s][1] if s in TYRE_SETS else Path(s)


# key -> (lowest, highest, why).  bev_midsize.yaml's values for scale in brackets.
VEHICLE_RANGES: dict[str, tuple[float, float, str]] = {
    "mass_kg": (500.0, 4000.0, "a passenger car or light van: quadricycles start below "
                "500 kg, N1 vans end at 3.5 t gross [2200]"),
    "wheelbase_m": (1.8, 4.0, "Smart ForTwo 1.87 m to a long-wheelbase van ~3.7 m [2.735]"),
    "track_front_m": (1.1, 2.0, "city car ~1.3 m to a wide SUV ~1.75 m [1.54]"),
    "track_rear_m": (1.1, 2.0, "as the front track [1.51]"),
    "front_axle_load_fraction": (0.3, 0.7, "rear-engined ~0.4 to front-heavy ~0.62 [0.53]"),
    "cog_height_m": (0.3, 1.2, "sports car ~0.45 m to a high van ~1.0 m [0.547]"),
    "unsprung_mass_per_wheel_kg": (10.0, 150.0, "wheel, tyre, hub, brake and half the links: "
                                   "25-70 kg on cars [45]"),
    "body_roll_inertia_kg_m2": (50.0, 8000.0, "see the gyration-radius check [1500]"),
    "body_pitch_inertia_kg_m2": (100.0, 15000.0, "see the gyration-radius check [2000]"),
    "body_yaw_inertia_kg_m2": (100.0, 15000.0, "see the gyration-radius check [2500]"),
    "wheel_spin_inertia_kg_m2": (0.3, 5.0, "wheel, tyre and brake disc about the axle: "
                                 "0.5-1.2 on cars (REFERENCES.md), up to ~3 on vans [1.2]"),
    "rolling_radius_m": (0.2, 0.6, "13-inch city-car wheel ~0.27 m to 22-inch SUV "
                         "~0.40 m, with margin [0.336]"),
    "drag_coefficient": (0.15, 1.0, "best production cars ~0.2, a van ~0.4 [0.267]"),
    "frontal_area_m2": (1.0, 6.0, "city car ~1.9 m^2 to a high van ~4.5 m^2 [2.36]"),
    "air_density_kg_m3": (0.7, 1.6, "4000 m altitude ~0.8 to -40 degC ~1.5 [1.204]"),
    "rolling_resistance_coefficient": (0.0, 0.05, "EU label tyres 0.005-0.012; 0 = none; "
                                       "0.05 is soft sand [0.009]"),
    "gravity_m_s2": (9.7, 9.9, "on Earth: 9.78 at the equator, 9.83 at the poles [9.81]"),
    "spring_rate_front_N_per_m": (5e3, 3e5, "body modes 0.8-3 Hz for 200-900 kg per corner;"
                                  " race cars reach 2e5 [48000]"),
    "spring_rate_rear_N_per_m": (5e3, 3e5, "as the front [46000]"),
    "damper_front_N_s_per_m": (100.0, 3e4, "damping ratio 0.05-1.5 of the body mode "
                               "[2800]"),
    "damper_rear_N_s_per_m": (100.0, 3e4, "as the front [2600]"),
    "antiroll_front_N_per_m": (0.0, 2e5, "0 = no bar; stiff bars ~1e5 [20000]"),
    "antiroll_rear_N_per_m": (0.0, 2e5, "as the front [10000]"),
    "tyre_vertical_stiffness_N_per_m": (1e5, 1e6, "car tyres 150-400 kN/m, van tyres to "
                                        "~600 kN/m [280835]"),
    "tyre_vertical_damping_N_s_per_m": (0.0, 1e4, "a few hundred to a few thousand N s/m "
                                        "[2000]"),
    "slip_speed_floor_m_s": (0.05, 2.0, "regularisation: below 0.05 m/s the slip ODE is "
                             "stiff; above 2 m/s it blurs the slip of a stopping car [0.3]"),
    "low_speed_blend_m_s": (0.1, 5.0, "TNO VXLOW-like fade of the carcass damping [1.0]"),
    "carcass_damping_long_N_s_per_m": (0.0, 5e4, "~0.5 of critical for the carcass on a "
                                       "quarter car ~8 kN s/m; see the RK4 check [8000]"),
    "carcass_damping_lat_N_s_per_m": (0.0, 5e4, "as the longitudinal [8000]"),
    "carcass_damping_residual_long_s": (0.0, 0.01, "damper / carcass stiffness at every "
                                        "speed, MF-Swift's DAMP_RESIDUAL (0.002 s in public "
                                        "MF 6.x parameter sets); 0.01 s adds d R^2 Kx / "
                                        "(I_w sigma) <= ~400 1/s, inside RK4 at 1 ms "
                                        "[0.002 in bev_midsize; 0 when left out]"),
    "relaxation_length_min_m": (0.035, 0.5, "slip relaxation V/sigma at 300 km/h inside "
                                "RK4 at 1 ms: sigma >= 83.3 x 1e-3 / 2.5 = 0.033 m [0.05]"),
    "steering_ratio": (8.0, 30.0, "steering-wheel / road-wheel angle: 14-18 on cars, ~10 "
                       "on karts and race cars, ~25 on vans [15]"),
    "ackermann_fraction": (0.0, 1.0, "parallel (0) to full Ackermann (1) [0.5]"),
}

# Radii of gyration of the sprung body, sqrt(I / m_s) [m]: a box of a car's size has
# ~0.5-0.8 m in roll and ~1.0-1.4 m in pitch and yaw; bev_midsize has 0.86, 0.99 and 1.11.
GYRATION_RANGES = {"body_roll_inertia_kg_m2": (0.3, 1.5),
                   "body_pitch_inertia_kg_m2": (0.5, 2.5),
                   "body_yaw_inertia_kg_m2": (0.5, 2.5)}
# Largest |lambda| dt the explicit RK4 may see: its stability region reaches 2.79 on the
# negative real axis and 2.83 on the imaginary one; 2.5 keeps a margin.
RK4_LAMBDA_DT_MAX = 2.5

#: the shipped vehicle sets (vehicle/params/NAME.yaml); bev_midsize_suv_tyre is bev_midsize
#: with its rolling radius left to the tyre, for suv_pac2002 (that file's header)
_VEHICLE_SETS = ("bev_midsize", "bev_midsize_suv_tyre")


def vehicle_path(name_or_path) -> Path:
    """The file of a vehicle set given by name (``vehicle/params/NAME.yaml``) or path."""
    s = str(name_or_path)
    path = Path(s)
    if path.suffix in (".yaml", ".yml"):
        return path
    if "/" in s or "\\" in s or path.is_absolute():
        raise InputError(s, None, "a vehicle file must end in .yaml or .yml")
    if s not in _VEHICLE_SETS and not (PARAMS_DIR / f"{s}.yaml").is_file():
        raise InputError(None, "vehicle", f"unknown vehicle set {shown(s)} (known: "
                         f"{', '.join(_VEHICLE_SETS)}; or a FILE.yaml)")
    return PARAMS_DIR / f"{s}.yaml"


def check_vehicle(v: dict, src) -> None:
    """Checks of combinations (module docstring); raises :class:`InputError`."""
    m, mu = v["mass_kg"], v["unsprung_mass_per_wheel_kg"]
    ms = m - 4.0 * mu
    if ms < 0.65 * m:
        raise InputError(src, "unsprung_mass_per_wheel_kg", f"4 x {mu:g} kg is "
                         f"{4 * mu / m:.0%} of mass_kg = {m:g} kg; cars carry 10-20 % "
                         "unsprung (at most 35 % is accepted)")
    for key, (lo, hi) in GYRATION_RANGES.items():
        k = math.sqrt(v[key] / ms)
        if not lo <= k <= hi:
            raise InputError(src, key, f"{v[key]:g} kg m^2 on a sprung mass of {ms:g} kg is a "
                             f"radius of gyration of {k:.2f} m; a car body has {lo:g} .. "
                             f"{hi:g} m")
    # the rear axle lifts off at a = g (1 - f) L / h; a car must stay on four wheels in
    # the hardest stop a dry road allows, ~1.2 g (bev_midsize: 2.35 g)
    a_lift = (1.0 - v["front_axle_load_fraction"]) * v["wheelbase_m"] / v["cog_height_m"]
    if a_lift < 1.2:
        raise InputError(src, "cog_height_m", f"{v['cog_height_m']:g} m: the rear axle would "
                         f"lift at {a_lift:.2f} g of braking (wheelbase {v['wheelbase_m']:g} m,"
                         f" {1 - v['front_axle_load_fraction']:.0%} on the rear); a car stays "
                         "on its wheels to at least 1.2 g")


def check_vehicle_tyre(v: dict, tyre: TyreParams, src, tyre_src=None) -> None:
    """The car on its tyre: the rolling radius against the tyre's unloaded radius (a
    loaded tyre rolls on 0.85-1.02 r0; bev_midsize: 0.336 m on the Sedan's 0.344 m), and
    the fastest modes of the chassis against its explicit RK4 at its largest step
    (vehicle/chassis.py: carcass damping on the wheel spin, wheel hop), with the radius
    and stiffness the car actually gets (:func:`vehicle.chassis.tyre_geometry`)."""
    tsrc = tyre_src or tyre.source
    try:
        r, kt = tyre_geometry(v, tyre)
    except ValueError:
        raise InputError(tsrc, "VERTICAL_STIFFNESS", "missing, and the vehicle file gives no "
                         "tyre_vertical_stiffness_N_per_m") from None
    r0 = tyre.coeffs.get("UNLOADED_RADIUS")
    key_r = "rolling_radius_m" if "rolling_radius_m" in v else None
    if not 0.2 <= r <= 0.6:
        raise InputError(src if key_r else tsrc, key_r or "UNLOADED_RADIUS",
                         f"rolling radius {r:.3g} m is outside 0.2 .. 0.6 m")
    if r0 is not None and not 0.85 <= r / r0 <= 1.02:
        raise InputError(src if key_r else tsrc, key_r or "UNLOADED_RADIUS",
                         f"rolling radius {r:.3g} m on a tyre of unloaded radius {r0:g} m "
                         f"({tsrc}) is {r / r0:.2f} r0; a loaded tyre rolls on 0.85 .. 1.02 r0"
                         + (_radius_advice(v, tyre, src) if key_r else ""))
    iw, mu = v["wheel_spin_inertia_kg_m2"], v["unsprung_mass_per_wheel_kg"]
    key_kt = ("tyre_vertical_stiffness_N_per_m" if "tyre_vertical_stiffness_N_per_m" in v
              else "unsprung_mass_per_wheel_kg")
    modes = {
        "carcass_damping_long_N_s_per_m": ("carcass damping on the wheel spin, c r^2 / I_w",
                                           v["carcass_damping_long_N_s_per_m"] * r * r / iw),
        key_kt: ("wheel hop, sqrt((k_t + k_s) / m_u)", math.sqrt(
            (kt + max(v["spring_rate_front_N_per_m"], v["spring_rate_rear_N_per_m"])) / mu)),
        "tyre_vertical_damping_N_s_per_m": ("tyre and damper on the wheel, c / m_u",
                                            (v["tyre_vertical_damping_N_s_per_m"]
                                             + max(v["damper_front_N_s_per_m"],
                                                   v["damper_rear_N_s_per_m"])) / mu),
    }
    for key, (what, lam) in modes.items():
        if lam * DT_MAX > RK4_LAMBDA_DT_MAX:
            raise InputError(src, key, f"{what} = {lam:.3g} 1/s: faster than the chassis' "
                             f"RK4 at {DT_MAX:g} s can follow (|lambda| dt <= "
                             f"{RK4_LAMBDA_DT_MAX:g}); with wheel_spin_inertia_kg_m2 = "
                             f"{iw:g}, unsprung_mass_per_wheel_kg = {mu:g}")


def _radius_advice(v: dict, tyre: TyreParams, src) -> str:
    """What to do when a vehicle file's rolling_radius_m does not fit the tyre: a measured
    radius belongs to the tyre it was measured on (bev_midsize's 0.336 m to the Sedan
    tyre), so the car on another tyre should take that tyre's own radius."""
    own = {k: x for k, x in v.items() if k != "rolling_radius_m"}
    try:
        r_own = tyre_geometry(own, tyre)[0]
    except ValueError:
        return ""
    r0 = tyre.coeffs["UNLOADED_RADIUS"]
    if not (0.2 <= r_own <= 0.6 and 0.85 <= r_own / r0 <= 1.02):
        return ""                     # the tyre's own radius would not do either
    here = Path(src).resolve() if src is not None else None
    fits = []
    for name, path in vehicle_sets().items():
        if path.resolve() == here:
            continue
        r = read_yaml(path).get("rolling_radius_m")
        if r is None or (isinstance(r, (int, float)) and 0.85 <= r / r0 <= 1.02):
            fits.append(name)
    return (f": this vehicle's rolling_radius_m was set for another tyre; leave it out to "
            f"take the tyre's ({r_own:.3f} m from its file)"
            + (f", or use the vehicle set {' or '.join(fits)}" if fits else ""))


def load_vehicle(name_or_path="bev_midsize") -> dict:
    """Read a vehicle parameter set by name (``vehicle/params/NAME.yaml``) or path.

    Returns a dict of floats (and ``name``, and ``powertrain`` when the file has the
    traction motors' section, :func:`vehicle.powertrain.load_powertrain`); unknown or
    missing keys, non-numbers, values outside :data:`VEHICLE_RANGES` and the combinations
    of :func:`check_vehicle` raise :class:`~dehb_io.InputError`.  The keys in
    :data:`vehicle.chassis.VEHICLE_OPTIONAL_KEYS` may be left out: the tyre file then gives
    the rolling radius and the tyre vertical stiffness (checked with the tyre by
    :func:`check_vehicle_tyre`), and the residual carcass damping is 0
    (:data:`vehicle.chassis.VEHICLE_DEFAULTS`).
    """
    path = vehicle_path(name_or_path)
    data = dict(require_mapping(read_yaml(path), path))
    powertrain = data.pop("powertrain", None)     # the traction motors (optional section)
    required = tuple(k for k in VEHICLE_KEYS[1:] if k not in VEHICLE_OPTIONAL_KEYS)
    check_keys(data, VEHICLE_KEYS, path, required=required)
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise InputError(path, "name", f"expected a string, got {shown(name)}")
    out: dict = {"name": name}
    for k in VEHICLE_KEYS[1:]:
        if k not in data:
            continue
        lo, hi, why = VEHICLE_RANGES[k]
        v = require_number(data[k], path, k)
        if not lo <= v <= hi:
            raise InputError(path, k, f"{shown(v)} is outside {lo:g} .. {hi:g}: {why}")
        out[k] = v
    check_vehicle(out, path)
    if powertrain is not None:
        from vehicle.powertrain import load_powertrain
        out["powertrain"] = load_powertrain(powertrain, path)
    return out


def vehicle_sets() -> dict[str, Path]:
    """The shipped vehicle parameter sets by name (the files of ``vehicle/params/`` that
    describe a car)."""
    out = {}
    for p in sorted(PARAMS_DIR.glob("*.yaml")):
        data = read_yaml(p)
        if isinstance(data, dict) and "mass_kg" in data:
            out[p.stem] = p
    return out


def default_tyre(model: str = "mf") -> TyreParams:
    """The dry-asphalt tyre: ``"mf"`` (the shipped Sedan PAC2002 .tir) or ``"dugoff"``."""
    if model == "mf":
        return load_tyre(SEDAN_TIR)
    if model == "dugoff":
        return load_tyre(DUGOFF_DRY)
    raise InputError(None, "tyre model", f"expected 'mf' or 'dugoff', got {shown(model)}")
