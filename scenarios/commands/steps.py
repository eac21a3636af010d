"""``dehb steps``: pressure steps to 20, 100 and 150 bar from rest (pads off the disc) for
the optimised design and Solution A under the corner cascade (paper Fig. 10-13)."""

from __future__ import annotations

import math
from pathlib import Path

from actuator.params import CORNER_FILE, load_corner_params
from controllers.pid import PID_FILE
from controllers.steps import (
    DESIGNS,
    DT_RANGE_S,
    LEVELS_BAR,
    T_END_RANGE_S,
    pressure_steps,
    write_steps,
)
from dehb_io import InputError


def add_arguments(p):
    p.add_argument("--out", required=True, help="output folder (PNGs and steps.json)")
    p.add_argument("--params", default=str(CORNER_FILE), help="corner parameter file")
    p.add_argument("--gains", default=str(PID_FILE), help="gains file (controllers/params)")
    p.add_argument("--t-end", type=float, default=1.0, help="simulated time per step [s]")
    p.add_argument("--dt", type=float, default=1e-4, help="corner step [s] (1e-4)")


def run(args) -> int:
    lo, hi = T_END_RANGE_S
    if not (lo <= args.t_end <= hi) or not math.isfinite(args.t_end):
        raise InputError(None, "--t-end", f"{args.t_end!r} s is outside {lo:g} .. {hi:g} s")
    if not (DT_RANGE_S[0] <= args.dt <= DT_RANGE_S[1]):
        raise InputError(None, "--dt", f"{args.dt!r} s is outside 1e-6 .. 1e-3 s")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(out, None, "exists and is not a folder")
    params = load_corner_params(args.params)
    results, report = pressure_steps(params, args.gains, DESIGNS, LEVELS_BAR, args.t_end,
                                     args.dt)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(out, None, f"cannot create the folder: {exc.strerror}") from None
    write_steps(out, results, report)
    for name in DESIGNS:
        for level in LEVELS_BAR:
            m = report["designs"][name][f"{level:g}bar"]
            print(f"{name:14s} {level:5.0f} bar: rise {m['rise_time_10_90_s'] * 1e3:6.1f} ms, "
                  f"t90 {m['t_90_s'] * 1e3:6.1f} ms, overshoot {m['overshoot_pct']:5.2f} %, "
                  f"I_pk {m['peak_current_A']:6.1f} A, P_pk {m['peak_power_W']:6.1f} W, "
                  f"E_90 {m['energy_to_90pct_J']:6.2f} J, hold {m['holding_power_W']:6.1f} W")
    print(f"wrote {out}/steps.json and pressure/current/power/energy PNGs")
    return 0
