"""``dehb crosscheck``: the sizing framework against the multiphysics reference (Fig. 6-7)."""

from __future__ import annotations

import math
from pathlib import Path

from actuator.crosscheck import MAX_HOLD_S, crosscheck_report, write_crosscheck_figures
from actuator.params import CORNER_FILE, get_design, load_corner_params
from dehb_io import InputError, json_text

# (label, framework key, reference key, deviation key, unit, scale)
_ROWS = [
    ("time to contact", "t_contact_framework_s", "t_contact_reference_s", None, "ms", 1e3),
    ("peak current, gap closure", "peak_current_framework_A", "peak_current_reference_A",
     "peak_current_deviation", "A", 1.0),
    ("current at end of acceleration", "current_end_of_acceleration_framework_A",
     "current_end_of_acceleration_reference_A", "end_of_acceleration_current_deviation", "A",
     1.0),
    ("most negative current", "min_current_framework_A", "min_current_reference_A", None, "A",
     1.0),
    ("peak electric power", "peak_power_framework_W", "peak_power_reference_W",
     "peak_power_deviation", "W", 1.0),
    ("steady current (hold)", "steady_current_framework_A", "steady_current_reference_A",
     "steady_current_deviation", "A", 1.0),
    ("steady pressure (hold)", "p_max_bar", "steady_pressure_reference_bar", None, "bar", 1.0),
]


def add_arguments(p):
    p.add_argument("--design", default="optimised",
                   help="design name (optimised, solution-a) or a design FILE.yaml")
    p.add_argument("--params", default=str(CORNER_FILE), help="corner parameter file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="DIR", help="write Fig. 6, Fig. 7 and pressure plots here")
    p.add_argument("--hold", type=float, default=2.0, metavar="S",
                   help="holding time after t_cont for the steady state [s] (default 2)")
    p.add_argument("--attribute", action="store_true",
                   help="also rerun with one effect switched off at a time (slower)")


def run(args) -> int:
    params = load_corner_params(args.params)
    design = get_design(args.design)
    if not (math.isfinite(args.hold) and 0.0 < args.hold <= MAX_HOLD_S):
        raise InputError(None, "--hold", f"expected a time in (0, {MAX_HOLD_S:g}] s, got "
                         f"{args.hold!r}")
    try:
        cc, report = crosscheck_report(design, params, hold_s=args.hold,
                                       attribute=args.attribute)
    except ValueError as exc:
        raise InputError(None, "--design", str(exc)) from None
    if args.out:
        report["figures"] = [str(p) for p in write_crosscheck_figures(cc, Path(args.out))]
    if args.json:
        print(json_text(report))
        return 0
    s = report
    print(f"design {design.name}: framework vs multiphysics reference, Fig. 6 voltage "
          f"(hold {s['V_hold_V']:.3f} V for {s['hold_s']:g} s)")
    print(f"  {'':34s} {'framework':>10s} {'reference':>10s} {'deviation':>10s}")
    for label, kf, kr, kd, unit, scale in _ROWS:
        dev = f"{100.0 * s[kd]:+9.2f}%" if kd else ""
        print(f"  {label:34s} {s[kf] * scale:10.4g} {s[kr] * scale:10.4g} {dev:>10s}  {unit}")
    print(f"  deviation = {s['deviation_definition']}")
    for row in report.get("attribution", []):
        print(f"  {row['variant']:38s} peak I {100 * row['peak_current_deviation']:+6.2f}%  "
              f"I(t_acc) {100 * row['end_of_acceleration_current_deviation']:+6.2f}%  "
              f"peak P {100 * row['peak_power_deviation']:+6.2f}%")
    for f in report.get("figures", []):
        print(f"  wrote {f}")
    return 0
